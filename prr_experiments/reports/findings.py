"""The sentences of a sweep report: the main finding, the synchronization benefit, the
controllers compared, the tuned gains (with their edge-of-range flags).

Every number in a sentence is computed here from the frames of :mod:`.pairing` and
:mod:`.analysis` or from the ``prr-tune`` results (``tuned.json``), and worded by
:mod:`.wording`; nothing is typed in.
"""

from __future__ import annotations

import pandas as pd

from prr_experiments.reports.columns import (
    CONTROLLER_COLUMN,
    HEADLINE,
    MAX_RATIOS,
    completed,
    config_key,
)
from prr_experiments.reports.render import Section
from prr_experiments.reports.units import config_unit, metric_unit, with_unit
from prr_experiments.reports.wording import percent_change, with_interval
from prr_experiments.tuning.record import TunedResult
from prr_experiments.tuning.search_spaces import EDGE_FACTOR, SEARCH_SPACES, edge_of_range

#: A change of the ratio smaller than this is "no difference".
NEGLIGIBLE = 0.01


def main_finding(
    pairs: pd.DataFrame, breakdown: list[str], tuned: dict[str, TunedResult] | None
) -> list[str]:
    """The report's answer in a few paragraphs.

    Parameters
    ----------
    pairs : pandas.DataFrame
        :func:`.pairing.pair_controllers`.
    breakdown : list of str
        The ``cfg.*`` columns the benefit is broken down by.
    tuned : dict or None
        The ``prr-tune`` results (``tuned.json``).

    Returns
    -------
    list of str
        Paragraphs; empty if there is neither a pair nor two tuned controllers.
    """
    lines = []
    if not pairs.empty:
        medians = {axis: pairs[f"ratio {axis} max"].median() for axis in ("x", "y", "phi")}
        text = (
            "With fixed gains, adding the synchronization error (A-S against plain adaptive) "
            "changes the maximum pose error by a median of "
            + ", ".join(f"{percent_change(ratio)} in {axis}" for axis, ratio in medians.items())
            + f" over {len(pairs)} paired runs."
        )
        effects = []
        for column in breakdown:
            label = config_key(column)
            if label not in pairs:
                continue
            by_value = pairs.groupby(label)["ratio x max"].median()
            if by_value.max() - by_value.min() >= NEGLIGIBLE:
                unit = config_unit(label)
                effects.append(
                    f"{label} (x: {percent_change(by_value.min())} at "
                    f"{with_unit(by_value.idxmin(), unit)}, {percent_change(by_value.max())} "
                    f"at {with_unit(by_value.idxmax(), unit)})"
                )
            else:
                effects.append(f"not on {label}")
        if effects:
            text += " The benefit depends on " + "; ".join(effects) + "."
        lines.append(text)
    if tuned is not None and len(tuned) > 1:
        ordered = sorted(tuned.items(), key=lambda item: item[1].value)
        best_value = ordered[0][1].value
        objective = ordered[0][1].objective
        unit = metric_unit(objective)
        lines.append(
            "With each controller's gains tuned under the same torque limit, the "
            f"{objective} is "
            + ", ".join(f"{name} {with_unit(entry.value, unit, '.4g')}" for name, entry in ordered)
            + f": the worst is {ordered[-1][1].value / best_value:.2f} times the best."
        )
    return lines


def _with_interval(summary_row: pd.Series, name: str, scale: float = 1.0, digits: int = 3) -> str:
    """:func:`.wording.with_interval` of column ``name`` of a :func:`.analysis.matched_summary`
    row, times ``scale``."""
    ends = (summary_row[key] * scale for key in (name, f"{name} low", f"{name} high"))
    return with_interval(*ends, digits=digits)


