"""Involute helical geometry and the plane of action against the reference's reference values and
exact limits.

Tolerances: published geometry 1e-5 relative (the values are given to 6 significant digits);
exact identities of the contact-line geometry 1e-9 (round-off only).
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.mesh.geometry import PlaneOfAction, helical_geometry, plane_of_action, rigid_fluctuation


def test_reference_pair_geometry(ref):
    g = helical_geometry(ref.gear_pair)
    assert_allclose(g.contact_ratio_transverse, 1.44059, rtol=1e-5)   # the reference's stated value, 1e-5
    assert_allclose(g.contact_ratio_overlap, 1.34524, rtol=1e-5)
    assert_allclose(g.centre_distance_m, 65.0993e-3, rtol=1e-5)
    assert_allclose(g.base_diameter_pinion_m, 51.1948e-3, rtol=1e-5)
    assert_allclose(g.base_diameter_gear_m, 69.6249e-3, rtol=1e-5)


def test_plane_of_action_ends_and_pitch_point(ref):
    g = helical_geometry(ref.gear_pair)
    poa = plane_of_action(g)
    r1, r2 = poa.radii_m(np.array([0.0, poa.length_m, poa.pitch_point_m]))
    # start of contact A: gear tip; end E: pinion tip; C: working pitch circles (exact, 1e-12)
    assert_allclose(r2[0], g.tip_diameter_gear_m / 2, rtol=1e-12)
    assert_allclose(r1[1], g.tip_diameter_pinion_m / 2, rtol=1e-12)
    cw = math.cos(g.working_pressure_angle_rad)
    assert_allclose([r1[2], r2[2]], [g.base_radius_pinion_m / cw, g.base_radius_gear_m / cw], rtol=1e-12)
    assert_allclose(poa.overlap_shift_m / poa.base_pitch_m, g.contact_ratio_overlap, rtol=1e-12)
    assert poa.lines == 3


def _rigid_ratio(poa: PlaneOfAction, eps_a: float, eps_b: float) -> float:
    # L(tau) is piecewise linear with kinks where a line end meets a zone corner
    kinks = np.array([0.0, eps_a % 1, eps_b % 1, (eps_a + eps_b) % 1])
    L = poa.contact_length_m(np.concatenate([kinks, np.linspace(0, 1, 257)]))
    mean = eps_a * poa.face_width_m * math.sqrt(1 + poa.tan_base_helix ** 2)   # exact mean, eps_a b / cos(beta_b)
    return (L.max() - L.min()) / mean


def test_contact_length_mean_is_exact(ref):
    g = helical_geometry(ref.gear_pair)
    poa = plane_of_action(g)
    tau = np.arange(4096) / 4096
    # mean of a piecewise-linear periodic function on a uniform grid: O(1/P^2), here < 1e-6
    assert_allclose(poa.contact_length_m(tau).mean(),
                    g.contact_ratio_transverse * g.face_width_m / math.cos(g.base_helix_angle_rad), rtol=1e-6)


def test_rigid_limit_reference_half(ref):
    g = helical_geometry(ref.gear_pair)
    ea, eb = g.contact_ratio_transverse, g.contact_ratio_overlap
    assert_allclose(rigid_fluctuation(ea, eb), 0.178, atol=5e-4)      # the reference's 17.8 %
    assert_allclose(_rigid_ratio(plane_of_action(g), ea, eb), rigid_fluctuation(ea, eb), rtol=1e-9)


@pytest.mark.parametrize("ea, eb", [(1.2, 0.3), (1.7, 0.6), (1.9, 1.05), (2.3, 1.8), (1.1, 0.95), (1.5, 0.5)])
def test_rigid_limit_formula_general(ea, eb):
    poa = PlaneOfAction(length_m=ea, face_width_m=eb, base_pitch_m=1.0, tan_base_helix=1.0, start_m=0.1,
                        line_m=5.0, base_radius_pinion_m=1.0, base_radius_gear_m=1.0)
    assert_allclose(_rigid_ratio(poa, ea, eb), rigid_fluctuation(ea, eb), rtol=1e-9)


def test_integer_overlap_ratio_has_constant_contact_length(ref):
    pair = ref.gear_pair
    b = 2 * math.pi * pair.normal_module_m / math.sin(pair.helix_angle_rad)   # eps_beta = 2 exactly
    g = helical_geometry(ref.updated({"gear_pair.face_width_m": b}).gear_pair)
    assert_allclose(g.contact_ratio_overlap, 2.0, rtol=1e-12)
    L = plane_of_action(g).contact_length_m(np.linspace(0, 1, 501))
    assert np.ptp(L) / L.mean() < 1e-9                                    # vanishes (round-off)
    assert rigid_fluctuation(g.contact_ratio_transverse, g.contact_ratio_overlap) < 1e-12
