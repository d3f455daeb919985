"""The synchronization family's ``controller=`` options: built from the config with the keys
each applies, refused where a key does not apply, and run by ``prr-run``."""

import json

import numpy as np
import pytest
from omegaconf import OmegaConf

from prr_experiments.config.build import ConfigError, check_config
from prr_experiments.control.laws.as_printed import PrintedASLaw
from prr_experiments.control.laws.pd import PDLaw
from prr_experiments.experiment import build_experiment, load_config
from tests.cli.conftest import run_cli

NEW_OPTIONS = (
    "as_diagonal",
    "cross_coupled",
    "cross_coupled_diagonal",
    "contouring",
    "contouring_diagonal",
)


def test_contouring_builds_its_base_from_the_keys_under_base():
    adaptive = build_experiment(
        load_config(["controller=contouring", "controller.K_r=30", "controller.K_c=5"])
    ).controller
    law = adaptive.params.law
    assert adaptive.kind == "contouring" and isinstance(law.base, PrintedASLaw)
    np.testing.assert_array_equal(law.base.gains.K_r, np.full(3, 30.0))
    np.testing.assert_array_equal(law.base.gains.Gamma, np.zeros(3))
    assert (law.K_c, law.K_cd, law.v_min, law.diagonal) == (5.0, 161.5, 1e-3, False)
    pd = build_experiment(
        load_config(["controller=contouring_diagonal", "controller.base=pd", "controller.K_p=3e5"])
    ).controller
    assert pd.kind == "contouring_diagonal" and isinstance(pd.params.law.base, PDLaw)
    np.testing.assert_array_equal(pd.params.law.base.K_p, np.full(3, 3e5))
    assert pd.params.law.diagonal and pd.estimator is None


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (
            ["controller=contouring", "controller.K_p=3e5"],
            "controller.K_p = 300000.0 is not allowed here: it applies only with "
            "controller.base = 'pd', so this run would ignore it",
        ),
        (
            ["controller=contouring", "controller.base=pd", "controller.Lambda=2"],
            "controller.Lambda = 2.0 is not allowed here: it applies only with "
            "controller.base = 'adaptive', so this run would ignore it",
        ),
    ],
)
def test_a_base_key_under_the_other_base_is_refused(overrides, message):
    with pytest.raises(ConfigError) as error:
        check_config(load_config(overrides))
    assert str(error.value) == message


def test_partners_share_their_laws_keys():
    for law, partner in (
        ("cross_coupled", "cross_coupled_diagonal"),
        ("contouring", "contouring_diagonal"),
        ("adaptive_matched", "as_diagonal"),
    ):
        keys = [
            OmegaConf.to_container(load_config([f"controller={o}"]).controller)
            for o in (law, partner)
        ]
        assert keys[1].pop("name") == partner and keys[0].pop("name") == law
        assert keys[0] == keys[1]


@pytest.mark.slow
def test_prr_run_runs_each_new_option_on_the_paper_move(tmp_path):
    process = run_cli(
        ["--multirun", f"controller={','.join(NEW_OPTIONS)}", "output.figures=false"], tmp_path
    )
    assert process.returncode == 0, process.stderr
    metrics = [json.loads(path.read_text()) for path in tmp_path.rglob("metrics.json")]
    assert sorted(m["controller"] for m in metrics) == sorted(NEW_OPTIONS)
    for run in metrics:
        assert run["status"] == "completed", (run["controller"], run["reason"])
        assert abs(run["x_err_max_mm"]) < 0.2  # the zero-order hold's 0.1 mm at 10 kHz
