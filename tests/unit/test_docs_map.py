"""docs/architecture.md is the map of the code: its layout names every module of webgear (by its
file name, or by a pattern such as ``config*.py``), so a module added without a line there fails."""

import fnmatch
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _layout() -> str:
    text = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    start = text.index("## Layout")
    return text[start:text.index("```", text.index("```", start) + 3)]


def _named(layout: str) -> set[str]:
    return set(re.findall(r"[\w*]+\.py", layout))


def test_every_module_is_on_the_map():
    names = _named(_layout())
    missing = []
    for f in sorted((ROOT / "webgear").rglob("*.py")):
        if f.name == "__init__.py" and f.parent.name != "webgear":
            continue
        if not any(fnmatch.fnmatch(f.name, n) for n in names):
            missing.append(str(f.relative_to(ROOT)))
    assert not missing, f"modules docs/architecture.md does not name: {missing}"


def test_the_map_check_sees_a_missing_module():
    names = _named("x.py, config*.py")
    assert any(fnmatch.fnmatch("config_run.py", n) for n in names)
    assert not any(fnmatch.fnmatch("other.py", n) for n in names)
