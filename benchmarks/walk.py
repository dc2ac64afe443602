"""How far a model build walks through the code: ``build_model(load_design("located"))`` traced.

    PYTHONPATH=. python benchmarks/walk.py [--against REV]
    PYTHONPATH=. python benchmarks/walk.py --tree DIR [--module-prefix webgear|physics]

The first form measures this tree and the tree of ``--against`` (default ``ace41c2^``, the layout
before the packages moved under ``webgear``), checked out into a temporary ``git worktree``
(removed at the end, on Ctrl-C too, and pruned), each in its own subprocess with ``PYTHONPATH``
that tree, and writes ``benchmarks/results/walk.json``. The second prints one tree's numbers;
``--module-prefix`` says where ``build_model`` and ``load_design`` live (``webgear``:
``webgear.physics...``; ``physics``: ``physics...``, the old layout), detected when left out.

A profiler (``sys.setprofile``, call events only) records every call of Python code whose file
lies in the project's packages (the tree's ``webgear/``, and in the old layout its top-level
``physics/``, ``surrogates/``, ``optimize/``, ``reports/`` too); a generator's or a
comprehension's resumption is not a new call (only its first call event counts). Three builds
are traced in one process: the first (it pays the lazy imports, whose module bodies count as
calls, and fills the per-process caches, the LTCA's among them), the second (the same build
warm: the headline numbers) and one with ``operating=`` given, as ``solve(operating=...)`` and
sweeps pass it (the design's operating point at 3/4 of its speed).

Definitions (``walk_counts``), over the sequence of the files of the call events:

* rooms: distinct project files entered;
* stays: maximal runs of consecutive call events in the same file (the sequence collapsed);
* returns: stays in a file entered before (and left since): stays - rooms;
* upward moves: transitions between consecutive stays whose target module lies in a layer
  listed earlier in ``LAYERS`` than the source's (towards the foundation; ``downward_moves`` and
  ``lateral_moves`` the others). ``LAYERS`` follows the data flow of docs/architecture.md
  (design file -> Design -> components -> Model -> solve -> surrogates -> optimize -> reports ->
  CLI), with the components (ring, groove, bodies, axial, mesh, bearing) as one layer of peers
  and the plain checks and file helpers below the design:
  0 foundation: physics.errors, argcheck, schema, tomlio, fileio, plugins;
  1 materials; 2 design: physics.design, fit, limits, arguments;
  3 components: physics.ring, ring_radial, ring_kernels, groove, axial, bodies, mesh/, bearing/;
  4 model: physics.dynamics/; 5 whole-design physics: every other physics module (evaluate,
  summary, statics_batch, ring_batch, studies, datagen, ...); 6 surrogates; 7 optimize;
  8 reports; 9 cli; 10 the front door (webgear/__init__.py, __main__.py);
* parent-package calls (the other reading of "upward"): calls whose callee module lies in a
  proper ancestor package of the package of the calling module (the nearest project frame up
  the stack), e.g. webgear.physics.dynamics.model -> webgear.physics.design;
* helical_geometry: calls of the function named ``helical_geometry``.

Static, over every ``.py`` of the tree's packages (``ast``): private names imported across modules,
``from X import _y`` (dunder names aside; relative imports resolved; imports inside functions
count) where X is another project module; ``_y`` is reported as a module where X._y is a file of
the tree (a private submodule) and as a name otherwise.

Beside them each build's record holds its stays by package (``stays_by_package``), its ten most
frequent moves between files (``top_moves``) and the callers of each helical_geometry call.

Targets stated for the warm build: under 35 stays; one helical_geometry per build; no private
name imported across modules.
"""

from __future__ import annotations

