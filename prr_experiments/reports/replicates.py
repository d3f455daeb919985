"""Reading the replicates of a sweep's runs: one row per replicate, for the pairs of
:func:`.pairing.pair_replicates`.

A run with ``sim.replicates > 1`` has ``replicates.parquet`` (one row per replicate: its index,
seeds, status, reason and every metric); a single run is its own replicate 0. A run that
stopped before writing its replicates (invalid config, a crash) stands for each of its
``sim.replicates`` replicates with its own status and reason, so that its partner's replicates
are excluded with that reason rather than left without a partner.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from prr_experiments.reports.pairing import REPLICATE

REPLICATES = Path("replicates.parquet")
REPLICATE_COUNT = "cfg.sim.replicates"


def _replicate_count(run: pd.Series) -> int:
    count = run.get(REPLICATE_COUNT)
    return 1 if count is None or pd.isna(count) else int(count)


def _run_replicates(run: pd.Series, metric_columns: list[str]) -> pd.DataFrame:
    """The replicate rows of one run (a row of :attr:`.load.SweepRuns.runs`)."""
    path = Path(run["run_dir"]) / REPLICATES
    config = run[[c for c in run.index if c.startswith("cfg.")] + ["run_dir", "job"]]
    if path.exists():
        rows = pd.read_parquet(path)
    elif run["status"] == "completed" or _replicate_count(run) == 1:
        rows = run[[c for c in metric_columns if c in run.index]].to_frame().T
        rows[REPLICATE] = 0
    else:
        rows = pd.DataFrame({REPLICATE: range(_replicate_count(run))})
        rows["status"], rows["reason"] = run["status"], run.get("reason", "")
    # The run's config on every row, in one block: a column at a time fragments the frame (a
    # pandas PerformanceWarning for each run of a study, whose config has ~200 keys).
    shared = pd.DataFrame({key: [value] * len(rows) for key, value in config.items()}, rows.index)
    return pd.concat([rows.drop(columns=[c for c in shared if c in rows]), shared], axis=1)


def replicate_rows(runs: pd.DataFrame) -> pd.DataFrame:
    """One row per replicate of every run.

    Parameters
    ----------
    runs : pandas.DataFrame
        :attr:`prr_experiments.reports.load.SweepRuns.runs` (``run_dir``, ``job``,
        ``status``, the ``cfg.*`` columns, the metrics).

    Returns
    -------
    pandas.DataFrame
        The run's ``cfg.*`` columns, ``run_dir`` and ``job`` on each of its replicates' rows,
        with ``replicate``, ``status``, ``reason``, the seed columns and the metrics of that
        replicate. Runs in the order of ``runs``, replicates in index order.
    """
    if runs.empty:
        return pd.DataFrame(columns=[*runs.columns, REPLICATE])
    metric_columns = [c for c in runs.columns if not c.startswith("cfg.")]
    frames = [_run_replicates(run, metric_columns) for _, run in runs.iterrows()]
    return pd.concat(frames, ignore_index=True)
