"""How many RK4 steps a control period takes: chosen by accuracy, not habit.

The ideal plant is smooth: on the paper's move RK4 with one step per 10 kHz period is within
2.4e-12 m of DOP853 (1 kHz with ten steps: 2.7e-12 m), so the default step is
:data:`MAX_STEP` = 100 us (``sim.max_step``). Friction adds its own limits
(docs/controllers.md, "The simulator"; measured with PD on the paper move, pose against DOP853):

* Coulomb and Stribeck: every velocity reversal passes through the smooth sign
  ``tanh(v / v_c)`` in about a microsecond, a kink at the step's scale that RK4 integrates
  with an error of about ``F_c h^2 / m``: 3.6e-8 m at 100 us, 3.1e-9 (Coulomb) and 6.5e-9 m
  (Stribeck) at 50 us, 0.5-4.4e-9 m at 25 us at 1 and 10 kHz. Their step is
  :data:`SMOOTH_SIGN_STEP` = 25 us.
* LuGre: the bristle state relaxes at the rate ``sigma_0 |v| / g(v)``, up to
  ``sigma_0 v / F_c`` while sliding (87,500 1/s on the paper's move, 7 m/s): a stiff mode. RK4
  is stable to ``h lambda = 2.78`` on the real axis; :data:`BRISTLE_STEP_FACTOR` = 2 keeps it
  damped as the continuous mode is (at 25 us, ``h lambda = 2.2``: 1.0e-10 m; at 50 us it is
  unstable and the run is 4 mm off). ``v`` is the reference's peak slider speed plus
  :data:`SPEED_ALLOWANCE` for the tracking error and disturbance-driven motion.
"""

from __future__ import annotations

import math

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.robot.kinematics import STATUS_OK, inverse_kinematics_into, jacobian_into
from prr_experiments.sim.records import FrictionLaw, FrictionModel
from prr_experiments.sim.settings import MAX_STEP

__all__ = ["MAX_STEP", "peak_slider_speed", "step_limit", "substeps_for"]

#: Largest step with the Coulomb and Stribeck laws' smooth sign (s).
SMOOTH_SIGN_STEP = 2.5e-5
#: LuGre: the step is at most this over the bristle mode's fastest rate.
BRISTLE_STEP_FACTOR = 2.0
#: Slider speed allowed beyond the reference's peak for the LuGre bound (m/s).
SPEED_ALLOWANCE = 0.5


@jit
def peak_slider_speed(geometry, poses, rates):
    """Largest ``|J_P(X_d) X_d_dot|`` over a reference's samples (m/s); poses and rates (n, 3)."""
    q = np.empty(3)
    jac = np.empty((3, 3))
    peak = 0.0
    for k in range(poses.shape[0]):
        status, _ = inverse_kinematics_into(geometry, poses[k], q)
        if status != STATUS_OK or jacobian_into(geometry, poses[k], q, jac) == 0.0:
            continue
        for leg in range(3):
            rate = jac[leg, 0] * rates[k, 0] + jac[leg, 1] * rates[k, 1]
            peak = max(peak, abs(rate + jac[leg, 2] * rates[k, 2]))
    return peak


def step_limit(max_step: float, friction: FrictionModel, slider_speed: float) -> float:
    """The largest RK4 step (s) for ``friction`` at slider speeds up to ``slider_speed``
    (m/s, the reference's peak): ``max_step``, or less as the friction law needs (module
    docstring)."""
    law = FrictionLaw(friction.law)
    if law in (FrictionLaw.COULOMB, FrictionLaw.STRIBECK):
        return min(max_step, SMOOTH_SIGN_STEP)
    if law == FrictionLaw.LUGRE:
        speed = slider_speed + SPEED_ALLOWANCE
        rate = float(np.max(friction.bristle_stiffness * speed / friction.coulomb))
        return min(max_step, BRISTLE_STEP_FACTOR / rate)
    return max_step


def substeps_for(period: float, limit: float) -> int:
    """RK4 steps per control ``period`` so that none is longer than ``limit`` (s)."""
    return max(1, math.ceil(period / limit * (1.0 - 1e-12)))
