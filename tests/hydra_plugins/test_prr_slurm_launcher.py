"""The SLURM launcher's own keys (no SLURM needed: nothing is submitted)."""

import pytest

from hydra_plugins.prr_slurm_launcher.prr_slurm_launcher import PrrSlurmLauncher


@pytest.mark.parametrize(
    ("key", "value", "allowed"),
    [
        ("poll_s", 0, "a number of seconds > 0"),
        ("max_array_size", 0, "an integer >= 1"),
        ("result_wait_s", -1, "a number of seconds >= 0"),
    ],
)
def test_bad_launcher_keys_are_named_with_what_is_allowed(key, value, allowed):
    message = f"hydra.launcher.{key} = {value!r} is not allowed: {allowed}"
    with pytest.raises(ValueError, match=message.replace("(", r"\(")):
        PrrSlurmLauncher(**{key: value})


def test_the_launcher_is_what_hydra_launcher_slurm_selects():
    from prr_experiments.experiment import load_config

    config = load_config(["hydra/launcher=slurm"], return_hydra_config=True)
    launcher = config.hydra.launcher
    assert launcher._target_.endswith("prr_slurm_launcher.PrrSlurmLauncher")
    assert (launcher.warm_cache, launcher.max_array_size, launcher.cpus_per_task) == (True, 1000, 1)
