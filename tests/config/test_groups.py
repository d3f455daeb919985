"""The config groups as declared: the registry against conf/, every key's spec written once,
the one "not a <group>" error, and the keys that apply only under another setting."""

from __future__ import annotations

import dataclasses
from importlib import resources
from pathlib import Path

import pytest
import yaml
from omegaconf import OmegaConf

from prr_experiments.allowed import (
    ALLOWED,
    Integer,
    Names,
    NotAllowed,
    Number,
    Numbers,
    OneOf,
    resolved,
)
from prr_experiments.config.build import ConfigError, check_config
from prr_experiments.config.checks import shown
from prr_experiments.config.groups import (
    GROUPS,
    actuator,
    disturbance,
    estimator,
    friction,
    mismatch,
    payload,
    sim,
)
from prr_experiments.config.keys import APPLIES, SOURCE, defaults_of
from prr_experiments.config.registry import build
from prr_experiments.config.values import checked
from prr_experiments.control import EstimatorSettings
from prr_experiments.control.model_error import ModelError
from prr_experiments.experiment import load_config
from prr_experiments.robot import PARAMETER_NAMES
from prr_experiments.sim.effects import ActuatorSettings, DisturbanceSettings, FrictionSettings
from prr_experiments.sim.settings import PayloadSettings, SensorSettings, SimSettings

CONF = Path(str(resources.files("prr_experiments.conf")))
#: Keys that allow less in the config than in the settings they are: a drawn model error may
#: leave what a user may type, and the lag option's zero time constant would be no lag.
#: Issue 26: every mismatch and friction key typed within a physical range.
NARROWED = {("actuator", "time_constant"), ("mismatch", "link_length_error")}
NARROWED |= {
    ("mismatch", key)
    for key in ("guide_angle_offsets", "platform_joint_errors")
    + ("angle_spread", "length_spread", "joint_spread")
}
NARROWED |= {
    ("friction", key)
    for key in ("coulomb", "static", "stribeck_velocity", "coulomb_velocity", "viscous")
    + ("sigma_0", "sigma_1", "sigma_2")
}
#: The settings dataclass each schema's ``setting`` keys are fields of.
SETTINGS = {
    payload.PayloadConfig: PayloadSettings,
    sim.SimConfig: SimSettings,
    sim.SensorConfig: SensorSettings,
    estimator.EstimatorConfig: EstimatorSettings,
    friction.CoulombFrictionConfig: FrictionSettings,
    friction.StribeckFrictionConfig: FrictionSettings,
    friction.LuGreFrictionConfig: FrictionSettings,
    disturbance.StepDisturbanceConfig: DisturbanceSettings,
    disturbance.ImpulseDisturbanceConfig: DisturbanceSettings,
    disturbance.PeriodicDisturbanceConfig: DisturbanceSettings,
    disturbance.WhiteNoiseDisturbanceConfig: DisturbanceSettings,
    actuator.ActuatorConfig: ActuatorSettings,
    actuator.LagActuatorConfig: ActuatorSettings,
    mismatch.ParameterMismatchConfig: ModelError,
    mismatch.CalibrationMismatchConfig: ModelError,
}


def _schemas():
    for group in GROUPS:
        for option_name, option in group.options.items():
            yield group, option_name, option.schema


def _fields(schema):
    """Every field of a schema, nested schemas' fields with their path."""
    for item in dataclasses.fields(schema):
        default = (
            item.default_factory() if item.default_factory is not dataclasses.MISSING else None
        )
        if dataclasses.is_dataclass(default):
            for path, inner in _fields(type(default)):
                yield f"{item.name}.{path}", inner
        else:
            yield item.name, item


def test_every_shipped_option_names_a_registered_schema_and_back():
    for group in GROUPS:
        named = set()
        for path in sorted((CONF / group.name).glob("*.yaml")):
            defaults = yaml.safe_load(path.read_text())["defaults"]
            schema = next(entry for entry in defaults if str(entry).startswith("/schema/"))
            option = schema.removeprefix(f"/schema/{group.name}/").removesuffix("@_here_")
            assert option in group.options, (path, schema)
            named.add(option)
        assert named == set(group.options), group.name


