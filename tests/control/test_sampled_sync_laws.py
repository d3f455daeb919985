"""The numerical sampled-data limit of the synchronization family's laws
(``control/linearized_sync_laws.py``) against closed forms and against the limits the laws'
engineer found (``docs/controllers.md``: cross_coupled's ``beta`` 6,600-6,700 1/s and its
partner's 9,950-10,050 1/s at 10 kHz; contouring stable at 4,000 times its defaults at the
move's end poses and leaving between 5,000 and 5,600 times at the start)."""

import math

import numpy as np
import pytest
from omegaconf import OmegaConf

from prr_experiments import trajectories as tr
from prr_experiments.control.linear_feedback import OperatingPoint, linearize
from prr_experiments.control.sampled_stability import limit_ratio, operating_points
from prr_experiments.experiment import load_config
from prr_experiments.sim import reference_samples, sample_times

PERIOD = 1e-4


def _settings(kind):
    settings = OmegaConf.to_container(load_config([f"controller={kind}"]).controller)
    settings.pop("name")
    return settings


def _critical(ratio_of, low, high):
    """The value where ``ratio_of`` reaches 1, by bisection in log space."""
    for _ in range(200):
        middle = math.sqrt(low * high)
        low, high = (middle, high) if ratio_of(middle) < 1 else (low, middle)
    return low


@pytest.fixture(scope="module")
def paper_points(robot):
    references = reference_samples(tr.paper(), sample_times(0.2, 10_000.0))
    return references, operating_points(robot, robot, references[::50], PERIOD)


@pytest.mark.parametrize(
    ("kind", "eigenvalue"), [("cross_coupled", 3.0), ("cross_coupled_diagonal", 2.0)]
)
def test_the_critical_beta_is_the_nyquist_closed_form_and_the_laws_engineers(
    robot, paper_points, kind, eigenvalue
):
    """On legs of one mass ``m`` the model term adds ``m beta c`` to the velocity gain on the
    coupling's modes of eigenvalue ``c`` (3 for ``L``, 2 for ``2 I``), so ``beta`` reaches the
    limit at ``(2 / T - K_r / m - Lambda) / c``; on the robot's inertia along the paper move
    the limit is within the laws' engineer's bracket."""
    settings = _settings(kind)
    mass = 22.5
    inertia = mass * np.eye(3)
    decoupled = OperatingPoint(PERIOD, np.zeros(3), np.zeros(3), np.eye(3), inertia, inertia)

    def ratio(points):
        return lambda beta: max(
            limit_ratio(p, linearize(kind, {**settings, "beta": beta}, p)) for p in points
        )

    expected = (2 / PERIOD - settings["K_r"] / mass - settings["Lambda"]) / eigenvalue
    assert _critical(ratio([decoupled]), 1.0, 1e6) == pytest.approx(expected, rel=1e-9)
    bracket = {"cross_coupled": (6600, 6700), "cross_coupled_diagonal": (9950, 10050)}[kind]
    found = _critical(ratio(paper_points[1]), 1.0, 1e6)
    assert bracket[0] < found < bracket[1]
    assert settings["beta"] * 20_000 < found  # the default far inside


@pytest.mark.parametrize("kind", ["contouring", "contouring_diagonal"])
def test_contouring_limits_are_the_laws_engineers(robot, paper_points, kind):
    """The factor on both correction gains at which the loop reaches its limit: at least
    4,000 at the move's end poses, between 5,000 and 5,600 at its start (law; its partner,
    with only the diagonal, is further inside)."""
    settings = _settings(kind)
    references = paper_points[0]

    def factor(rows):
        points = operating_points(robot, robot, rows, PERIOD)

        def ratio(scale):
            scaled = {**settings, "K_c": scale * settings["K_c"], "K_cd": scale * settings["K_cd"]}
            return max(limit_ratio(p, linearize(kind, scaled, p)) for p in points)

        assert ratio(1.0) < 1
        return _critical(ratio, 1.0, 1e7)

    start, end = factor(references[1:2]), factor(references[-1:])
    assert min(start, end) > 4000
    if kind == "contouring":
        assert 5000 < start < 5600
    else:
        assert start > 5600
