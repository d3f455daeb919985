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
# # Explore a study: the robustness study's paired ratios, one robot, and its rerun
#
# The committed robustness study (`reports/robustness/`, README "The robustness study") runs
# every controller arm on every held-out condition, each replicate a robot of its own, the same
# robot for every arm. Two of its files are tables:
#
# - `ratios.parquet`: per condition, comparison (`arm / arm`) and metric, the median paired
#   ratio with its 95 % bootstrap interval, `P(better)` and whether it differs from 1;
# - `replicates.parquet`: one row per (condition, arm, replicate): its `job`,
#   `cfg.study.condition`, `cfg.study.arm`, `cfg.study.split`, `replicate`, `status` and
#   `reason`, the seeds, the robot's draw (`robot_*` columns, `robot_seed` first) and the
#   study's metrics.

# %%
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from prr_experiments.experiment import load_config, run_experiment
from prr_experiments.reports.pairing import paired_ratio

# %matplotlib inline

STUDY = Path("../reports/robustness")
ratios = pd.read_parquet(STUDY / "ratios.parquet")
replicates = pd.read_parquet(STUDY / "replicates.parquet")
METRIC = "position_err_rms_mm"
overview = ratios[ratios["metric"] == METRIC].pivot(
    index="cfg.study.condition", columns="comparison", values="median_ratio"
)
overview.round(3)

# %% [markdown]
# ## One condition's paired ratios
#
# A 16 N step on leg 2 during a circle (`circle_step_leg2`), A-S against PD, each tuned by the
# same 150-trial `prr-tune` on the training conditions (`as_tuned`, `pd_tuned`): on each robot,
# the ratio of A-S's position error to PD's on the same robot (below 1: A-S did better there).

# %%
CONDITION, ARM, BASELINE = "circle_step_leg2", "as_tuned", "pd_tuned"
condition = replicates[replicates["cfg.study.condition"] == CONDITION]


def arm_rows(arm: str) -> pd.DataFrame:
    """The condition's replicates under ``arm``, indexed by replicate."""
    return condition[condition["cfg.study.arm"] == arm].set_index("replicate").sort_index()


ours, baseline = arm_rows(ARM), arm_rows(BASELINE)
# The pairing: replicate r is the same robot under both arms.
assert ours.index.equals(baseline.index)
assert (ours["robot_seed"] == baseline["robot_seed"]).all()
completed = (ours["status"] == "completed") & (baseline["status"] == "completed")
paired = pd.Series(
    paired_ratio(
        ours.loc[completed, METRIC].to_numpy(), baseline.loc[completed, METRIC].to_numpy()
    ),
    index=ours.index[completed],
    name=f"{ARM} / {BASELINE}",
)
row = ratios[
    (ratios["cfg.study.condition"] == CONDITION)
    & (ratios["comparison"] == f"{ARM} / {BASELINE}")
    & (ratios["metric"] == METRIC)
].iloc[0]
# The report's median is the median of these ratios, over the same robots.
assert row["n"] == len(paired) and paired.median() == row["median_ratio"]
print(
    f"{len(paired)} robots: median paired ratio {paired.median():.4f}; the report's "
    f"{row['median_ratio']:.4f} [{row['ci_low']:.4f}, {row['ci_high']:.4f}] over {row['n']}"
)
paired.describe()

# %%
figure, axis = plt.subplots(figsize=(7, 4))
axis.plot(paired.index, paired.to_numpy(), "o", label="one robot")
axis.axhline(row["median_ratio"], color="C1", label="the report's median")
axis.axhspan(row["ci_low"], row["ci_high"], color="C1", alpha=0.2, label="its 95 % interval")
axis.axhline(1.0, color="k", lw=0.8, ls=":")
axis.set_xlabel("replicate (robot)")
axis.set_ylabel(f"{METRIC}, {ARM} / {BASELINE}")
axis.set_title(f"{CONDITION}: paired ratio on each robot")
axis.legend()
axis.grid(alpha=0.3)
# %% [markdown]
# ## One robot, rerun alone
#
# The robot on which A-S did worst against PD. Its draw is in the `robot_*` columns;
# the study ran it as replicate `r` of the job `experiment=robustness condition=<c> arm=<a>`.
# The same overrides with `sim.first_replicate=r sim.replicates=1` run that robot alone: the
# same plant, the same sensor and disturbance seeds, so the same metrics, exactly.

# %%
robot = int(paired.idxmax())
draw = ours.loc[robot, [c for c in ours.columns if c.startswith("robot_")]]
print(f"replicate {robot}: paired ratio {paired[robot]:.4f}")
draw

# %%
reruns = {}
for arm, recorded in ((ARM, ours.loc[robot]), (BASELINE, baseline.loc[robot])):
    overrides = [
        "experiment=robustness",
        f"condition={CONDITION}",
        f"arm={arm}",
        f"sim.first_replicate={robot}",
        "sim.replicates=1",
    ]
    outcome = run_experiment(load_config(overrides))
    reruns[arm] = outcome.result
    # The row's labels in the study (its job, condition, arm, split) are not values of the run.
    labels = [key for key in recorded.index if key.startswith("cfg.") or key == "job"]
    recorded = recorded.drop(labels=labels).dropna()
    missing = set(recorded.index) - set(outcome.metrics) - {"replicate"}
    assert not missing, f"the rerun has no {sorted(missing)}"
    assert outcome.built.setup.replicates[0].index == robot
    different = {
        key: (value, outcome.metrics[key])
        for key, value in recorded.items()
        if key in outcome.metrics and outcome.metrics[key] != value
    }
    assert not different, f"{arm}: the rerun differs from the study in {different}"
    print(f"{arm}: {len(recorded) - 1} recorded values reproduced exactly")

# %% [markdown]
# The rerun has what the study did not keep for 50 robots: the time series. The position error
# of that robot under both arms; the step on leg 2 starts at the condition's start time plus
# the robot's own draw of the disturbance's timing (`robot_disturbance_shift`, s).

# %%
start_s = load_config(["experiment=robustness", f"condition={CONDITION}"]).disturbance.start_time
figure, axis = plt.subplots(figsize=(7, 4))
axis.axvline(start_s + draw["robot_disturbance_shift"], color="k", lw=0.8, ls="--", label="step")
for arm, result in reruns.items():
    error_mm = np.hypot(result.pose_error[:, 0], result.pose_error[:, 1]) * 1e3
    axis.plot(result.time, error_mm, label=arm)
axis.set_xlabel("time (s)")
axis.set_ylabel("position error |(x, y) - desired| (mm)")
axis.set_title(f"{CONDITION}, replicate {robot} (robot seed {int(draw['robot_seed'])})")
axis.legend()
axis.grid(alpha=0.3)
