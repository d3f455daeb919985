"""The sweeper's job configs are Hydra's own, exactly: for every job of every shipped
experiment and for random grids over group choices and value keys (``+key``, ``++key``,
``~key``, Hydra's keys, interpolations), :class:`PrecomposedConfigLoader` gives the config
``ConfigLoaderImpl.load_sweep_config`` gives (node types, metadata, flags, key order, every
leaf's value and type; ``hydra.overrides``, ``hydra.job`` and ``hydra.runtime`` included), or
the same error."""

from __future__ import annotations

import copy
import pickle

import pytest
from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.override_parser.overrides_parser import OverridesParser
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from omegaconf import OmegaConf, open_dict, read_write

from hydra_plugins.prr_sweeper import _groups as groups
from hydra_plugins.prr_sweeper._composition import PrecomposedConfigLoader, covering
from tests.hydra_plugins.conftest import master_config
from tests.hydra_plugins.equality import config_differences

#: Every shipped experiment and its number of jobs.
EXPERIMENTS = {
    "paper_rates": 5,
    "sync_benefit": 288,
    "gain_sweep": 72,
    "robustness": 384,
    "robustness_train": 8,
}
#: Jobs compared per test case (Hydra's own composition of each takes a fraction of a second:
#: the cases spread over make test's workers).
CHUNK = 48


def sweep_jobs(loader, master, arguments: list[str]) -> list[list[str]]:
    """The jobs Hydra's basic sweeper makes of ``hydra.sweeper.params`` and ``arguments``."""
    params = OmegaConf.to_container(master.hydra.sweeper.params or {})
    lines = [f"{key}={value}" for key, value in params.items()] + arguments
    parsed = OverridesParser.create(config_loader=loader).parse_overrides(lines)
    return BasicSweeper.split_arguments(parsed, None)[0]


def hydra_task_config(config):
    """What Hydra's ``run_job`` gives the task: a deep copy of the job's config without
    ``hydra``."""
    task = copy.deepcopy(config)
    with read_write(task), open_dict(task):
        del task["hydra"]
    return task


def assert_same_job(loader, precomposed, master, job: list[str]) -> bool:
    """The job's config from ``precomposed`` is Hydra's, and so is its task config where it
    makes one (returns whether it did), or both raise the same error."""
    try:
        expected = loader.load_sweep_config(master, list(job))
    except Exception as error:  # noqa: BLE001 - the same error is what is compared
        with pytest.raises(type(error)) as raised:
            precomposed.load_job_configs(master, list(job))
        assert str(raised.value) == str(error), job
        return False
    got, task = precomposed.load_job_configs(master, list(job))
    assert config_differences(expected, got) == [], job
    if task is not None:
        assert config_differences(hydra_task_config(expected), task) == [], job
    return task is not None


CASES = [
    (experiment, start)
    for experiment, count in EXPERIMENTS.items()
    for start in range(0, count, CHUNK)
]


@pytest.mark.slow
@pytest.mark.parametrize(("experiment", "start"), CASES, ids=[f"{e}-{s}" for e, s in CASES])
def test_every_job_of_every_shipped_experiment_is_hydras_composition(
    hydra_loader, experiment, start
):
    arguments = [f"experiment={experiment}"]
    # As prr-bench and the tests run them: a sweep directory set (onto ${now:...}).
    master = master_config(hydra_loader, [*arguments, "hydra/launcher=joblib", "hydra.sweep.dir=s"])
    jobs = sweep_jobs(hydra_loader, master, arguments)
    assert len(jobs) == EXPERIMENTS[experiment]
    precomposed = PrecomposedConfigLoader(hydra_loader)
    chunk = jobs[start : start + CHUNK]
    # As the sweeper composes them: the chunk's group compositions at once, their common
    # beginnings merged once.
    keys = {precomposed.group_key(master, job) for job in chunk}
    assert precomposed.compose_sweep(keys) == {}
    for job in chunk:
        assert assert_same_job(hydra_loader, precomposed, master, job)  # its task part too
    # One group composition per distinct combination of group choices, whatever the values.
    assert len(precomposed._cache.compositions) == len(keys)


