"""The engineering materials between rubber and metals, the physical flag and the search catalogue.

Each new material's numbers are checked against the published values or derivations named in
its ``source`` (tolerance stated beside each), and its ring in the located design against an
independent closed form of the conical ring's torsion.
"""

import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.design import shipped_design
from webgear.physics.errors import DesignError, InputError
from webgear.physics.materials import (Material, builtin_materials, library, load_materials, material_from_table,
                               search_catalogue)
from webgear.physics.summary import ring_summary

NEW = ("polyurethane_93a", "peek", "glass_epoxy_qi", "ti6al4v")
LIB = builtin_materials()
SPEC = Path(__file__).resolve().parents[2] / "datasets" / "specs" / "web_design.toml"

# Physical ranges of each material class, from the sources cited in webgear/physics/materials.py:
# (E Pa, nu, rho kg/m^3, damping ratio, allowable shear stress Pa)
RANGES = {
    "polyurethane_93a": ((20e6, 45e6), (0.49, 0.4999), (1100, 1250), (0.05, 0.15), (2e6, 10e6)),  # 90-95 A
    "peek": ((3.5e9, 4.1e9), (0.38, 0.42), (1260, 1320), (0.02, 0.03), (20e6, 35e6)),
    "glass_epoxy_qi": ((15e9, 25e9), (0.25, 0.32), (1700, 2100), (0.02, 0.03), (25e6, 50e6)),
    "ti6al4v": ((110e9, 117e9), (0.31, 0.35), (4400, 4450), (0.01, 0.03), (200e6, 280e6)),
}


@pytest.mark.parametrize("name", NEW)
def test_new_material_consistent_sourced_physical(name):
    m = LIB[name]
    assert_allclose(m.G, m.E / (2 * (1 + m.nu)), rtol=1e-12)  # isotropic identity, to rounding
    assert len(m.source) > 100 and m.physical and m.unphysical_reason == ""
    for value, (lo, hi) in zip((m.E, m.nu, m.rho, m.damping_ratio, m.allowable_shear_stress_Pa), RANGES[name]):
        assert lo <= value <= hi, (name, value, lo, hi)


def test_glass_epoxy_from_lamina_invariants():
    """Quasi-isotropic laminate of Scotchply 1002 (Tsai & Hahn 1980) by the Tsai-Pagano invariants."""
    E1, E2, G12, n12, Y = 38.6e9, 8.27e9, 4.14e9, 0.26, 31e6
    d = 1 - n12 ** 2 * E2 / E1
    Q11, Q22, Q12, Q66 = E1 / d, E2 / d, n12 * E2 / d, G12
    U1 = (3 * Q11 + 3 * Q22 + 2 * Q12 + 4 * Q66) / 8
    U4 = (Q11 + Q22 + 6 * Q12 - 4 * Q66) / 8
    m = LIB["glass_epoxy_qi"]
    # stored to 4 digits: rtol 5e-4
    assert_allclose([m.E, m.nu, m.G], [(U1 ** 2 - U4 ** 2) / U1, U4 / U1, (U1 - U4) / 2], rtol=5e-4)
    # first-ply failure in in-plane shear tau: the -45 ply sees sigma_2 = (Q22 - Q12) gamma / 2 = Y,
    # gamma = tau / G; the allowable is half of it, stored to 2 digits (rtol 1e-2)
    tau_fpf = Y * ((U1 - U4) / 2) / ((Q22 - Q12) / 2)
    assert_allclose(tau_fpf, 74.6e6, rtol=1e-3)
    assert_allclose(m.allowable_shear_stress_Pa, 0.5 * tau_fpf, rtol=1e-2)


