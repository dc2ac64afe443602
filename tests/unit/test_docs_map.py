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


def _undocumented(path: Path) -> list[str]:
    """Public functions and classes of a module (and public methods of its public classes) without
    a docstring; a Protocol's stub (a body of ``...``) is covered by its class's docstring."""
    import ast
    tree = ast.parse(path.read_text(encoding="utf-8"))

    def stub(node) -> bool:
        return (isinstance(node, ast.FunctionDef) and len(node.body) == 1 and isinstance(node.body[0], ast.Expr)
                and isinstance(node.body[0].value, ast.Constant) and node.body[0].value.value is Ellipsis)

    out = []
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and not node.name.startswith("_"):
            if not ast.get_docstring(node):
                out.append(node.name)
            if isinstance(node, ast.ClassDef):
                out += [f"{node.name}.{m.name}" for m in node.body if isinstance(m, ast.FunctionDef)
                        and not m.name.startswith("_") and not ast.get_docstring(m) and not stub(m)]
    return out


def test_every_public_function_and_class_has_a_docstring():
    bad = {str(f.relative_to(ROOT)): names for f in sorted((ROOT / "webgear").rglob("*.py"))
           if (names := _undocumented(f))}
    assert not bad, f"public definitions without a docstring: {bad}"


def test_the_docstring_check_sees_a_missing_one(tmp_path):
    f = tmp_path / "m.py"
    f.write_text('def a():\n    """A."""\n\n\ndef b():\n    pass\n\n\nclass C:\n    """C."""\n\n'
                 '    def d(self): ...\n\n    def e(self):\n        return 1\n', encoding="utf-8")
    assert _undocumented(f) == ["b", "C.e"]