def matched_finding(summary: pd.DataFrame) -> list[str]:
    """The main finding's paragraph on gain matching (issue 16), from the overall
    :func:`.analysis.matched_summary`; empty without matched pairs.

    Says, per axis, the median ratios of A-S to plain adaptive and to the matched plain adaptive
    controller and the share of the benefit that survives matching, each with its 95 %
    bootstrap interval.
    """
    if summary.empty:
        return []
    parts = []
    for _, row in summary.iterrows():
        parts.append(
            f"{row['axis'].split()[0]}: against plain adaptive {_with_interval(row, 'vs adaptive')}, "
            f"against matched adaptive {_with_interval(row, 'vs matched')}, surviving "
            f"{_with_interval(row, 'surviving', 100, 1)} %"
        )
    return [
        "Gain matching (plain adaptive with A-S's e_dot and e gains, `controller=adaptive_matched`"
        f"; {int(summary['pairs'].iloc[0])} pairs with both partners): median ratio |A-S| / "
        "|partner| of the maximum error with its 95 % bootstrap interval, and the share of A-S's "
        "benefit over plain adaptive that is left against the matched controller (0 %: all of "
        "it is the larger velocity gain; 100 %: all of it is the synchronization): "
        + "; ".join(parts)
        + "."
    ]


def benefit_sentences(pairs: pd.DataFrame, breakdown: list[str]) -> list[str]:
    """Plain statements (list items) of where A-S helps, where it does not, and by how much.

    A single paragraph saying so when no A-S run has a plain-adaptive partner.
    """
    if pairs.empty:
        return ["No A-S run has a plain-adaptive partner: no synchronization benefit to report."]
    lines = []
    medians = {label: pairs[f"ratio {label}"].median() for label in ("x max", "y max", "phi max")}
    lines.append(
        f"- Overall ({len(pairs)} pairs), the maximum error with A-S is "
        + ", ".join(
            f"{percent_change(medians[label], words=True)} in {label.split()[0]}"
            for label in medians
        )
        + " than with plain adaptive control (medians)."
    )
    for label in medians:
        ratios = pairs[f"ratio {label}"].dropna()
        better = int((ratios < 1 - NEGLIGIBLE).sum())
        worse = int((ratios > 1 + NEGLIGIBLE).sum())
        lines.append(
            f"- {label.split()[0]}: A-S is better by more than {NEGLIGIBLE * 100:g} % in {better} "
            f"of {len(ratios)} pairs and worse by more than {NEGLIGIBLE * 100:g} % in {worse}; "
            "the ratio ranges from "
            f"{ratios.min():.3f} to {ratios.max():.3f}."
        )
    for column in breakdown:
        label = config_key(column)
        if label not in pairs:
            continue
        by_value = pairs.groupby(label)[list(MAX_RATIOS)].median()
        spread = (by_value.max() - by_value.min()).max()
        if spread < NEGLIGIBLE:
            lines.append(
                f"- {label} makes no difference to the benefit (median ratios within "
                f"{spread:.3f} of each other across its values)."
            )
            continue
        x_ratio = by_value["ratio x max"]
        best, worst = x_ratio.idxmin(), x_ratio.idxmax()
        unit = config_unit(label)
        lines.append(
            f"- {label}: the benefit is largest at {with_unit(best, unit)} (x error "
            f"{percent_change(x_ratio[best], words=True)}) and smallest at {with_unit(worst, unit)} "
            f"({percent_change(x_ratio[worst], words=True)})."
        )
    return lines


def controller_sentences(frame: pd.DataFrame) -> list[str]:
    """The controllers ranked by their median :data:`.analysis.HEADLINE` (list items).

    Empty when fewer than two controllers completed a run.
    """
    done = completed(frame)
    if CONTROLLER_COLUMN not in done or done[CONTROLLER_COLUMN].nunique() < 2:
        return []
    medians = done.groupby(CONTROLLER_COLUMN)[HEADLINE].median().sort_values()
    unit = metric_unit(HEADLINE)
    ranking = ", ".join(
        f"{name} {with_unit(value, unit, '.4g')}" for name, value in medians.items()
    )
    lines = [f"- Median position-error RMS by controller: {ranking}."]
    if "pd" in medians and "as" in medians and medians["pd"] < medians["as"]:
        lines.append(
            "- The PD baseline (with nominal feedforward, our gains) has "
            f"{medians['as'] / medians['pd']:.1f} times less position error than A-S with the "
            "paper's gains: at these gains the synchronization term is a small correction, and "
            "the comparison of each controller at its best needs tuned gains (`prr-tune`)."
        )
    return lines


