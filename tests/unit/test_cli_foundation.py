"""CLI of the foundation: design show/check/init, materials, ring compare; errors exit 2."""

import json
import math

import pytest
from numpy.testing import assert_allclose

from webgear.physics.design import Design
from webgear.physics.materials import builtin_materials
from webgear.physics.ring import torsional_stiffness_exact
from webgear.cli.main import main

REQUIRED = ["ring.axial_stiffness_N_per_m", "ring.torsional_stiffness_Nm_per_rad", "ring.bending_stiffness_N_per_m",
            "ring.static_windup_deg", "ring.max_shear_stress_Pa", "groove.pinion.torsional_stiffness_Nm_per_rad",
            "groove.gear.torsional_stiffness_Nm_per_rad"]


def _run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_design_show_json_keys_and_hand_values(capsys):
    code, out, _ = _run(capsys, "design", "show", "reference", "--json")
    assert code == 0
    data = json.loads(out)
    for dotted in REQUIRED:
        node = data
        for part in dotted.split("."):
            node = node[part]
        assert isinstance(node, float) and node > 0, dotted
    assert data["design"]["ring"]["material"] == "silicone_rubber"
    # values by hand (gear_steel G = E / (2 (1 + nu)) = 206e9 / 2.6; grooves 15 mm long):
    # groove torsion G J / L, pinion solid d 30 mm: J = pi 0.03^4 / 32; gear d 50 / bore 20 mm
    # (rtol 1e-12: the same closed form, evaluated in another order)
    G = 206e9 / 2.6
    assert_allclose(data["groove"]["pinion"]["torsional_stiffness_Nm_per_rad"], G * math.pi * 0.03 ** 4 / 32 / 0.015,
                    rtol=1e-12)
    assert_allclose(data["groove"]["gear"]["torsional_stiffness_Nm_per_rad"],
                    G * math.pi * (0.05 ** 4 - 0.02 ** 4) / 32 / 0.015, rtol=1e-12)
    # loads: T_in = 1e5 W / (8000 rpm * 2 pi / 60) = 119.366 N m; one ring carries T_in * 34 / 25 / 2
    T_ring = 1e5 / (8000 * 2 * math.pi / 60) * 34 / 25 / 2
    assert_allclose(data["loads"]["input_torque_Nm"], 119.36621, rtol=1e-7)
    assert_allclose(data["ring"]["torque_Nm"], T_ring, rtol=1e-12)
    # wind-up T / k_t with k_t from the closed form of the cone's torsion integral (rtol 1e-9: the
    # summary's k_t is the 24-node quadrature, exact to ~1e-12, see test_ring_limits)
    # reference ring: L 15 mm, small-end bore d0 48 mm, wall h 5 mm, cone 3 deg: rho_big = 24 mm + L tan 3
    k_t = torsional_stiffness_exact(0.015, 0.024 + 0.015 * math.tan(math.radians(3.0)), 0.005, math.radians(3.0),
                                    builtin_materials()["silicone_rubber"].G)
    assert_allclose(data["ring"]["static_windup_deg"], math.degrees(T_ring / k_t), rtol=1e-9)
    # peak torsional shear stress T r_o / J at the small end of the cone: r_i = 24 mm, r_o = 29 mm
    assert_allclose(data["ring"]["max_shear_stress_Pa"],
                    T_ring * 0.029 / (math.pi / 2 * (0.029 ** 4 - 0.024 ** 4)), rtol=1e-12)


def test_design_show_table(capsys):
    code, out, _ = _run(capsys, "design", "show")
    assert code == 0 and "static_windup_deg" in out and "N m/rad" in out and "warning: ring shear stress" in out


def test_set_override(capsys):
    code, out, _ = _run(capsys, "design", "show", "--set", "ring.material=spring_steel", "--json")
    assert code == 0 and json.loads(out)["ring"]["material"] == "spring_steel"


def test_check_good_and_bad(capsys, tmp_path):
    assert _run(capsys, "design", "check", "reference")[0] == 0
    bad = tmp_path / "bad.toml"
    from webgear.physics.design import reference_design
    bad.write_text(reference_design().to_toml().replace("thickness_m = 0.005", "thickness_m = -0.005"))
    code, out, err = _run(capsys, "design", "check", str(bad))
    assert code == 2 and out == ""
    assert err.strip().splitlines() == [f"webgear: error: {bad}: ring.thickness_m = -0.005 m: must be > 0"]
    assert "Traceback" not in err


def test_missing_file_one_line(capsys, tmp_path):
    code, _, err = _run(capsys, "design", "show", str(tmp_path / "none.toml"))
    assert code == 2 and len(err.strip().splitlines()) == 1


def test_init_writes_and_refuses_overwrite(capsys, tmp_path):
    out = tmp_path / "mine.toml"
    assert _run(capsys, "design", "init", str(out), "--name", "mine")[0] == 0
    assert Design.from_toml(out).meta.name == "mine"
    code, _, err = _run(capsys, "design", "init", str(out))
    assert code == 2 and "exists already" in err


def test_materials_json(capsys):
    code, out, _ = _run(capsys, "materials", "--json")
    names = {m["name"] for m in json.loads(out)["materials"]}
    assert code == 0 and {"beryllium_copper", "ni40cr20co20mo", "spring_steel", "silicone_rubber"} <= names


def test_ring_compare_json(capsys):
    code, out, _ = _run(capsys, "ring", "compare", "--json", "--materials", "spring_steel", "rigid")
    rings = json.loads(out)["rings"]
    assert code == 0 and rings["rigid"]["rigid"] is True
    assert rings["spring_steel"]["torsional_stiffness_Nm_per_rad"] > 1e6


def test_argparse_errors_exit_2(capsys):
    with pytest.raises(SystemExit) as info:
        main(["design", "frobnicate"])
    assert info.value.code == 2