def test_metal_and_peek_allowables_half_torsional_yield():
    # 0.5 sigma_y / sqrt(3): Ti-6Al-4V 828 MPa (ASTM B265 grade 5 minimum), PEEK 98 MPa (Victrex 450G);
    # stored to 3 digits (rtol 1e-3)
    assert_allclose(LIB["ti6al4v"].allowable_shear_stress_Pa, 0.5 * 828e6 / math.sqrt(3), rtol=1e-3)
    assert_allclose(LIB["peek"].allowable_shear_stress_Pa, 0.5 * 98e6 / math.sqrt(3), rtol=1e-3)
    # the derived Ti shear modulus against the MMPDS handbook value 42.7 GPa (rtol 1e-2)
    assert_allclose(LIB["ti6al4v"].G, 42.7e9, rtol=1e-2)


def test_polyurethane_from_hardness_bulk_modulus_rebound():
    m = LIB["polyurethane_93a"]
    shore = 93.0
    gent = 0.0981 * (56 + 7.62336 * shore) / (0.137505 * (254 - 2.54 * shore)) * 1e6  # Gent (1958), Pa
    assert_allclose(m.E, gent, rtol=0.03)  # 30 MPa used for 30.7 MPa
    # nu = 0.5 - E / (6 K) for a bulk modulus K of 2 to 3 GPa
    assert 0.5 - m.E / (6 * 2e9) <= m.nu <= 0.5 - m.E / (6 * 3e9)
    # xi = tan(delta) / 2, tan(delta) = -ln(R) / pi, rebound R = 53 % (rtol 2e-2)
    assert_allclose(m.damping_ratio, -math.log(0.53) / (2 * math.pi), rtol=2e-2)
    # allowable at the 0.5 design shear strain (stored to 2 digits, rtol 2e-3)
    assert_allclose(m.allowable_shear_stress_Pa, 0.5 * m.G, rtol=2e-3)


def test_new_materials_against_the_design_space_ranges():
    """The virtual-material ranges of the response design space (web_design.toml) cover PEEK, the
    laminate and Ti-6Al-4V in every property; the polyurethane's nu = 0.498 lies above its 0.49."""
    v = tomllib.loads(SPEC.read_text(encoding="utf-8"))["variables"]
    rng = lambda key: (v[f"material.{key}"]["low"], v[f"material.{key}"]["high"])
    for name in NEW:
        m = LIB[name]
        values = {"youngs_modulus_Pa": m.E, "density_kg_per_m3": m.rho, "damping_ratio": m.damping_ratio,
                  "allowable_shear_strain": m.allowable_shear_stress_Pa / m.G, "poisson_ratio": m.nu}
        for key, value in values.items():
            lo, hi = rng(key)
            if name == "polyurethane_93a" and key == "poisson_ratio":
                continue  # reported, not asserted: the spec's bound may move
            assert lo <= value <= hi, (name, key, value, lo, hi)


# --- the physical flag and the search catalogue ----------------------------------------------

def test_catalogue_excludes_the_as_printed_alloy_by_default():
    cat = search_catalogue()
    assert "ni40cr20co20mo" not in cat and "ni40cr20co20mo_physical" in cat
    assert set(NEW) <= set(cat)
    assert set(search_catalogue(include_unphysical=True)) == set(library())
    assert not LIB["ni40cr20co20mo"].physical and "1.95 GPa" in LIB["ni40cr20co20mo"].unphysical_reason
    assert [n for n, m in LIB.items() if not m.physical] == ["ni40cr20co20mo"]
    with pytest.raises(InputError, match="include_unphysical"):
        search_catalogue(include_unphysical="yes")


def _user(tmp_path, extra=""):
    f = tmp_path / "m.toml"
    f.write_text('[materials.nbr]\ndensity_kg_per_m3 = 1200\nshear_modulus_Pa = 1.0e6\npoisson_ratio = 0.49\n'
                 'damping_ratio = 0.1\nallowable_shear_stress_Pa = 5e5\nsource = "test"\n' + extra)
    return load_materials(str(f))


