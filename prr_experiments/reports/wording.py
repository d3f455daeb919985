"""How every report words a ratio and an interval, so that the same number reads the same in
the sweep report, the robustness report and the paper report.
"""

from __future__ import annotations


def percent_change(ratio: float, words: bool = False) -> str:
    """A ratio as the change it is, to 0.1 %.

    Parameters
    ----------
    ratio : float
        New over old (A-S over its partner, ours over the paper's, ...).
    words : bool
        False: signed (0.93 -> ``"-7.0 %"``, 1.02 -> ``"+2.0 %"``); True: in words
        (``"7.0 % smaller"``, ``"2.0 % larger"``; no change is "0.0 % smaller").

    Returns
    -------
    str
    """
    change = (ratio - 1.0) * 100
    if words:
        return f"{abs(change):.1f} % {'smaller' if change <= 0 else 'larger'}"
    return f"{change:+.1f} %"


def with_interval(value: float, low: float, high: float, digits: int = 3) -> str:
    """``value [low, high]``, each to ``digits`` decimals: ``0.974 [0.952, 0.985]``."""
    return f"{value:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"


def made_from(sweep_dir, runs: int, statuses, members: str, names, conditions: int) -> str:
    """The first sentence of a study report (robustness, synchronization family): the sweep,
    its runs and simulations, who was compared and on how many conditions.

    Parameters
    ----------
    sweep_dir : path-like
    runs : int
        Runs of the sweep.
    statuses : pandas.Series of str
        The status of every simulation (one per replicate).
    members : str
        What was compared ("arms", "controllers"), followed by ``names``.
    names : sequence of str
    conditions : int
    """
    done = int((statuses == "completed").sum())
    return (
        f"Made from `{sweep_dir}` ({runs} runs, {len(statuses)} simulations of which {done} "
        f"completed; {members} {', '.join(names)}; {conditions} conditions)."
    )