def test_every_key_of_a_built_option_reaches_its_object():
    """A key is an argument of the object its option builds (``setting``), so no builder can
    drop it; the exceptions are the keys a builder derives its arguments from."""
    for group, _, schema in _schemas():
        for path, item in _fields(schema):
            derived = (
                group.name == "robot"
                or (group.name == "mismatch" and item.name in PARAMETER_NAMES)
                # contouring's base picks the factory its base keys go to
                or (group.name == "controller" and item.name == "base")
            )
            if item.name != "name" and not derived:
                assert SOURCE in item.metadata, (schema.__name__, path)


def _bad_value(spec):
    """A value that ``spec`` refuses."""
    if isinstance(spec, Number):
        return spec.low - 1.0 if spec.low is not None else float("inf")
    if isinstance(spec, Integer):
        return spec.low - 1
    if isinstance(spec, OneOf):
        return "bogus"
    if isinstance(spec, Names):
        return []
    if isinstance(spec, Numbers):
        return [1.0, 2.0] if len(spec.shape) == 1 else [[1.0]]
    raise AssertionError(f"no bad value for {spec}")


def _nodes(schema):
    """A schema and the schemas of its nested nodes (``sim.sensor``)."""
    yield schema
    for item in dataclasses.fields(schema):
        if item.default_factory is not dataclasses.MISSING:
            default = item.default_factory()
            if dataclasses.is_dataclass(default):
                yield from _nodes(type(default))


def _settings_keys():
    """(group, schema, config field, settings class, settings field) of every key that is a
    settings dataclass's field with a spec."""
    for group, _, option in _schemas():
        for schema in _nodes(option):
            settings = SETTINGS.get(schema)
            fields = {
                item.name: item for item in (dataclasses.fields(settings) if settings else ())
            }
            for item in dataclasses.fields(schema):
                source = fields.get(item.metadata.get(SOURCE))
                if source is not None and ALLOWED in source.metadata:
                    yield group.name, schema, item, settings, source


def test_a_key_read_from_a_settings_field_has_that_fields_spec():
    """The range lives once, on the settings field; the config key holds the same object (or,
    where the config allows less, the same spec but for the narrowed ends)."""
    keys = list(_settings_keys())
    for group, schema, item, settings, source in keys:
        ours, theirs = item.metadata[ALLOWED], source.metadata[ALLOWED]
        if (group, item.name) in NARROWED:
            assert ours != theirs and type(ours) is type(theirs)
            if isinstance(ours, Number):
                assert ours.unit == theirs.unit
            else:  # a list: each entry narrowed, the same list
                assert isinstance(ours, Numbers) and ours.shape == theirs.shape
                assert ours.what == theirs.what and ours.each.high is not None
        else:
            assert ours is theirs, (schema.__name__, item.name, settings.__name__)
    assert len(keys) > 50


@pytest.mark.parametrize(
    ("group", "schema", "item", "settings", "source"),
    [key for key in _settings_keys() if (key[0], key[2].name) not in NARROWED],
    ids=lambda value: getattr(value, "__name__", getattr(value, "name", str(value))),
)
def test_the_config_and_the_settings_refuse_a_value_in_the_same_words(
    group, schema, item, settings, source
):
    # A spec that depends on other keys (estimator.initial_gain): as it is with their defaults.
    bad = _bad_value(resolved(item.metadata[ALLOWED], defaults_of(settings)))
    node = OmegaConf.structured(schema)
    node[item.name] = bad
    with pytest.raises(ConfigError) as from_config:
        checked(node, group)
    with pytest.raises(NotAllowed) as from_settings:
        settings(**{source.name: tuple(bad) if isinstance(bad, list) else bad})
    said = str(from_config.value).partition(" is not allowed")[2]
    assert said and said == str(from_settings.value).partition(" is not allowed")[2]


@pytest.mark.parametrize("group", GROUPS, ids=lambda group: group.name)
def test_a_node_of_another_groups_schema_is_refused_in_one_sentence(group):
    stranger = friction.CoulombFrictionConfig if group.name != "friction" else payload.PayloadConfig
    node = OmegaConf.structured(stranger)
    with pytest.raises(ConfigError) as error:
        build(group, node)
    assert str(error.value) == (
        f"{group.name} {node.name!r} has the schema {stranger.__name__}, which is not "
        f"{group.noun}; allowed: {list(group.options)}"
    )


