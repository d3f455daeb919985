"""Which run goes with which, for every report: the one paired ratio, the sweep report's
controller pairs (A-S beside plain adaptive and gain-matched plain adaptive) and the study's
replicate pairs (same condition, same replicate, same seeds).

Pure pandas: no files, no statistics (:mod:`.statistics`), no sentences.

A sweep run's partner is the first run whose key columns print as its own: a key that an
option lacks is null (NaN), and NaN equals NaN only as text.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from prr_experiments.reports.columns import (
    BENEFIT_METRICS,
    CONTROLLER_COLUMN,
    CONTROLLER_PREFIX,
    GAMMA_COLUMN,
    MATCHED,
    VARIANT_COLUMN,
    completed,
    condition_variables,
    config_key,
    plain_adaptive,
)

#: The keys an ``adaptive_matched`` run shares with the A-S run it is matched to (its gains are
#: derived from them).
MATCHED_KEYS = tuple(
    f"{CONTROLLER_PREFIX}{key}" for key in ("K_r", "K_e", "Gamma", "Lambda", "K_C")
)
#: The replicate key of the rows :mod:`.replicates` reads.
REPLICATE = "replicate"


class PairingError(ValueError):
    """The rows of the two controllers do not pair one to one."""


def paired_ratio(a, b):
    """``|a| / |b|``, the ratio of every pair of every report; NaN where ``b`` is 0 or missing.

    Parameters
    ----------
    a, b : float or numpy.ndarray of the same shape
        The metric of A and of B, pair by pair.

    Returns
    -------
    float or numpy.ndarray
        Below 1, A has the smaller error.
    """
    a, b = np.abs(np.asarray(a, dtype=float)), np.abs(np.asarray(b, dtype=float))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(b > 0, a / np.where(b > 0, b, 1.0), math.nan)
    return float(ratio) if ratio.ndim == 0 else ratio


def first_with_keys(candidates: pd.DataFrame, run: pd.Series, keys) -> pd.Series | None:
    """The first row of ``candidates`` whose ``keys`` print as ``run``'s, None if none does."""
    for _, candidate in candidates.iterrows():
        if all(str(candidate.get(key)) == str(run.get(key)) for key in keys):
            return candidate
    return None


def matched_partner(group: pd.DataFrame, run: pd.Series) -> pd.Series | None:
    """The ``adaptive_matched`` run of ``group`` matched to the A-S ``run``: the same A-S gains
    (:data:`MATCHED_KEYS`). None if there is none, or if ``run`` is not the printed law (the
    matching is derived for it)."""
    if str(run.get(VARIANT_COLUMN, "printed")) not in ("printed", "nan", "None"):
        return None
    return first_with_keys(group[group[CONTROLLER_COLUMN] == MATCHED], run, MATCHED_KEYS)


def _ratios(run: pd.Series, base: pd.Series | None, prefix: str) -> dict:
    """``<prefix><label>`` = :func:`paired_ratio` of ``run`` and ``base`` for
    :data:`BENEFIT_METRICS` (NaN without a base)."""
    return {
        f"{prefix}{label}": math.nan if base is None else paired_ratio(run[metric], base[metric])
        for metric, label in BENEFIT_METRICS
    }


