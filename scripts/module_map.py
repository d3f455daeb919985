"""Print the module map of docs/architecture.md: one row per module of the package (and the
Hydra plugins), its lines and the first sentence of its docstring.

    python scripts/module_map.py > /tmp/map.md   # then paste it under "Every module"
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("prr_experiments", "hydra_plugins")


def modules() -> list[Path]:
    """Every Python module of the package and the plugins, in path order."""
    found = []
    for package in PACKAGES:
        found.extend(sorted((ROOT / package).rglob("*.py")))
    return [path for path in found if "__pycache__" not in path.parts]


def summary(path: Path) -> str:
    """The docstring's first sentence, on one line (empty without a docstring)."""
    docstring = ast.get_docstring(ast.parse(path.read_text())) or ""
    text = " ".join(docstring.split())
    end = text.find(". ")
    return (text if end < 0 else text[: end + 1]).replace("|", "\\|")


def main() -> None:
    print("| module | lines | what it owns |")
    print("| --- | ---: | --- |")
    for path in modules():
        relative = path.relative_to(ROOT).as_posix()
        lines = path.read_text().count("\n")
        print(f"| `{relative}` | {lines} | {summary(path)} |")


if __name__ == "__main__":
    sys.exit(main())
