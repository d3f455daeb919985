import json
import math
import re

import optuna
import pytest

from prr_experiments.cli.tune import best_feasible, main, record, split_trials, tune
from prr_experiments.reports.findings import tuned_section
from prr_experiments.reports.load import read_tuned


def test_tuning_respects_the_torque_limit_resumes_and_records(tmp_path):
    storage = f"sqlite:///{tmp_path}/tune.db"
    study = tune("pd", trials=4, storage=storage, study_name="pd-test", torque_limit=25.0)
    assert len(study.trials) == 4
    # The first trial is the documented default gains.
    assert study.trials[0].params == {"K_p": 2.0e5, "K_d": 2.0e3}
    best = best_feasible(study)
    assert best is not None and best.user_attrs["torque_max_Nm"] <= 25.0
    assert best.value <= study.trials[0].value  # never worse than the defaults
    for trial in study.trials:
        feasible = trial.user_attrs["torque_excess_Nm"] <= 0
        assert feasible == (trial.user_attrs.get("torque_max_Nm", math.inf) <= 25.0)
    # Same storage and name: the study resumes.
    resumed = tune("pd", trials=2, storage=storage, study_name="pd-test", torque_limit=25.0)
    assert len(resumed.trials) == 6
    # ... with new points, not the first session's again (its sampler stream is another).
    first = [t.params for t in resumed.trials[:4]]
    assert all(t.params not in first for t in resumed.trials[4:])
    assert len(optuna.load_study(study_name="pd-test", storage=storage).trials) == 6
    path = record(tmp_path, resumed, best_feasible(resumed))
    entry = json.loads(path.read_text())["pd"]
    assert entry["trials"] == 6 and entry["torque_limit_Nm"] == 25.0
    table = tuned_section(read_tuned(path)).blocks[-1]
    assert table["controller"].tolist() == ["pd"]


def test_help_shows_the_whole_description(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--help"])
    assert stop.value.code == 0
    text = capsys.readouterr().out
    assert "for the smallest pose error under a\ntorque limit; the fair" in text
    assert "shown by prr-report." in text and "``" not in text and ":func:" not in text


def test_command_shows_a_progress_bar_with_the_time_left(tmp_path, capsys):
    main(["--controller", "pd", "--trials", "2", "--storage", f"sqlite:///{tmp_path}/t.db"])
    bar = capsys.readouterr().err
    # tqdm's bar through Optuna: trials done of the total, [elapsed<left].
    assert "2/2" in bar and re.search(r"\[\d+:\d\d<\d+:\d\d", bar), bar


def test_trials_are_split_among_workers_exactly():
    assert split_trials(5, 2) == [3, 2]
    assert split_trials(6, 3) == [2, 2, 2]
    assert split_trials(2, 4) == [1, 1]  # never a worker with nothing to do
    assert sum(split_trials(150, 16)) == 150
