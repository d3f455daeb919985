"""The RK4 step is chosen by accuracy: the default stays within 1e-8 m of DOP853."""

import math

import numpy as np
import pytest

from prr_experiments import trajectories as tr
from prr_experiments.control import pd_controller
from prr_experiments.sim import SimSettings, simulate
from prr_experiments.sim.effects import FrictionSettings, PlantEffects
from prr_experiments.sim.stepping import (
    BRISTLE_STEP_FACTOR,
    SMOOTH_SIGN_STEP,
    SPEED_ALLOWANCE,
)

LAWS = ("none", "coulomb", "stribeck", "lugre")


def _paper_peak_slider_speed(robot):
    times = np.arange(0, 201) * 1e-4
    poses, rates, _ = tr.paper().evaluate(times)
    return max(np.abs(robot.jacobian(x) @ v).max() for x, v in zip(poses, rates, strict=True))


@pytest.mark.slow
@pytest.mark.parametrize("rate", [10_000.0, 1_000.0])
@pytest.mark.parametrize("law", LAWS)
def test_default_step_stays_within_1e8_m_of_dop853(robot, law, rate):
    effects = PlantEffects(friction=FrictionSettings(law=law))
    controller = pd_controller(robot, control_rate=rate)
    settle = SimSettings(control_rate=rate, settle_time=0.005)
    reference = simulate(
        robot,
        controller,
        tr.paper(),
        SimSettings(control_rate=rate, settle_time=0.005, integrator="scipy"),
        effects=effects,
    )
    fixed = simulate(robot, controller, tr.paper(), settle, effects=effects)
    assert fixed.ok and reference.ok
    assert np.max(np.abs(fixed.pose[:, :2] - reference.pose[:, :2])) < 1e-8
    assert (
        np.max(np.abs(fixed.pose[:, 2] - reference.pose[:, 2]))
        < 1e-8 / robot.geometry.platform_radius
    )


def test_derived_substeps_follow_the_friction_law(robot):
    def substeps(law, rate=10_000.0, **settings):
        result = simulate(
            robot,
            pd_controller(robot, control_rate=rate),
            tr.paper(),
            SimSettings(control_rate=rate, **settings),
            effects=PlantEffects(friction=FrictionSettings(law=law)),
        )
        return result.metadata["substeps"]

    # The smooth plant: one 100 us step per 10 kHz period, ten at 1 kHz.
    assert substeps("none") == 1
    assert substeps("none", rate=1_000.0) == 10
    assert substeps("none", max_step=2e-5) == 5
    assert substeps("coulomb") == substeps("stribeck") == math.ceil(1e-4 / SMOOTH_SIGN_STEP)
    # LuGre: 2 / (sigma_0 (v_peak + allowance) / F_c) with the smallest F_c (8 N, leg 1).
    lugre = FrictionSettings(law="lugre")
    speed = _paper_peak_slider_speed(robot) + SPEED_ALLOWANCE
    legs = zip(lugre.bristle_stiffness, lugre.coulomb, strict=True)
    rate_max = max(stiffness * speed / coulomb for stiffness, coulomb in legs)
    assert substeps("lugre") == math.ceil(1e-4 / (BRISTLE_STEP_FACTOR / rate_max))
    # An explicit sim.substeps wins.
    assert substeps("lugre", substeps=3) == 3