def test_a_subclass_of_a_registered_schema_builds_as_that_schema():
    @dataclasses.dataclass
    class WetCoulomb(friction.CoulombFrictionConfig):
        name: str = "wet"

    settings = build(friction.GROUP, OmegaConf.structured(WetCoulomb))
    assert settings.law == "coulomb" and settings.coulomb == (8.0, 10.0, 12.0)


CONDITIONS = [
    # (composed with, key=value refused, what it applies only with, accepted with)
    ([], "sim.rtol=1e-6", "sim.integrator = 'scipy'", ["sim.integrator=scipy"]),
    (
        ["sim.plant=mujoco"],
        "sim.substeps=2",
        "sim.integrator = 'rk4' and sim.plant = 'model'",
        ["sim.plant=model"],
    ),
    (["sim.plant=mujoco"], "sim.integrator=scipy", "sim.plant = 'model'", ["sim.plant=model"]),
    (
        ["sim.sensor.velocity=difference"],
        "sim.sensor.velocity_noise=0.1",
        "sim.sensor.velocity = 'exact'",
        ["sim.sensor.velocity=exact"],
    ),
    (
        [],
        "sim.sensor.velocity_filter_rate=500",
        "sim.sensor.velocity = 'filtered_difference'",
        ["sim.sensor.velocity=filtered_difference"],
    ),
    (
        ["mismatch=calibration"],
        "mismatch.joint_spread=0.001",
        "mismatch.random = true",
        ["mismatch.random=true"],
    ),
    (
        ["controller.variant=lyapunov"],
        "controller.accel_estimate=filtered_difference",
        "controller.variant = 'printed'",
        ["controller.variant=printed"],
    ),
    (
        [],
        "controller.accel_filter_rate=500",
        "controller.accel_estimate = 'filtered_difference'",
        ["controller.accel_estimate=filtered_difference"],
    ),
    (
        ["estimator=gradient"],
        "estimator.forgetting=0.1",
        "estimator.mode = 'composite' or 'oracle'",
        ["estimator.mode=oracle"],
    ),
    (
        ["estimator=none"],
        "estimator.adaptation_rate=5",
        "estimator.mode other than 'none'",
        ["estimator.mode=gradient"],
    ),
    (
        [],
        "estimator.coulomb_velocity=0.01",
        "a coulomb_i entry in estimator.estimated",
        ["estimator.estimated=[coulomb_1]"],
    ),
    (
        ["controller=contouring"],
        "controller.K_p=3e5",
        "controller.base = 'pd'",
        ["controller.base=pd"],
    ),
    (
        ["controller=contouring", "controller.base=pd"],
        "controller.Lambda=2",
        "controller.base = 'adaptive'",
        ["controller.base=adaptive"],
    ),
]


@pytest.mark.parametrize(("base", "setting", "condition", "holds"), CONDITIONS)
def test_a_key_set_where_it_does_not_apply_is_refused(base, setting, condition, holds):
    key = setting.partition("=")[0]
    cfg = load_config([*base, setting])
    with pytest.raises(ConfigError) as error:
        check_config(cfg)
    assert str(error.value) == (
        f"{key} = {shown(OmegaConf.select(cfg, key))} is not allowed here: it applies only "
        f"with {condition}, so this run would ignore it"
    )
    check_config(load_config([*base, setting, *holds]))  # where it applies, it is taken
    check_config(load_config(base))  # and its default is never refused


def test_every_applies_condition_is_exercised():
    declared = {
        f"{group.name}.{path}"
        for group, _, schema in _schemas()
        for path, item in _fields(schema)
        if APPLIES in item.metadata
    }
    tried = {setting.partition("=")[0] for _, setting, _, _ in CONDITIONS}
    siblings = {"sim.atol", "sim.max_step", "mismatch.spread", "mismatch.angle_spread"}
    siblings |= {"mismatch.length_spread", "mismatch.seed", "estimator.filter_rate"}
    siblings |= {"estimator.gain_bound_ratio", "estimator.estimated", "estimator.initial_gain"}
    # contouring's other base keys, each under the same condition as K_p or Lambda
    siblings |= {"controller.K_d", "controller.feedforward", "controller.K_r", "controller.K_e"}
    assert declared == tried | siblings
