"""benchmarks/walk.py's counting: rooms, stays, returns and layer moves of a call sequence, the
parent-package calls, the tracer on a tiny package and the private imports across modules."""

import sys
import textwrap

from benchmarks.walk import Tracer, canonical, is_parent_call, layer, private_imports, trace_numbers, walk_counts

PHYS = "webgear.physics"


def test_rooms_stays_and_returns_of_a_synthetic_sequence():
    # a a b b a c a: stays a | b | a | c | a -> 5 stays in 3 rooms, 2 of them returns to a
    seq = [f"{PHYS}.{x}" for x in "aabbaca"]
    got = walk_counts(seq)
    assert (got["calls"], got["rooms"], got["stays"], got["returns"]) == (7, 3, 5, 2)
    assert walk_counts([])["stays"] == 0
    one = walk_counts([f"{PHYS}.design"] * 4)
    assert (one["rooms"], one["stays"], one["returns"], one["lateral_moves"]) == (1, 1, 0, 0)


def test_layer_moves_follow_the_stated_order():
    # model -> mesh (earlier layer: up), mesh -> bearing (same layer), bearing -> design (up),
    # design -> model (down), model -> surrogates (down)
    seq = [f"{PHYS}.dynamics.model", f"{PHYS}.mesh.geometry", f"{PHYS}.bearing.reynolds", f"{PHYS}.design",
           f"{PHYS}.dynamics.statics", "webgear.surrogates.bearing"]
    got = walk_counts(seq)
    assert (got["upward_moves"], got["lateral_moves"], got["downward_moves"]) == (2, 1, 2)
    assert layer(f"{PHYS}.errors") < layer(f"{PHYS}.materials") < layer(f"{PHYS}.design") \
        < layer(f"{PHYS}.ring") == layer(f"{PHYS}.mesh.tooth") < layer(f"{PHYS}.dynamics.plan") \
        < layer(f"{PHYS}.evaluate") < layer("webgear.optimize.search") < layer("webgear.cli.main") < layer("webgear")


def test_the_old_layout_maps_onto_the_same_layers():
    assert canonical("physics.mesh.geometry") == f"{PHYS}.mesh.geometry"
    assert canonical("webgear.cli.main") == "webgear.cli.main"
    assert layer("physics.dynamics.model") == layer(f"{PHYS}.dynamics.model")


def test_parent_package_calls():
    assert is_parent_call(f"{PHYS}.dynamics.model", False, f"{PHYS}.design", False)
    assert is_parent_call(f"{PHYS}.dynamics.model", False, "webgear", True)       # the front door's package
    assert not is_parent_call(f"{PHYS}.dynamics.model", False, f"{PHYS}.dynamics.elements", False)
    assert not is_parent_call(f"{PHYS}.design", False, f"{PHYS}.dynamics.model", False)
    assert not is_parent_call(f"{PHYS}.mesh.geometry", False, f"{PHYS}.bearing.reynolds", False)


FIXTURE = "walk_fixture_pkg"


def _package(tmp_path):
    pkg = tmp_path / FIXTURE
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "base.py").write_text(textwrap.dedent("""
        def helical_geometry():
            return sum(i for i in range(3))

        def _hidden():
            return 1
    """))
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "sub" / "_impl.py").write_text("X = 1\n")
    (pkg / "sub" / "top.py").write_text(textwrap.dedent("""
        from ..base import helical_geometry, _hidden
        from . import _impl
        from ._impl import X as _X

        def _own():
            return 0

        def build():
            return helical_geometry() + helical_geometry() + _own() + _hidden()
    """))
    return pkg


def test_the_tracer_counts_calls_of_the_package_alone(tmp_path, monkeypatch):
    _package(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        from walk_fixture_pkg.sub.top import build
        tr = Tracer(tmp_path, (FIXTURE,))
        got = trace_numbers(tr, tr.run(build))
    finally:
        for m in [m for m in sys.modules if m.split(".")[0] == FIXTURE]:
            del sys.modules[m]
    # build | helical_geometry, genexpr (its 3 resumptions are not calls) | ... : files top, base, base,
    # base, base, top, base
    names = [e[1] for e in tr.events]
    assert names == ["build", "helical_geometry", "<genexpr>", "helical_geometry", "<genexpr>", "_own", "_hidden"]
    assert (got["calls"], got["rooms"], got["stays"], got["returns"]) == (7, 2, 4, 2)
    assert got["helical_geometry"] == 2
    assert got["helical_geometry_callers"] == [f"{FIXTURE}.sub.top.build"] * 2
    # top (.sub) calls base (the package above): 3 calls into the parent package (the genexprs are base's own)
    assert got["parent_package_calls"] == 3
    assert got["rooms_list"] == [f"{FIXTURE}.base", f"{FIXTURE}.sub.top"]


def test_private_imports_across_modules(tmp_path):
    pkg = _package(tmp_path)
    got = sorted((p["module"], p["imports"], p["from"], p["kind"]) for p in private_imports(tmp_path, (FIXTURE,)))
    # _X is a public name bound to a private alias: not a private import
    assert got == [(f"{FIXTURE}.sub.top", "_hidden", f"{FIXTURE}.base", "name"),
                   (f"{FIXTURE}.sub.top", "_impl", f"{FIXTURE}.sub", "module")]
    (pkg / "sub" / "top.py").write_text("from .. import base\nfrom .top import _self\n")
    assert private_imports(tmp_path, (FIXTURE,)) == []
