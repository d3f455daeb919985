"""Units of the numbers a report prints."""

import pytest

from prr_experiments.metrics import objective_names
from prr_experiments.reports.units import config_unit, metric_unit, with_unit


@pytest.mark.parametrize(
    ("metric", "unit"),
    [
        ("position_err_rms_mm", "mm"),
        ("phi_err_max_deg", "deg"),
        ("torque_max_Nm", "N*m"),
        ("sync_err_rms_mm_s", "mm/s"),
        ("eps2_max_mm_s", "mm/s"),
        ("control_effort_N2m2s", "N^2 m^2 s"),
        ("friction_work_J", "J"),
        ("theta_m_P_final_rel_err", ""),
    ],
)
def test_metric_units_follow_the_name(metric, unit):
    assert metric_unit(metric) == unit


def test_every_objective_but_relative_errors_has_a_unit():
    unitless = [name for name in objective_names() if not metric_unit(name)]
    assert unitless and all(name.endswith("_rel_err") for name in unitless)


def test_values_are_printed_with_their_unit():
    assert with_unit(0.000696912, metric_unit("position_err_rms_mm")) == "0.0006969 mm"
    assert with_unit(0.5, config_unit("payload.mass")) == "0.5 kg"
    assert with_unit(10000.0, config_unit("sim.control_rate")) == "10000 Hz"
    assert with_unit(1.03, config_unit("controller.Gamma"), ".3g") == "1.03 s"
    assert with_unit(2.0, config_unit("controller.K_C")) == "2"  # dimensionless
    assert config_unit("estimator.mode") == ""
