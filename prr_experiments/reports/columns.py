"""The vocabulary of a frame of runs (:func:`.load.collect`): its config columns, the metrics the
reports compare, which runs completed, which keys were swept, which runs are plain adaptive.

Pure pandas: no files, no statistics, no sentences.
"""

from __future__ import annotations

import pandas as pd

CONTROLLER_PREFIX = "cfg.controller."
CONTROLLER_COLUMN = f"{CONTROLLER_PREFIX}name"
GAMMA_COLUMN = f"{CONTROLLER_PREFIX}Gamma"
VARIANT_COLUMN = f"{CONTROLLER_PREFIX}variant"
#: The controller option of plain adaptive control at A-S's own gains (issue 16).
MATCHED = "adaptive_matched"
#: Metrics compared between the paired runs of a sweep: (metric, label).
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
#: The synchronization family's metrics (issue 24), in the per-controller table when the runs
#: recorded them (older runs did not).
FAMILY_METRICS = ("contour_err_rms_mm", "leg_sync_err_rms_mm", "coupling_share")
#: Columns of the per-controller table: magnitudes of the signed maxima.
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


def plain_adaptive(frame: pd.DataFrame) -> pd.Series:
    """Which runs are plain adaptive control: ``controller=adaptive``, or A-S with
    ``Gamma = 0`` (the same law, e* = e, computed by the same code)."""
    adaptive = frame[CONTROLLER_COLUMN] == "adaptive"
    if GAMMA_COLUMN in frame:
        gamma = pd.to_numeric(frame[GAMMA_COLUMN], errors="coerce")
        adaptive |= (frame[CONTROLLER_COLUMN] == "as") & (gamma == 0)
    return adaptive
