import pytest

from prr_experiments.tuning.conditions import (
    ConditionError,
    override_conditions,
    preset_conditions,
    sweep_jobs,
)


def test_a_preset_expands_like_the_basic_sweeper():
    # experiment=paper_rates sweeps sim.control_rate over 5 values.
    conditions = preset_conditions("paper_rates")
    rates = [c[0] for c in conditions]
    assert rates == [f"sim.control_rate={r}" for r in (2500, 5000, 10000, 20000, 40000)]
    assert all(c[1:] == ["experiment=paper_rates"] for c in conditions)
    # An override after the preset replaces its sweep of the same key; the preset's controller
    # sweep is dropped (3 controllers x 4 payloads -> 4 conditions, each once).
    conditions = preset_conditions(
        "sync_benefit", ["sim.control_rate=10000", "trajectory.speed=1", "estimator=composite"]
    )
    assert [c[0] for c in conditions] == [
        "payload=none",
        "payload=half_kg",
        "payload=one_kg",
        "payload=two_kg",
    ]
    assert all(not any(o.startswith("controller=") for o in c) for c in conditions)
    assert len(sweep_jobs(["controller=as,pd", "payload=none,one_kg"])) == 4


def test_override_sets_are_conditions():
    conditions = override_conditions(
        ["payload=none,one_kg", "", "disturbance=step 'disturbance.legs=[0,1,0]'"],
        ["sim.replicates=3"],
    )
    assert conditions == [
        ["payload=none", "sim.replicates=3"],
        ["payload=one_kg", "sim.replicates=3"],
        ["sim.replicates=3"],
        ["disturbance=step", "disturbance.legs=[0,1,0]", "sim.replicates=3"],
    ]


def test_bad_conditions_are_refused_with_the_reason():
    with pytest.raises(ConditionError, match=r"controller\.Gamma=0 is not allowed in a training"):
        preset_conditions("gain_sweep")  # it sweeps A-S gains: not a set of conditions
    with pytest.raises(ConditionError, match="lists no conditions"):
        preset_conditions("paper")
    with pytest.raises(ConditionError, match=r"'nope' is not allowed .*allowed: \['gain_sweep'"):
        preset_conditions("nope")
    with pytest.raises(ConditionError, match="controller.K_r=3 is not allowed"):
        override_conditions(["payload=one_kg controller.K_r=3"])
    with pytest.raises(ConditionError, match="no condition given"):
        override_conditions([])
