"""The numbers of a sweep report."""

import pandas as pd

from prr_experiments.reports.analysis import quartiles


def test_quartiles_per_group_are_the_25th_50th_and_75th_percentiles():
    values = pd.Series([1.0, 2.0, 3.0, 4.0, 5.0, 10.0, 10.0, 10.0])
    groups = pd.Series(["a"] * 5 + ["b"] * 3)
    spread = quartiles(values, groups)
    assert spread.index.tolist() == ["a", "b"]
    assert spread.loc["a"].tolist() == [2.0, 3.0, 4.0]  # linear interpolation, numpy's default
    assert spread.loc["b"].tolist() == [10.0, 10.0, 10.0]