def gains_at_edges(tuned: dict[str, TunedResult]) -> list[str]:
    """``"<controller> <gain> = <value> (range <low> to <high>)"`` for each tuned gain at the
    edge of its search range (:func:`prr_experiments.tuning.search_spaces.edge_of_range`)."""
    edges = []
    for controller, entry in tuned.items():
        for gain, value in entry.gains.items():
            if edge_of_range(controller, gain, value):
                low, high = SEARCH_SPACES[controller][gain]
                unit = config_unit(f"controller.{gain}")
                edges.append(
                    f"{controller} {gain} = {with_unit(value, unit, '.4g')} (range {low:g} to "
                    f"{with_unit(high, unit, 'g')})"
                )
    return edges


def tuned_section(tuned: dict[str, TunedResult]) -> Section:
    """ "Each controller at its best": the ``prr-tune`` results, best first.

    Parameters
    ----------
    tuned : dict of str to TunedResult
        ``tuned.json``: for each controller, its study's best trial
        (:class:`prr_experiments.tuning.record.TunedResult`).

    Returns
    -------
    Section
        The paragraph, the list of observations, then the table (one row per controller).
    """
    section = Section("Each controller at its best (tuned gains)")
    section.blocks.append(
        "Gains tuned by `prr-tune` (Optuna TPE, SQLite storage) for the smallest objective under "
        "the motor-torque limit, on the conditions given by the overrides; this, not the sweep "
        "at fixed gains, is the fair comparison of the controllers."
    )
    rows = []
    for controller, entry in sorted(tuned.items(), key=lambda item: item[1].value):
        metrics = entry.metrics
        rows.append(
            {
                "controller": controller,
                "conditions": " ".join(entry.overrides) or "paper experiment",
                "trials": entry.trials,
                "torque limit (N*m)": entry.torque_limit_Nm,
                entry.objective: entry.value,
                "abs x max (mm)": abs(metrics["x_err_max_mm"]),
                "abs y max (mm)": abs(metrics["y_err_max_mm"]),
                "abs phi max (deg)": abs(metrics["phi_err_max_deg"]),
                "max torque (N*m)": metrics["torque_max_Nm"],
                "gains": ", ".join(f"{k}={v:.4g}" for k, v in entry.gains.items()),
            }
        )
    edges = gains_at_edges(tuned)
    if edges:
        section.blocks.append(
            f"- At the edge of the search range (within a factor {EDGE_FACTOR:g} of a bound; a "
            "wider range might do better): " + "; ".join(edges) + "."
        )
    synchronization = tuned["as"].gains.get("Gamma") if "as" in tuned else None
    if synchronization is not None and edge_of_range("as", "Gamma", synchronization) == "low":
        section.blocks.append(
            f"- The tuned A-S has Gamma = {with_unit(synchronization, config_unit('controller.Gamma'), '.3g')}, the bottom of its range: under "
            "these conditions the tuner switches the synchronization term off."
        )
    trials = sorted({entry.trials for entry in tuned.values()})
    section.blocks.append(
        f"- With {', '.join(map(str, trials))} trials per controller, differences of a few "
        "percent between the tuned controllers may not survive more trials."
    )
    if len(rows) > 1:
        objective = next(iter(tuned.values())).objective
        unit = metric_unit(objective)
        best, runner_up = rows[0], rows[1]
        section.blocks.append(
            f"- At its best, {best['controller']} has the smallest {objective} "
            f"({with_unit(best[objective], unit, '.4g')}), "
            f"{runner_up[objective] / best[objective]:.2f} times less than "
            f"{runner_up['controller']} ({with_unit(runner_up[objective], unit, '.4g')})."
        )
    section.blocks.append(pd.DataFrame(rows))
    return section
