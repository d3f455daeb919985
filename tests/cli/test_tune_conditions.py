import pytest

from prr_experiments.cli.tune import main


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (
            ["--experiment", "paper_rates", "--condition", "payload=none"],
            "give --experiment or --condition, not both",
        ),
        (
            ["--experiment", "gain_sweep"],
            "prr-tune: error: experiment 'gain_sweep': controller.Gamma=0 is not allowed in a "
            "training condition",
        ),
        (
            ["--condition", "payload=none", "--condition", "sim.replicate=3"],
            "prr-tune: error: condition #1 (sim.replicate=3) is not allowed: sim.replicate is "
            "not a key",
        ),
        (
            ["--condition", "payload=none", "--objective", "speed"],
            "prr-tune: error: objective = 'speed' is not allowed; allowed: ['x_err_max_mm'",
        ),
    ],
)
def test_bad_multi_condition_input_exits_2_before_simulating(tmp_path, capsys, arguments, message):
    storage = f"sqlite:///{tmp_path}/tune.db"
    with pytest.raises(SystemExit) as stopped:
        main(["--controller", "pd", "--storage", storage, *arguments])
    assert stopped.value.code == 2
    assert message in capsys.readouterr().err