def test_catalogue_includes_user_materials_no_shadowing(tmp_path):
    mats = _user(tmp_path, '[materials.fantasy]\ndensity_kg_per_m3 = 100\nyoungs_modulus_Pa = 1e6\n'
                           'poisson_ratio = 0.3\nallowable_shear_stress_Pa = 1e9\nphysical = false\n'
                           'unphysical_reason = "a test of the flag"\n')
    cat = search_catalogue(mats)
    assert "nbr" in cat and "fantasy" not in cat and "ni40cr20co20mo" not in cat
    assert "fantasy" in search_catalogue(mats, include_unphysical=True)
    with pytest.raises(DesignError, match="shadows a built-in"):
        search_catalogue({"peek": mats["nbr"]})
    # a design's own [materials.*] tables are the catalogue's user part
    d = shipped_design("located").updated({"materials": {k: m.to_dict() for k, m in mats.items()}})
    assert set(search_catalogue(d.materials)) == set(search_catalogue()) | {"nbr"}
    assert d.materials["fantasy"].to_dict()["physical"] is False  # the flag round-trips


@pytest.mark.parametrize("table, match", [
    ({"physical": False}, "unphysical_reason.*required"),
    ({"physical": False, "unphysical_reason": "  "}, "unphysical_reason.*required"),
    ({"physical": "no", "unphysical_reason": "x"}, "physical = 'no'.*true or false"),
    ({"unphysical_reason": "why"}, "only with physical = false"),
])
def test_physical_flag_validated(table, match):
    base = {"density_kg_per_m3": 1000.0, "youngs_modulus_Pa": 1e9, "poisson_ratio": 0.3,
            "allowable_shear_stress_Pa": 1e7}
    with pytest.raises(DesignError, match=match):
        material_from_table("x", {**base, **table})


def test_physical_flag_typo_suggests():
    with pytest.raises(DesignError, match="did you mean 'physical'"):
        material_from_table("x", {"density_kg_per_m3": 1000.0, "youngs_modulus_Pa": 1e9, "poisson_ratio": 0.3,
                                  "allowable_shear_stress_Pa": 1e7, "physicall": False})


# --- the located ring in each new material -----------------------------------------------------

def _hand_ring(d, G):
    """Wind-up (deg) and peak stress (Pa) of the located ring by hand, independently of webgear.physics.ring.

    Ring torque: half the output torque, T = P / omega_in * z2 / z1 / 2. Torsion of the conical
    tube with constant wall h and mean radius r(z) = r_s + z tan(alpha), r_s = d0/2 + h/2: the
    annulus has J = 2 pi r^3 h (1 + h^2 / (4 r^2)) exactly, and with dr = tan(alpha) dz and the
    partial fractions 1/(r (r^2 + a^2)) = (1/a^2)(1/r - r/(r^2 + a^2)), a = h/2,
        1/k = int_0^L dz / (G J) = 2 / (pi G h^3 tan(alpha)) [ln(r / sqrt(r^2 + h^2/4))]_{r_s}^{r_b}.
    Peak stress T r_o / J at the small end (smallest J), r_o = d0/2 + h."""
    op, gp, r = d.operating, d.gear_pair, d.ring
    torque = op.power_kW * 1e3 / (op.speed_rpm * 2 * math.pi / 60) * gp.teeth_gear / gp.teeth_pinion / 2
    h, t, L = r.thickness_m, math.tan(math.radians(r.cone_angle_deg)), r.length_m
    rs = r.min_aperture_m / 2 + h / 2
    rb = rs + L * t
    f = lambda x: math.log(x / math.sqrt(x * x + h * h / 4))
    k = G * math.pi * h ** 3 * t / (2 * (f(rb) - f(rs)))
    ro, ri = r.min_aperture_m / 2 + h, r.min_aperture_m / 2
    tau = torque * ro / (math.pi / 2 * (ro ** 4 - ri ** 4))
    return math.degrees(torque / k), tau, k


