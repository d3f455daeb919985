import numpy as np

from prr_experiments.metrics import control_effort, relative_error, rms, signed_max


def test_signed_max_keeps_the_sign_of_the_largest_magnitude():
    values = np.array([[0.1, -0.3], [-0.21, 0.2], [0.05, 0.29]])
    np.testing.assert_array_equal(signed_max(values), [-0.21, -0.3])


def test_rms_of_a_sine_is_amplitude_over_sqrt2():
    t = np.linspace(0, 1, 100001)[:-1]
    assert np.isclose(rms(3 * np.sin(2 * np.pi * 5 * t)), 3 / np.sqrt(2), rtol=1e-9)


def test_control_effort_of_a_held_constant():
    time = np.linspace(0, 2, 201)
    torque = np.full((201, 3), 2.0)
    assert np.isclose(control_effort(time, torque), 3 * 4.0 * 2.0)


def test_relative_error():
    np.testing.assert_allclose(relative_error([3.4, 1.1], [3.5, 1.0]), [-0.1 / 3.5, 0.1])