import ast
import json
import os
import subprocess
import sys
import tempfile
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OLD_PACKAGES = ("physics", "surrogates", "optimize", "reports", "webgear")
LAYERS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("foundation", ("webgear.physics.errors", "webgear.physics.argcheck", "webgear.physics.schema",
                    "webgear.physics.tomlio", "webgear.physics.fileio", "webgear.physics.plugins")),
    ("materials", ("webgear.physics.materials",)),
    ("design", ("webgear.physics.design", "webgear.physics.fit", "webgear.physics.limits",
                "webgear.physics.arguments")),
    ("components", ("webgear.physics.ring", "webgear.physics.ring_radial", "webgear.physics.ring_kernels",
                    "webgear.physics.groove", "webgear.physics.axial", "webgear.physics.bodies",
                    "webgear.physics.mesh", "webgear.physics.bearing")),
    ("model", ("webgear.physics.dynamics",)),
    ("whole-design physics", ("webgear.physics",)),
    ("surrogates", ("webgear.surrogates",)),
    ("optimize", ("webgear.optimize",)),
    ("reports", ("webgear.reports",)),
    ("cli", ("webgear.cli",)),
    ("front door", ("webgear",)),
)
"""The layer order of the upward moves (module docstring): a module belongs to the first layer
with a prefix it starts with (a prefix matches itself and its submodules)."""


def canonical(module: str) -> str:
    """A module's name in the current layout (``physics.x`` of the old one is ``webgear.physics.x``)."""
    head = module.split(".")[0]
    return module if head == "webgear" or head not in OLD_PACKAGES else "webgear." + module


def layer(module: str) -> int:
    """Index in ``LAYERS`` of a module (either layout)."""
    m = canonical(module)
    for i, (_, prefixes) in enumerate(LAYERS):
        if any(m == p or m.startswith(p + ".") for p in prefixes if p != "webgear"):
            return i
    return len(LAYERS) - 1   # webgear/__init__.py, __main__.py


def package_of(module: str, is_package: bool = False) -> str:
    return module if is_package else module.rpartition(".")[0]


def walk_counts(files: list[str], modules: dict[str, str] | None = None) -> dict:
    """rooms, stays, returns and the layer moves of a sequence of call events' files (module
    docstring). ``modules``: file -> module name (default: the file names are module names)."""
    modules = modules or {}
    stays = [f for i, f in enumerate(files) if i == 0 or files[i - 1] != f]
    mods = [modules.get(f, f) for f in stays]
    moves = [(layer(a), layer(b)) for a, b in zip(mods, mods[1:])]
    return {"calls": len(files), "rooms": len(set(files)), "stays": len(stays), "returns": len(stays) - len(set(stays)),
            "upward_moves": sum(b < a for a, b in moves), "downward_moves": sum(b > a for a, b in moves),
            "lateral_moves": sum(b == a for a, b in moves)}


def is_parent_call(caller: str, caller_is_package: bool, callee: str, callee_is_package: bool) -> bool:
    """The callee's package is a proper ancestor of the caller's package."""
    a, b = package_of(caller, caller_is_package), package_of(callee, callee_is_package)
    return bool(b) and a != b and a.startswith(b + ".")


class Tracer:
    """Call events of the project's code (``sys.setprofile``), with the nearest project caller."""

    GENERATOR_FLAGS = 0x20 | 0x80 | 0x200   # CO_GENERATOR, CO_COROUTINE, CO_ASYNC_GENERATOR

    def __init__(self, tree: Path, packages: tuple[str, ...]):
        self.roots = tuple(str((tree / p).resolve()) + os.sep for p in packages if (tree / p).is_dir())
        self.tree = str(tree.resolve()) + os.sep
        self.events: list[tuple[str, str, str | None, str | None]] = []   # file, function, caller's file, function
        self._started: dict[int, object] = {}
        self._files: dict[str, str | None] = {}   # code file name -> its real path when it is ours

    def _ours(self, filename: str) -> str | None:
        if filename not in self._files:
            real = os.path.realpath(filename)
            self._files[filename] = real if real.startswith(self.roots) else None
        return self._files[filename]

    def __call__(self, frame, event, arg):
        if event != "call":
            return
        code = frame.f_code
        path = self._ours(code.co_filename)
        if path is None:
            return
        if code.co_flags & self.GENERATOR_FLAGS:
            if id(frame) in self._started:
                return   # a resumption, not a call
            self._started[id(frame)] = frame   # kept alive, so its id is not reused while tracing
        up = frame.f_back
        while up is not None and self._ours(up.f_code.co_filename) is None:
            up = up.f_back
        self.events.append((path, code.co_name, None if up is None else self._ours(up.f_code.co_filename),
                            None if up is None else up.f_code.co_name))

    def run(self, fn):
        self.events, self._started = [], {}
        sys.setprofile(self)
        try:
            fn()
        finally:
            sys.setprofile(None)
        self._started = {}
        return self.events

    def module_is_package(self, module: str) -> bool:
        return any(Path(r).parent.joinpath(*module.split("."), "__init__.py").is_file() for r in self.roots)

    def module(self, filename: str) -> tuple[str, bool]:
        rel = Path(filename[len(self.tree):]).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            return ".".join(parts[:-1]), True
        return ".".join(parts), False


