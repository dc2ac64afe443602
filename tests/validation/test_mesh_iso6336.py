"""ISO 6336-1 method B stiffness against the ISO/TR 6336-30 worked example and the reference's value
for the reference half. Tolerance 1e-4 relative (the published figures carry 7 digits)."""

import math

import pytest
from numpy.testing import assert_allclose

from webgear.physics.design import GearPair
from webgear.physics.errors import InputError
from webgear.physics.mesh.geometry import helical_geometry
from webgear.physics.mesh.iso6336 import iso6336_stiffness


def tr_example() -> GearPair:
    """ISO/TR 6336-30 example: m_n 8, z 17/103, b 100, x 0.145/0, beta 15.8 deg, h_fP = 1.4 m_n."""
    return GearPair(normal_module_m=0.008, teeth_pinion=17, teeth_gear=103, normal_pressure_angle_deg=20.0,
                    helix_angle_deg=15.8, face_width_m=0.100, addendum_coef=1.0, dedendum_coef=1.4,
                    profile_shift_pinion=0.145, profile_shift_gear=0.0, backlash_m=0.0, mesh_damping_ratio=0.05,
                    stagger_deg=0.0, material="gear_steel")


def test_tr_6336_30_worked_example():
    iso = iso6336_stiffness(tr_example())
    assert_allclose(iso.single_theoretical_N_per_mm_um, 17.85584, rtol=1e-4)   # c'_th
    assert_allclose(iso.single_N_per_mm_um, 12.37047, rtol=1e-4)               # c'
    assert_allclose(helical_geometry(tr_example()).centre_distance_m, 0.500, rtol=1e-5)   # a_w = 500 mm


def test_reference_half_mesh_stiffness(ref):
    iso = iso6336_stiffness(ref.gear_pair)
    assert_allclose(iso.mesh_transverse_N_per_m, 3.256e8, rtol=1e-4)          # c_gamma_alpha b, stated value
    cb = math.cos(helical_geometry(ref.gear_pair).base_helix_angle_rad)
    assert_allclose(iso.mesh_normal_N_per_m, iso.mesh_transverse_N_per_m / cb ** 2, rtol=1e-14)
    assert_allclose(iso.mesh_beta_N_per_mm_um, 0.85 * iso.mesh_alpha_N_per_mm_um, rtol=1e-14)


def test_low_load_factor(ref):
    full = iso6336_stiffness(ref.gear_pair, line_load_N_per_mm=150.0)
    low = iso6336_stiffness(ref.gear_pair, line_load_N_per_mm=50.0)
    assert_allclose(full.single_N_per_mm_um, iso6336_stiffness(ref.gear_pair).single_N_per_mm_um, rtol=1e-14)
    assert_allclose(low.single_N_per_mm_um / full.single_N_per_mm_um, 0.5 ** 0.25, rtol=1e-14)
    with pytest.raises(InputError, match="line_load_N_per_mm"):
        iso6336_stiffness(ref.gear_pair, line_load_N_per_mm=-1.0)
