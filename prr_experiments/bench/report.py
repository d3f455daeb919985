"""The text ``prr-bench`` prints: every figure measured, then each checked against its target."""

from __future__ import annotations

#: Issues 14 and 23's targets (us, ms, s; the ratio one is against MuJoCo's mj_step, same
#: process; study_efficiency: at least). The per-job overhead is everything a job of a serial
#: value sweep costs beyond its simulation, Hydra included.
TARGETS = {
    "plant_derivative_us": 0.4,
    "controller_step_us": 5.0,
    "paper_run_ms": 4.0,
    "control_period_us": 10.0,
    "control_period_over_mujoco_step": 0.7,
    "sweep_job_total_overhead_ms": 25.0,
    "sweep_1000_s": 20.0,
    "tune_trial_overhead_fraction": 0.10,
    "first_compile_s": 30.0,
    "study_efficiency": 0.85,
    "study_start_s": 5.0,
}


def _target_rows(numbers: dict) -> list[str]:
    """Each measured figure beside its target, with a verdict."""
    if "mujoco_step_us" in numbers:
        numbers["control_period_over_mujoco_step"] = (
            numbers["control_period_us"] / numbers["mujoco_step_us"]
        )
    lines = [f"{'target check':34s}{'measured':>12s}{'target':>12s}"]
    higher_is_better = {"study_efficiency"}
    for key, target in TARGETS.items():
        if key not in numbers:
            continue
        value = numbers[key]
        met = value >= target if key in higher_is_better else value <= target
        sign = ">=" if key in higher_is_better else "<="
        lines.append(
            f"  {key:32s}{value:12.3f}{sign:>6s}{target:6g}  {'met' if met else 'NOT met'}"
        )
    return lines


def report(numbers: dict) -> str:
    """prr-bench's table: every figure measured, then :data:`TARGETS` checked."""
    rows = [
        ("plant derivative (us)", "plant_derivative_us", "plant_derivative_numpy_us"),
        ("controller step (us)", "controller_step_us", "controller_step_numpy_us"),
        ("paper run, steady (ms)", "paper_run_ms", "paper_run_numpy_ms"),
    ]
    lines = [f"{'':34s}{'compiled':>12s}{'numpy':>12s}{'ratio':>10s}"]
    for label, ours, reference in rows:
        ratio = numbers[reference] / numbers[ours]
        lines.append(f"{label:34s}{numbers[ours]:12.3f}{numbers[reference]:12.1f}{ratio:9.0f}x")
    lines.append(
        f"{'  per evaluation inside RK4 (us)':34s}{numbers['plant_derivative_in_rk4_us']:12.3f}"
        "   (one RK4 period / 4: with the step's own work)"
    )
    python_call = numbers["plant_derivative_python_call_us"]
    lines.append(f"{'  one plant call from Python (us)':34s}{python_call:12.3f}")
    lines.append(f"{'  paper run / real time':34s}{numbers['paper_run_ms'] / 30.0:12.3f}")
    lines.append(
        f"{'control period, compiled loop (us)':34s}{numbers['control_period_us']:12.2f}"
        f"   (A-S + composite estimator + FK + {numbers['control_period_substeps']} RK4 step(s)"
        " + checks + log)"
    )
    lines.append(
        f"{'  ... with every effect on (us)':34s}{numbers['control_period_effects_us']:12.2f}"
        f"   ({numbers['control_period_effects_substeps']} RK4 steps: LuGre, noise disturbance,"
        " lag, delay, gain errors, torque and sensor noise)"
    )
    if "replicates_serial_s" in numbers:
        lines.append(
            f"{'one study job, replicates (s)':34s}{numbers['replicates_serial_s']:12.3f}"
            f"   ({numbers['replicates']} one after another; on {numbers['replicates_threads']}"
            f" threads {numbers['replicates_parallel_s']:.3f} s,"
            f" {numbers['replicates_parallel_speedup']:.2f}x)"
        )
    if "mujoco_step_us" in numbers:
        lines.append(
            f"{'MuJoCo mj_step alone (us)':34s}{numbers['mujoco_step_us']:12.2f}"
            "   (RK4, one step per period, called from Python)"
        )
    if "period_mujoco_us" in numbers:
        lines.append(
            f"{'  per period, MuJoCo plant (us)':34s}{numbers['period_mujoco_us']:12.1f}"
            "   (controller + one MuJoCo RK4 step, Python loop)"
        )
    lines.extend(_outside_core_rows(numbers))
    lines.append("")
    lines.extend(_target_rows(numbers))
    return "\n".join(lines)


