"""The paper-reproduction report: ``prr-paper-report [--out reports/paper]``.

The console entry point: argument parsing, and the one case runner it hands the report
(:func:`run_case`: each case composed and run as ``prr-run`` does); the report is
:func:`prr_experiments.reports.paper.write_report`'s.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from prr_experiments.experiment import ExperimentOutcome, load_config, run_experiment
from prr_experiments.reports.paper import write_report


def run_case(overrides: list[str]) -> ExperimentOutcome:
    """One case of the paper's experiment: the config composed from ``overrides`` as
    ``prr-run`` composes it, then run."""
    return run_experiment(load_config(list(overrides)))


def main(argv: list[str] | None = None) -> None:
    """The ``prr-paper-report`` command."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("reports/paper"), help="output folder")
    args = parser.parse_args(argv)
    path = write_report(args.out, run_case)
    print(f"wrote {path}")
    print(json.dumps(json.loads((args.out / "numbers.json").read_text())["default"], indent=1))


if __name__ == "__main__":
    main()
