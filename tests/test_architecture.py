"""docs/architecture.md names every module of the package once, and only modules that exist."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs" / "architecture.md"
#: Where a path named in the page may live: the repository, the package, the plugins.
BASES = (ROOT, ROOT / "prr_experiments", ROOT / "hydra_plugins")
#: The recipe's example of a new law: files a contributor writes, not files of the package.
RECIPE_EXAMPLES = {"prr_experiments/control/laws/mine.py", "tests/control/laws/test_mine.py"}


def _module_map_script():
    spec = importlib.util.spec_from_file_location("module_map", ROOT / "scripts" / "module_map.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _mapped_modules(text: str, begin: str, end: str) -> list[str]:
    table = text.split(begin, 1)[1].split(end, 1)[0]
    return re.findall(r"^\| `([^`]+\.py)` \|", table, flags=re.MULTILINE)


def test_the_module_map_names_every_module_once():
    script = _module_map_script()
    mapped = _mapped_modules(DOCS.read_text(), script.BEGIN, script.END)
    modules = [path.relative_to(ROOT).as_posix() for path in script.modules()]
    assert len(mapped) == len(set(mapped)), "a module is named twice in the map"
    missing = sorted(set(modules) - set(mapped))
    gone = sorted(set(mapped) - set(modules))
    assert not missing and not gone, (
        f"the module map is out of date (missing {missing}, gone {gone}): "
        "run python scripts/module_map.py --write"
    )


def test_every_path_the_page_names_exists():
    named = set(re.findall(r"`([\w/]+(?:\.py|/))`", DOCS.read_text())) - RECIPE_EXAMPLES
    assert len(named) > 50  # the layers table and the module map
    absent = sorted(name for name in named if not any((base / name).exists() for base in BASES))
    assert not absent, f"docs/architecture.md names paths that do not exist: {absent}"
