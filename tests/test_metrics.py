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


def test_replicate_summary_keeps_the_metrics_of_the_completed_replicates():
    """A replicate that failed at its first sample has only header keys; the summary is over
    the others, and says how many failed."""
    from prr_experiments.metrics import replicate_summary

    failed = {
        "status": "diverged",
        "reason": "diverged at t = 0 s",
        "controller": "as",
        "samples": 0,
        "replicate": 0,
    }
    done = [
        {
            "status": "completed",
            "reason": "",
            "controller": "as",
            "samples": 300,
            "replicate": r,
            "x_err_max_mm": float(r),
        }
        for r in (1, 2, 3)
    ]
    summary = replicate_summary([failed, *done])
    assert summary["status"] == "diverged" and summary["reason"].startswith("1 of 4")
    assert summary["x_err_max_mm"] == 2.0 and summary["x_err_max_mm_mean"] == 2.0
    assert summary["replicates"] == 4 and summary["replicates_completed"] == 3
