"""The sweep report's figures against a swept variable."""

import warnings

import matplotlib.pyplot as plt
import pandas as pd
import pytest
from matplotlib.image import imread

from prr_experiments.reports.columns import CONTROLLER_COLUMN, HEADLINE
from prr_experiments.reports.figures import plot_against

MASS = "cfg.payload.mass"


def _runs(statuses):
    return pd.DataFrame(
        {
            CONTROLLER_COLUMN: ["as", "adaptive"] * (len(statuses) // 2),
            MASS: [0.0, 0.0, 1.0, 1.0][: len(statuses)],
            "status": statuses,
            HEADLINE: [0.1, 0.2, 0.3, 0.4][: len(statuses)],
        }
    )


@pytest.mark.parametrize(
    "statuses", [["diverged"] * 4, ["completed", "diverged", "completed", "diverged"]]
)
def test_a_sweep_where_runs_failed_is_plotted_without_a_warning(tmp_path, statuses):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # matplotlib's "No artists with labels" among them
        figure = plot_against(_runs(statuses), pd.DataFrame(), MASS, tmp_path)
    plt.close("all")
    assert imread(tmp_path / figure.path).shape[0] > 100  # the figure is written all the same
