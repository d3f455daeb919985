"""``prr-warm``: compile the numeric core into numba's on-disk cache
(:func:`prr_experiments.warm.warm_core`)."""

from __future__ import annotations

import argparse
import os

from prr_experiments import warm


def main(argv: list[str] | None = None) -> None:
    """The ``prr-warm`` command."""
    parser = argparse.ArgumentParser(prog="prr-warm", description=warm.__doc__.splitlines()[0])
    parser.parse_args(argv)
    elapsed = warm.warm_core()
    print(f"prr-warm: numeric core ready in {os.environ['NUMBA_CACHE_DIR']} ({elapsed:.1f} s)")


if __name__ == "__main__":
    main()
