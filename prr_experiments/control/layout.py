"""Layouts of the flat float arrays that carry a controller's settings and state.

The compiled controller step (:mod:`prr_experiments.control.core`) takes two float64 vectors,
``params`` (constant during a run) and ``state`` (changed by every step), so that a step is a
plain nopython call with no Python objects. Each named block below is a ``slice`` (or an index
for scalars) into one of them; :class:`prr_experiments.control.controllers.Controller` fills
them from friendly arguments.
"""

from __future__ import annotations


def _blocks(*spec: tuple[str, int]) -> tuple[dict[str, slice], int]:
    blocks, offset = {}, 0
    for name, size in spec:
        blocks[name] = slice(offset, offset + size)
        offset += size
    return blocks, offset


# Controller kinds.
KIND_PD = 0
KIND_SYNC_ADAPTIVE = 1

# Estimator modes (SPEC 5.3).
ESTIMATOR_NONE = 0
ESTIMATOR_GRADIENT = 1  # tracking term only, no prediction error
ESTIMATOR_COMPOSITE = 2  # prediction error from filtered signals
ESTIMATOR_ORACLE = 3  # prediction error from the true parameters: simulation only

# A-S variants (SPEC 5.2): eqs. 10-12 as printed, or the variant whose Lyapunov argument holds.
VARIANT_PRINTED = 0
VARIANT_LYAPUNOV = 1

# Joint acceleration used in u_dot by the printed variant (SPEC 5.2).
ACCEL_DESIRED = 0  # q_ddot taken as q_d_ddot (error accelerations zero)
ACCEL_FILTERED_DIFFERENCE = 1  # filtered backward difference of the measured q_dot

PARAM_BLOCKS, PARAM_SIZE = _blocks(
    ("kind", 1),
    ("dt", 1),
    ("ratio", 1),  # 2 pi / l: F_a = ratio * tau
    ("torque_limit", 3),  # N*m, inf for none
    ("gain_a", 3),  # PD: K_p (N/m); A-S: K_r (N s/m)
    ("gain_b", 3),  # PD: K_d (N s/m); A-S: K_e (N/m)
    ("gamma", 3),  # A-S: Gamma (s), diagonal
    ("lambda", 3),  # A-S: Lambda (1/s), diagonal
    ("sync_gain", 3),  # A-S: K_C, diagonal
    ("feedforward", 1),  # PD: 1 adds the nominal inverse dynamics of the reference
    ("theta_nominal", 6),
    ("estimate_mask", 6),  # 1 for each estimated entry of theta
    ("estimator", 1),
    ("filter_rate", 1),  # lambda_f (1/s)
    ("forgetting", 1),  # lambda_0 (1/s)
    ("gain_bound", 1),  # k_0
    ("p_initial", 6),  # diagonal of P(0)
    ("theta_true", 6),  # oracle only (nan otherwise)
    ("fk_tolerance", 1),
    ("variant", 1),  # A-S: VARIANT_PRINTED or VARIANT_LYAPUNOV
    ("accel_estimate", 1),  # A-S printed: ACCEL_DESIRED or ACCEL_FILTERED_DIFFERENCE
    ("accel_filter_rate", 1),  # rad/s of the first-order filter on the differenced velocity
)

STATE_BLOCKS, STATE_SIZE = _blocks(
    ("pose_estimate", 3),  # the controller's own forward kinematics (warm start)
    ("theta_hat", 6),
    ("gain_matrix", 36),  # P, row-major 6x6
    ("norm_vector", 6),  # power-iteration vector for ||P||
    ("filtered_momentum", 18),  # F[Y_H], row-major 3x6
    ("filtered_transpose", 18),  # F[Y_T]
    ("filtered_friction", 18),  # F[Y_v]
    ("previous_momentum", 18),  # Y_H at the previous sample (trapezoidal filter input)
    ("previous_transpose", 18),
    ("previous_friction", 18),
    ("filtered_force", 3),  # F[F_a]
    ("applied_force", 3),  # F_a held since the last sample (N)
    ("steps", 1),
    ("sync_integral", 3),  # variant lyapunov: sigma, the integral of eps
    ("previous_q_dot", 3),  # accel_estimate filtered_difference
    ("accel_estimate", 3),  # its filtered estimate of q_ddot
)

