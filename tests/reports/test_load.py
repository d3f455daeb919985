"""Reading a sweep's own record: the launcher's job failures and how the sweep was made."""

import json
import shutil

from prr_experiments.reports.load import collect
from prr_experiments.reports.provenance import SweepProvenance, read_provenance
from tests.reports.conftest import CONTROLLERS

REASON = "SLURM job 7_1 ended TIMEOUT without writing metrics.json"


def _fail_job(job, with_config: bool):
    (job / "metrics.json").unlink()
    if not with_config:
        shutil.rmtree(job / ".hydra")
    (job / "job_failure.json").write_text(json.dumps({"status": "job_failed", "reason": REASON}))


def test_a_job_the_launcher_recorded_as_failed_is_job_failed_with_its_reason(sweep_copy):
    _fail_job(sweep_copy / "1", with_config=True)  # it ran, then SLURM killed it
    _fail_job(sweep_copy / "2", with_config=False)  # it never started (failing setup line)
    summary = collect(sweep_copy).summary().set_index("job")
    assert summary.loc["0", "status"] == "completed"
    assert summary.loc[["1", "2"], "status"].tolist() == ["job_failed", "job_failed"]
    assert summary.loc[["1", "2"], "reason"].tolist() == [REASON, REASON]


def test_provenance_is_the_sweeps_command_line_and_launcher(small_sweep):
    provenance = read_provenance(small_sweep)
    assert provenance == SweepProvenance(
        f"prr-run --multirun hydra.sweep.dir={small_sweep} controller={','.join(CONTROLLERS)} "
        "report.enabled=false",
        "basic",
    )


def test_provenance_falls_back_to_the_first_jobs_hydra_file(sweep_copy):
    (sweep_copy / "multirun.yaml").unlink()
    provenance = read_provenance(sweep_copy)
    assert provenance.launcher == "basic"
    assert "controller=as" in provenance.command.split()  # job 0's own override
    (sweep_copy / "0" / ".hydra" / "hydra.yaml").write_text("[not, a, mapping]")
    assert read_provenance(sweep_copy) is None
