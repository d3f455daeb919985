"""The report code raises no pandas FutureWarning, on the frames that used to trigger one."""

import json
import warnings

import numpy as np
import pandas as pd

from prr_experiments.reports.analysis import oracle_run_count
from prr_experiments.reports.load import collect
from prr_experiments.reports.sweep import write_sweep_report


def test_oracle_count_on_object_columns_with_missing_values():
    # An unfinished run has no metrics.json: NaN among the booleans makes the column object
    # dtype, where fillna(False) warned "Downcasting object dtype arrays on .fillna".
    frame = pd.DataFrame(
        {
            "oracle": pd.Series([True, False, np.nan, False], dtype=object),
            "estimator": pd.Series(["oracle", "composite", np.nan, "oracle"], dtype=object),
        }
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error", FutureWarning)
        # Row 0 (both fields) and row 3 (the estimator field alone) used the oracle.
        assert oracle_run_count(frame) == 2
        assert oracle_run_count(frame.drop(columns="estimator")) == 1
        assert oracle_run_count(frame.drop(columns=["oracle", "estimator"])) == 0


def test_report_of_a_sweep_with_an_unfinished_and_an_oracle_run(sweep_copy, tmp_path):
    (sweep_copy / "1" / "metrics.json").unlink()  # unfinished: NaN in every metrics column
    metrics_file = sweep_copy / "0" / "metrics.json"
    metrics = json.loads(metrics_file.read_text())
    metrics.update(estimator="oracle", oracle=True)
    metrics_file.write_text(json.dumps(metrics))
    runs = collect(sweep_copy).runs
    assert runs["oracle"].dtype == object and runs["oracle"].isna().sum() == 1
    with warnings.catch_warnings():
        warnings.simplefilter("error", FutureWarning)
        written = write_sweep_report(sweep_copy, "r", tmp_path / "reports")
    markdown = (written.report_dir / "report.md").read_text()
    assert "Runs with the oracle estimator (`estimator` = oracle in `summary.csv`)" in markdown
    assert "| 1 | unfinished | no metrics.json: " in markdown
