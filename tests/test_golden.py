"""Golden runs: the complete record of a few representative runs, hashed bit for bit.

A refactor of the numeric core, the config builders or the experiment layer must not change a
single bit of what a run computes. Each case below is run through ``run_experiment`` and every
array of its :class:`~prr_experiments.sim.result.SimulationResult` (every replicate's), plus its
metrics, is hashed; the hashes are in ``tests/data/golden.json``.

Bit-for-bit equality holds on the machine type the hashes were recorded on (numba compiles for
the host CPU, and another instruction set may round differently). On another CPU the test
compares the recorded metrics to 1e-9 relative instead, and says so.

Regenerate after a change that is *meant* to change the numbers (and say why in the commit):
``python -m tests.test_golden`` (writes the file).
"""

from __future__ import annotations

import hashlib
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

GOLDEN = Path(__file__).parent / "data" / "golden.json"

#: name -> prr-run overrides. Together they pass through every law, estimator mode, plant
#: effect, sensor model and the replicate loop.
CASES: dict[str, list[str]] = {
    "as_paper": [],
    "pd_paper": ["controller=pd"],
    "adaptive_matched_payload": ["controller=adaptive_matched", "payload=one_kg"],
    "as_lyapunov_gradient": ["controller.variant=lyapunov", "estimator=gradient"],
    "as_filtered_acceleration": [
        "controller.accel_estimate=filtered_difference",
        "controller.Gamma=0.5",
        "estimator=oracle",
    ],
    "every_effect": [
        "trajectory=circle",
        "friction=lugre",
        "disturbance=step",
        "actuator=lag",
        "actuator.delay_samples=1",
        "actuator.torque_constant_error=[0.05,0.0,-0.05]",
        "mismatch=calibration",
        "mismatch.link_length_error=0.0002",
        "payload=step_one_kg",
        "sim.sensor.encoder_counts=4096",
        "sim.sensor.velocity=filtered_difference",
        "sim.torque_limit=5.0",
        "sim.duration=0.12",
    ],
    "friction_estimated": [
        "friction=coulomb",
        "estimator.estimated=[platform_mass,slider_effective_mass,coulomb_1,coulomb_2,coulomb_3]",
    ],
    "replicates_noise_random_model": [
        "disturbance=white_noise",
        "mismatch=parameters",
        "mismatch.random=true",
        "sim.replicates=3",
        "sim.sensor.position_noise=1e-6",
        "sim.sensor.velocity_noise=1e-4",
    ],
    # A study condition with a fixed arm (a tuned arm's gains change when the study is re-tuned).
    "study_condition": ["condition=circle_step_leg2", "arm=matched_paper", "sim.duration=0.1"],
}


def _hash_array(digest, name: str, value: np.ndarray) -> None:
    array = np.ascontiguousarray(value)
    digest.update(name.encode())
    digest.update(str(array.dtype).encode())
    digest.update(str(array.shape).encode())
    digest.update(array.tobytes())


def result_hash(result) -> str:
    """SHA-256 of every array field of a SimulationResult, its status and reason."""
    digest = hashlib.sha256()
    for name, value in sorted(vars(result).items()):
        if isinstance(value, np.ndarray):
            _hash_array(digest, name, value)
        elif isinstance(value, str | bool | int | float):
            digest.update(f"{name}={value!r}".encode())
    return digest.hexdigest()


def _plain_metrics(metrics: dict) -> dict:
    return {
        key: (float(value) if isinstance(value, int | float | np.floating) else value)
        for key, value in sorted(metrics.items())
        if not isinstance(value, dict | list)
    }


def host_cpu() -> str:
    """The CPU numba compiles for (its name and features): bits are compared on the same one."""
    import llvmlite.binding as llvm

    return f"{llvm.get_host_cpu_name()} {llvm.get_host_cpu_features().flatten()}"


def run_case(overrides: list[str]) -> dict:
    from prr_experiments.experiment import load_config, run_experiment

    outcome = run_experiment(load_config(overrides))
    results = outcome.replicates or [outcome.result]
    return {
        "results": [result_hash(result) for result in results],
        "metrics": _plain_metrics(outcome.metrics),
    }


def _recorded_keys(now: dict, recorded: dict) -> dict:
    """``now``'s metrics of the keys ``recorded`` has, in its order (every one must be there)."""
    missing = sorted(set(recorded) - set(now))
    assert not missing, f"recorded metrics no longer computed: {missing}"
    return {key: now[key] for key in recorded}


def _recorded() -> dict:
    return json.loads(GOLDEN.read_text())


@pytest.mark.parametrize("name", sorted(CASES))
def test_golden_run(name):
    recorded = _recorded()
    case = recorded["cases"][name]
    assert case["overrides"] == CASES[name], "the case's overrides changed: regenerate"
    now = run_case(CASES[name])
    if recorded["cpu"] == host_cpu():
        assert now["results"] == case["results"], (
            f"{name}: the run's arrays are not bit for bit the recorded ones"
        )
        # Through JSON, where NaN equals NaN.
        assert json.dumps(_recorded_keys(now["metrics"], case["metrics"])) == json.dumps(
            case["metrics"]
        )
        return
    # Another CPU: the same numbers to rounding.
    _recorded_keys(now["metrics"], case["metrics"])
    for key, value in case["metrics"].items():
        got = now["metrics"][key]
        if isinstance(value, float) and not math.isnan(value):
            assert got == pytest.approx(value, rel=1e-9, abs=1e-15), key
        else:
            assert got == value or (isinstance(got, float) and math.isnan(got)), key


def write_golden() -> None:
    cases = {}
    for name, overrides in CASES.items():
        cases[name] = {"overrides": overrides, **run_case(overrides)}
        print(name, cases[name]["results"][0][:16], file=sys.stderr)
    GOLDEN.write_text(json.dumps({"cpu": host_cpu(), "cases": cases}, indent=1) + "\n")


if __name__ == "__main__":
    write_golden()
