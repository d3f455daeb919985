"""Sweep reports (SPEC 10): ``prr-report <sweep_dir> [--name NAME] [--out-root reports]``.

The console entry point: argument parsing, messages and exit statuses; the report is
:func:`prr_experiments.reports.sweep.write_sweep_report`'s (and, for a study sweep,
:mod:`prr_experiments.reports.robustness`').

Exit status: 0, the report is written; 3, the report is written but some job directories are
broken (one ``prr-report: broken run <dir>: <problem>`` line each on stderr, and listed in the
report); 2, no report: the sweep directory does not exist or holds no job directory, the
report folder's ``tuned.json`` cannot be read, the report cannot be written (a folder that is
not writable, a full disk: the message names the file), or the command line is wrong.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from prr_experiments import options
from prr_experiments.reports.jobs import SweepDirError
from prr_experiments.reports.load import TunedResultsError
from prr_experiments.reports.robustness_load import StudyError
from prr_experiments.reports.sweep import broken_run_lines, job_directories, write_sweep_report

PROGRAM = "prr-report"
EXIT_BROKEN_RUNS = 3
EXIT_NO_REPORT = 2


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=PROGRAM,
        description=__doc__.splitlines()[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=(
            "exit status:\n"
            "  0  the report is written\n"
            f"  {EXIT_BROKEN_RUNS}  the report is written, but some job directories are broken\n"
            "     (unreadable or invalid files); each is listed in the report and on stderr\n"
            f"  {EXIT_NO_REPORT}  no report: the sweep directory does not exist or holds no job\n"
            "     directory, the report folder's tuned.json cannot be read, the report cannot\n"
            "     be written, or bad arguments"
        ),
    )
    parser.add_argument("sweep_dir", type=Path, help="a sweep directory (outputs/sweeps/<time>)")
    parser.add_argument(
        "--name",
        type=options.folder_name("--out-root"),
        help="report name, a folder inside --out-root (default: sweep-<sweep dir name>)",
    )
    parser.add_argument(
        "--out-root", type=options.folder, default=Path("reports"), help="parent folder"
    )
    parser.add_argument(
        "--train",
        type=Path,
        help="a study only: the sweep of the same arms on the training conditions",
    )
    return parser


def main(argv: list[str] | None = None) -> int:
    """The ``prr-report`` command; returns its exit status (see the module docstring)."""
    args = _parser().parse_args(argv)
    try:
        report = write_sweep_report(args.sweep_dir, args.name, args.out_root, args.train)
    except (SweepDirError, TunedResultsError, StudyError) as error:
        print(f"{PROGRAM}: error: {error}", file=sys.stderr)
        return EXIT_NO_REPORT
    except OSError as error:
        # Each file is written atomically: what is there is whole, but the report is not.
        print(f"{PROGRAM}: error: cannot write {error.filename}: {error.strerror}", file=sys.stderr)
        return EXIT_NO_REPORT
    print(
        f"{PROGRAM}: wrote {report.report_dir}/report.md, report.html, summary.csv, summary.parquet"
    )
    if not report.broken:
        return 0
    for line in broken_run_lines(report.broken, PROGRAM):
        print(line, file=sys.stderr)
    print(
        f"{PROGRAM}: {job_directories(len(report.broken))} broken, listed in "
        f"{report.report_dir}/report.md",
        file=sys.stderr,
    )
    return EXIT_BROKEN_RUNS


if __name__ == "__main__":
    raise SystemExit(main())