#: Per-step outputs written by the controller step (one row of the run log).
OUTPUT_BLOCKS, OUTPUT_SIZE = _blocks(
    ("torque", 3),  # motor torques after saturation (N*m)
    ("force", 3),  # slider forces (N)
    ("q_desired", 3),
    ("q_dot_desired", 3),
    ("tracking_error", 3),  # e = q - q_d
    ("synchronization_error", 3),  # eps
    ("coupled_error", 3),  # e*
    ("sliding_variable", 3),  # r
    ("pose_estimate", 3),  # the controller's FK pose
    ("prediction_error", 3),  # e_1
)


def offsets(blocks: dict[str, slice]) -> dict[str, int]:
    """Start index of each block (the compiled code uses these as constants)."""
    return {name: block.start for name, block in blocks.items()}


_P = offsets(PARAM_BLOCKS)
_S = offsets(STATE_BLOCKS)
_O = offsets(OUTPUT_BLOCKS)

# Module-level integer constants: numba freezes them into the compiled code.
P_KIND, P_DT, P_RATIO, P_TORQUE_LIMIT = _P["kind"], _P["dt"], _P["ratio"], _P["torque_limit"]
P_GAIN_A, P_GAIN_B, P_GAMMA, P_LAMBDA = _P["gain_a"], _P["gain_b"], _P["gamma"], _P["lambda"]
P_SYNC_GAIN, P_FEEDFORWARD = _P["sync_gain"], _P["feedforward"]
P_THETA_NOMINAL, P_ESTIMATE_MASK, P_ESTIMATOR = (
    _P["theta_nominal"],
    _P["estimate_mask"],
    _P["estimator"],
)
P_FILTER_RATE, P_FORGETTING, P_GAIN_BOUND = _P["filter_rate"], _P["forgetting"], _P["gain_bound"]
P_P_INITIAL, P_THETA_TRUE, P_FK_TOLERANCE = _P["p_initial"], _P["theta_true"], _P["fk_tolerance"]
P_VARIANT = _P["variant"]
P_ACCEL_ESTIMATE, P_ACCEL_FILTER_RATE = _P["accel_estimate"], _P["accel_filter_rate"]

S_POSE, S_THETA, S_GAIN, S_NORM_VECTOR = (
    _S["pose_estimate"],
    _S["theta_hat"],
    _S["gain_matrix"],
    _S["norm_vector"],
)
S_F_MOMENTUM, S_F_TRANSPOSE, S_F_FRICTION = (
    _S["filtered_momentum"],
    _S["filtered_transpose"],
    _S["filtered_friction"],
)
S_PREV_MOMENTUM, S_PREV_TRANSPOSE, S_PREV_FRICTION = (
    _S["previous_momentum"],
    _S["previous_transpose"],
    _S["previous_friction"],
)
S_F_FORCE, S_APPLIED_FORCE, S_STEPS = _S["filtered_force"], _S["applied_force"], _S["steps"]
S_SYNC_INTEGRAL = _S["sync_integral"]
S_PREVIOUS_Q_DOT, S_ACCEL_ESTIMATE = _S["previous_q_dot"], _S["accel_estimate"]

O_TORQUE, O_FORCE, O_Q_DESIRED, O_Q_DOT_DESIRED = (
    _O["torque"],
    _O["force"],
    _O["q_desired"],
    _O["q_dot_desired"],
)
O_TRACKING, O_SYNC, O_COUPLED, O_SLIDING = (
    _O["tracking_error"],
    _O["synchronization_error"],
    _O["coupled_error"],
    _O["sliding_variable"],
)
O_POSE_ESTIMATE, O_PREDICTION = _O["pose_estimate"], _O["prediction_error"]

# Controller step statuses (0 is success).
CONTROL_OK = 0
CONTROL_FK_FAILED = 1
CONTROL_REFERENCE_UNREACHABLE = 2
CONTROL_SINGULAR = 3
