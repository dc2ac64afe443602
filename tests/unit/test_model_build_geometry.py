"""A model build computes the design's derived geometry (``helical_geometry``) once and hands it in."""

import sys

import pytest

import webgear.physics.mesh.geometry as geometry
from webgear.physics.design import shipped_design
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.settings import ModelOptions


@pytest.fixture
def counted(monkeypatch):
    """Every module's name for ``helical_geometry`` replaced by a wrapper that counts its calls."""
    import webgear.physics.mesh.reuse  # noqa: F401  (every module a build can enter is loaded)
    import webgear.physics.mesh.stiffness  # noqa: F401
    real = geometry.helical_geometry
    calls = []

    def wrapper(pair):
        calls.append(pair)
        return real(pair)

    for mod in list(sys.modules.values()):
        if getattr(mod, "__name__", "").startswith("webgear") and getattr(mod, "helical_geometry", None) is real:
            monkeypatch.setattr(mod, "helical_geometry", wrapper)
    return calls


@pytest.mark.parametrize("options", [ModelOptions(), ModelOptions(mesh_reuse=True, bearing="short"),
                                     ModelOptions(mesh="contact_line", bearing="short")])
def test_one_geometry_per_build(counted, options):
    base = shipped_design("located")
    # a ring of its own, so that the build runs its own tooth contact analysis (not the process's cache)
    design = base.updated({"ring.thickness_m": base.ring.thickness_m * 1.0123, "groove.gear.bore_m": 0.0117})
    counted.clear()
    model = build_model(design, options=options)
    assert len(counted) == 1
    assert counted[0] is design.gear_pair
    assert model.static is not None


def test_one_geometry_per_design_check(counted):
    base = shipped_design("located")
    counted.clear()
    base.updated({"ring.thickness_m": base.ring.thickness_m * 1.01})
    assert len(counted) == 1
