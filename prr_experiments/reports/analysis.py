"""The numbers of a sweep report, from its controller pairs (:func:`.pairing.pair_controllers`)
and its frame of runs (:func:`.load.collect`): the gain-matched summary with its bootstrap
intervals, median ratios, quartiles, medians by controller.

Pure pandas: no files, no figures, no sentences.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from prr_experiments.reports.columns import (
    CONTROLLER_COLUMN,
    FAMILY_METRICS,
    HEADLINE,
    MAGNITUDES,
    completed,
    plain_adaptive,
)
from prr_experiments.reports.statistics import bootstrap_interval, surviving_fraction


def matched_summary(pairs: pd.DataFrame, by: str | None = None) -> pd.DataFrame:
    """A-S against plain adaptive and against matched adaptive, side by side, with intervals.

    Parameters
    ----------
    pairs : pandas.DataFrame
        :func:`.pairing.pair_controllers`.
    by : str or None
        A key to break the summary down by (a column of ``pairs``), or None for all pairs.

    Returns
    -------
    pandas.DataFrame
        One row per maximum-error axis (and value of ``by``), over the pairs that have both
        partners: ``pairs``; ``vs adaptive`` and ``vs matched``, the median ratios
        ``|A-S| / |partner|``; ``surviving``, :func:`.statistics.surviving_fraction`; each with
        its :func:`.statistics.bootstrap_interval` (``... low``, ``... high``). Empty without
        matched pairs.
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
                row[f"{name} low"], row[f"{name} high"] = bootstrap_interval(statistic, samples)
            rows.append(row)
    return pd.DataFrame(rows)


def median_ratios(pairs: pd.DataFrame, by: str | None) -> pd.DataFrame:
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
    maxima, ``torque_max_Nm``, and those of :data:`.columns.FAMILY_METRICS` the runs recorded.
    """
    done = completed(frame)
    magnitudes = done.assign(**{label: done[key].abs() for label, key in MAGNITUDES.items()})
    shown = [HEADLINE, *MAGNITUDES, "torque_max_Nm", *(m for m in FAMILY_METRICS if m in done)]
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
