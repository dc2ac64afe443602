"""Node masses, design torques, ring wind-up/stress/spline clearance of the summary."""

import math

from numpy.testing import assert_allclose

from webgear.physics.bodies import gear_rim, pinion_half, ring_body, web_node
from webgear.physics.summary import design_summary, design_torques


def test_pinion_half_mass_by_hand(ref):
    # solid cylinder at d1 = 25 * 2 mm / cos 25 deg, b = 20 mm, plus half the 30 x 15 mm groove (rtol 1e-12)
    d1 = 25 * 0.002 / math.cos(math.radians(25))
    m = 7850 * math.pi / 4 * (d1 ** 2 * 0.020 + 0.030 ** 2 * 0.0075)
    assert_allclose(pinion_half(ref).mass_kg, m, rtol=1e-12)


def test_overrides_take_precedence(ref):
    d = ref.updated({"gear_pair.pinion_mass_kg": 1.0, "gear_pair.pinion_inertia_kgm2": 1e-3})
    assert (pinion_half(d).mass_kg, pinion_half(d).inertia_kgm2) == (1.0, 1e-3)
    d = ref.updated({"gear_pair.rim_mass_kg": 0.5})
    assert gear_rim(d).mass_kg == 0.5 and gear_rim(d).inertia_kgm2 == gear_rim(ref).inertia_kgm2


def test_web_node_includes_ring_and_half_groove(ref):
    half_groove = 7850 * math.pi / 4 * (0.05 ** 2 - 0.02 ** 2) * 0.0075
    assert_allclose(web_node(ref).mass_kg, 0.6 + ring_body(ref).mass_kg + half_groove, rtol=1e-12)
    d = ref.updated({"web.mass_factor": 0.01})
    assert_allclose(web_node(d).mass_kg, 0.006 + ring_body(ref).mass_kg + half_groove, rtol=1e-12)
    # ring mass: conical annulus volume by hand (Pappus: mean radius), rtol 1e-9
    r = ref.ring
    vol = math.pi * r.length_m * r.thickness_m * (r.min_aperture_m + r.length_m * math.tan(r.cone_angle_rad) + r.thickness_m)
    assert_allclose(ring_body(ref).mass_kg, 1100 * vol, rtol=1e-9)
    assert ring_body(ref.updated({"ring.material": "rigid"})).mass_kg == 0.0


def test_design_torques_balance(ref):
    """By hand for the reference design (100 kW at 8000 rpm, 25/34 teeth, two helical halves):
    T_in = 100e3 / (8000 * 2 pi / 60) = 119.3662 N m; T_out = T_in * 34 / 25 = 162.3380 N m; each
    half's ring carries T_out / 2 = 81.1690 N m."""
    t = design_torques(ref)
    assert_allclose(t["input_torque_Nm"], 119.3662, rtol=1e-6)
    assert_allclose(t["output_torque_Nm"], 162.3380, rtol=1e-6)
    assert_allclose(t["ring_torque_Nm"], 81.1690, rtol=1e-6)


def test_windup_stress_and_spline(ref):
    """By hand for the reference silicone ring (axial path: a tube of length 15 mm, thickness 5 mm,
    bore 48 mm at its small end, 3 deg cone) under 81.1690 N m. The shear stress T r_o / J is
    largest at the small end, r_i = 24 mm, r_o = 29 mm: J = pi / 2 (r_o^4 - r_i^4) = 5.89844e-7 m^4,
    tau = 81.1690 * 0.029 / 5.89844e-7 = 3.99073 MPa, so against the 1 MPa allowable the margin is
    1 / 3.99073 - 1 = -0.749420 (overstressed). With the torsional stiffness 83.8179 N m/rad (the
    ring's own model, validated in test_ring*), the wind-up is 81.1690 / 83.8179 rad = 55.4851 deg,
    and the spline gap closes at 1.4 times it (the design's spline_engage_load_ratio): 77.6791 deg."""
    s = design_summary(ref)["ring"]
    assert ref.ring.spline_engage_load_ratio == 1.4 and ref.ring_material.allowable_shear_stress_Pa == 1e6
    assert_allclose(s["max_shear_stress_Pa"], 3.99073e6, rtol=1e-5)
    assert_allclose(s["shear_stress_margin"], -0.749420, rtol=1e-5)
    assert_allclose(s["torsional_stiffness_Nm_per_rad"], 83.8179, rtol=1e-5)
    assert_allclose(s["static_windup_deg"], 55.4851, rtol=1e-5)
    assert_allclose(s["spline_clearance_deg"], 77.6791, rtol=1e-5)


def test_rigid_ring_summary(ref):
    s = design_summary(ref.updated({"ring.material": "rigid"}))["ring"]
    assert s["rigid"] is True and "torsional_stiffness_Nm_per_rad" not in s