def pair_controllers(frame: pd.DataFrame, variables: list[str]) -> pd.DataFrame:
    """A-S runs beside the plain-adaptive run that differs from them only in the controller,
    and beside the gain-matched plain-adaptive run (``controller=adaptive_matched`` with the
    same A-S gains), if the sweep has one.

    Plain adaptive is ``controller=adaptive`` or A-S at ``Gamma = 0`` (:func:`.columns.plain_adaptive`);
    among several such partners the one with the A-S run's other controller settings is taken
    (the first, if none has them).

    Parameters
    ----------
    frame : pandas.DataFrame
        One row per run.
    variables : list of str
        The swept variables (:func:`.columns.swept_variables`).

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
    gains = [v for v in variables if v.startswith(CONTROLLER_PREFIX) and v != CONTROLLER_COLUMN]
    shared = [v for v in gains if v != GAMMA_COLUMN]
    rows = []
    groups = done.groupby(condition, dropna=False) if condition else [((), done)]
    for key, group in groups:
        key = key if isinstance(key, tuple) else (key,)
        adaptive = plain_adaptive(group)
        baseline = group[adaptive]
        if baseline.empty:
            continue
        for _, run in group[(group[CONTROLLER_COLUMN] == "as") & ~adaptive].iterrows():
            base = first_with_keys(baseline, run, shared)
            base = baseline.iloc[0] if base is None else base
            matched = matched_partner(group, run)
            row = {config_key(v): value for v, value in zip(condition, key, strict=True)}
            row |= {config_key(column): run[column] for column in gains}
            row |= _ratios(run, base, "ratio ") | _ratios(run, matched, "matched ratio ")
            row["as run"], row["adaptive run"] = run["run_dir"], base["run_dir"]
            row["matched run"] = None if matched is None else matched["run_dir"]
            rows.append(row)
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class PairedReplicates:
    """What :func:`pair_replicates` made of two controllers' rows.

    Parameters
    ----------
    pairs : pandas.DataFrame
        One row per pair whose two replicates completed: the key columns, ``run_a``,
        ``run_b`` (run directories, if the rows have ``run_dir``) and ``<metric>_a``,
        ``<metric>_b`` for each metric.
    excluded : pandas.DataFrame
        One row per pair where a replicate did not complete or has no partner: the key
        columns, ``status_a``, ``status_b`` and ``reason`` (which side failed, or is
        :data:`MISSING`, and why). Nothing is dropped silently.
    """

    pairs: pd.DataFrame
    excluded: pd.DataFrame


def _plain(value):
    """A numpy scalar as the Python value it holds (for messages)."""
    return value.item() if isinstance(value, np.generic) else value


def _key_text(key) -> str:
    return ", ".join(f"{name} = {_plain(value)!r}" for name, value in key.items())


def _check_unique(rows: pd.DataFrame, keys: list[str], side: str) -> None:
    duplicated = rows[rows.duplicated(keys, keep=False)]
    if not duplicated.empty:
        first = duplicated.iloc[0][keys]
        raise PairingError(
            f"controller {side} has {len(duplicated)} rows sharing a key, e.g. "
            f"{_key_text(first)}: each condition and replicate must appear once per controller"
        )


#: The status of the side of a pair that has no row at all (its job is missing from the sweep
#: or never wrote its config).
MISSING = "missing"


def _mark_missing(merged: pd.DataFrame) -> pd.DataFrame:
    """The pairs with one side absent, that side's status :data:`MISSING`: they are excluded
    with that reason, as a failed replicate is, instead of stopping the whole report."""
    merged = merged.copy()
    for side, only in (("b", "left_only"), ("a", "right_only")):
        lonely = merged["_merge"] == only
        merged[f"status_{side}"] = merged[f"status_{side}"].astype(object)
        merged.loc[lonely, f"status_{side}"] = MISSING
        if f"reason_{side}" in merged:
            merged[f"reason_{side}"] = merged[f"reason_{side}"].astype(object)
            merged.loc[lonely, f"reason_{side}"] = (
                "no run of this condition and replicate (its job is missing from the sweep or "
                "did not start)"
            )
    return merged


def _check_seeds(merged: pd.DataFrame, keys: list[str], seeds: list[str]) -> None:
    for seed in seeds:
        a, b = merged[f"{seed}_a"], merged[f"{seed}_b"]
        # A replicate that never ran (its run stopped first) has no seeds to compare.
        differ = a.notna() & b.notna() & (a != b)
        if differ.any():
            row = merged[differ].iloc[0]
            raise PairingError(
                f"{seed} differs within a pair ({_plain(row[f'{seed}_a'])!r} for A, "
                f"{_plain(row[f'{seed}_b'])!r} for B) at {_key_text(row[keys])}: a pair must share "
                "its seeds"
            )


def _exclusion_reason(row: pd.Series) -> str:
    """Which side of a merged pair did not complete, and why (``A diverged: ...``)."""
    parts = []
    for side in ("a", "b"):
        if row[f"status_{side}"] != "completed":
            why = row.get(f"reason_{side}", "")
            why = why if isinstance(why, str) else ""
            parts.append(f"{side.upper()} {row[f'status_{side}']}" + (f": {why}" if why else ""))
    return "; ".join(parts)


def pair_replicates(
    rows: pd.DataFrame,
    is_a: pd.Series,
    is_b: pd.Series,
    condition: Sequence[str],
    metrics: Sequence[str],
) -> PairedReplicates:
    """Pair each replicate of controller A with the replicate of controller B that has the
    same condition and replicate index (hence the same seeds).

    Parameters
    ----------
    rows : pandas.DataFrame
        One row per replicate (:func:`.replicates.replicate_rows`): the condition columns,
        :data:`REPLICATE`, ``status``, the metrics and, if present, ``run_dir``, ``reason`` and
        seed columns (names ending in ``_seed``).
    is_a, is_b : pandas.Series of bool
        Which rows are controller A and which are controller B (disjoint).
    condition : sequence of str
        The columns that define a condition (what a pair has in common besides the replicate).
    metrics : sequence of str
        The metrics to carry into the pairs.

    Returns
    -------
    PairedReplicates
        The pairs whose two replicates completed, and the pairs excluded because one did not.

    Raises
    ------
    PairingError
        If a column is missing, the masks overlap, a controller has two rows with the same key,
        or the seed columns of a pair differ. A row without a partner is an excluded pair, its
        partner's status :data:`MISSING`.
    """
    keys = [*condition, REPLICATE]
    missing = [c for c in [*keys, "status", *metrics] if c not in rows]
    if missing:
        raise PairingError(f"the rows lack the columns {missing}; they have {list(rows.columns)}")
    if (is_a & is_b).any():
        raise PairingError(f"{int((is_a & is_b).sum())} rows are marked as both controllers")
    seeds = [c for c in rows.columns if c.endswith("_seed") and c not in keys]
    carried = [c for c in ("run_dir", "reason") if c in rows]
    columns = list(dict.fromkeys([*keys, "status", *carried, *seeds, *metrics]))
    side_a, side_b = rows.loc[is_a, columns], rows.loc[is_b, columns]
    _check_unique(side_a, keys, "A")
    _check_unique(side_b, keys, "B")
    merged = side_a.merge(side_b, on=keys, how="outer", suffixes=("_a", "_b"), indicator=True)
    merged = _mark_missing(merged)
    _check_seeds(merged, keys, seeds)
    done = (merged["status_a"] == "completed") & (merged["status_b"] == "completed")
    renamed = {"run_dir_a": "run_a", "run_dir_b": "run_b"}
    pair_columns = [*keys, *(renamed[c] for c in renamed if c in merged)]
    pair_columns += [f"{m}_{side}" for m in metrics for side in ("a", "b")]
    pairs = merged.rename(columns=renamed).loc[done, pair_columns].reset_index(drop=True)
    excluded = merged.loc[~done, [*keys, "status_a", "status_b"]].reset_index(drop=True)
    reasons = [_exclusion_reason(row) for _, row in merged.loc[~done].iterrows()]
    excluded["reason"] = pd.Series(reasons, dtype=object)
    return PairedReplicates(pairs, excluded)
