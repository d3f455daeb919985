"""The paper-reproduction report: the numbers, figures and animation of
``reports/paper/`` (``prr-paper-report``, :mod:`prr_experiments.cli.paper_report`).

The paper's experiment is run by the caller: :func:`paper_numbers` and :func:`write_report`
take ``run_case``, which composes and runs one case the way ``prr-run`` does (the console entry
point passes :func:`prr_experiments.cli.paper_report.run_case`; reports never run experiments
themselves). The cases: each controller at the default control rate and across 2.5-40 kHz,
eq. 25 as printed, and MuJoCo as the plant. :func:`write_report` writes ``report.md``, the same
as a standalone ``report.html``, its figures, the animation of the move
(``figures/mechanism.gif``) and ``numbers.json`` (every number in the report, for the
regeneration test); the text is :mod:`.paper_sections`'.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from prr_experiments.io import write_figure, write_json
from prr_experiments.plotting import pose_error_figure, pose_figure, torque_figure
from prr_experiments.reports.animation import magnification, write_animation
from prr_experiments.reports.paper_sections import CONTROLLERS, KEYS, TITLE, sections
from prr_experiments.reports.render import render_markdown, write_pages

RATES = (2_500.0, 5_000.0, 10_000.0, 20_000.0, 40_000.0)
RMS_KEYS = ("x_err_rms_mm", "y_err_rms_mm", "phi_err_rms_deg")
#: One case of the paper's experiment: its overrides in, the outcome of the run out (with
#: ``metrics``, ``result``, a :class:`~prr_experiments.sim.SimulationResult`, and
#: ``built.robot``, as :func:`prr_experiments.experiment.run_experiment` returns it).
RunCase = Callable[[list[str]], object]


def _completed(run_case: RunCase, overrides: list[str]):
    outcome = run_case(list(overrides))
    if outcome.result.status != "completed":
        raise RuntimeError(f"paper run {overrides} failed: {outcome.result.reason}")
    return outcome


def _mujoco_numbers(run_case: RunCase, default) -> dict:
    """The same A-S run with MuJoCo as the plant: an independent model of the mechanism."""
    mujoco_run = _completed(run_case, ["sim.plant=mujoco"])
    scale = np.array([1e3, 1e3, 180.0 / np.pi])
    difference = np.max(np.abs(mujoco_run.result.pose - default.pose), axis=0) * scale
    error = np.max(np.abs(default.pose_error), axis=0) * scale
    return {
        "pose_difference_max": difference.tolist(),
        "pose_error_max": error.tolist(),
        "constraint_residual_max_m": mujoco_run.metrics["constraint_residual_max_m"],
    }


def paper_numbers(run_case: RunCase) -> tuple[dict, object]:
    """Every number of the report, and the default A-S run's outcome (for the figures and the
    animation).

    Parameters
    ----------
    run_case : callable
        Runs one case from its overrides (:data:`RunCase`).

    Raises
    ------
    RuntimeError
        If a run does not complete.
    """
    numbers: dict = {"default": {}, "rates": {}, "literal": {}}
    default_outcome = None
    for controller in CONTROLLERS:
        outcome = _completed(run_case, [f"controller={controller}"])
        numbers["default"][controller] = {k: outcome.metrics[k] for k in KEYS + RMS_KEYS}
        if controller == "as":
            default_outcome = outcome
            default = outcome.result
            # The zero-order hold delays the torque by half a period on average.
            numbers["hold_delay_x_mm"] = float(
                np.max(np.abs(default.pose_rate_desired[:, 0])) * 0.5 / default.control_rate * 1e3
            )
            numbers["animation_magnification"] = magnification(default.pose_error)
    for rate in RATES:
        numbers["rates"][f"{rate:g}"] = {
            controller: {
                k: _completed(
                    run_case, [f"controller={controller}", f"sim.control_rate={rate:g}"]
                ).metrics[k]
                for k in KEYS
            }
            for controller in CONTROLLERS
        }
    literal = _completed(run_case, ["trajectory=paper_eq25_literal"])
    numbers["literal"]["as"] = {k: literal.metrics[k] for k in KEYS}
    numbers["mujoco"] = _mujoco_numbers(run_case, default_outcome.result)
    return numbers, default_outcome


def write_report(out: Path, run_case: RunCase) -> Path:
    """Run every case and write the report into ``out``; returns ``out / "report.md"``."""
    out = Path(out)
    numbers, outcome = paper_numbers(run_case)
    default = outcome.result
    figures = out / "figures"
    for name, make in (
        ("fig2_pose.png", pose_figure),
        ("fig3_pose_error.png", pose_error_figure),
        ("fig4_torque.png", torque_figure),
    ):
        figure = make(default)
        write_figure(figures / name, figure)
        plt.close(figure)
    write_animation(outcome.built.robot, default, figures)
    write_json(out / "numbers.json", numbers)
    markdown, _ = write_pages(out, render_markdown(TITLE, sections(numbers)))
    return markdown
