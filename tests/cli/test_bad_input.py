"""SPEC 11: each kind of bad input exits non-zero with a message naming key, value and what
is allowed, and leaves no output that looks like success."""

import json

import pytest

from tests.cli.one_process import run_many

CASES = [
    # (overrides, exit code, fragments the message must contain)
    (
        ["controller=foo"],
        2,
        [
            "controller=foo is not an option",
            "allowed: adaptive, adaptive_matched, as, as_diagonal, contouring, "
            "contouring_diagonal, cross_coupled, cross_coupled_diagonal, pd",
        ],
    ),
    (["trajectory=spiral"], 2, ["trajectory=spiral is not an option", "paper_eq25_literal"]),
    (["robot.platform_mass=-1"], 2, ["robot.platform_mass = -1.0", "(0, 1000] (kg)"]),
    (["robot.link_mass=0"], 2, ["robot.link_mass = 0.0", "(0, 1000] (kg)"]),
    (["robot.link_length=-0.2"], 2, ["robot.link_length = -0.2", "(0, 10] (m)"]),
    (["robot.screw_lead=0"], 2, ["robot.screw_lead = 0.0", "(0, 1] (m)"]),
    (["robot.platform_mass=heavy"], 2, ["robot.platform_mass = 'heavy'", "a number"]),
    (["robot.branches=[a,b,c]"], 2, ["robot.branches[0] = 'a'", "a list of numbers"]),
    (["sim.substeps=2.5"], 2, ["sim.substeps = 2.5", "an integer"]),
    (["output.figures=maybe"], 2, ["output.figures = 'maybe'", "true or false"]),
    (["controller.K_r=-2"], 2, ["controller.K_r = -2.0", "(0, 1e+12] (N s/m)"]),
    (["controller.Lambda=0"], 2, ["controller.Lambda = 0.0", "(0, 1e+12] (1/s)"]),
    (["controller=pd", "controller.K_d=0"], 2, ["controller.K_d = 0.0", "(0, 1e+12]"]),
    (["controller.Gamma=-1"], 2, ["controller.Gamma = -1.0", "[0, 1e+12] (s)"]),
    (["controller.variant=exact"], 2, ["controller.variant = 'exact'", "lyapunov"]),
    (["controller.accel_estimate=kalman"], 2, ["controller.accel_estimate = 'kalman'", "desired"]),
    (
        ["controller.accel_filter_rate=500"],
        2,
        ["controller.accel_filter_rate = 500.0", "applies only with", "filtered_difference"],
    ),
    (["sim.rtol=1e-6"], 2, ["sim.rtol = 1e-06", "applies only with sim.integrator = 'scipy'"]),
    (
        ["estimator.initial_gain=[1,1,1,1,1,-1]"],
        2,
        ["estimator.initial_gain", "-1.0", "positive definite"],
    ),
    (["estimator.mode=magic"], 2, ["estimator.mode = 'magic'", "oracle"]),
    (["estimator.estimated=[payload]"], 2, ["estimator.estimated", "payload", "platform_mass"]),
    (
        ["trajectory=point_to_point", "trajectory.end=[0.3,0,0]"],
        2,
        ["trajectory", "t = ", "pose (x=", "unreachable"],
    ),
    (
        ["robot.guide_singularity_threshold=0.95"],
        2,
        ["trajectory", "t = 0 s", "singularity", "guide_singularity_threshold = 0.95"],
    ),
    (["sim.control_rate=1"], 2, ["sim.control_rate = 1.0", "(10, 1e+06] (Hz)"]),
    (["sim.control_rate=0"], 2, ["sim.control_rate = 0.0", "(10, 1e+06]"]),
    (["sim.duration=-1"], 2, ["sim.duration = -1.0", "(0, 10000] (s)"]),
    (["sim.substeps=0"], 2, ["sim.substeps = 0", "[1, 1000]"]),
    (["sim.sensor.seed=-1"], 2, ["sim.sensor.seed = -1", "an integer in [0, "]),
    (["payload.mass=-3"], 2, ["payload.mass = -3.0", "[0, 100] (kg)"]),
    (["sim.initial_offset=[0.1,0,0]"], 2, ["sim.initial_offset = [0.1, 0.0, 0.0]", "+-0.05"]),
    (
        [
            "robot.stroke_limits=[[0.13,0.3],[0.13,0.3],[0.13,0.3]]",
            "sim.initial_offset=[0,-0.03,0]",
        ],
        2,
        ["sim.initial_offset = [0.0, -0.03, 0.0]", "unusable pose", "stroke"],
    ),
    (["payload.mass=1e6"], 2, ["payload.mass = 1000000.0", "[0, 100]"]),
    (["objective=speed"], 2, ["objective = 'speed'", "x_err_max_mm"]),
    (["~controller.K_r"], 2, ["~controller.K_r", "removing a key is not allowed"]),
    # Issue 10, item 1: the key the user set, not a value derived from it.
    (["robot.side=0"], 2, ["robot.side = 0.0 is not allowed", "(0, 10] (m)"]),
    # Item 2: a geometry singular everywhere is a robot error, not a trajectory error.
    (
        ["robot.guide_angles=[0.5,0.5,2.6]"],
        2,
        ["robot.guide_angles", "legs 1 and 2 are identical", "type ii singularity at every pose"],
    ),
    (
        ["robot.platform_joints=[[0,0],[0,0],[0,0]]"],
        2,
        ["robot.platform_joints", "no slider motion can rotate the platform"],
    ),
    # Item 3: the length of every list-valued key.
    (
        ["trajectory=point_to_point", "trajectory.end=[0.5,0.01]"],
        2,
        ["trajectory.end = [0.5, 0.01] is not allowed", "a list of 3 finite numbers"],
    ),
    (["robot.guide_angles=[0,2]"], 2, ["robot.guide_angles = [0.0, 2.0]", "a list of 3"]),
    (
        ["robot.guide_points=[[0,0.1],[0.1,0]]"],
        2,
        ["robot.guide_points", "a list of 3 lists of 2 finite numbers"],
    ),
    (
        ["trajectory=multisine", "trajectory.harmonics=[[1],[2],[3]]"],
        2,
        ["trajectory.harmonics", "a list of 3 lists of 2 finite harmonics"],
    ),
    # Item 4: unknown keys, with and without +, with the nearest valid key.
    (
        ["controller.Kr=5"],
        2,
        [
            "controller.Kr is not a key of controller 'as'",
            "Did you mean controller.K_r?",
            "controller.K_e",
        ],
    ),
    (["+controller.Kr=5"], 2, ["controller.Kr is not a key", "Did you mean controller.K_r?"]),
    (["++controller.Kr=5"], 2, ["controller.Kr is not a key", "Did you mean controller.K_r?"]),
    (["sim.sensor.sed=3"], 2, ["sim.sensor.sed is not a key", "Did you mean sim.sensor.seed?"]),
    (
        ["controller=pd", "controller.Gamma=1"],
        2,
        [
            "controller.Gamma is not a key of controller 'pd'",
            "it is one of 'adaptive_matched', 'as'",
        ],
    ),
    (["+payload.color=red"], 2, ["payload.color is not a key of payload 'none'"]),
    # Issue 22: every group refuses in the same words, the range read where it is declared.
    (
        ["friction=coulomb", "friction.coulomb=[-1,0,0]"],
        2,
        [
            "friction.coulomb = [-1.0, 0.0, 0.0] is not allowed: a list of 3 finite numbers "
            "(one per leg, N), each a number in [0, 10000]"
        ],
    ),
    (
        ["friction=lugre", "friction.sigma_0=[1,1]"],
        2,
        ["friction.sigma_0 = [1.0, 1.0] is not allowed: a list of 3 finite numbers (one per leg"],
    ),
    (
        ["disturbance=periodic", "disturbance.frequency=0"],
        2,
        ["disturbance.frequency = 0.0 is not allowed: a number in (0, 100000] (Hz)"],
    ),
    (
        ["disturbance=step", "disturbance.target=floor"],
        2,
        ["disturbance.target = 'floor' is not allowed; allowed: ['sliders', 'platform']"],
    ),
    (
        ["actuator=lag", "actuator.time_constant=0"],
        2,
        ["actuator.time_constant = 0.0 is not allowed: a number in (0, 10] (s)"],
    ),
    (["actuator.delay_samples=-1"], 2, ["actuator.delay_samples = -1", "[0, 1000]"]),
    (
        ["mismatch=parameters", "mismatch.platform_mass=0"],
        2,
        ["mismatch.platform_mass = 0.0 is not allowed: a number in (0, 100]"],
    ),
    (
        ["mismatch=parameters", "mismatch.spread=0.2"],
        2,
        ["mismatch.spread = 0.2 is not allowed here", "applies only with mismatch.random = true"],
    ),
    (
        ["estimator=none", "estimator.adaptation_rate=5"],
        2,
        ["estimator.adaptation_rate = 5.0", "applies only with estimator.mode other than 'none'"],
    ),
    (
        ["sim.sensor.velocity_filter_rate=500"],
        2,
        ["sim.sensor.velocity_filter_rate = 500.0", "sim.sensor.velocity = 'filtered_difference'"],
    ),
    (
        ["trajectory=circle", "trajectory.radius=0"],
        2,
        ["trajectory.radius = 0.0 is not allowed: a number in (0, 1] (m)"],
    ),
    (["payload.step_time=-1"], 2, ["payload.step_time = -1.0", "[0, 10000] (s)"]),
    # Issue 26: every mismatch and friction key has a physical range ...
    (
        ["mismatch=calibration", "mismatch.link_length_error=0.5"],
        2,
        ["mismatch.link_length_error = 0.5 is not allowed: a number in [-0.02, 0.02] (m)"],
    ),
    (
        ["mismatch=calibration", "mismatch.guide_angle_offsets=[1,0,0]"],
        2,
        ["mismatch.guide_angle_offsets = [1.0, 0.0, 0.0]", "each a number in [-0.1, 0.1]"],
    ),
    (
        ["friction=lugre", "friction.sigma_0=[1e300,1e5,1e5]"],
        2,
        ["friction.sigma_0 = [1e+300, 100000.0, 100000.0]", "each a number in (0, 1e+09]"],
    ),
    # ... one number for a per-leg list is refused in plain words, with the list to write ...
    (
        ["friction=coulomb", "friction.coulomb=10"],
        2,
        [
            "friction.coulomb = 10 is not allowed: a list of 3 finite numbers (one per leg, N), "
            "not one value; the same on each: friction.coulomb=[10,10,10]"
        ],
    ),
    # ... and a sweep's report never leaves report.out_root (refused before its first job).
    (
        ["--multirun", "controller=as,pd", "report.name=../../x"],
        2,
        ["report.name = '../../x' is not allowed: one folder name", "inside report.out_root"],
    ),
]