def trace_numbers(tracer: Tracer, events: list) -> dict:
    """``walk_counts`` of traced events, the parent-package calls and the helical_geometry calls."""
    files = [e[0] for e in events]
    modules = {f: tracer.module(f)[0] for f in set(files)}
    out = walk_counts(files, modules)
    parent = 0
    for f, _, caller, _ in events:
        if caller is not None:
            (a, ap), (b, bp) = tracer.module(caller), tracer.module(f)
            parent += is_parent_call(a, ap, b, bp)
    out["parent_package_calls"] = parent
    out["module_bodies"] = sum(e[1] == "<module>" for e in events)
    hg = [e for e in events if e[1] == "helical_geometry"]
    out["helical_geometry"] = len(hg)
    out["helical_geometry_callers"] = [None if c is None else f"{tracer.module(c)[0]}.{cn}" for _, _, c, cn in hg]
    out["rooms_list"] = sorted({tracer.module(f)[0] for f in files})
    stays = [modules[f] for i, f in enumerate(files) if i == 0 or files[i - 1] != f]
    out["stays_by_package"] = dict(Counter(package_of(m, tracer.module_is_package(m)) for m in stays).most_common())
    out["top_moves"] = [f"{a} -> {b}: {n}" for (a, b), n in Counter(zip(stays, stays[1:])).most_common(10)]
    return out


def _module_files(tree: Path, packages: tuple[str, ...]) -> dict[str, tuple[Path, bool]]:
    mods = {}
    for p in packages:
        for f in sorted((tree / p).rglob("*.py")) if (tree / p).is_dir() else []:
            parts = list(f.relative_to(tree).with_suffix("").parts)
            ispkg = parts[-1] == "__init__"
            mods[".".join(parts[:-1] if ispkg else parts)] = (f, ispkg)
    return mods


def private_imports(tree: Path, packages: tuple[str, ...]) -> list[dict]:
    """Every ``from X import _y`` of the tree's packages where X is another project module (module
    docstring)."""
    mods = _module_files(tree, packages)
    heads = {m.split(".")[0] for m in mods}
    out = []
    for m, (f, ispkg) in mods.items():
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if not isinstance(node, ast.ImportFrom):
                continue
            if node.level:
                base = m.split(".") if ispkg else m.split(".")[:-1]
                base = base[:len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] not in heads or target == m:
                continue
            for a in node.names:
                n = a.name
                if n.startswith("_") and not (n.startswith("__") and n.endswith("__")):
                    kind = "module" if f"{target}.{n}" in mods else "name"
                    out.append({"module": m, "imports": n, "from": target, "kind": kind, "line": node.lineno})
    return out


def detect_prefix(tree: Path) -> str:
    return "webgear" if (tree / "webgear" / "physics").is_dir() else "physics"


def child(tree: Path, prefix: str) -> dict:
    """One tree's numbers (run with ``PYTHONPATH`` = that tree)."""
    import importlib
    base = "webgear.physics" if prefix == "webgear" else "physics"
    packages = ("webgear",) if prefix == "webgear" else OLD_PACKAGES
    model_module = importlib.import_module(f"{base}.dynamics.model")
    if not Path(model_module.__file__).resolve().is_relative_to(tree):
        raise SystemExit(f"{base} was imported from {model_module.__file__}, not from {tree}: "
                         f"run with PYTHONPATH={tree}")
    build_model = model_module.build_model
    load_design = importlib.import_module(f"{base}.design").load_design
    tracer = Tracer(tree, packages)
    d = load_design("located")
    slower = d.updated({"operating.speed_rpm": 0.75 * d.operating.speed_rpm}).operating
    first = trace_numbers(tracer, tracer.run(lambda: build_model(d)))
    warm = trace_numbers(tracer, tracer.run(lambda: build_model(d)))
    with_op = trace_numbers(tracer, tracer.run(lambda: build_model(d, operating=slower)))
    priv = private_imports(tree, packages)
    return {"tree": str(tree), "module_prefix": prefix, "packages": list(packages),
            "build_model": f"{base}.dynamics.model.build_model", "load_design": f"{base}.design.load_design",
            "first_build": first, "warm_build": warm,
            "operating_given": {"operating": f"the design's at speed_rpm {slower.speed_rpm:g} (3/4 of its own)",
                                **with_op},
            "private_imports": {"count": len(priv), "names": sum(p["kind"] == "name" for p in priv),
                                "modules": sum(p["kind"] == "module" for p in priv), "list": priv}}