def _outside_core_rows(numbers: dict) -> list[str]:
    """What a run costs outside the compiled core: the first run, Hydra, sweeps, the study."""
    lines = []
    for label in ("compile", "cached"):
        key = f"first_run_{label}_s"
        if key in numbers:
            lines.append(
                f"{'first paper run, ' + label + ' (s)':34s}{numbers[key]:12.2f}"
                f"{'':22s}  (imports {numbers[key.replace('_s', '_import_s')]:.2f} s)"
            )
    if "hydra_compose_ms" in numbers:
        lines.append(f"{'Hydra compose, one job (ms)':34s}{numbers['hydra_compose_ms']:12.1f}")
    if "sweeper" in numbers:
        lines.append(f"{'sweeps timed with hydra/sweeper=':34s}{numbers['sweeper']:>12s}")
    if "sweep_job_ms" in numbers:
        lines.append(
            f"{'serial sweep, per job (ms)':34s}{numbers['sweep_job_ms']:12.1f}"
            f"   (simulation {numbers['sweep_job_simulation_ms']:.1f}, everything else"
            f" {numbers['sweep_job_total_overhead_ms']:.1f}: Hydra, composition, files, logging)"
        )
        if "sweep_job_difference_ms" in numbers:
            lines.append(
                f"{'  ... as (wall(21) - wall(1)) / 20':34s}"
                f"{numbers['sweep_job_difference_ms']:12.1f}"
                "   (the former figure: a sweep's one-off costs counted as the jobs')"
            )
    if "sweep_1000_s" in numbers:
        label = f"{numbers['sweep_1000_runs']}-run value sweep, joblib x2 (s)"
        lines.append(
            f"{label:34s}{numbers['sweep_1000_s']:12.1f}"
            "   (controller.K_r, end-of-sweep report included)"
        )
    if "sweep_wall_s" in numbers:
        runs = numbers["sweep_runs"]
        ratio = numbers["sweep_numpy_estimate_s"] / numbers["sweep_wall_s"]
        lines.append(
            f"{f'{runs}-run sweep, joblib x2 (s)':34s}{numbers['sweep_wall_s']:12.1f}"
            f"{numbers['sweep_numpy_estimate_s']:12.1f}{ratio:9.0f}x"
        )
        lines.append(
            "  (numpy column of the sweep: runs x one numpy paper run / 2 cores, estimated)"
        )
    if "tune_trial_ms" in numbers:
        lines.append(
            f"{'prr-tune trial (ms)':34s}{numbers['tune_trial_ms']:12.1f}"
            f"   (simulations {numbers['tune_trial_simulation_ms']:.1f}; A-S on robustness_train,"
            f" {numbers['tune_trials']} trials, SQLite)"
        )
    if "study_s" in numbers:
        lines.append(
            f"{'study (s)':34s}{numbers['study_s']:12.1f}   ({numbers['study_runs']} jobs, "
            f"{numbers['study_simulations']} simulations, {numbers['study_periods']} periods,"
            f" {numbers['study_periods_per_s']:.0f} periods/s, efficiency"
            f" {numbers['study_efficiency']:.2f})"
        )
        lines.append(f"{'  ... before its first job (s)':34s}{numbers['study_start_s']:12.1f}")
    return lines
