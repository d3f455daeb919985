"""prr-run's job runner does what Hydra's ``run_job`` does: the same ``.hydra`` files byte for
byte, the same log file, callbacks, HydraConfig and JobReturn; and a job whose config cannot
be composed is its ``invalid_config`` result."""

from __future__ import annotations

import json
import os
import shutil
import string
from pathlib import Path

import pytest
import yaml
from hydra.core.hydra_config import HydraConfig
from hydra.core.utils import JobStatus
from hydra.core.utils import run_job as hydra_run_job
from hydra.types import HydraContext
from hypothesis import given, settings
from hypothesis import strategies as st
from omegaconf import OmegaConf, open_dict

from hydra_plugins.prr_sweeper._composition import PrecomposedConfigLoader
from hydra_plugins.prr_sweeper._config_text import ConfigText
from hydra_plugins.prr_sweeper._job import execute_sweep_job, run_job
from tests.hydra_plugins.conftest import master_config
from tests.hydra_plugins.equality import config_differences


class RecordingCallbacks:
    """What Hydra's ``Callbacks`` is asked, with what it is shown."""

    def __init__(self) -> None:
        self.calls: list[tuple] = []

    def on_job_start(self, config, task_function) -> None:
        self.calls.append(("start", OmegaConf.to_yaml(config)))

    def on_job_end(self, config, job_return) -> None:
        self.calls.append(("end", OmegaConf.to_yaml(config), job_return.status))


def recording_task(seen: list):
    def task(cfg):
        seen.append((OmegaConf.to_yaml(cfg), OmegaConf.to_yaml(HydraConfig.get()), os.getcwd()))
        if cfg.get("payload", {}).get("mass") == 13.0:
            raise RuntimeError("the task failed")
        return 42.0

    return task


def _job_config(loader, master, job, index):
    config = loader.load_sweep_config(master, job)
    with open_dict(config):
        config.hydra.job.id = index
        config.hydra.job.num = index
    return config


def _files(folder: Path) -> dict[str, bytes]:
    return {
        str(path.relative_to(folder)): path.read_bytes()
        for path in sorted(folder.rglob("*"))
        if path.is_file()
    }


@pytest.mark.parametrize(
    "job",
    [
        ["payload.mass=0.5"],
        ["payload.mass=13"],  # the task raises: a FAILED JobReturn holding the error
        ["controller=pd", "hydra.job.chdir=true"],
        ["experiment=robustness", "condition=circle_lag", "arm=pd_tuned"],
        ["hydra.output_subdir=null", "+hydra.job.env_set.PRR_TEST=1"],
    ],
)
def test_the_job_runner_does_what_hydras_run_job_does(hydra_loader, tmp_path, job):
    master = master_config(hydra_loader, [f"hydra.sweep.dir={tmp_path}/sweep"])
    results = {}
    for name, runner in (("hydra", hydra_run_job), ("prr", run_job)):
        callbacks, seen = RecordingCallbacks(), []
        config = _job_config(hydra_loader, master, job, 3)
        context = HydraContext(config_loader=hydra_loader, callbacks=callbacks)
        returned = runner(
            hydra_context=context,
            task_function=recording_task(seen),
            config=config,
            job_dir_key="hydra.sweep.dir",
            job_subdir_key="hydra.sweep.subdir",
        )
        folder = tmp_path / "sweep" / "3"
        results[name] = (returned, callbacks.calls, seen, _files(folder))
        shutil.move(folder, tmp_path / name)
    (hydra_ret, hydra_calls, hydra_seen, hydra_files), (ret, calls, seen, files) = (
        results["hydra"],
        results["prr"],
    )
    assert files == hydra_files
    assert (".hydra/hydra.yaml" in files) == ("hydra.output_subdir=null" not in job)
    assert any(name.endswith(".log") for name in files)
    assert calls == hydra_calls and seen == hydra_seen
    assert (ret.status, ret.overrides, ret.task_name, ret.working_dir) == (
        hydra_ret.status,
        hydra_ret.overrides,
        hydra_ret.task_name,
        hydra_ret.working_dir,
    )
    if ret.status == JobStatus.FAILED:
        assert repr(ret._return_value) == repr(hydra_ret._return_value)
    else:
        assert ret.return_value == hydra_ret.return_value == 42.0
    assert config_differences(hydra_ret.cfg, ret.cfg) == []
    assert config_differences(hydra_ret.hydra_cfg, ret.hydra_cfg) == []
    assert os.environ.get("PRR_TEST") is None


