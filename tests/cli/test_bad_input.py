"""SPEC 11: each kind of bad input exits non-zero with a message naming key, value and what
is allowed, and leaves no output that looks like success."""

import pytest

CASES = [
    # (overrides, exit code, fragments the message must contain)
    (["controller=foo"], 1, ["Could not find 'controller/foo'", "Available options", "pd"]),
    (["trajectory=spiral"], 1, ["Could not find 'trajectory/spiral'", "paper_eq25_literal"]),
    (["robot.platform_mass=-1"], 2, ["robot.platform_mass = -1.0", "> 0"]),
    (["robot.link_mass=0"], 2, ["robot.link_mass = 0.0", "> 0"]),
    (["robot.link_length=-0.2"], 2, ["robot.link_length = -0.2", "> 0"]),
    (["robot.screw_lead=0"], 2, ["robot.screw_lead = 0.0", "> 0"]),
    (["robot.platform_mass=heavy"], 1, ["robot.platform_mass", "heavy", "Float"]),
    (["controller.K_r=-2"], 2, ["controller.K_r = -2.0", "> 0"]),
    (["controller.Lambda=0"], 2, ["controller.Lambda = 0.0", "> 0"]),
    (["controller=pd", "controller.K_d=0"], 2, ["controller.K_d = 0.0", "> 0"]),
    (["controller.Gamma=-1"], 2, ["controller.Gamma = -1.0", "> 0"]),
    (["controller.variant=exact"], 2, ["controller.variant = 'exact'", "lyapunov"]),
    (["controller.accel_estimate=kalman"], 2, ["controller.accel_estimate = 'kalman'", "desired"]),
    (
        ["estimator.initial_gain=[1,1,1,1,1,-1]"],
        2,
        ["estimator.initial_gain", "-1.0", "positive definite"],
    ),
    (["estimator.prediction=magic"], 2, ["estimator.prediction = 'magic'", "oracle"]),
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
    (["sim.control_rate=1"], 2, ["sim.control_rate = 1.0", "allowed range (10, 1e+06]"]),
    (["sim.control_rate=0"], 2, ["sim.control_rate = 0.0", "allowed range"]),
    (["sim.duration=-1"], 2, ["sim.duration = -1.0", "allowed range"]),
    (["sim.substeps=0"], 2, ["sim.substeps = 0", "[1, 1000]"]),
    (["payload.mass=-3"], 2, ["payload.mass = -3.0", "allowed range [0, 100]"]),
    (["sim.initial_offset=[0.1,0,0]"], 2, ["sim.initial_offset = [0.1, 0.0, 0.0]", "+-0.05"]),
    (
        [
            "robot.stroke_limits=[[0.13,0.3],[0.13,0.3],[0.13,0.3]]",
            "sim.initial_offset=[0,-0.03,0]",
        ],
        2,
        ["sim.initial_offset = [0.0, -0.03, 0.0]", "unusable pose", "stroke"],
    ),
    (["payload.mass=1e6"], 2, ["payload.mass = 1000000.0", "allowed range [0, 100]"]),
    (["objective=speed"], 2, ["objective = 'speed'", "x_err_max_mm"]),
]


@pytest.mark.parametrize(
    ("overrides", "code", "fragments"), CASES, ids=[" ".join(c[0]) for c in CASES]
)
def test_bad_input_is_a_clear_error(cli, overrides, code, fragments):
    process = cli(*overrides)
    assert process.returncode == code, (process.stdout, process.stderr)
    message = process.stderr
    for fragment in fragments:
        assert fragment in message, (fragment, message)
    assert "Traceback" not in message
    outputs = cli.cwd / "outputs"
    assert not list(outputs.rglob("metrics.json")) and not list(outputs.rglob("*.parquet"))
    assert not list(outputs.rglob("*.png"))
    assert not any(path.is_dir() and path.name.startswith("20") for path in outputs.rglob("*"))