@pytest.mark.parametrize("name", NEW)
def test_located_ring_windup_and_margin_by_hand(name):
    d = shipped_design("located").updated({"ring.material": name})
    assert d.ring.load_path == "axial"
    s = ring_summary(d)
    windup_deg, tau, k = _hand_ring(d, LIB[name].G)
    # Gauss-Legendre (24 nodes) of a smooth integrand against the closed form: rtol 1e-9
    assert_allclose(s["torsional_stiffness_Nm_per_rad"], k, rtol=1e-9)
    assert_allclose(s["static_windup_deg"], windup_deg, rtol=1e-9)
    assert_allclose(s["max_shear_stress_Pa"], tau, rtol=1e-12)
    assert_allclose(s["shear_stress_margin"], LIB[name].allowable_shear_stress_Pa / tau - 1, rtol=1e-12)
    # and wind-up x G is the same for every material at fixed geometry (beryllium copper's)
    becu = ring_summary(shipped_design("located"))
    assert_allclose(s["static_windup_deg"] * LIB[name].G,
                    becu["static_windup_deg"] * LIB["beryllium_copper"].G, rtol=1e-12)


# the located ring's numbers (axial path, design torque 81.2 N m), as a record of what the
# report quotes; the hand calculation above is the check
LOCATED = {"polyurethane_93a": (11.31, 0.253), "peek": (0.0857, 6.09), "glass_epoxy_qi": (0.01516, 8.27),
           "ti6al4v": (0.002671, 58.9)}


@pytest.mark.parametrize("name", NEW)
def test_located_ring_quoted_values(name):
    s = ring_summary(shipped_design("located").updated({"ring.material": name}))
    # quoted to 3-4 digits: rtol 2e-3
    assert_allclose([s["static_windup_deg"], s["shear_stress_margin"]], LOCATED[name], rtol=2e-3)


@pytest.mark.parametrize("name", NEW)
def test_located_model_builds_with_each_new_ring(name):
    from webgear.physics.dynamics.components import LinearBearing
    from webgear.physics.dynamics.model import build_model
    from webgear.physics.dynamics.settings import ModelOptions
    d = shipped_design("located").updated({"ring.material": name})
    fast = ModelOptions(mesh="contact_line", bearing=LinearBearing(((3e8, 0.0), (0.0, 3e8)),
                                                                   ((2e4, 0.0), (0.0, 2e4))))
    m = build_model(d, options=fast)
    windup = np.degrees(np.abs(m.static["ring_windup_rad"]))
    assert np.all(np.isfinite(m.M)) and np.all(np.isfinite(windup))
    # the halves share the torque unevenly (timing error, located pinion), but the two rings'
    # torques sum to the output torque (static balance), so their mean wind-up is half the
    # output torque over k_t: the ring summary's, to the static solve's round-off (rtol 1e-9)
    assert_allclose(windup.mean(), ring_summary(d)["static_windup_deg"], rtol=1e-9)


# --- where a user sees the list ---------------------------------------------------------------

def _cli(capsys, *argv):
    from webgear.cli.main import main
    code = main(list(argv))
    return code, capsys.readouterr().out


def test_cli_materials_shows_flag_and_search(capsys):
    code, out = _cli(capsys, "materials")
    assert code == 0 and "physical" in out and "ni40cr20co20mo is not a physical material" in out
    row = next(line for line in out.splitlines() if line.startswith("ni40cr20co20mo "))
    assert row.rstrip().endswith("NO")
    code, out = _cli(capsys, "materials", "--search", "--json")
    names = {m["name"] for m in json.loads(out)["materials"]}
    assert code == 0 and "ni40cr20co20mo" not in names and set(NEW) <= names
    code, out = _cli(capsys, "materials", "--json")
    flags = {m["name"]: m["physical"] for m in json.loads(out)["materials"]}
    assert flags["ni40cr20co20mo"] is False and flags["peek"] is True


def test_cli_ring_compare_marks_unphysical(capsys):
    code, out = _cli(capsys, "ring", "compare", "--design", "located", "--load-path", "axial",
                     "--materials", "ni40cr20co20mo", "peek")
    assert code == 0 and "not physical materials" in out and out.rstrip().endswith("ni40cr20co20mo")
