# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Reproduce the paper: Table 2, Figures 2-4 and the parameter estimates
#
# The paper ("Adaptive Synchronization Control of a Planar Parallel Manipulator") simulates its
# adaptive synchronization (A-S) controller on a 20 ms move of the P-R-R manipulator with the
# gains `K_r = 18, K_e = 50.4, Gamma = 1.03, Lambda = 0.04` and the parameters of its Table 1.
# That is `prr-run`'s default experiment. Here it runs through the Python API:
# `load_config` composes the config exactly as `prr-run` does (Hydra's compose API, the same
# overrides), and `run_experiment` builds, simulates and measures it.

# %%
import json
from pathlib import Path

import numpy as np
import pandas as pd

from prr_experiments.experiment import load_config, run_experiment
from prr_experiments.plotting import (
    parameter_figure,
    pose_error_figure,
    pose_figure,
    torque_figure,
)
from prr_experiments.published import TABLE_2, TABLE_2_SOURCE
from prr_experiments.robot import PARAMETER_NAMES

# prr_experiments.plotting selects matplotlib's Agg backend (figures to files); show them here.
# %matplotlib inline

# %% [markdown]
# ## Table 2 beside ours
#
# A-S, plain adaptive control (A-S with `Gamma = 0`) and our PD baseline, each on the paper's
# move at our default control rate of 10 kHz (the paper does not give its rate). Table 2 holds
# the signed maximum of each pose error (the sample of largest magnitude) and the largest motor
# torque.

# %%
outcomes = {
    controller: run_experiment(load_config([f"controller={controller}"]))
    for controller in ("as", "adaptive", "pd")
}
for controller, outcome in outcomes.items():
    assert outcome.result.status == "completed", (controller, outcome.result.reason)

table = pd.DataFrame(
    {
        TABLE_2_SOURCE: TABLE_2,
        **{
            f"ours, {name}": {key: o.metrics[key] for key in TABLE_2}
            for name, o in outcomes.items()
        },
    }
).T
table

# %% [markdown]
# Our A-S errors have the paper's signs and order of magnitude; the torque is larger (the
# committed report, `reports/paper/report.md`, says why). These are the numbers of that report:
# `prr-paper-report` runs the same cases, and its `numbers.json` agrees with this session's runs
# to the tolerance its own regeneration test uses.

# %%
committed = json.loads(Path("../reports/paper/numbers.json").read_text())["default"]
for controller, outcome in outcomes.items():
    for key, value in committed[controller].items():
        np.testing.assert_allclose(outcome.metrics[key], value, rtol=1e-6, atol=1e-9, err_msg=key)
ratio = {key: outcomes["as"].metrics[key] / TABLE_2[key] for key in TABLE_2}
pd.Series(ratio, name="ours / paper (A-S)")

# %% [markdown]
# ## Figures 2-4
#
# The platform's pose against the reference (Figure 2), the pose error (Figure 3) and the three
# motor torques (Figure 4), drawn by `prr_experiments.plotting` from the A-S run's
# `SimulationResult`: the same functions `prr-run` writes its figures with.

# %%
result = outcomes["as"].result
figure = pose_figure(result)

# %%
figure = pose_error_figure(result)

# %%
figure = torque_figure(result)

# %% [markdown]
# ## The parameter estimates
#
# With no payload the controller starts from the true parameters (as the paper's does), so the
# composite estimator has little to learn: the estimates stay within a fraction of a percent.
# With a 1 kg payload on the platform (`payload=one_kg`) the platform's mass is 1 kg more than
# the controller's model, and the estimate moves toward it during the move.

# %%
loaded = run_experiment(load_config(["payload=one_kg"])).result
estimates = pd.DataFrame(
    {
        "model (start)": loaded.theta_hat[0],
        "estimate (end)": loaded.theta_hat[-1],
        "true": loaded.theta_true,
    },
    index=PARAMETER_NAMES[: loaded.theta_hat.shape[1]],
)
drift = np.max(np.abs(result.theta_hat / result.theta_true_series - 1.0))
print(f"largest relative drift of an estimate without payload: {drift:.2e}")
start_error, end_error = (
    abs(estimates.loc["platform_mass", k] - loaded.theta_true[0])
    for k in ("model (start)", "estimate (end)")
)
assert end_error < start_error, "the platform mass estimate should move toward the payload's"
estimates

# %%
figure = parameter_figure(loaded)