#: Group choices a random grid draws from, and value overrides of every kind Hydra has.
GROUPS = {
    "controller": ["as", "adaptive", "adaptive_matched", "pd"],
    "trajectory": ["paper", "circle", "multisine"],
    "payload": ["none", "one_kg", "step_one_kg"],
    "friction": ["none", "coulomb", "lugre"],
    "estimator": ["composite", "gradient", "none"],
    "condition": ["circle_step_leg2", "train_lag", "multisine_payload_half"],
    "experiment": ["robustness", "paper", "sync_benefit"],
}
VALUES = [
    "controller.K_r={f}",
    "controller.K_p={f}",
    "payload.mass={f}",
    "sim.duration={f}",
    "sim.substeps={i}",
    "sim.control_rate=abc",
    "+controller.extra={i}",
    "+sim.brand_new={i}",
    "++sim.substeps={i}",
    "++payload.mass={f}",
    "~sim.rtol",
    "~controller",
    "output.figures=true",
    "actuator.torque_constant_error=[{f},0,0]",
    "+note=${{controller.name}}",
    "hydra.job.chdir=true",
    "hydra.job.env_copy=[HOME]",
    "hydra.runtime.choices.extra=x",
    "hydra.verbose=true",
    "hydra.sweep.dir=elsewhere{i}",  # onto an interpolation (${now:...})
    "hydra.run.dir=${{controller.name}}",
    "~hydra.run.dir",
    "+hydra.job.env_set.EXTRA=v{i}",
    "report.name=r{i}",
]


@st.composite
def grids(draw):
    """A grid of 2 to 4 jobs: some groups fixed, one swept; some value overrides fixed, one
    swept (drawn from every kind of override above)."""
    groups = draw(st.lists(st.sampled_from(sorted(GROUPS)), unique=True, max_size=3))
    fixed = [f"{group}={draw(st.sampled_from(GROUPS[group]))}" for group in groups]
    values = draw(st.lists(st.sampled_from(VALUES), unique=True, max_size=3))
    number = st.floats(0.01, 50, allow_nan=False).map(lambda x: f"{x:.4g}")
    fixed += [v.format(f=draw(number), i=draw(st.integers(1, 9))) for v in values if v not in fixed]
    swept_group = draw(st.sampled_from(sorted(set(GROUPS) - set(groups))))
    options = draw(st.lists(st.sampled_from(GROUPS[swept_group]), min_size=1, max_size=2))
    masses = draw(st.lists(number, min_size=1, max_size=2, unique=True))
    return [
        [*fixed, f"{swept_group}={option}", f"payload.mass={mass}"]
        for option in options
        for mass in masses
    ]


