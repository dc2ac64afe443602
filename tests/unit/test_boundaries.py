"""The one-way flow of docs/architecture.md: physics <- surrogates <- optimize <- reports <- CLI,
all under the one package ``webgear`` (whose front door, ``webgear/__init__.py``, and CLI sit last)."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PKG = ROOT / "webgear"
FORBIDDEN = {
    "physics": {"webgear.surrogates", "webgear.optimize", "webgear.reports", "webgear.cli", "webgear"},
    "surrogates": {"webgear.optimize", "webgear.reports", "webgear.cli", "webgear"},
    "optimize": {"webgear.reports", "webgear.cli", "webgear"},
    "reports": {"webgear.cli", "webgear"},
}
# the old top-level names: nothing may import them any more
OLD = {"physics", "surrogates", "optimize", "reports"}


def _imports(path: Path) -> set[str]:
    """Absolute module names imported by ``path`` (``from webgear import x`` counts as ``webgear``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            out.add(node.module)
    return out


def _hits(names: set[str], forbidden: set[str]) -> list[str]:
    """The forbidden packages among ``names``: ``webgear`` alone is the front door, so it matches
    only ``webgear`` itself; the others match their submodules too."""
    return sorted({f for f in forbidden for n in names
                   if n == f or (f != "webgear" and n.startswith(f + "."))})


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_package_imports_stay_upstream(package):
    pkg = PKG / package
    assert pkg.is_dir(), f"webgear/{package}/ is missing"
    files = list(pkg.rglob("*.py"))
    assert files
    bad = {str(f.relative_to(ROOT)): _hits(_imports(f), FORBIDDEN[package]) for f in files}
    bad = {k: v for k, v in bad.items() if v}
    assert not bad, f"imports against the data flow: {bad}"


def test_the_check_sees_a_forbidden_import():
    assert _hits({"webgear.optimize.campaign", "numpy"}, FORBIDDEN["surrogates"]) == ["webgear.optimize"]
    assert _hits({"webgear"}, FORBIDDEN["physics"]) == ["webgear"]
    assert _hits({"webgear.physics.design"}, FORBIDDEN["physics"]) == []


def test_nothing_imports_the_old_top_level_names():
    files = [f for d in ("webgear", "tests", "benchmarks") for f in (ROOT / d).rglob("*.py")]
    bad = {str(f.relative_to(ROOT)): sorted({n.split(".")[0] for n in _imports(f)} & OLD) for f in files}
    bad = {k: v for k, v in bad.items() if v}
    assert not bad, f"imports of the old top-level packages: {bad}"


def test_physics_does_not_import_optuna():
    files = list((PKG / "physics").rglob("*.py"))
    assert files
    bad = [str(f) for f in files if any(n.split(".")[0] == "optuna" for n in _imports(f))]
    assert not bad


def test_a_target_named_in_the_old_layout_keeps_its_fingerprint_and_loads():
    """Model files and datasets written before the packages moved under ``webgear`` name their
    bearing loader ``surrogates.bearing:bundled``: the fingerprint is the same as for the new name
    (the shipped models are not refused), and the target still loads."""
    from webgear.physics.fingerprint import physics_fingerprint
    from webgear.physics.plugins import canonical_target, load_target, package_relative
    assert canonical_target("surrogates.bearing:bundled") == "webgear.surrogates.bearing:bundled"
    assert canonical_target("webgear.surrogates.bearing:bundled") == "webgear.surrogates.bearing:bundled"
    assert canonical_target("mypackage.bearings:mine") == "mypackage.bearings:mine"
    assert package_relative("webgear.surrogates.bearing:bundled") == "surrogates.bearing:bundled"
    old = {"bearing": "surrogate", "bearing_loader": "surrogates.bearing:bundled", "solver": {"x": 1}}
    new = {**old, "bearing_loader": "webgear.surrogates.bearing:bundled"}
    other = {**old, "bearing_loader": "mypackage.bearings:mine"}
    assert physics_fingerprint(old) == physics_fingerprint(new) != physics_fingerprint(other)
    assert load_target("surrogates.bearing:bundled") is load_target("webgear.surrogates.bearing:bundled")


def test_the_bundled_bearing_surrogate_is_registered_in_one_place():
    """``webgear/__init__.py`` registers it, and runs before any module of the package: so a
    module of physics alone sees it, and no other module registers it again."""
    calls = []
    for f in PKG.rglob("*.py"):
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "register_bearing_model":
                calls.append(str(f.relative_to(ROOT)))
    assert calls == ["webgear/__init__.py"]
    from webgear.optimize.verify_full import BEARINGS
    from webgear.physics.plugins import bearing_target
    assert BEARINGS["surrogate"] == bearing_target("surrogate") == "webgear.surrogates.bearing:bundled"


def _module_graph() -> dict[str, set[str]]:
    """Every import between webgear's modules, those inside functions and under TYPE_CHECKING too
    (an import hidden in a function is still a dependency)."""
    mods = {}
    for f in PKG.rglob("*.py"):
        parts = list(f.relative_to(ROOT).with_suffix("").parts)
        ispkg = parts[-1] == "__init__"
        mods[".".join(parts[:-1] if ispkg else parts)] = (f, ispkg)
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for m, (f, ispkg) in mods.items():
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = m.split(".") if ispkg else m.split(".")[:-1]
                if node.level > 1:
                    base = base[:-(node.level - 1)]
                b = ".".join(base + [node.module]) if node.level and node.module else (
                    ".".join(base) if node.level else node.module)
                targets = [b] + [f"{b}.{a.name}" for a in node.names]
            else:
                continue
            for t in targets:
                while t and t not in mods:
                    t = t.rpartition(".")[0]
                if t and t != m and not m.startswith(t + ".") and t != "webgear":
                    graph[m].add(t)
    return graph


def _circles(graph: dict[str, set[str]]) -> list[frozenset[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    out: list[frozenset[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(frozenset(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


# The one circle that stays, for now: a Design validates itself on construction (fit), and fit's
# checks read the gear geometry and the operating limits, whose functions annotate their arguments
# with the design's section types (type-only imports, never executed). Splitting the section
# records out of design.py removes it.
KNOWN_CIRCLES = {frozenset({"webgear.physics.design", "webgear.physics.fit", "webgear.physics.limits",
                            "webgear.physics.mesh.geometry"})}


def test_no_import_circles_but_the_known_one():
    assert set(_circles(_module_graph())) <= KNOWN_CIRCLES


def test_the_circle_check_finds_a_circle():
    assert _circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [frozenset({"a", "b", "c"})]
    assert _circles({"a": {"b"}, "b": set()}) == []


# reports/ render records: nothing there builds or solves a model, makes a search problem or samples
NO_SOLVER_IN_REPORTS = {
    "webgear.physics.dynamics", "webgear.physics.evaluate", "webgear.physics.bearing", "webgear.physics.mesh",
    "webgear.physics.ring", "webgear.physics.ring_radial", "webgear.physics.ring_batch", "webgear.physics.groove",
    "webgear.physics.axial", "webgear.physics.statics_solve", "webgear.physics.statics_batch",
    "webgear.physics.statics_table", "webgear.physics.summary", "webgear.physics.datagen",
    "webgear.physics.studies.make_csv", "webgear.physics.studies.make_missing",
    "webgear.physics.motion_map.run_motion_map",
    "webgear.optimize.problem", "webgear.optimize.search", "webgear.optimize.evaluation", "webgear.optimize.verify",
    "webgear.optimize.verify_full", "webgear.optimize.report_data", "webgear.optimize.sensitivity",
    "webgear.optimize.campaign", "webgear.optimize.campaign_rounds", "webgear.optimize.campaign_init",
    "webgear.optimize.campaign_status.join_worker", "webgear.optimize.data", "webgear.optimize.preflight",
    "webgear.optimize.rank", "webgear.optimize.samplers", "webgear.optimize.search_model", "webgear.optimize.workers",
    "webgear.surrogates.response_io", "webgear.surrogates.response_harmonic", "webgear.surrogates.active",
    "SALib", "optuna",
}
"""What webgear/reports/ may not import, a module or one name of it: whatever builds or solves a
model (the dynamics, bearings, mesh, ring and statics, the harmonic balance of the search model and
of the harmonic tier, the motion map's study), makes a search problem or runs trials, or samples.
Its data records and plain helpers (webgear.physics.errors, fileio and units,
webgear.optimize.report_records, the stored motion map read back, the demo's sweep definitions in
webgear.physics.studies) stay allowed."""


def _imported(path: Path) -> set[str]:
    """``_imports`` and, for each ``from M import x``, ``M.x`` too (a forbidden function of an
    allowed module), and each attribute of an imported module the file uses (``import M as m``
    then ``m.x``: ``M.x``)."""
    out = _imports(path)
    tree = ast.parse(path.read_text(encoding="utf-8"))
    alias = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            out |= {f"{node.module}.{a.name}" for a in node.names}
            alias |= {a.asname or a.name: f"{node.module}.{a.name}" for a in node.names}
        elif isinstance(node, ast.Import):
            alias |= {a.asname: a.name for a in node.names if a.asname}
            alias |= {a.name.split(".")[0]: a.name.split(".")[0] for a in node.names if not a.asname}
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute):
            chain, v = [node.attr], node.value
            while isinstance(v, ast.Attribute):
                chain.append(v.attr)
                v = v.value
            if isinstance(v, ast.Name) and v.id in alias:
                out.add(".".join([alias[v.id], *reversed(chain)]))
    return out


def _solver_hits(names: set[str]) -> list[str]:
    return sorted({f for f in NO_SOLVER_IN_REPORTS for n in names if n == f or n.startswith(f + ".")})


def test_reports_call_no_solver():
    files = list((PKG / "reports").rglob("*.py"))
    assert len(files) > 10
    bad = {str(f.relative_to(ROOT)): hits for f in files if (hits := _solver_hits(_imported(f)))}
    assert not bad, f"webgear/reports/ must only read records and render, but imports: {bad}"


def test_the_solver_rule_sees_a_counter_example(tmp_path):
    """The check fails on a module that does what reports/ may not: each kind of forbidden import
    (plain, from-import, a submodule, a function-level one) is seen; allowed helpers are not."""
    bad = tmp_path / "bad.py"
    bad.write_text("import numpy\nimport SALib.sample.sobol\nfrom webgear.physics.errors import InputError\n"
                   "from webgear.optimize.report_records import SobolRecord\n"
                   "def f():\n    from webgear.physics.dynamics.sweep import sweep\n"
                   "    import optuna.visualization\n    from webgear.physics.evaluate import evaluate\n"
                   "    from webgear.optimize.problem import SearchProblem\n"
                   "    from webgear.physics.studies import DEMO_SWEEPS, make_csv\n"
                   "    from webgear.physics.motion_map import load_motion_map, run_motion_map\n"
                   "    from webgear.optimize.campaign_status import join_worker, read_run\n"
                   "import webgear.physics.motion_map as mm\nimport webgear.physics.studies\n"
                   "def g():\n    mm.run_motion_map('out')\n    webgear.physics.studies.make_missing('d')\n",
                   encoding="utf-8")
    assert _solver_hits(_imported(bad)) == ["SALib", "optuna", "webgear.optimize.campaign_status.join_worker",
                                            "webgear.optimize.problem", "webgear.physics.dynamics",
                                            "webgear.physics.evaluate", "webgear.physics.motion_map.run_motion_map",
                                            "webgear.physics.studies.make_csv", "webgear.physics.studies.make_missing"]
    ok = tmp_path / "ok.py"
    ok.write_text("from webgear.physics.fileio import read_json\nfrom webgear.physics.units import deg\n"
                  "from webgear.optimize.report_records import stored\nimport webgear.physics.errors\n"
                  "from webgear.physics.studies import DEMO_SWEEPS\n"
                  "from webgear.physics.motion_map import load_motion_map, regions\n"
                  "from webgear.optimize.campaign_status import read_run\n"
                  "import webgear.physics.motion_map as mm\nmm.load_motion_map('d')\n", encoding="utf-8")
    assert _solver_hits(_imported(ok)) == []


def _private_imports(path: Path) -> list[str]:
    """``from M import _x`` of a webgear module (relative or absolute): a private name used
    outside the module that owns it."""
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and (node.level > 0 or (node.module or "").startswith("webgear")):
            out += [f"{'.' * node.level}{node.module or ''}.{a.name}" for a in node.names
                    if a.name.startswith("_") and not a.name.startswith("__")]
    return out


@pytest.mark.parametrize("package", ["physics", "surrogates", "optimize", "reports", "cli"])
def test_no_private_name_is_imported_across_modules(package, tmp_path):
    files = list((PKG / package).rglob("*.py"))
    assert files, f"webgear/{package}/ is missing"
    bad = {str(f.relative_to(ROOT)): hits for f in files if (hits := _private_imports(f))}
    assert not bad, f"private names imported from another module (make them public where shared): {bad}"
    example = tmp_path / "x.py"
    example.write_text("from .results import _plain\nfrom webgear.optimize.select import pareto_order\n"
                       "from __future__ import annotations\n", encoding="utf-8")
    assert _private_imports(example) == [".results._plain"]
