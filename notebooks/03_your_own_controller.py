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
# # Your own controller, beside A-S
#
# `docs/architecture.md` ("A new control law is one room") gives the recipe for a new control
# law called `mine`:
#
# 1. **the law module** `prr_experiments/control/laws/mine.py`: its record of gains (a
#    `NamedTuple` with `new_memory()`), its memory record, its compiled feedback
#    `feedback(params, state, reference, motion, signals) -> force` registered with
#    `@register_law(MineLaw)` over `@jit(inline=True)`, and its factory `mine_controller(...)`;
# 2. **the law registry**: one import line in `prr_experiments/control/laws/__init__.py`;
# 3. **the config**: one schema in `prr_experiments/config/groups/controller.py`, one line in its
#    registry, and `conf/controller/mine.yaml`;
# 4. **the docs**: a section in `docs/controllers.md`;
# 5. **the tests**: `tests/control/laws/test_mine.py`.
#
# **Which of the two this notebook does, and why.** A law written in a notebook cell would be
# registered (the registry is a dict) but could not be run the way the package runs laws:
#
# - the feedback is inlined into the compiled step, and numba compiles the step and the loop
#   above it afresh for each law record type (about a minute of CPU time a law), with nothing
#   kept for the next kernel: the package's compiled code is cached on disk, keyed by a hash of
#   the numeric core's source files (`prr_experiments/_jit.py`: "a jitted function may only
#   call code from these" packages), which a notebook's cell is not part of;
# - a run is composed from the config, and a controller option is a schema and a YAML file
#   inside the package (step 3), so `load_config(["controller=mine"])` cannot name a law
#   defined here.
#
# So a new law is the five steps above, in the package. What the architecture does allow from
# outside is a **config-level variant**: a new controller composed from the laws that exist,
# by overrides alone. Here that is *PD with a contour stiffness*: Koren's contouring correction
# (`controller=contouring`, `docs/controllers.md`) on the PD base, at tuned PD's gains, which
# pushes the platform back onto the desired path along its normal; it is run beside A-S on one
# robustness-study condition, on the same robots.

# %%
import numpy as np
import pandas as pd

from prr_experiments.config.build import ConfigError
from prr_experiments.control.registry import LAWS
from prr_experiments.experiment import load_config, run_experiment

# %matplotlib inline

# The compiled laws the package registers (their records), each one room.
sorted(record.__name__ for record in LAWS)

# %% [markdown]
# ## The variant, as overrides
#
# PD's gains are those of the study's tuned PD arm (`conf/arm/pd_tuned.yaml`); the contour
# stiffness `K_c` (N/m) and damping `K_cd` (N s/m) act along the path's normal only.

# %%
tuned_pd = load_config(["arm=pd_tuned"]).controller
mine = [
    "controller=contouring",
    "controller.base=pd",
    f"controller.K_p={tuned_pd.K_p!r}",
    f"controller.K_d={tuned_pd.K_d!r}",
]
# K_c about tuned PD's own K_p: twice the stiffness along the path's normal.
contour_gains = ["controller.K_c=6e5", "controller.K_cd=0"]
mine

# %% [markdown]
# The config checks the variant as it checks every run: a value outside what a key allows is
# refused before anything is simulated, naming the key, the value and what is allowed.

# %%
try:
    run_experiment(load_config([*mine, "controller.K_c=-1"]))
except ConfigError as error:
    refusal = str(error)
assert "K_c" in refusal and "-1" in refusal
print(refusal)

# %% [markdown]
# ## One condition, the same robots
#
# The robustness study's condition `circle_step_leg2` (a 16 N step on leg 2 during a circle),
# with its measurement noise and torque limit, on the study's first 8 robots
# (`population=robots`: each replicate a robot of its own, the same robot for every
# controller). A-S is the study's tuned arm (`arm=as_tuned`).

# %%
condition = ["experiment=robustness", "condition=circle_step_leg2", "sim.replicates=8"]
arms = {
    "A-S (tuned)": ["arm=as_tuned"],
    "PD (tuned)": ["arm=pd_tuned"],
    "PD + contour stiffness (mine)": [*mine, *contour_gains],
    "mine at K_c = K_cd = 0": [*mine, "controller.K_c=0", "controller.K_cd=0"],
}
outcomes = {
    name: run_experiment(load_config([*condition, *overrides])) for name, overrides in arms.items()
}
rows = {name: pd.DataFrame(outcome.replicate_metrics) for name, outcome in outcomes.items()}
for name, frame in rows.items():
    assert (frame["status"] == "completed").all(), (name, frame["reason"].unique())
    # The pairing: every controller met the same robots.
    assert frame["robot_seed"].tolist() == rows["A-S (tuned)"]["robot_seed"].tolist()

# %% [markdown]
# The contouring correction at zero gains is its base law bit for bit (`docs/controllers.md`):
# the variant at `K_c = K_cd = 0` and tuned PD give the same motion on every robot.

# %%
for zero, base in zip(
    outcomes["mine at K_c = K_cd = 0"].replicates, outcomes["PD (tuned)"].replicates, strict=True
):
    assert np.array_equal(zero.pose, base.pose) and np.array_equal(zero.torque, base.torque)
del outcomes["mine at K_c = K_cd = 0"], rows["mine at K_c = K_cd = 0"]

# %% [markdown]
# ## Beside A-S
#
# Each robot's position error (RMS, mm) under each controller, and its paired ratio to A-S on
# the same robot (below 1: better than A-S on that robot).

# %%
metric = "position_err_rms_mm"
errors = pd.DataFrame({name: frame[metric] for name, frame in rows.items()})
errors.index = rows["A-S (tuned)"]["robot_seed"].rename("robot_seed")
ratios = errors.drop(columns="A-S (tuned)").div(errors["A-S (tuned)"], axis=0)
summary = pd.DataFrame(
    {
        f"median {metric}": errors.median(),
        "median ratio to A-S": ratios.median(),
        "robots better than A-S": (ratios < 1).sum(),
    }
)
row = summary.loc["PD + contour stiffness (mine)"]
print(
    f"mine: median ratio to A-S {row['median ratio to A-S']:.3f}, better than A-S on "
    f"{int(row['robots better than A-S'])} of {len(ratios)} robots; the correction's own effect is "
    f"mine against tuned PD ({summary.loc['PD (tuned)', 'median ratio to A-S']:.3f})"
)
summary

# %%
axis = ratios.plot(marker="o", linestyle="none", figsize=(7, 4))
axis.axhline(1.0, color="k", lw=0.8, ls=":")
axis.set_ylabel(f"{metric} / A-S's on the same robot")
axis.set_title("circle_step_leg2, paired by robot")
axis.grid(alpha=0.3)

# %% [markdown]
# A contour stiffness is no free gain: the correction acts on the controller's first-order
# estimate of the path error, so what it adds depends on the condition and its noise; the
# study's `contouring` arms (on plain adaptive control, tuned by `prr-tune`) are where the
# project measures it across conditions (`reports/sync-family/`, `reports/robustness/`).
#
# To make the variant a law of its own (or to write a new one), follow the five steps above in
# the package; then `prr-tune --controller <name>` tunes it as it tunes the others, and the
# study's arms (`conf/arm/`) can include it.