@settings(
    max_examples=25,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(grid=grids(), launcher=st.sampled_from([[], ["hydra/launcher=joblib"]]))
# Found by the search: a value override under a deleted group (the precomposed loader walked
# into the missing node instead of leaving the job to Hydra's order and its error).
@example(
    grid=[
        ["~controller", "controller.K_r=41.44", "condition=circle_step_leg2", "payload.mass=0.01"]
    ],
    launcher=[],
)
def test_random_grids_are_hydras_composition(hydra_loader, grid, launcher):
    master = master_config(hydra_loader, [*launcher, "hydra.sweep.dir=sweep"])
    precomposed = PrecomposedConfigLoader(hydra_loader)
    keys = set()
    for job in grid:
        try:
            keys.add(precomposed.group_key(master, job))
        except Exception:  # noqa: BLE001, S112 - the job's own error is compared below
            continue
    precomposed.compose_sweep(key for key in keys if key is not None)
    for job in grid:
        assert_same_job(hydra_loader, precomposed, master, job)


def test_a_group_composition_is_reused_and_a_copy_each_time(hydra_loader, monkeypatch):
    master = master_config(hydra_loader, [])
    composed = []
    real = groups.GroupComposer.compose
    monkeypatch.setattr(
        groups.GroupComposer, "compose", lambda self, key: composed.append(key) or real(self, key)
    )
    precomposed = PrecomposedConfigLoader(hydra_loader)
    jobs = [[f"controller={c}", f"payload.mass={m}"] for c in ("as", "pd") for m in (0, 1, 2)]
    configs = [precomposed.load_sweep_config(master, job) for job in jobs]
    assert composed == [("config", ("controller=as",)), ("config", ("controller=pd",))]
    assert [c.payload.mass for c in configs] == [0.0, 1.0, 2.0] * 2
    configs[0].controller.K_r = 1.0  # a job's config is its own
    assert precomposed.load_sweep_config(master, jobs[0]).controller.K_r == 18.0


def test_a_failing_group_composition_fails_every_job_of_it_with_hydras_error(hydra_loader):
    master = master_config(hydra_loader, [])
    precomposed = PrecomposedConfigLoader(hydra_loader)
    for mass in (0, 1):
        job = ["controller=nonexistent", f"payload.mass={mass}"]
        assert_same_job(hydra_loader, precomposed, master, job)
    assert len(precomposed._cache.errors) == 1


def test_pickled_it_keeps_its_compositions_but_not_their_errors(hydra_loader):
    master = master_config(hydra_loader, [])
    precomposed = PrecomposedConfigLoader(hydra_loader)
    good, bad = ["controller=pd"], ["controller=nonexistent"]
    precomposed.load_sweep_config(master, good)
    with pytest.raises(Exception, match="nonexistent"):
        precomposed.load_sweep_config(master, bad)
    copy = pickle.loads(pickle.dumps(precomposed))
    assert list(copy._cache.compositions) == [precomposed.group_key(master, good)]
    assert copy._cache.errors == {}
    only = precomposed.only([precomposed.group_key(master, bad)])
    assert only._cache.compositions == {} and only.loader is hydra_loader


def test_a_searchpath_override_is_composed_by_hydra_itself(hydra_loader, tmp_path):
    (tmp_path / "controller").mkdir()
    (tmp_path / "controller" / "soft.yaml").write_text(
        "defaults:\n  - /schema/controller/pd@_here_\n  - _self_\nname: soft\nK_p: 1.0e5\n"
    )
    master = master_config(hydra_loader, [f"hydra.searchpath=[file://{tmp_path}]"])
    precomposed = PrecomposedConfigLoader(hydra_loader)
    job = ["controller=soft", "controller.K_d=100"]
    assert precomposed.group_key(master, job) is None
    assert_same_job(hydra_loader, precomposed, master, job)
    assert precomposed._cache.compositions == {}


def test_a_defaults_list_interpolation_is_resolved_as_hydra_resolves_it(hydra_loader, tmp_path):
    """A user's option whose defaults list interpolates a group choice (``- /mirror:
    ${controller}``), from a user's config directory (``--config-dir``: composed from the
    cache); and one Hydra cannot resolve, with Hydra's error."""
    from hydra._internal.config_loader_impl import ConfigLoaderImpl
    from hydra._internal.utils import create_config_search_path
    from hydra.core.config_search_path import SearchPathQuery

    (tmp_path / "mirror").mkdir()
    for option in ("as", "pd"):
        (tmp_path / "mirror" / f"{option}.yaml").write_text(
            f"# @package hydra.job.env_set\nMIRROR: {option}\n"
        )
    (tmp_path / "payload").mkdir()
    (tmp_path / "payload" / "mirrored.yaml").write_text(
        "defaults:\n  - /schema/payload/payload@_here_\n  - /mirror: ${controller}\n"
        "  - _self_\nname: mirrored\nmass: 0.5\n"
    )
    (tmp_path / "extra").mkdir()  # appended last, so processed first: nothing known yet
    (tmp_path / "extra" / "x.yaml").write_text("defaults:\n  - /mirror: ${payload}\n")
    search_path = create_config_search_path("pkg://prr_experiments.conf")
    # Where --config-dir puts it (hydra._internal.utils.run_hydra).
    search_path.prepend("command-line", f"file://{tmp_path}", SearchPathQuery(provider="schema"))
    loader = ConfigLoaderImpl(config_search_path=search_path)
    master = master_config(loader, [])
    precomposed = PrecomposedConfigLoader(loader)
    jobs = [["payload=mirrored", f"controller={option}"] for option in ("as", "pd")]
    jobs.append(["+extra=x"])
    errors = precomposed.compose_sweep({precomposed.group_key(master, j) for j in jobs})
    assert list(errors) == [precomposed.group_key(master, jobs[2])]
    for job in jobs:
        assert_same_job(loader, precomposed, master, job)
    for job, option in zip(jobs, ("as", "pd"), strict=False):
        assert precomposed.load_sweep_config(master, job).hydra.job.env_set.MIRROR == option


def test_the_covering_keys_name_every_option_of_a_grid_in_max_m_n_keys():
    grid = [
        ("config", (f"condition={c}", f"arm={a}", "experiment=robustness"))
        for c in "abcde"
        for a in "xyz"
    ]
    cover = covering(grid)
    assert cover[0] == grid[0]  # the first job's, which starts first
    assert len(cover) == 5  # max(5 conditions, 3 arms)
    assert {line for key in cover for line in key[1]} == {line for key in grid for line in key[1]}
    assert cover == sorted(cover, key=grid.index)
    assert covering([("config", ())]) == [("config", ())]  # a value sweep: its one key
    assert covering([("config", ()), ("other", ())]) == [("config", ()), ("other", ())]
    assert covering([]) == []


def test_a_sweep_composes_its_covering_keys_and_every_key_if_one_of_them_fails(hydra_loader):
    master = master_config(hydra_loader, [])
    jobs = [[f"controller={c}", f"payload={p}"] for c in ("as", "pd") for p in ("none", "one_kg")]
    precomposed = PrecomposedConfigLoader(hydra_loader)
    keys = [precomposed.group_key(master, job) for job in jobs]
    assert precomposed.check_sweep(keys) == {}
    assert list(precomposed._cache.compositions) == [keys[0], keys[3]]
    failing = PrecomposedConfigLoader(hydra_loader)
    jobs = [["controller=nonexistent"]] + [[f"controller={c}"] for c in ("as", "pd")]
    keys = [failing.group_key(master, job) for job in jobs]
    assert list(failing.check_sweep(keys)) == [keys[0]]
    assert list(failing._cache.compositions) == keys[1:]  # every other key composed


def test_a_worker_composes_the_keys_left_to_it_as_hydra_does(hydra_loader):
    """Pickled after the sweep's check (a joblib worker's copy: the covering compositions and
    the merges kept for their shared beginnings), it composes the other keys as Hydra does."""
    master = master_config(hydra_loader, ["experiment=robustness"])
    jobs = [
        [f"condition={c}", f"arm={a}", "experiment=robustness", "sim.replicates=2"]
        for c in ("paper_move", "circle_lag", "multisine_payload_half")
        for a in ("as_paper", "pd_tuned")
    ]
    precomposed = PrecomposedConfigLoader(hydra_loader)
    precomposed.check_sweep([precomposed.group_key(master, job) for job in jobs])
    worker = pickle.loads(pickle.dumps(precomposed))
    assert len(worker._cache.compositions) == 3 and worker._merged
    for job in jobs:
        assert_same_job(hydra_loader, worker, master, job)
    assert len(worker._cache.compositions) == 6


def test_the_covering_keys_composed_elsewhere_are_taken_and_a_failure_there_composes_all(
    hydra_loader,
):
    master = master_config(hydra_loader, [])
    jobs = [[f"controller={c}"] for c in ("as", "pd", "adaptive", "cross_coupled")]
    elsewhere = PrecomposedConfigLoader(hydra_loader)  # another process's, in the launcher
    asked = []

    def compose_elsewhere(loader, keys):
        asked.extend(keys)
        return lambda: {key: elsewhere.compose_groups(key) for key in keys}

    precomposed = PrecomposedConfigLoader(hydra_loader)
    keys = [precomposed.group_key(master, job) for job in jobs]
    assert precomposed.check_sweep(keys, compose_elsewhere) == {}
    assert asked == keys[1:]  # a third here (the first job's key), the rest elsewhere
    assert list(elsewhere._cache.compositions) == keys[1:]
    for job in jobs:
        assert_same_job(hydra_loader, precomposed, master, job)

    failing = PrecomposedConfigLoader(hydra_loader)
    jobs.append(["controller=nonexistent"])
    keys = [failing.group_key(master, job) for job in jobs]
    errors = failing.check_sweep(keys, lambda loader, keys: lambda: dict.fromkeys(keys))
    assert list(errors) == [keys[-1]]  # Hydra's error, from composing every key here
    assert "nonexistent" in str(errors[keys[-1]])
    assert list(failing._cache.compositions) == keys[:-1]


NAMES = st.sampled_from(["controller", "K_r", "sim", "x1", "true", "null", "inf", "nan", "hydra"])
NUMBERS = st.one_of(
    st.integers(-(10**30), 10**30).map(str),
    st.integers(0, 20)
    .flatmap(lambda places: st.decimals(allow_nan=False, allow_infinity=False, places=places))
    .map(lambda number: format(number, "f")),
    st.sampled_from(["0", "-0", "0.0", "-0.0", "00.5", "1_000", "1e3", "1.", ".5", "+1", "0x1"]),
)


@settings(max_examples=300, deadline=None)
@given(
    key=st.lists(NAMES, min_size=1, max_size=3).map(".".join),
    numbers=st.lists(NUMBERS, min_size=2, max_size=4),
)
def test_a_number_override_parsed_from_one_of_its_form_is_hydras_parse(key, numbers):
    """After one ``key=number`` line of a form parsed by Hydra, the others of that form are
    made from it: each equals Hydra's own parse (type, value type and value, key, line)."""
    precomposed = PrecomposedConfigLoader(None)
    lines = [f"{key}={number}" for number in numbers]
    hydra_parser = OverridesParser.create()
    for line in lines:
        try:
            expected = hydra_parser.parse_overrides([line])[0]
        except Exception:  # noqa: BLE001 - then ours must raise too
            with pytest.raises(Exception):  # noqa: B017, PT011 - Hydra's own
                precomposed._parse([line])
            continue
        (ours,) = precomposed._parse([line])
        assert ours == expected and type(ours._value) is type(expected._value), line


def test_a_value_sweep_parses_each_form_once(monkeypatch):
    parsed = []
    real = OverridesParser.parse_overrides
    monkeypatch.setattr(
        OverridesParser,
        "parse_overrides",
        lambda self, overrides: parsed.extend(overrides) or real(self, overrides),
    )
    precomposed = PrecomposedConfigLoader(None)
    lines = [f"controller.K_r={10 + 0.05 * k:.2f}" for k in range(50)] + ["payload.mass=2"]
    values = [override.value() for override in precomposed._parse(lines)]
    assert values == [float(f"{10 + 0.05 * k:.2f}") for k in range(50)] + [2]
    assert parsed == ["controller.K_r=10.00", "payload.mass=2"]
