"""Koren's contouring correction (``controller=contouring``) on plain adaptive control and PD,
and its diagonal partner: the contour error, the correction's task-space form, the partner's
split, the reduction to the base law and the sampled-data margin of the defaults."""

import numpy as np
import pytest

from prr_experiments import trajectories as tr
from prr_experiments.control import (
    EstimatorSettings,
    adaptive_controller,
    as_controller,
    pd_controller,
)
from prr_experiments.control.gains import diagonal_part
from prr_experiments.control.laws.contouring import contouring_controller, path_projection
from prr_experiments.sim import PayloadSettings, simulate
from tests.control.laws.conftest import (
    PAPER_REFERENCES,
    assert_relatively_close,
    assert_same_run,
    one_period_map,
    random_sample,
    spectral_radius,
)

OFF = EstimatorSettings(mode="none")
#: Gains large enough that the correction is of the base's size at the random states.
CONTOUR = dict(K_c=3e4, K_cd=4e2, v_min=1e-3)


def _normal(path_rate):
    """The path normal: the tangent ``p_d_dot / |p_d_dot|`` turned by +90 deg."""
    tangent = path_rate[:2] / np.linalg.norm(path_rate[:2])
    return np.array([-tangent[1], tangent[0]])


def _joint_gain(robot, pose, path_rate, v_min=1e-3):
    """``A = J_P^-T P J_P^-1`` (3, 3) at ``pose``: the correction is ``-K_c A e - K_cd A e_dot``."""
    inverse = np.linalg.inv(robot.jacobian(pose))
    projection = np.zeros((3, 3))
    projection[:2, :2] = path_projection(np.asarray(path_rate, dtype=float), v_min)
    return inverse.T @ projection @ inverse


def test_contour_error_of_offsets_along_and_across_the_path():
    rng = np.random.default_rng(3)
    for _ in range(50):
        path_rate = np.concatenate([rng.normal(size=2), [rng.normal() * 10]])
        projection = path_projection(path_rate, 1e-3)
        tangent, normal = path_rate[:2] / np.linalg.norm(path_rate[:2]), _normal(path_rate)
        size = rng.uniform(1e-6, 1e-3)
        np.testing.assert_allclose(projection @ (size * tangent), 0.0, atol=1e-15 * size)
        across = projection @ (size * normal)
        np.testing.assert_allclose(normal @ across, size, rtol=1e-14)  # eps_c = n^T dp
        np.testing.assert_allclose(np.linalg.norm(across), size, rtol=1e-14)
        np.testing.assert_allclose(tangent @ normal, 0.0, atol=1e-15)
        turn = tangent[0] * normal[1] - tangent[1] * normal[0]
        np.testing.assert_allclose(turn, 1.0, rtol=1e-15)  # n is t turned by +90 deg
    # At or below v_min the whole position error is the contour error.
    offset = np.array([3e-4, -2e-4])
    for slow in (np.zeros(3), np.array([6e-4, 8e-4, 5.0])):  # |p_d_dot| 0 and exactly 1 mm/s
        np.testing.assert_array_equal(path_projection(slow, 1e-3) @ offset, offset)


@pytest.mark.parametrize("diagonal", [False, True], ids=["law", "partner"])
@pytest.mark.parametrize("base_name", ["adaptive", "pd"])
def test_zero_gains_are_the_base_law_bit_for_bit(robot, base_name, diagonal):
    payload = PayloadSettings(mass=0.5)  # so that the adaptation has something to do

    def base():
        if base_name == "pd":
            return pd_controller(robot)
        return adaptive_controller(robot, references=PAPER_REFERENCES)

    zero = contouring_controller(base(), K_c=0.0, K_cd=0.0, diagonal=diagonal)
    runs = [simulate(robot, c, tr.paper(), payload=payload) for c in (zero, base())]
    assert_same_run(*runs)
    corrected = simulate(robot, contouring_controller(base()), tr.paper(), payload=payload)
    assert corrected.ok and not np.array_equal(corrected.torque, runs[1].torque)


def _forces(robot, controllers, seed, count=50):
    """The slider forces (the commanded ones: no torque limit) of each of ``controllers`` at
    ``count`` random states: ``(reference, forces, signals of the first, e_dot)`` each."""
    rng = np.random.default_rng(seed)
    rows = []
    for _ in range(count):
        reference, pose, q, q_dot = random_sample(robot, rng)
        steps = [c.step(c.initial_state(pose), reference, q, q_dot) for c in controllers]
        rows.append((reference, [s.force for s in steps], steps[0], q_dot - steps[0].q_dot_desired))
    return rows


