"""``ring.load_path``: a plain, validated design value that every consumer follows."""

import json
import tomllib

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.design import LOAD_PATHS, Design
from webgear.physics.dynamics import dofs
from webgear.physics.dynamics.components import LinearBearing
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.settings import ModelOptions
from webgear.physics.errors import DesignError
from webgear.physics.ring import ring_stiffness
from webgear.physics.ring_radial import radial_max_shear_stress
from webgear.physics.space import Categorical, Continuous, DesignSpace
from webgear.physics.summary import design_summary
from webgear.cli.main import main

FAST = ModelOptions(mesh="contact_line", bearing=LinearBearing(((3e8, 0.0), (0.0, 3e8)), ((2e4, 0.0), (0.0, 2e4))))


def _run(capsys, *argv):
    code = main(list(argv))
    return code, capsys.readouterr()


def test_default_is_the_seeds_axial_path_and_round_trips(ref, tmp_path):
    assert ref.ring.load_path == "axial" and LOAD_PATHS == ("axial", "radial")
    rad = ref.updated({"ring.load_path": "radial"})
    text = rad.to_toml()
    assert 'load_path = "radial"' in text
    back = Design.from_dict(tomllib.loads(text))
    assert back == rad and back.ring.load_path == "radial"
    rad.to_toml(tmp_path / "r.toml")
    assert Design.from_toml(tmp_path / "r.toml") == rad


@pytest.mark.parametrize("bad", ["sideways", "", 1])
def test_bad_load_path_is_a_design_error(ref, bad):
    with pytest.raises(DesignError, match="ring.load_path"):
        ref.updated({"ring.load_path": bad})


def test_radial_layer_must_fit_between_rim_and_web(ref):
    # the layer is bonded inside the rim's bore: it cannot be longer than the rim (20 mm)
    with pytest.raises(DesignError, match="ring.length_m = 0.025 m: must be <= the rim width"):
        ref.updated({"ring.load_path": "radial", "ring.length_m": 0.025})
    # ... and onto a web hub outside the web's 40 mm journal
    with pytest.raises(DesignError, match="ring.min_aperture_m = 0.04 m: must exceed the web journal"):
        ref.updated({"ring.load_path": "radial", "ring.min_aperture_m": 0.040})
    # the same geometry is fine on the axial path (a tube loaded end to end)
    assert ref.updated({"ring.length_m": 0.025}).ring.load_path == "axial"


def test_summary_follows_the_path(ref):
    ax = design_summary(ref)["ring"]
    d = ref.updated({"ring.load_path": "radial"})
    rad = design_summary(d)["ring"]
    k = ring_stiffness(d.ring, d.ring_material)
    assert rad["load_path"] == "radial" and ax["load_path"] == "axial"
    assert_allclose(rad["torsional_stiffness_Nm_per_rad"], k.torsional_Nm_per_rad, rtol=0)
    assert_allclose(rad["lateral_stiffness_N_per_m"], k.radial_N_per_m, rtol=0)
    assert_allclose(np.radians(rad["static_windup_deg"]), rad["torque_Nm"] / k.torsional_Nm_per_rad, rtol=1e-14)
    assert_allclose(rad["max_shear_stress_Pa"], radial_max_shear_stress(d.ring, rad["torque_Nm"]), rtol=0)
    assert_allclose(rad["shear_stress_margin"], 1e6 / rad["max_shear_stress_Pa"] - 1, rtol=1e-14)
    assert rad["static_windup_deg"] < ax["static_windup_deg"] / 8  # 9 times stiffer in torsion
    assert "bending_stiffness_N_per_m" not in rad and "bending_stiffness_N_per_m" in ax
    # the axial path's numbers are unchanged by the new key (golden values of test_ring_limits)
    assert_allclose(ax["torsional_stiffness_Nm_per_rad"], 83.81791448519799, rtol=1e-9)


def test_dynamics_uses_the_chosen_paths_springs(ref):
    d = ref.updated({"ring.load_path": "radial"})
    m = build_model(d, options=FAST)
    k = ring_stiffness(d.ring, d.ring_material)
    D = dofs.dof
    for ax, kk in (("x", k.radial_N_per_m), ("z", k.axial_N_per_m), ("theta", k.torsional_Nm_per_rad)):
        assert_allclose(-m.K0[D("g1", ax), D("eg1", ax)], kk, rtol=1e-12)
    # and the static wind-up the model finds is the summary's
    assert_allclose(np.degrees(np.abs(m.static["ring_windup_rad"])),
                    design_summary(d)["ring"]["static_windup_deg"], rtol=1e-6)


def test_design_space_takes_the_load_path_as_a_categorical(ref):
    space = DesignSpace([Continuous("ring.thickness_m", 0.003, 0.006, unit="m"),
                         Categorical("ring.load_path", LOAD_PATHS)])
    assert space.values_of(ref)["ring.load_path"] == "axial"
    d = space.apply(ref, {"ring.thickness_m": 0.004, "ring.load_path": "radial"})
    assert d.ring.load_path == "radial"
    X = space.encode({"ring.thickness_m": [0.004, 0.005], "ring.load_path": ["axial", "radial"]})
    assert_allclose(X[:, 1:], [[1, 0], [0, 1]], rtol=0)
    assert list(space.decode(X)["ring.load_path"]) == ["axial", "radial"]


def test_ring_compare_shows_both_paths(capsys):
    code, out = _run(capsys, "ring", "compare", "--materials", "silicone_rubber", "spring_steel")
    assert code == 0 and "load path 'axial' (the design's)" in out.out and "load path 'radial'" in out.out
    code, out = _run(capsys, "ring", "compare", "--json", "--materials", "silicone_rubber")
    data = json.loads(out.out)
    paths = data["load_paths"]
    ratio = (paths["radial"]["rings"]["silicone_rubber"]["torsional_stiffness_Nm_per_rad"]
             / paths["axial"]["rings"]["silicone_rubber"]["torsional_stiffness_Nm_per_rad"])
    assert 8 < ratio < 10 and data["rings"] == paths["axial"]["rings"]
    # a path the geometry cannot take is reported, not fatal; naming it for the design is exit 2
    code, out = _run(capsys, "ring", "compare", "--json", "--set", "ring.length_m=0.025")
    assert code == 0 and json.loads(out.out)["load_paths"]["radial"]["fits"] is False
    code, out = _run(capsys, "ring", "compare", "--set", "ring.length_m=0.025", "--set", "ring.load_path=radial")
    assert code == 2 and "ring.length_m" in out.err


def test_design_show_lists_the_path(capsys):
    code, out = _run(capsys, "design", "show", "--set", "ring.load_path=radial", "--json")
    data = json.loads(out.out)
    assert code == 0 and data["design"]["ring"]["load_path"] == "radial"
    assert data["ring"]["tilting_stiffness_Nm_per_rad"] > 0
    code, out = _run(capsys, "design", "show", "--set", "ring.load_path=sideways")
    assert code == 2 and "ring.load_path" in out.err
