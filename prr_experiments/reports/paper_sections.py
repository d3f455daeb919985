"""The paper report's text: every section of ``reports/paper/report.md``, each number taken from
``numbers.json`` (:func:`.paper.paper_numbers`), and the report as Markdown and as a page.

Report text templates: the paragraphs are written as the page reads.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from prr_experiments.published import TABLE_2
from prr_experiments.reports.animation import GIF_NAME
from prr_experiments.reports.render import Figure, Section, render_html, render_markdown
from prr_experiments.reports.wording import percent_change

#: The controllers of the report's tables, in their order.
CONTROLLERS = ("as", "adaptive", "pd")
#: Table 2's numbers: the signed maxima of the pose error and the peak motor torque.
KEYS = ("x_err_max_mm", "y_err_max_mm", "phi_err_max_deg", "torque_max_Nm")
COMMAND = "prr-paper-report --out reports/paper"
TITLE = "Reproducing the paper's Table 2 and Figures 2-4"
#: Columns of the error tables: the maxima of Table 2 and the peak motor torque.
ERROR_COLUMNS = ("max x error (mm)", "max y error (mm)", "max phi error (deg)", "max torque (N*m)")


def _lines(*lines: str) -> str:
    """One paragraph written over several source lines (Markdown joins them)."""
    return "\n".join(lines)


def _error_table(rows: dict, leading: tuple[str, ...] = ("",)) -> pd.DataFrame:
    """Table 2's columns (:data:`KEYS`, to 3 decimals), one row per ``cells -> values`` item.

    ``cells`` (a string, or a tuple for several ``leading`` columns) fill the leading columns.
    """
    records = []
    for cells, values in rows.items():
        cells = cells if isinstance(cells, tuple) else (cells,)
        records.append(
            dict(zip(leading, cells, strict=True))
            | {column: f"{values[k]:.3f}" for column, k in zip(ERROR_COLUMNS, KEYS, strict=True)}
        )
    return pd.DataFrame(records)


def _mujoco_line(mujoco: dict) -> str:
    difference, error = mujoco["pose_difference_max"], mujoco["pose_error_max"]
    orders = min(np.log10(e / d) for d, e in zip(difference, error, strict=True))
    return (
        "The same A-S run with MuJoCo as the plant (`sim.plant=mujoco`: the mechanism rebuilt as a "
        "MuJoCo body tree with its loops closed by equality constraints, RK4, one step per "
        "control period) differs from ours by at most "
        f"{difference[0]:.2e} mm in x, {difference[1]:.2e} mm in y and {difference[2]:.2e} deg in "
        f"phi: at least {orders:.1f} orders of magnitude below the controller's pose errors "
        f"({error[0]:.3f} mm, {error[1]:.3f} mm, {error[2]:.3f} deg). The largest loop-closure "
        f"residual in MuJoCo was {mujoco['constraint_residual_max_m']:.1e} m."
    )


#: The footnotes, as Markdown footnote definitions (continuation lines indented).
FOOTNOTES = (
    "[^layout]: The paper's Figure 1 (the guide layout) is not in its text. We assume the guides",
    "    lie on the sides of an equilateral triangle 0.12 m from the centre, the links are",
    "    200 mm, the platform joints are the vertices of the 100 mm platform, and every leg is",
    "    on the same assembly branch (`docs/model.md`). The inertias of the platform and links",
    "    are not given either: a uniform plate and slender rods.",
    "[^rate]: The paper gives neither `K_C` (we use identity), the estimator's `lambda_0`, `k_0`,",
    "    `P(0)`, `lambda_f`, nor the control sampling rate and integrator (we use 10 kHz and RK4",
    "    with steps of at most 100 us, one per period, and show 2.5-40 kHz).",
    "[^eq25]: Eq. 25 adds `phi_f` (60 deg) to `phi_I` (10 deg) and would end at 70 deg, while",
    "    the text states the end pose 60 deg and `v_phi = 43.63 rad/s` (a 50-degree turn in",
    "    20 ms). We use the 50-degree reading; the literal one is in the last table.",
    '[^skew]: The paper\'s "H - 2C q_dot is skew-symmetric" should read `H_dot - 2C`; our `C`',
    "    satisfies it (tested).",
    "[^u]: Eqs. 11-12 are inconsistent: as printed, `r = (1 + Gamma) e_dot + Lambda e*`, not",
    "    `e*_dot + Lambda e*`; we implement them as printed. `u_dot` needs the joint",
    "    acceleration, which we replace by the desired one (`docs/controllers.md`).",
    "[^eq16]: Eq. 16 needs `theta_tilde`, the unknown true parameter error. We use the",
    "    composite adaptation of the paper's ref. [12] with a prediction error from filtered",
    "    signals.",
    "[^three]: `P` is called 3x3, so three parameters are estimated; the paper does not say",
    "    which. We estimate the platform mass and inertia and the slider's effective mass.",
    "[^torque]: Most of the torque drives the motors' own rotors: `J_m (2 pi / l)^2 = 21.9 kg`",
    "    reflected onto each 0.2 kg slider. The torque follows the sliders' accelerations and",
    "    so the unknown guide layout; by inverse dynamics the same move needs 24.08 N*m in ours",
    "    (0.96 N*m without rotor inertia).",
)
NOTES_AFTERWORD = _lines(
    "Notes [^skew], [^u] and [^three] concern the model and controller rather than a number",
    "above; they are listed for completeness.",
)


def _lead() -> Section:
    return Section(
        None,
        [
            _lines(
                f"Generated by `{COMMAND}` (every number below; `numbers.json` holds them at full",
                "precision and `tests/reports/test_paper_report.py` regenerates and checks them).",
            ),
            _lines(
                'The paper ("Adaptive Synchronization Control of a Planar Parallel Manipulator") simulates',
                "its adaptive synchronization (A-S) controller on a 20 ms move of a 3-DOF P-R-R planar",
                "parallel manipulator, from (0, 0, 10 deg) to (20 mm, 10 mm, 60 deg), with the gains",
                "K_r = 18 N s/m, K_e = 50.4 N/m, Gamma = 1.03 s, Lambda = 0.04 1/s and the parameters of its Table 1. We",
                "run the same move, gains and parameters[^layout] with the controller sampled at a fixed",
                "rate and its torque held between samples[^rate], the paper's 50-degree reading of its",
                "eq. 25[^eq25], and the composite estimator the paper's eq. 16 stands for[^eq16]. With no",
                "payload our controllers start from the true parameters, as the paper's do (\"we have",
                'already known the exact values of all system parameters").',
            ),
        ],
    )


def _table_2(numbers: dict) -> Section:
    default = numbers["default"]
    ratio = {key: default["as"][key] / TABLE_2[key] for key in KEYS}
    return Section(
        "Table 2, beside ours (10 kHz, our default)",
        [
            _lines(
                "Signed maximum (the sample of largest magnitude) of each pose error, and the largest",
                "motor torque.",
            ),
            _error_table(
                {
                    "paper, Table 2 (A-S)": TABLE_2,
                    "ours, A-S": default["as"],
                    "ours, plain adaptive (A-S with Gamma = 0)": default["adaptive"],
                    "ours, PD with feedforward (our baseline)": default["pd"],
                }
            ),
            f"Our A-S errors have the paper's signs and order of magnitude: x, y and phi are "
            f"{ratio['x_err_max_mm']:.2f}, {ratio['y_err_max_mm']:.2f} and "
            f"{ratio['phi_err_max_deg']:.2f} times the paper's at 10 kHz. They depend on the "
            "control rate, which the paper does not give (next table). Our peak torque is "
            f"{ratio['torque_max_Nm']:.1f} times the paper's[^torque].",
        ],
    )


def _across_rates(numbers: dict) -> Section:
    default = numbers["default"]
    rates = numbers["rates"]
    error_keys = KEYS[:3]

    def distance(rate):
        values = rates[rate]["as"]
        return sum(abs(np.log(abs(values[k] / TABLE_2[k]))) for k in error_keys)

    closest = float(min(rates, key=distance))
    pd_better = all(abs(default["pd"][k]) < abs(default["as"][k]) for k in error_keys)
    as_rates = [rates[r]["as"]["x_err_max_mm"] for r in rates]
    halving = [as_rates[i] / as_rates[i + 1] for i in range(len(as_rates) - 1)]
    as_vs_adaptive = abs(default["as"]["x_err_max_mm"]) / abs(default["adaptive"]["x_err_max_mm"])
    return Section(
        "Across control rates",
        [
            _lines(
                "With the true parameters the pose error is the zero-order hold's delay: it halves each",
                f"time the control period halves. At {closest / 1e3:g} kHz our A-S errors are closest to the paper's.",
            ),
            _error_table(
                {
                    (f"{float(rate) / 1e3:g}", controller): by_controller[controller]
                    for rate, by_controller in rates.items()
                    for controller in CONTROLLERS
                },
                leading=("rate (kHz)", "controller"),
            ),
            "Ratio of the A-S x error between successive rates: "
            + ", ".join(f"{value:.2f}" for value in halving)
            + ".",
            f"With the paper's gains, at 10 kHz A-S has a {percent_change(as_vs_adaptive, words=True)} "
            "maximum x error than plain adaptive control (the synchronization term is the only "
            "difference). "
            + (
                "The PD baseline (stiffer feedback and model feedforward) has smaller maxima than "
                "both on every axis."
                if pd_better
                else "The PD baseline (stiffer feedback and model feedforward) does not beat A-S "
                "on every axis."
            ),
        ],
    )


def _figures(numbers: dict) -> Section:
    default = numbers["default"]
    return Section(
        "Figures 2-4",
        [
            "Ours at 10 kHz, A-S, beside what the paper says of its own.",
            _lines(
                '**Figure 2** (paper: "the actual and desired pose profiles of the platform using the A-S',
                "controller ... the dashed line represents the desired profile, and the solid line",
                'represents the actual profile"). At this scale the two coincide.',
            ),
            Figure("figures/fig2_pose.png", "Figure 2: pose"),
            _lines(
                '**Figure 3** (paper: "the pose error profiles of the platform using the A-S controller",',
                "from which Table 2's maxima are read). Ours follow the platform's speed: they peak",
                "mid-move, where the speed is highest, at about the distance covered in half a control",
                f"period (the hold's mean delay): {numbers['hold_delay_x_mm']:.3f} mm in x at 10 kHz. After",
                "the move a residual of micrometres remains and settles slowly: with the paper's gains in SI",
                "units the position feedback (K_e = 50.4 N/m) is weak against the 22 kg reflected slider",
                "mass.",
            ),
            Figure("figures/fig3_pose_error.png", "Figure 3: pose error"),
            _lines(
                '**Figure 4** (paper: "the torque profiles of the three DC motors"; Table 2: maximum',
                f"8.532 N*m). Ours peak at {default['as']['torque_max_Nm']:.3f} N*m.",
            ),
            Figure("figures/fig4_torque.png", "Figure 4: motor torques"),
        ],
    )


def _animation(numbers: dict) -> Section:
    factor = numbers["animation_magnification"]
    return Section(
        "The move, animated",
        [
            _lines(
                "The same run (A-S, 10 kHz): guides (grey), sliders, links and platform (blue), the",
                "desired platform (dashed red), the path the platform centre traced (blue) and the",
                "desired path (dotted red), the time in the corner; the right panel is a close-up of",
                f"the platform. The pose errors are too small to see at this scale and are drawn {factor:g}",
                f"times their size: the drawn pose is `X_d + {factor:g} (X - X_d)`, the sliders and links",
                "placed for it by the robot's inverse kinematics. `prr-run output.animation=true` writes",
                "the same for any run.",
            ),
            Figure(
                f"figures/{GIF_NAME}",
                f"Animation: the mechanism doing the move, errors x{factor:g}",
            ),
        ],
    )


def _literal(numbers: dict) -> Section:
    return Section(
        "Eq. 25 as printed",
        [
            _lines(
                "Read literally, eq. 25 ends the turn at 70 deg instead of the stated 60 deg; the A-S run on",
                "that move (10 kHz):",
            ),
            _error_table({"ours, A-S, eq. 25 literal": numbers["literal"]["as"]}),
        ],
    )


def sections(numbers: dict) -> list[Section]:
    """The report's sections, every number taken from ``numbers`` (:func:`.paper.paper_numbers`)."""
    return [
        _lead(),
        _table_2(numbers),
        _across_rates(numbers),
        Section("An independent plant", [_mujoco_line(numbers["mujoco"])]),
        _figures(numbers),
        _animation(numbers),
        _literal(numbers),
        Section("Notes on the paper", [_lines(*FOOTNOTES), NOTES_AFTERWORD]),
    ]


def render(numbers: dict) -> str:
    """The report as Markdown."""
    return render_markdown(TITLE, sections(numbers))


def render_page(numbers: dict, out: Path) -> str:
    """The report as one standalone HTML page, its figures read from ``out`` and inlined."""
    return render_html(TITLE, sections(numbers), out)
