"""The units a report prints numbers with: of a metric (from its name's suffix) and of a
config key (the keys sweeps and ``prr-tune`` vary).

Every number in a report's prose goes through :func:`with_unit`, so a value never appears
without what it measures ("0.0006969 mm", "0.5 kg", "10000 Hz").
"""

from __future__ import annotations

from prr_experiments.reports.render import format_value

#: Metric-name suffixes and their units, longest first (``_mm_s`` before ``_mm``).
METRIC_SUFFIX_UNITS = (
    ("_N2m2s", "N^2 m^2 s"),
    ("_mm_s", "mm/s"),
    ("_rel_err", ""),
    ("_deg", "deg"),
    ("_Nm", "N*m"),
    ("_mm", "mm"),
    ("_J", "J"),
)

#: Units of the config keys a report may print a value of (SI, as in the configs); keys of
#: dimensionless numbers map to "" and words (``estimator.mode``) are not numbers.
CONFIG_UNITS = {
    "payload.mass": "kg",
    "payload.inertia": "kg m^2",
    "payload.step_time": "s",
    "sim.control_rate": "Hz",
    "sim.torque_limit": "N*m",
    "trajectory.speed": "x nominal speed",
    "trajectory.move_time": "s",
    "controller.K_r": "N s/m",
    "controller.K_e": "N/m",
    "controller.Gamma": "s",
    "controller.Lambda": "1/s",
    "controller.K_C": "",
    "controller.K_p": "N/m",
    "controller.K_d": "N s/m",
}


def metric_unit(metric: str) -> str:
    """The unit of a metric of :func:`prr_experiments.metrics.run_metrics` by its name
    (``position_err_rms_mm`` -> ``mm``); "" for a ratio or a count."""
    for suffix, unit in METRIC_SUFFIX_UNITS:
        if metric.endswith(suffix):
            return unit
    return ""


def config_unit(key: str) -> str:
    """The unit of a config key's value (``payload.mass`` -> ``kg``); "" if none is known."""
    return CONFIG_UNITS.get(key, "")


def with_unit(value, unit: str, spec: str | None = None) -> str:
    """``value`` formatted (``spec``, else :func:`.render.format_value`) and followed by its
    unit when it has one: ``with_unit(0.5, "kg")`` -> ``"0.5 kg"``."""
    text = format(value, spec) if spec is not None else format_value(value)
    return f"{text} {unit}" if unit else text
