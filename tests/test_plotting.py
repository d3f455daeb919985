"""Figures of one run: what each line shows."""

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from prr_experiments import trajectories as tr  # noqa: E402
from prr_experiments.control import as_controller  # noqa: E402
from prr_experiments.plotting import parameter_figure  # noqa: E402
from prr_experiments.robot import PARAMETER_NAMES, PRRRobot  # noqa: E402
from prr_experiments.sim import PayloadSettings, reference_samples, sample_times, simulate  # noqa: E402


def test_parameter_estimates_are_divided_by_the_truth_at_each_time():
    robot = PRRRobot.default()
    references = reference_samples(tr.paper(), sample_times(0.03, 10_000.0))
    controller = as_controller(robot, references=references)
    result = simulate(
        robot, controller, tr.paper(), payload=PayloadSettings(mass=1.0, step_time=0.01)
    )
    figure = parameter_figure(result)
    lines = {line.get_label(): line for line in figure.axes[0].get_lines()}
    platform_mass = lines[PARAMETER_NAMES[0]]
    expected = result.theta_hat[:, 0] / result.theta_true_series[:, 0]
    np.testing.assert_allclose(platform_mass.get_ydata(), expected)
    # Before the step the estimate starts at the truth of the unloaded platform: ratio 1, not
    # the 1 / (1 + payload / m_P) a division by the final truth would show.
    assert platform_mass.get_ydata()[0] == 1.0
    plt.close(figure)