@pytest.fixture(scope="module")
def refused(tmp_path_factory):
    """Every case of :data:`CASES` through ``prr-run``'s ``main()``, all in one child process
    (:mod:`tests.cli.one_process`), each in a folder of its own: ``[(folder, result)]``."""
    folders = [tmp_path_factory.mktemp("case") for _ in CASES]
    results = run_many(
        [(folder, overrides) for folder, (overrides, _, _) in zip(folders, CASES, strict=True)]
    )
    return list(zip(folders, results, strict=True))


# One worker runs every case, so that the child process starts once.
@pytest.mark.xdist_group("bad_input")
@pytest.mark.parametrize(
    ("index", "code", "fragments"),
    [(index, code, fragments) for index, (_, code, fragments) in enumerate(CASES)],
    ids=[" ".join(c[0]) for c in CASES],
)
def test_bad_input_is_a_clear_error(refused, index, code, fragments):
    folder, process = refused[index]
    assert process.returncode == code, (process.stdout, process.stderr)
    message = process.stderr
    for fragment in fragments:
        assert fragment in message, (fragment, message)
    assert "Traceback" not in message
    assert "To append to your config" not in message  # Hydra's advice to bypass the schema
    assert "ListConfig" not in message  # OmegaConf's words, not the user's
    outputs = folder / "outputs"
    assert not list(outputs.rglob("metrics.json")) and not list(outputs.rglob("*.parquet"))
    assert not list(outputs.rglob("*.png"))
    assert not any(path.is_dir() and path.name.startswith("20") for path in outputs.rglob("*"))