def test_config_text_is_omegaconfs_yaml_for_every_part_of_a_job(hydra_loader):
    text = ConfigText()
    master = master_config(hydra_loader, ["hydra/launcher=joblib"])
    for job in (
        ["experiment=robustness", "condition=circle_step_leg2", "arm=as_paper"],
        ["experiment=robustness", "condition=paper_move", "arm=pd_default"],
        ["controller=pd", "payload.mass=2"],
        ["controller=pd", "payload.mass=3"],
    ):
        config = hydra_loader.load_sweep_config(master, job)
        task = config.copy()
        with open_dict(task):
            del task["hydra"]
        for part in (config, task, OmegaConf.masked_copy(config, "hydra")):
            assert text.to_yaml(part) == OmegaConf.to_yaml(part)
            # What prr-report reads them with (libyaml) gives what PyYAML gives.
            written = text.to_yaml(part)
            assert yaml.load(written, Loader=yaml.CSafeLoader) == yaml.safe_load(written)


#: Strings YAML writes in every style: plain, quoted, folded past 80 columns, escaped.
TEXTS = st.text(string.printable + "éü→", max_size=120) | st.sampled_from(
    ["", "true", "1", "1.0", "null", "~", "a: b", "- x", "${x}", "x" * 90, "a b " * 30]
)
LEAVES = st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True) | TEXTS
#: Keys YAML writes plainly, quoted, or as complex keys (``? ...``, past 128 characters).
KEYS = st.sampled_from(["a", "b", "run"]) | st.text(string.ascii_letters, min_size=1, max_size=8)
KEYS |= st.sampled_from(["true", "1", "a b", "x" * 130, "?", "- y", "é", "k: v", ""])
TREES = st.recursive(
    LEAVES,
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(KEYS, inner, max_size=3),
    max_leaves=12,
)

_SHARED = ConfigText()  # one memo across examples, as in a worker that runs many jobs


@settings(max_examples=300, deadline=None)
@given(
    tree=st.dictionaries(st.sampled_from(["a", "b", "hydra", "c"]), TREES, max_size=4),
    wrap=st.booleans(),
)
def test_config_text_is_omegaconfs_yaml_for_any_config(tree, wrap):
    config = OmegaConf.create({"hydra": tree} if wrap else tree)
    written = _SHARED.to_yaml(config)
    assert written == OmegaConf.to_yaml(config)
    assert repr(yaml.load(written, Loader=yaml.CSafeLoader)) == repr(yaml.safe_load(written))


def test_a_job_that_cannot_be_composed_is_its_invalid_config(hydra_loader, tmp_path):
    master = master_config(hydra_loader, [f"hydra.sweep.dir={tmp_path}/sweep"])
    callbacks = RecordingCallbacks()
    context = HydraContext(config_loader=PrecomposedConfigLoader(hydra_loader), callbacks=callbacks)
    job = ["controller.K_r=abc", "payload.mass=1"]
    ret = execute_sweep_job(4, job, context, master, recording_task([]))
    run_dir = tmp_path / "sweep" / "4"
    metrics = json.loads((run_dir / "metrics.json").read_text())
    assert metrics["status"] == "invalid_config"
    assert metrics["reason"].startswith("controller.K_r = 'abc' is not allowed: a number")
    assert yaml.safe_load((run_dir / ".hydra" / "overrides.yaml").read_text()) == job
    assert (run_dir / ".hydra" / "config.yaml").read_text() == "{}\n"
    assert ret.status == JobStatus.COMPLETED and ret.return_value == float("inf")
    assert ret.overrides == job
    assert [call[0] for call in callbacks.calls] == ["end"]
    assert f"output_dir: {run_dir}" in callbacks.calls[0][1]
