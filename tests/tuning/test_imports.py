"""``tuning`` sits below the command line: importing any of its modules imports no
``prr_experiments.cli`` module, and the record the reports read imports no Optuna."""

import json
import pkgutil
import subprocess
import sys

import prr_experiments.tuning

MODULES = sorted(
    f"prr_experiments.tuning.{module.name}"
    for module in pkgutil.iter_modules(prr_experiments.tuning.__path__)
)

SCRIPT = """
import importlib, json, sys
for name in sys.argv[1:]:
    importlib.import_module(name)
print(json.dumps(sorted(sys.modules)))
"""


def _imported(*modules):
    process = subprocess.run(
        [sys.executable, "-c", SCRIPT, *modules], capture_output=True, text=True, timeout=300
    )
    assert process.returncode == 0, process.stderr
    return json.loads(process.stdout)


def test_no_tuning_module_imports_the_command_line():
    assert {"prr_experiments.tuning.study", "prr_experiments.tuning.objective"} <= set(MODULES)
    imported = _imported(*MODULES)
    assert set(MODULES) <= set(imported)
    assert [name for name in imported if name.startswith("prr_experiments.cli")] == []


def test_the_record_and_the_ranges_import_no_optuna():
    imported = _imported("prr_experiments.tuning.record", "prr_experiments.tuning.search_spaces")
    assert [name for name in imported if name.split(".")[0] == "optuna"] == []