@pytest.mark.xdist_group("bad_input")
@pytest.mark.parametrize("index", [0, 2, len(CASES) - 1])
def test_the_console_script_refuses_as_main_does(refused, cli, index):
    """The cases above call ``main()`` in one process; the console script, in a process of
    its own, gives the same exit status and the same message."""
    process = cli(*CASES[index][0])
    assert process.returncode == refused[index][1].returncode
    assert process.stderr == refused[index][1].stderr


SCHEMALESS = {
    "trajectory": ("TrajectoryConfig", "a trajectory"),
    "controller": ("ControllerConfig", "a controller"),
    "friction": ("FrictionConfig", "a friction law"),
    "disturbance": ("DisturbanceConfig", "a disturbance"),
    "mismatch": ("MismatchConfig", "a model error"),
}


@pytest.mark.parametrize("group", sorted(SCHEMALESS))
def test_an_option_that_names_no_schema_is_refused(cli, group):
    """A user's option whose YAML names no schema is its group's base: no option."""
    (cli.cwd / "my_conf" / group).mkdir(parents=True)
    (cli.cwd / "my_conf" / group / "bare.yaml").write_text("name: bare\n")
    process = cli("--config-dir", "my_conf", f"{group}=bare")
    assert process.returncode == 2, process.stderr
    schema, noun = SCHEMALESS[group]
    assert f"{group} 'bare' has the schema {schema}, which is not {noun}; allowed: [" in (
        process.stderr
    )
    assert "Traceback" not in process.stderr and "Error executing job" not in process.stderr
    assert not list((cli.cwd / "outputs").rglob("metrics.json"))