def _spawn(tree: Path, prefix: str | None = None) -> dict:
    cmd = [sys.executable, str(Path(__file__).resolve()), "--tree", str(tree)]
    if prefix:
        cmd += ["--module-prefix", prefix]
    env = {**os.environ, "PYTHONPATH": str(tree), "NUMBA_CACHE_DIR": tempfile.mkdtemp(prefix="webgear-walk-numba-")}
    try:
        p = subprocess.run(cmd, env=env, cwd=str(tree), capture_output=True, text=True)
    finally:
        import shutil
        shutil.rmtree(env["NUMBA_CACHE_DIR"], ignore_errors=True)
    if p.returncode != 0:
        raise RuntimeError(f"the walk of {tree} failed:\n{p.stderr[-4000:]}")
    return json.loads(p.stdout)


def targets(warm: dict, with_op: dict, priv: dict) -> dict:
    return {"build_under_35_stays": warm["stays"] < 35,
            "one_helical_geometry_per_build": warm["helical_geometry"] == 1 and with_op["helical_geometry"] == 1,
            "no_private_name_imported_across_modules": priv["count"] == 0}


def _git(*args: str) -> str:
    return subprocess.run(["git", "-C", str(ROOT), *args], check=True, capture_output=True, text=True).stdout.strip()


def measure(against: str) -> dict:
    import shutil
    rev = _git("rev-parse", "--verify", against + "^{commit}")
    tmp = Path(tempfile.mkdtemp(prefix="webgear-walk-"))
    base = tmp / "before"
    try:
        _git("worktree", "add", "--detach", str(base), rev)
        now = _spawn(ROOT)
        before = _spawn(base)
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(base)], capture_output=True)
        shutil.rmtree(tmp, ignore_errors=True)
        subprocess.run(["git", "-C", str(ROOT), "worktree", "prune"], capture_output=True)
    before["tree"] = f"{against} ({rev[:12]}, a temporary worktree)"
    now["tree"] = f"this tree ({_git('rev-parse', 'HEAD')[:12]})"
    for t in (now, before):
        t["targets_met"] = targets(t["warm_build"], t["operating_given"], t["private_imports"])
    return {"call": "build_model(load_design('located'))", "against": against, "against_commit": rev,
            "definitions": "Over " + " ".join(__doc__.split("Definitions (``walk_counts``), over", 1)[1]
                                              .split("Targets stated", 1)[0].split()),
            "layers": [{"layer": i, "name": n, "prefixes": list(p)} for i, (n, p) in enumerate(LAYERS)],
            "targets": "warm build under 35 stays; one helical_geometry per build; no private name imported "
                       "across modules",
            "now": now, "before": before}


def main() -> None:
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--against", default="ace41c2^", help="the other tree's revision (default ace41c2^)")
    ap.add_argument("--tree", type=Path, help="measure this tree alone (run with PYTHONPATH=DIR) and print JSON")
    ap.add_argument("--module-prefix", choices=("webgear", "physics"), help="the tree's layout (default: detected)")
    ap.add_argument("--out", default="walk", help="results/NAME.json")
    args = ap.parse_args()
    if args.tree is not None:
        tree = args.tree.resolve()
        print(json.dumps(child(tree, args.module_prefix or detect_prefix(tree)), indent=2))
        return
    sys.path.insert(0, str(ROOT))
    from benchmarks._harness import write
    write(args.out, measure(args.against))


if __name__ == "__main__":
    main()
