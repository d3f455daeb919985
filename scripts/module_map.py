"""Write the module map of docs/architecture.md: one row per module of the package and of the
Hydra plugins (empty ``__init__.py`` files aside), with the first sentence of its docstring.

    python scripts/module_map.py           # print the map
    python scripts/module_map.py --write   # replace the map between its markers in the docs

``tests/test_architecture.py`` checks that the map names every module once and nothing else.
"""

from __future__ import annotations

import argparse
import ast
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("prr_experiments", "hydra_plugins")
DOCS = ROOT / "docs" / "architecture.md"
BEGIN = "<!-- module map: written by scripts/module_map.py --write -->"
END = "<!-- end of the module map -->"
#: A summary longer than this is cut at a word (a first sentence that runs on).
SUMMARY_CHARS = 180


def modules() -> list[Path]:
    """Every Python module of the package and the plugins, in path order, without the empty
    ``__init__.py`` files."""
    found = []
    for package in PACKAGES:
        found.extend(sorted((ROOT / package).rglob("*.py")))
    return [
        path
        for path in found
        if "__pycache__" not in path.parts
        and not (path.name == "__init__.py" and not path.read_text().strip())
    ]


def summary(path: Path) -> str:
    """The docstring's first sentence, on one line (empty without a docstring)."""
    docstring = ast.get_docstring(ast.parse(path.read_text())) or ""
    text = " ".join(docstring.split())
    end = text.find(". ")
    text = text if end < 0 else text[: end + 1]
    if len(text) > SUMMARY_CHARS:
        text = text[:SUMMARY_CHARS].rsplit(" ", 1)[0] + " ..."
    return text.replace("|", "\\|")


def module_map() -> str:
    """The map as a Markdown table, between its markers."""
    rows = [BEGIN, "", "| module | what it owns |", "| --- | --- |"]
    for path in modules():
        rows.append(f"| `{path.relative_to(ROOT).as_posix()}` | {summary(path)} |")
    return "\n".join([*rows, "", END])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--write", action="store_true", help=f"update {DOCS.name} in place")
    if not parser.parse_args().write:
        print(module_map())
        return 0
    text = DOCS.read_text()
    if BEGIN not in text or END not in text:
        print(f"{DOCS}: the markers {BEGIN!r} and {END!r} are missing", file=sys.stderr)
        return 1
    before, rest = text.split(BEGIN, 1)
    after = rest.split(END, 1)[1]
    DOCS.write_text(before + module_map() + after)
    return 0


if __name__ == "__main__":
    sys.exit(main())