def test_integers_in_float_lists_are_accepted(cli):
    """Issue 10, item 5: a user who types 1 for 1.0 gets the run (nested lists included)."""
    process = cli(
        "robot.guide_directions=[[1,0],[-0.5,0.866],[-0.5,-0.866]]",
        "robot.stroke_limits=[[-1,1],[-1,1],[-1,1]]",
        "sim.initial_offset=[0,0,0]",
        "output.figures=false",
    )
    assert process.returncode == 0, process.stderr
    config = next((cli.cwd / "outputs").rglob("config.yaml")).read_text()
    assert "- 1\n" not in config or "stroke_limits" in config
    metrics = json.loads(next((cli.cwd / "outputs").rglob("metrics.json")).read_text())
    assert metrics["status"] == "completed"


def test_added_keys_are_refused_inside_sweeps_too(cli):
    """``+`` is no way around the schema: where the command line cannot be checked before
    composing (an experiment preset picks the options), every job refuses the key."""
    process = cli(
        "--multirun",
        "experiment=paper_rates",
        "+controller.Kr=5",
        "hydra.sweep.dir=sweep",
        "report.enabled=false",
    )
    assert process.returncode == 0, process.stderr
    jobs = [json.loads(path.read_text()) for path in (cli.cwd / "sweep").glob("*/metrics.json")]
    assert len(jobs) == 5
    for job in jobs:
        assert job["status"] == "invalid_config"
        assert "controller.Kr is not a key of controller 'as'" in job["reason"]
        assert "Did you mean controller.K_r?" in job["reason"]
