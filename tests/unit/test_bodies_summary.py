"""Node masses, design torques, ring wind-up/stress/spline clearance of the summary."""

import math

from numpy.testing import assert_allclose

from webgear.physics.bodies import gear_rim, pinion_half, ring_body, web_node
from webgear.physics.ring import ring_stiffness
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
    t = design_torques(ref)
    assert_allclose(t["input_torque_Nm"], 100e3 / (8000 * 2 * math.pi / 60), rtol=1e-14)
    assert_allclose(t["output_torque_Nm"], t["input_torque_Nm"] * 34 / 25, rtol=1e-14)  # z_g / z_p balances
    assert_allclose(t["ring_torque_Nm"], t["output_torque_Nm"] / 2, rtol=1e-14)


def test_windup_stress_and_spline(ref):
    s = design_summary(ref)["ring"]
    k = ring_stiffness(ref.ring, ref.ring_material).torsional_Nm_per_rad
    windup = s["torque_Nm"] / k
    assert_allclose(s["static_windup_deg"], math.degrees(windup), rtol=1e-14)
    assert_allclose(s["spline_clearance_deg"], 1.4 * math.degrees(windup), rtol=1e-14)
    assert_allclose(s["shear_stress_margin"], 1e6 / s["max_shear_stress_Pa"] - 1, rtol=1e-14)
    assert s["shear_stress_margin"] < 0  # the reference silicone ring is overstressed at design torque


def test_rigid_ring_summary(ref):
    s = design_summary(ref.updated({"ring.material": "rigid"}))["ring"]
    assert s["rigid"] is True and "torsional_stiffness_Nm_per_rad" not in s
