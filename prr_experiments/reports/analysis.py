"""The numbers of a sweep report, from the frame of runs (:func:`.load.collect`): which config
keys were swept, the A-S / plain-adaptive pairs (and gain-matched plain-adaptive partners) and
their ratios with bootstrap intervals, medians by controller.

Pure pandas: no files, no figures, no sentences.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

#: Metrics compared between paired runs: (metric, label).
BENEFIT_METRICS = (
    ("x_err_max_mm", "x max"),
    ("y_err_max_mm", "y max"),
    ("phi_err_max_deg", "phi max"),
    ("x_err_rms_mm", "x rms"),
    ("y_err_rms_mm", "y rms"),
    ("phi_err_rms_deg", "phi rms"),
)
#: The ratio columns of the maximum error on each axis (what the sentences and plots show).
MAX_RATIOS = ("ratio x max", "ratio y max", "ratio phi max")
#: The error a run is summarised by.
HEADLINE = "position_err_rms_mm"
CONTROLLER_PREFIX = "cfg.controller."
CONTROLLER_COLUMN = f"{CONTROLLER_PREFIX}name"
#: Columns of the per-controller table: magnitudes of the signed maxima, and the peak torque.
MAGNITUDES = {
    "abs x max (mm)": "x_err_max_mm",
    "abs y max (mm)": "y_err_max_mm",
    "abs phi max (deg)": "phi_err_max_deg",
}


def config_key(column: str) -> str:
    """The config key of a ``cfg.*`` column (``cfg.payload.mass`` -> ``payload.mass``)."""
    return column.removeprefix("cfg.")


def completed(frame: pd.DataFrame) -> pd.DataFrame:
    """The runs whose status is ``completed``."""
    return frame[frame["status"] == "completed"]


def swept_variables(frame: pd.DataFrame) -> list[str]:
    """Config columns (``cfg.*``) that take more than one value across the runs.

    A ``name`` key that is one-to-one with another varying key of its group (a payload's name
    and its mass) is dropped in favour of that key; a key that is null where its option does
    not have it varies only if it takes several values where it is set.

    Parameters
    ----------
    frame : pandas.DataFrame
        One row per run, config values in ``cfg.*`` columns.

    Returns
    -------
    list of str
        The varying columns, in the frame's column order.
    """
    columns = [c for c in frame.columns if c.startswith("cfg.") and not c.startswith("cfg.hydra")]
    # Keys that only some options have (K_p for PD, K_r for the others) are null elsewhere:
    # being present in some runs is not being swept.
    varying = [c for c in columns if frame[c].dropna().astype(str).nunique() > 1]
    keep = []
    for column in varying:
        if column.endswith(".name") and column != CONTROLLER_COLUMN:
            group = column[: -len("name")]
            twins = [
                other
                for other in varying
                if other != column
                and other.startswith(group)
                and frame.groupby(column)[other].nunique().max() == 1
                and frame.groupby(other)[column].nunique().max() == 1
            ]
            if twins:
                continue
        keep.append(column)
    return keep


def condition_variables(variables: list[str]) -> list[str]:
    """The swept variables that are not controller settings: what a pair has in common."""
    return [v for v in variables if not v.startswith(CONTROLLER_PREFIX)]


GAMMA_COLUMN = f"{CONTROLLER_PREFIX}Gamma"


def plain_adaptive(frame: pd.DataFrame) -> pd.Series:
    """Which runs are plain adaptive control: ``controller=adaptive``, or A-S with
    ``Gamma = 0`` (the same law, e* = e, computed by the same code)."""
    adaptive = frame[CONTROLLER_COLUMN] == "adaptive"
    if GAMMA_COLUMN in frame:
        gamma = pd.to_numeric(frame[GAMMA_COLUMN], errors="coerce")
        adaptive |= (frame[CONTROLLER_COLUMN] == "as") & (gamma == 0)
    return adaptive


MATCHED = "adaptive_matched"
#: The keys an ``adaptive_matched`` run shares with the A-S run it is matched to (its gains are
#: derived from them).
MATCHED_KEYS = tuple(
    f"{CONTROLLER_PREFIX}{key}" for key in ("K_r", "K_e", "Gamma", "Lambda", "K_C")
)
VARIANT_COLUMN = f"{CONTROLLER_PREFIX}variant"


def matched_partner(group: pd.DataFrame, run: pd.Series) -> pd.Series | None:
    """The ``adaptive_matched`` run of ``group`` matched to the A-S ``run``: the same A-S gains
    (:data:`MATCHED_KEYS`). None if there is none, or if ``run`` is not the printed law (the
    matching is derived for it)."""
    if str(run.get(VARIANT_COLUMN, "printed")) not in ("printed", "nan", "None"):
        return None
    candidates = group[group[CONTROLLER_COLUMN] == MATCHED]
    for _, candidate in candidates.iterrows():
        if all(str(candidate.get(key)) == str(run.get(key)) for key in MATCHED_KEYS):
            return candidate
    return None


def _ratios(run: pd.Series, base: pd.Series | None, prefix: str) -> dict:
    """``<prefix><label>`` = ``|run| / |base|`` for :data:`BENEFIT_METRICS` (NaN without a base
    or when the base's error is 0)."""
    out = {}
    for metric, label in BENEFIT_METRICS:
        reference = math.nan if base is None else abs(base[metric])
        out[f"{prefix}{label}"] = abs(run[metric]) / reference if reference > 0 else math.nan
    return out


def _partner(baseline: pd.DataFrame, run: pd.Series, variables: list[str]) -> pd.Series:
    """The baseline run whose other controller settings (K_C, ...) match ``run``'s, if any."""
    shared = [
        v
        for v in variables
        if v.startswith(CONTROLLER_PREFIX) and v not in (CONTROLLER_COLUMN, GAMMA_COLUMN)
    ]
    for _, candidate in baseline.iterrows():
        if all(str(candidate.get(v)) == str(run.get(v)) for v in shared):
            return candidate
    return baseline.iloc[0]


def pair_controllers(frame: pd.DataFrame, variables: list[str]) -> pd.DataFrame:
    """A-S runs beside the plain-adaptive run that differs from them only in the controller,
    and beside the gain-matched plain-adaptive run (``controller=adaptive_matched`` with the
    same A-S gains), if the sweep has one.

    Plain adaptive is ``controller=adaptive`` or A-S at ``Gamma = 0`` (:func:`plain_adaptive`);
    among several such partners the one with the A-S run's other controller settings is taken.

    Parameters
    ----------
    frame : pandas.DataFrame
        One row per run.
    variables : list of str
        The swept variables (:func:`swept_variables`).

    Returns
    -------
    pandas.DataFrame
        One row per completed A-S run with a completed plain-adaptive partner: the condition
        (the non-controller swept variables) and the A-S run's own swept gains, keyed by config
        key; ``ratio <label>`` = ``|A-S| / |adaptive|`` for :data:`BENEFIT_METRICS` (NaN when
        the adaptive error is 0); ``matched ratio <label>`` = ``|A-S| / |matched adaptive|``
        against its :func:`matched_partner` (NaN without one); ``as run``, ``adaptive run`` and
        ``matched run`` (None without one), run directories. Empty when no run is paired.
    """
    done = completed(frame)
    condition = condition_variables(variables)
    if CONTROLLER_COLUMN not in done or done.empty:
        return pd.DataFrame()
    rows = []
    groups = done.groupby(condition, dropna=False) if condition else [((), done)]
    for key, group in groups:
        key = key if isinstance(key, tuple) else (key,)
        adaptive = plain_adaptive(group)
        baseline = group[adaptive]
        if baseline.empty:
            continue
        synchronized = group[(group[CONTROLLER_COLUMN] == "as") & ~adaptive]
        for _, run in synchronized.iterrows():
            base = _partner(baseline, run, variables)
            row = {config_key(v): value for v, value in zip(condition, key, strict=True)}
            for column in variables:
                if column.startswith(CONTROLLER_PREFIX) and column != CONTROLLER_COLUMN:
                    row[config_key(column)] = run[column]
            matched = matched_partner(group, run)
            row.update(_ratios(run, base, "ratio "))
            row.update(_ratios(run, matched, "matched ratio "))
            row["as run"] = run["run_dir"]
            row["adaptive run"] = base["run_dir"]
            row["matched run"] = None if matched is None else matched["run_dir"]
            rows.append(row)
    return pd.DataFrame(rows)


#: Resamples and seed of the bootstrap intervals (SPEC 14), fixed so a report is reproducible.
BOOTSTRAP_RESAMPLES = 2000
BOOTSTRAP_SEED = 0


def paired_interval(statistic, samples: tuple[np.ndarray, ...]) -> tuple[float, float]:
    """95 % percentile bootstrap interval of ``statistic`` over paired ``samples`` (NaN with
    fewer than two pairs; the point itself when every resample gives it)."""
    from scipy.stats import bootstrap

    if len(samples[0]) < 2:
        return math.nan, math.nan
    with np.errstate(divide="ignore", invalid="ignore"):
        result = bootstrap(
            samples,
            statistic,
            paired=True,
            vectorized=False,
            n_resamples=BOOTSTRAP_RESAMPLES,
            method="percentile",
            random_state=BOOTSTRAP_SEED,
        )
    low, high = result.confidence_interval
    return float(low), float(high)


def surviving_fraction(adaptive: np.ndarray, matched: np.ndarray) -> float:
    """How much of A-S's benefit over plain adaptive survives gain matching:
    ``(1 - median(matched ratios)) / (1 - median(adaptive ratios))`` (1: all of it is the
    synchronization; 0: all of it is the larger velocity gain; NaN with no benefit at all)."""
    benefit = 1.0 - float(np.median(adaptive))
    return (1.0 - float(np.median(matched))) / benefit if benefit != 0 else math.nan


def matched_summary(pairs: pd.DataFrame, by: str | None = None) -> pd.DataFrame:
    """A-S against plain adaptive and against matched adaptive, side by side, with intervals.

    Parameters
    ----------
    pairs : pandas.DataFrame
        :func:`pair_controllers`.
    by : str or None
        A key to break the summary down by (a column of ``pairs``), or None for all pairs.

    Returns
    -------
    pandas.DataFrame
        One row per maximum-error axis (and value of ``by``), over the pairs that have both
        partners: ``pairs``; ``vs adaptive`` and ``vs matched``, the median ratios
        ``|A-S| / |partner|``; ``surviving``, :func:`surviving_fraction`; each with its 95 %
        paired bootstrap interval (``... low``, ``... high``). Empty without matched pairs.
    """
    if pairs.empty or "matched ratio x max" not in pairs:
        return pd.DataFrame()
    both = pairs.dropna(subset=[f"matched ratio {axis} max" for axis in ("x", "y", "phi")])
    if both.empty:
        return pd.DataFrame()
    groups = both.groupby(by) if by is not None else [(None, both)]
    rows = []
    for value, group in groups:
        for axis in ("x", "y", "phi"):
            adaptive = group[f"ratio {axis} max"].to_numpy(float)
            matched = group[f"matched ratio {axis} max"].to_numpy(float)
            row = {} if by is None else {by: value}
            row |= {"axis": f"{axis} max", "pairs": len(group)}
            statistics = {
                "vs adaptive": ((adaptive,), np.median),
                "vs matched": ((matched,), np.median),
                "surviving": ((adaptive, matched), surviving_fraction),
            }
            for name, (samples, statistic) in statistics.items():
                row[name] = float(statistic(*samples))
                row[f"{name} low"], row[f"{name} high"] = paired_interval(statistic, samples)
            rows.append(row)
    return pd.DataFrame(rows)


def ratio_summary(pairs: pd.DataFrame, by: str | None) -> pd.DataFrame:
    """Median ratios of the pairs, overall (``by`` None) or for each value of the key ``by``.

    A ``pairs`` column (how many pairs each median is over) follows ``by``.
    """
    ratio_columns = [c for c in pairs.columns if c.startswith("ratio ")]
    if by is None:
        summary = pairs[ratio_columns].median().to_frame().T
        summary.insert(0, "pairs", len(pairs))
        return summary
    grouped = pairs.groupby(by)[ratio_columns].median().reset_index()
    grouped.insert(1, "pairs", pairs.groupby(by).size().to_numpy())
    return grouped


def quartiles(values: pd.Series, by: pd.Series) -> pd.DataFrame:
    """The 25th, 50th and 75th percentiles of ``values`` for each value of ``by``.

    Parameters
    ----------
    values : pandas.Series
        The numbers, one per run or pair.
    by : pandas.Series
        The group of each, same index.

    Returns
    -------
    pandas.DataFrame
        Index: the groups, sorted; columns ``q25``, ``median``, ``q75``.
    """
    grouped = values.groupby(by)
    return pd.DataFrame(
        {"q25": grouped.quantile(0.25), "median": grouped.median(), "q75": grouped.quantile(0.75)}
    )


def controller_medians(frame: pd.DataFrame) -> pd.DataFrame:
    """Medians over the completed runs, one row per controller (one row if none is named).

    Columns: the controller, :data:`HEADLINE`, the magnitudes :data:`MAGNITUDES` of the signed
    maxima, ``torque_max_Nm``.
    """
    done = completed(frame)
    magnitudes = done.assign(**{label: done[key].abs() for label, key in MAGNITUDES.items()})
    shown = [HEADLINE, *MAGNITUDES, "torque_max_Nm"]
    if CONTROLLER_COLUMN in done:
        # A-S at Gamma = 0 is plain adaptive control: shown as such, not among the A-S runs.
        zero_gamma = plain_adaptive(done) & (done[CONTROLLER_COLUMN] == "as")
        labels = done[CONTROLLER_COLUMN].where(~zero_gamma, "as, Gamma = 0 (plain adaptive)")
        magnitudes = magnitudes.assign(**{CONTROLLER_COLUMN: labels})
        return magnitudes.groupby([CONTROLLER_COLUMN])[shown].median().reset_index()
    return magnitudes[shown].median().to_frame().T


def oracle_run_count(frame: pd.DataFrame) -> int:
    """How many runs used the oracle estimator (the true parameters: simulation only).

    Read from the ``oracle`` and ``estimator`` fields of ``metrics.json``; runs without them
    (unfinished) are not counted.
    """
    flagged = pd.Series(False, index=frame.index)
    # eq() rather than fillna(False): these columns are of object dtype when unfinished runs
    # leave NaN in them, and fillna on object dtype downcasts (a pandas FutureWarning).
    if "oracle" in frame:
        flagged |= frame["oracle"].eq(True)
    if "estimator" in frame:
        flagged |= frame["estimator"].eq("oracle")
    return int(flagged.sum())