def test_correction_is_the_task_space_force_on_the_contour_error(robot):
    """``F - F_base = J_P^-T w``, ``w = -(K_c eps_c + K_cd eps_c_dot) n`` (no moment), with
    ``eps_c = n^T [J_P^-1 e]_xy`` and ``eps_c_dot = n^T [J_P^-1 e_dot]_xy`` at the controller's
    pose estimate."""
    base = adaptive_controller(robot, estimator=OFF)
    law = contouring_controller(base, **CONTOUR)
    for reference, (force, base_force), signals, rate in _forces(robot, (law, base), 11):
        inverse = np.linalg.inv(robot.jacobian(signals.pose_estimate))
        normal = _normal(reference[3:6])
        contour = normal @ (inverse @ signals.tracking_error)[:2]
        contour_rate = normal @ (inverse @ rate)[:2]
        push = -(CONTOUR["K_c"] * contour + CONTOUR["K_cd"] * contour_rate)
        assert_relatively_close(force - base_force, inverse.T @ np.append(push * normal, 0.0))


def test_law_is_its_partner_plus_the_off_diagonal_part(robot):
    """At 50 random states the law's force is the partner's plus
    ``-(A - diag A) (K_c e + K_cd e_dot)``, ``A = J_P^-T P J_P^-1`` at the pose estimate (to
    1e-12): the base parts are the same."""
    base = adaptive_controller(robot, estimator=OFF)
    law = contouring_controller(base, **CONTOUR)
    partner = contouring_controller(base, diagonal=True, **CONTOUR)
    assert (law.kind, partner.kind) == ("contouring", "contouring_diagonal")
    for reference, (force, partner_force), signals, rate in _forces(robot, (law, partner), 12):
        gain = _joint_gain(robot, signals.pose_estimate, reference[3:6])
        combined = CONTOUR["K_c"] * signals.tracking_error + CONTOUR["K_cd"] * rate
        assert_relatively_close(force - partner_force, -(gain - diagonal_part(gain)) @ combined)


def _identified_gains(robot, controller, pose, path_rate, rng):
    """The joint-space gains ``(G_p, G_v)`` of ``controller`` (a PD base without feedforward,
    so that its force is ``-G_p e - G_v e_dot`` at a fixed measured ``q``) identified from 12
    steps at the fixed ``pose`` with the reference moved around it."""
    q = robot.inverse_kinematics(pose)
    states, forces = [], []
    for _ in range(12):
        pose_d = pose + rng.normal(size=3) * [1e-4, 1e-4, 1e-3]
        reference = np.concatenate([pose_d, path_rate, np.zeros(3)])
        q_dot = robot.jacobian(pose) @ (path_rate + rng.normal(size=3) * [0.05, 0.05, 2.0])
        signals = controller.step(controller.initial_state(pose), reference, q, q_dot)
        states.append(np.concatenate([signals.tracking_error, q_dot - signals.q_dot_desired]))
        forces.append(signals.force)
    gains = -np.linalg.lstsq(np.array(states), np.array(forces), rcond=None)[0].T
    return gains[:, :3], gains[:, 3:]


def test_partner_keeps_each_legs_own_gains(robot):
    """The gains identified from the controllers' forces: the law's are the base's plus
    ``K_c A`` and ``K_cd A``; the partner's have the same diagonal and nothing else."""
    rng = np.random.default_rng(5)
    base = pd_controller(robot, K_p=2e5, K_d=2e3, feedforward=False)
    law = contouring_controller(base, **CONTOUR)
    partner = contouring_controller(base, diagonal=True, **CONTOUR)
    for _ in range(5):
        pose = np.array([0.02, 0.01, np.deg2rad(30)]) + rng.uniform(-1, 1, 3) * [0.01, 0.01, 0.3]
        path_rate = rng.normal(size=3) * [0.3, 0.3, 10.0]
        gain = _joint_gain(robot, pose, path_rate)
        law_gains = _identified_gains(robot, law, pose, path_rate, rng)
        partner_gains = _identified_gains(robot, partner, pose, path_rate, rng)
        expected = (
            2e5 * np.eye(3) + CONTOUR["K_c"] * gain,
            2e3 * np.eye(3) + CONTOUR["K_cd"] * gain,
        )
        for identified, partner_gain, derived in zip(
            law_gains, partner_gains, expected, strict=True
        ):
            scale = np.abs(derived).max()
            np.testing.assert_allclose(identified, derived, rtol=1e-8, atol=1e-8 * scale)
            np.testing.assert_allclose(np.diag(partner_gain), np.diag(identified), rtol=1e-8)
            off = partner_gain - diagonal_part(partner_gain)
            np.testing.assert_allclose(off, 0.0, atol=1e-8 * scale)


