"""Relief-groove sections against the beam/shaft closed forms."""

import math

from numpy.testing import assert_allclose

from webgear.physics.design import ReliefGroove
from webgear.physics.groove import groove_damping, groove_stiffness
from webgear.physics.materials import builtin_materials
from webgear.physics.ring import cowper_kappa

STEEL = builtin_materials()["gear_steel"]


def test_closed_forms_hollow_section():
    g = ReliefGroove(0.050, 0.015, 0.020)
    k = groove_stiffness(g, STEEL)
    J = math.pi / 32 * (0.05 ** 4 - 0.02 ** 4)
    A = math.pi / 4 * (0.05 ** 2 - 0.02 ** 2)
    kappa = float(cowper_kappa(0.01, 0.025, STEEL.nu))
    assert_allclose(k.torsional_Nm_per_rad, STEEL.G * J / 0.015, rtol=1e-14)
    assert_allclose(k.axial_N_per_m, STEEL.E * A / 0.015, rtol=1e-14)
    assert_allclose(k.lateral_N_per_m, 1 / (0.015 ** 3 / (12 * STEEL.E * J / 2) + 0.015 / (kappa * STEEL.G * A)),
                    rtol=1e-14)


def test_slender_groove_is_fixed_guided_euler_beam():
    g = ReliefGroove(0.030, 1.5, 0.0)  # l / D = 50
    k = groove_stiffness(g, STEEL)
    I = math.pi / 64 * 0.03 ** 4
    assert k.lateral_shear_fraction < 1e-3
    assert_allclose(k.lateral_N_per_m, 12 * STEEL.E * I / 1.5 ** 3, rtol=1e-3)
    assert_allclose(groove_stiffness(g, STEEL, shear=False).lateral_N_per_m, 12 * STEEL.E * I / 1.5 ** 3, rtol=1e-14)


def test_reference_grooves(ref):
    kp = groove_stiffness(ref.groove.pinion, STEEL)
    kg = groove_stiffness(ref.groove.gear, STEEL)
    # G pi D^4 / (32 l): 79.23 GPa * 7.952e-8 m^4 / 0.015 m = 4.200e5 N m/rad (rtol 1e-4, hand calculation)
    assert_allclose(kp.torsional_Nm_per_rad, 4.2004e5, rtol=1e-4)
    assert kg.torsional_Nm_per_rad > 7 * kp.torsional_Nm_per_rad  # hollow 50/20 vs solid 30
    c = groove_damping(kp, 0.02, 0.2, 1e-4)
    assert_allclose(c.torsional_Nms_per_rad, 2 * 0.02 * math.sqrt(kp.torsional_Nm_per_rad * 1e-4), rtol=1e-14)
