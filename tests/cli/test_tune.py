import json
import math
import re

import optuna
import pytest

from prr_experiments.cli.tune import main, split_trials
from prr_experiments.reports.findings import tuned_section
from prr_experiments.reports.load import read_tuned
from prr_experiments.tuning.objective import torque_excess, trial_outcome
from prr_experiments.tuning.record import write_tuned
from prr_experiments.tuning.study import TuningSpec, best_feasible, tune, tuned_result


def test_tuning_respects_the_torque_limit_resumes_and_records(tmp_path):
    storage = f"sqlite:///{tmp_path}/tune.db"
    spec = TuningSpec("pd", [[]], torque_limit=25.0)
    study = tune(spec, trials=4, storage=storage, name="pd-test")
    assert len(study.trials) == 4
    # The first trial is the documented default gains.
    assert study.trials[0].params == {"K_p": 2.0e5, "K_d": 2.0e3}
    best = best_feasible(study)
    assert best is not None and trial_outcome(best)["torque_max_Nm"] <= 25.0
    assert best.value <= study.trials[0].value  # never worse than the defaults
    for trial in study.trials:
        feasible = torque_excess(trial) <= 0
        assert feasible == (trial_outcome(trial).get("torque_max_Nm", math.inf) <= 25.0)
    # Same storage and name: the study resumes.
    resumed = tune(spec, trials=2, storage=storage, name="pd-test")
    assert len(resumed.trials) == 6
    # ... with new points, not the first session's again (its sampler stream is another).
    first = [t.params for t in resumed.trials[:4]]
    assert all(t.params not in first for t in resumed.trials[4:])
    assert len(optuna.load_study(study_name="pd-test", storage=storage).trials) == 6
    path = write_tuned(tmp_path / "tuned.json", "pd", tuned_result(resumed, best_feasible(resumed)))
    entry = json.loads(path.read_text())["pd"]
    assert entry["trials"] == 6 and entry["torque_limit_Nm"] == 25.0
    assert entry["overrides"] == [] and entry["objective"] == "position_err_rms_mm"
    table = tuned_section(read_tuned(path)).blocks[-1]
    assert table["controller"].tolist() == ["pd"]


def test_help_shows_the_whole_description(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--help"])
    assert stop.value.code == 0
    text = capsys.readouterr().out
    assert "for the smallest pose error under a\ntorque limit; the fair" in text
    assert "shown by prr-report." in text and "``" not in text and ":func:" not in text


def test_command_shows_a_progress_bar_and_how_to_rerun_the_best(tmp_path, capsys):
    storage = f"sqlite:///{tmp_path}/t.db"
    main(["--controller", "pd", "--trials", "2", "--storage", storage, "payload=one_kg"])
    captured = capsys.readouterr()
    # tqdm's bar through Optuna: trials done of the total, [elapsed<left].
    assert "2/2" in captured.err and re.search(r"\[\d+:\d\d<\d+:\d\d", captured.err), captured.err
    name = "pd-position_err_rms_mm-infNm-payload=one_kg"
    assert f"prr-tune: study {name!r}, 2 trials\n" in captured.out
    best = best_feasible(optuna.load_study(study_name=name, storage=storage))
    gains = " ".join(f"controller.{k}={v!r}" for k, v in best.params.items())
    assert f"rerun it: prr-run controller=pd payload=one_kg {gains}\n" in captured.out


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["sim.replicate=3"], "condition #0 (sim.replicate=3) is not allowed: sim.replicate is"),
        (["--objective", "speed"], "objective = 'speed' is not allowed; allowed: ['x_err_max_mm'"),
        (["--trials", "0"], "argument --trials: 0 is not allowed: an integer in [1, 1000000]"),
        (["--slurm-workers", "2", "--experiment", "paper_rates"], "--slurm-workers is not allowed"),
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
def test_bad_input_exits_2_before_simulating(tmp_path, capsys, arguments, message):
    storage = f"sqlite:///{tmp_path}/tune.db"
    with pytest.raises(SystemExit) as stopped:
        main(["--controller", "pd", "--storage", storage, *arguments])
    assert stopped.value.code == 2
    assert message in capsys.readouterr().err


def test_a_broken_tuned_json_is_refused_before_the_trials_and_kept(tmp_path, capsys):
    (tmp_path / "tuned.json").write_text('{"as": ')
    with pytest.raises(SystemExit) as stopped:
        main(
            ["--controller", "pd", "--storage", f"sqlite:///{tmp_path}/t.db"]
            + ["--report", str(tmp_path)]
        )
    assert stopped.value.code == 2
    assert f"{tmp_path / 'tuned.json'} cannot be read as JSON" in capsys.readouterr().err
    assert (tmp_path / "tuned.json").read_text() == '{"as": '
    assert not (tmp_path / "t.db").exists() or not optuna.get_all_study_summaries(
        f"sqlite:///{tmp_path}/t.db"
    )


def test_trials_are_split_among_workers_exactly():
    assert split_trials(5, 2) == [3, 2]
    assert split_trials(6, 3) == [2, 2, 2]
    assert split_trials(2, 4) == [1, 1]  # never a worker with nothing to do
    assert sum(split_trials(150, 16)) == 150