def test_along_path_pose_offset_is_second_order_in_the_law(robot):
    """The law's contour error is the first-order one, ``[J_P^-1 e]_xy``: a pose offset of
    1 um along the path gives a correction 1e-4 times smaller than the same offset across it."""
    base = pd_controller(robot, feedforward=False)
    law = contouring_controller(base, K_c=1e6, K_cd=0.0)
    pose_d = np.array([0.01, 0.005, np.deg2rad(35)])
    path_rate = np.array([1.0, 0.5, 20.0])
    reference = np.concatenate([pose_d, path_rate, np.zeros(3)])
    tangent = np.append(path_rate[:2] / np.linalg.norm(path_rate[:2]), 0.0)
    normal = np.append(_normal(path_rate), 0.0)
    corrections = []
    for direction in (tangent, normal):
        pose = pose_d + 1e-6 * direction
        q = robot.inverse_kinematics(pose)
        q_dot = robot.jacobian(pose) @ path_rate
        with_correction = law.step(law.initial_state(pose), reference, q, q_dot).force
        without = base.step(base.initial_state(pose), reference, q, q_dot).force
        corrections.append(np.linalg.norm(with_correction - without))
    # Across: K_c * 1 um through J_P^-T, about 1 N.
    assert 0.1 < corrections[1] < 10.0
    assert corrections[0] < 1e-4 * corrections[1]


def test_defaults_are_far_inside_the_sampled_data_limit(robot):
    """The joint-space loop linearized at the paper move's poses (``H e_ddot = F``) with the
    base plain adaptive law's ``-(K_r + H Lambda) e_dot - (K_r Lambda + K_e) e`` and the
    correction's ``-K_c A e - K_cd A e_dot`` at 10 kHz: stable at the defaults, and at 5,000
    times them; unstable at 5,600 times (docs)."""
    path_rate = PAPER_REFERENCES[100, 3:6]  # the move's (constant) path direction
    for pose in (np.array(tr.PAPER_START), np.array(tr.PAPER_END)):
        inertia = robot.joint_inertia(robot.inverse_kinematics(pose), guess=pose)
        for v_min in (1e-3, 1e3):  # along the path; the whole error (below v_min)
            gain = _joint_gain(robot, pose, path_rate, v_min)
            for partner in (gain, diagonal_part(gain)):

                def radius(scale, partner=partner, inertia=inertia):
                    velocity = 18.0 * np.eye(3) + 0.04 * inertia + scale * 161.5 * partner
                    position = 51.12 * np.eye(3) + scale * 92.6 * partner
                    return spectral_radius(one_period_map(inertia, velocity, position, 1e-4))

                assert radius(1.0) < 1.0
                assert radius(4_000.0) < 1.0
    inertia = robot.joint_inertia(robot.inverse_kinematics(np.array(tr.PAPER_START)))
    gain = _joint_gain(robot, np.array(tr.PAPER_START), path_rate)

    def along(scale):
        velocity = 18.0 * np.eye(3) + 0.04 * inertia + scale * 161.5 * gain
        position = 51.12 * np.eye(3) + scale * 92.6 * gain
        return spectral_radius(one_period_map(inertia, velocity, position, 1e-4))

    assert along(5_000.0) < 1.0 < along(5_600.0)


@pytest.mark.parametrize("diagonal", [False, True], ids=["law", "partner"])
@pytest.mark.parametrize("base_name", ["adaptive", "pd"])
def test_paper_move_completes_at_the_defaults(robot, base_name, diagonal):
    if base_name == "pd":
        base = pd_controller(robot)
    else:
        base = adaptive_controller(robot, references=PAPER_REFERENCES)
    result = simulate(robot, contouring_controller(base, diagonal=diagonal), tr.paper())
    assert result.status == "completed", result.reason
    assert np.max(np.abs(result.pose_error[:, :2])) < 2e-4  # the zero-order hold's 0.1 mm


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        (dict(K_c=-1.0), r"K_c = -1.0 is not allowed: one finite number >= 0 \(N/m\)"),
        (dict(K_cd=[1.0, 2.0, 3.0]), r"K_cd = \[1.0, 2.0, 3.0\] is not allowed: one finite"),
        (dict(v_min=float("inf")), r"v_min = inf is not allowed: one finite number >= 0 \(m/s\)"),
    ],
)
def test_bad_contour_settings_are_refused(robot, settings, message):
    with pytest.raises(ValueError, match=message):
        contouring_controller(pd_controller(robot), **settings)


def test_synchronizing_base_is_refused(robot):
    """Contouring's partner is its base plus the correction's diagonal only if the base's
    gains are diagonal: A-S (Gamma > 0) is refused by name."""
    with pytest.raises(ValueError, match=r"base = 'as' is not allowed: contouring's base is"):
        contouring_controller(as_controller(robot, estimator=OFF))
