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


def test_one_geometry_per_build_at_another_operating_point(counted):
    # a sweep's build: the design at another speed and power, checked again, its geometry derived once
    from dataclasses import replace
    base = shipped_design("located")
    op = replace(base.operating, speed_rpm=base.operating.speed_rpm * 0.8)
    counted.clear()
    model = build_model(base, operating=op, options=ModelOptions(mesh_reuse=True, bearing="short"))
    assert len(counted) == 1
    assert model.design.operating.speed_rpm == pytest.approx(0.8 * base.operating.speed_rpm)


def test_a_known_geometry_serves_only_a_pair_of_the_same_geometry(counted):
    from dataclasses import replace
    from webgear.physics.fit import geometry_of, known_geometry
    from webgear.physics.mesh.geometry import helical_geometry as real
    base = shipped_design("located")
    g = real(base.gear_pair)
    counted.clear()
    with known_geometry(base.gear_pair, g):
        # another timing error: the same geometry
        other_errors = base.updated({"gear_pair.errors.timing_error_m": 3e-6}).gear_pair
        assert geometry_of(other_errors) is g
        # another helix angle: its own
        steeper = replace(base.gear_pair, helix_angle_deg=base.gear_pair.helix_angle_deg + 1.0)
        assert geometry_of(steeper) is not g
    assert geometry_of(base.gear_pair) is not g          # outside the block: derived again
    assert len(counted) == 2                             # the steeper pair's and the last one


def test_one_geometry_per_design_check(counted):
    base = shipped_design("located")
    counted.clear()
    base.updated({"ring.thickness_m": base.ring.thickness_m * 1.01})
    assert len(counted) == 1


def test_one_geometry_per_point_in_the_batched_build(counted):
    from webgear.physics.dynamics.harmonic_build import build_models
    from webgear.physics.mesh.harmonics_table import harmonics_table
    base = shipped_design("located")
    options = ModelOptions(mesh_reuse=True, bearing="short")
    r = 0.5 * base.ring.outer_diameter_m
    table = harmonics_table(base, options, (r * 0.99, r * 1.01), (1500.0, 3500.0), n_radius=4, n_load=4)
    points = [{"ring.thickness_m": base.ring.thickness_m * (1 + 1e-3 * i)} for i in range(3)]
    counted.clear()
    models, _ = build_models(points, options, base, table)
    assert all(m.meshes[0].half.source == "table" for m in models)
    # the base's geometry, once: every point's check (design_of) and build take it (a space keeps the gear pair)
    assert len(counted) == 1 and counted[0] is base.gear_pair
