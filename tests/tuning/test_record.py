"""The ``tuned.json`` record: it round-trips, reads every committed file, and refuses what it
cannot read with the controller, the field and what is allowed."""

import json
import math
from pathlib import Path

import pytest

from prr_experiments.tuning.record import TunedFileError, TunedResult, read_tuned, write_tuned

REPORTS = Path(__file__).resolve().parents[2] / "reports"

ONE_CONDITION = TunedResult(
    study="pd-position_err_rms_mm-infNm-payload=one_kg",
    trials=4,
    objective="position_err_rms_mm",
    value=0.0125,
    torque_limit_Nm=math.inf,
    overrides=["payload=one_kg"],
    gains={"K_p": 2.0e5, "K_d": 2.0e3},
    metrics={
        "x_err_max_mm": -0.01,
        "y_err_max_mm": 0.02,
        "phi_err_max_deg": -0.003,
        "torque_max_Nm": 12.5,
    },
    conditions=[["payload=one_kg"]],
    sampler_seed=0,
    edges={},
)
SEVERAL = TunedResult(
    study="as-position_err_rms_mm-5Nm-conditions-0123456789",
    trials=3,
    objective="mean normalized position_err_rms_mm",
    value=0.5,
    torque_limit_Nm=5.0,
    overrides=["2 conditions: payload=none | payload=one_kg"],
    gains={"K_r": 18.0, "K_e": 50.4, "Gamma": 1e-5, "Lambda": 0.04, "K_C": 1.0},
    metrics=dict(ONE_CONDITION.metrics),
    conditions=[["payload=none"], ["payload=one_kg"]],
    reference=["controller=pd"],
    normalization="mean over conditions of ...",
    normalized_errors=[0.25, 0.75],
    sampler_seed=7,
    edges={"Gamma": "low"},
)


def test_records_round_trip_through_the_file_and_keep_other_controllers(tmp_path):
    path = tmp_path / "tuned.json"
    write_tuned(path, "pd", ONE_CONDITION)
    write_tuned(path, "as", SEVERAL)
    assert read_tuned(path) == {"pd": ONE_CONDITION, "as": SEVERAL}
    # An unlimited torque is written as "inf" (JSON has no infinity) and read back as inf.
    assert json.loads(path.read_text())["pd"]["torque_limit_Nm"] == "inf"
    # Fields without a value are left out of the file, as a single condition had none.
    assert "reference" not in json.loads(path.read_text())["pd"]
    replaced = TunedResult(**{**vars(SEVERAL), "trials": 9})
    write_tuned(path, "as", replaced)
    assert read_tuned(path) == {"pd": ONE_CONDITION, "as": replaced}


def test_every_committed_record_reads():
    files = sorted(REPORTS.glob("*/tuned*.json"))
    assert len(files) >= 4  # sync-benefit's and the robustness study's three
    for path in files:
        records = read_tuned(path)
        assert records, path
        for controller, record in records.items():
            assert record.gains and record.trials >= 1, (path, controller)
            assert json.loads(path.read_text())[controller] == record.to_json()


def test_no_file_is_no_record(tmp_path):
    assert read_tuned(tmp_path / "tuned.json") is None


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('{"as": ', "cannot be read as JSON: "),
        ("[1, 2]", "is not a JSON object (it holds a list)"),
        ('{"as": 3}', "controller 'as' is not a JSON object (it holds a number)"),
        (
            json.dumps({"pd": {**ONE_CONDITION.to_json(), "speed": 1}}),
            "controller 'pd': ['speed'] are not fields; allowed: ['study', 'trials'",
        ),
        (
            json.dumps({"pd": {k: v for k, v in ONE_CONDITION.to_json().items() if k != "value"}}),
            "controller 'pd' lacks ['value']; a prr-tune record has ['study', 'trials',",
        ),
        (
            json.dumps({"pd": {**ONE_CONDITION.to_json(), "trials": "four"}}),
            "controller 'pd': trials = 'four' is not allowed (a string); allowed: number",
        ),
        (
            json.dumps({"pd": {**ONE_CONDITION.to_json(), "gains": {"K_p": "big"}}}),
            "controller 'pd': gains.K_p = 'big' is not allowed (a string); allowed: number",
        ),
    ],
)
def test_what_is_not_a_record_is_refused_and_the_file_kept(tmp_path, text, message):
    path = tmp_path / "tuned.json"
    path.write_text(text)
    with pytest.raises(TunedFileError) as refused:
        read_tuned(path)
    assert str(refused.value).startswith(str(path)) and message in str(refused.value)
    with pytest.raises(TunedFileError):
        write_tuned(path, "pd", ONE_CONDITION)
    assert path.read_text() == text
