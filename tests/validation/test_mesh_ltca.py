"""LTCA of one half: rigid-tooth limit, load balance, cvxpy vs active set, ISO comparison,
linearity, modifications, convergence with slices and positions.

Tolerances: exact limits 1e-9 (round-off of sums over ~100 points); the two contact solvers
1e-6 relative (the reference's requirement); ISO 6336 25 % (the reference's bound: ISO's C_M = 0.8 and
its fitted q' make it an engineering estimate, not a reference solution).
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.mesh.geometry import helical_geometry, plane_of_action, rigid_fluctuation
from webgear.physics.mesh.iso6336 import iso6336_stiffness
from webgear.physics.mesh.ltca import MeshModel, MeshSettings
from webgear.physics.mesh.stiffness import body_radii_m, nominal_normal_load_N
from webgear.physics.mesh.tooth import hertz_compliance

MODS = {"gear_pair.modifications.tip_relief_m": 15e-6, "gear_pair.modifications.tip_relief_length_m": 2e-3,
        "gear_pair.modifications.crowning_m": 8e-6, "gear_pair.errors.lead_slope_m": 10e-6}


def model(design, **settings) -> MeshModel:
    return MeshModel(design.gear_pair, design.gear_material, *body_radii_m(design), MeshSettings(**settings))


def kinks(g):
    ea, eb = g.contact_ratio_transverse, g.contact_ratio_overlap
    return np.concatenate([[0.0, ea % 1, eb % 1, (ea + eb) % 1], np.linspace(0, 1, 64, endpoint=False)])


@pytest.mark.parametrize("slices", [7, 24])
def test_rigid_tooth_limit(ref, slices):
    g = helical_geometry(ref.gear_pair)
    m = model(ref, slices=slices, tooth_model="uniform")
    P = nominal_normal_load_N(ref)
    sw = m.sweep(kinks(g), P)
    # uniform stiffness per unit contact length: K = L(tau) / c_h exactly, for any slice count
    c_h = hertz_compliance(ref.gear_material.E, ref.gear_material.nu)
    assert_allclose(sw.stiffness_N_per_m, plane_of_action(g).contact_length_m(sw.tau) / c_h, rtol=1e-9)
    k_mean = g.contact_ratio_transverse * g.face_width_m / math.cos(g.base_helix_angle_rad) / c_h
    ratio = np.ptp(sw.stiffness_N_per_m) / k_mean
    assert_allclose(ratio, rigid_fluctuation(g.contact_ratio_transverse, g.contact_ratio_overlap), rtol=1e-9)
    assert_allclose(ratio, 0.178, atol=5e-4)                              # 17.8 % for the reference half


def test_rigid_limit_vanishes_for_integer_overlap(ref):
    b = 2 * math.pi * ref.gear_pair.normal_module_m / math.sin(ref.gear_pair.helix_angle_rad)
    d = ref.updated({"gear_pair.face_width_m": b})
    sw = model(d, slices=16, tooth_model="uniform").sweep(kinks(helical_geometry(d.gear_pair)), 1000.0)
    assert np.ptp(sw.stiffness_N_per_m) / sw.stiffness_N_per_m.mean() < 1e-9


@pytest.mark.parametrize("mods", [{}, MODS])
def test_load_balance_and_solver_agreement(ref, mods):
    d = ref.updated(mods) if mods else ref
    m = model(d)
    P = nominal_normal_load_N(d)
    fast = m.sweep(64, P)
    slow = m.sweep(64, P, solver="cvxpy")
    for sw in (fast, slow):
        assert_allclose(sw.load_N.sum(axis=(1, 2)), P, rtol=1e-9)       # the load sums to P
        assert sw.load_N.min() >= 0.0                                    # no negative contact force
    assert fast.residual < 1e-9
    # every position: loads and approach agree to 1e-6 relative
    assert np.max(np.abs(fast.load_N - slow.load_N), axis=(1, 2)).max() / P < 1e-6
    assert_allclose(fast.approach_m, slow.approach_m, rtol=1e-6)
    if mods:
        # constraints are active: some contact points of the zone carry nothing
        inzone = m.points(fast.tau).in_contact
        assert (inzone & (fast.load_N == 0)).sum() > 100


def test_mean_stiffness_against_iso6336(ref):
    sw = model(ref).sweep(64, nominal_normal_load_N(ref))
    iso = iso6336_stiffness(ref.gear_pair)
    # both along the normal line of action: ISO's transverse c_gamma_alpha b / cos^2(beta_b)
    assert abs(sw.stiffness_N_per_m.mean() / iso.mesh_normal_N_per_m - 1) < 0.25
    assert np.all(sw.unloaded_te_m == 0.0)                               # perfect involutes: no geometric TE


def test_linear_without_separations(ref):
    m = model(ref, slices=16)
    a, b = m.sweep(16, 1000.0), m.sweep(16, 3000.0)
    assert_allclose(a.stiffness_N_per_m, b.stiffness_N_per_m, rtol=1e-10)
    assert_allclose(3 * a.approach_m, b.approach_m, rtol=1e-10)


def test_modifications_effects(ref):
    P = nominal_normal_load_N(ref)
    base = model(ref, slices=24).sweep(32, P)
    zeta = model(ref, slices=24).points(base.tau).zeta_m

    def centroid(sw):
        return float((sw.load_N * zeta).sum() / sw.load_N.sum()) / ref.gear_pair.face_width_m

    crowned = ref.updated({"gear_pair.modifications.crowning_m": 10e-6})
    sloped = ref.updated({"gear_pair.errors.lead_slope_m": 8e-6})
    c = model(crowned, slices=24).sweep(32, P)
    s = model(sloped, slices=24).sweep(32, P)
    assert c.stiffness_N_per_m.mean() < base.stiffness_N_per_m.mean()     # Eq. 13 is a secant stiffness
    w = lambda sw: float((sw.load_N * np.abs(zeta / ref.gear_pair.face_width_m - 0.5)).sum() / sw.load_N.sum())
    assert w(c) < w(base)                                                 # crowning pulls load to mid-face
    assert centroid(s) < centroid(base) - 0.05                            # positive slope: load to the apex
    # a larger load closes more of the gaps: the secant stiffness grows with load
    hi = model(crowned, slices=24).sweep(32, 3 * P)
    assert hi.stiffness_N_per_m.mean() > c.stiffness_N_per_m.mean()


def test_convergence_with_slices(ref):
    P = nominal_normal_load_N(ref)
    km = np.array([model(ref, slices=n).sweep(32, P).stiffness_N_per_m.mean() for n in (12, 24, 48)])
    d1, d2 = abs(km[1] - km[0]), abs(km[2] - km[1])
    order = math.log2(d1 / d2)
    assert order > 1.5                                                    # observed ~1.9
    assert d2 / km[2] < 2e-3


def test_convergence_with_positions(ref):
    m = model(ref, slices=24)
    P = nominal_normal_load_N(ref)
    km = np.array([m.sweep(n, P).stiffness_N_per_m.mean() for n in (16, 32, 64, 128)])
    d = np.abs(np.diff(km))
    assert np.all(d[1:] < d[:-1])
    assert math.log2(d[0] / d[2]) / 2 > 1.4                              # observed ~1.8 (kinks)
    assert d[-1] / km[-1] < 1e-4


@pytest.mark.slow
def test_convergence_with_slices_fine(ref):
    P = nominal_normal_load_N(ref)
    km = np.array([model(ref, slices=n).sweep(32, P).stiffness_N_per_m.mean() for n in (24, 48, 96)])
    assert abs(km[2] - km[1]) < abs(km[1] - km[0]) / 2.5
    assert abs(km[2] / km[1] - 1) < 5e-4


def _pair(z1, z2, beta, x1, x2, mn, b_over_mn):
    from webgear.physics.design import GearPair
    return GearPair(normal_module_m=mn, teeth_pinion=z1, teeth_gear=z2, normal_pressure_angle_deg=20.0,
                    helix_angle_deg=beta, face_width_m=b_over_mn * mn, addendum_coef=1.0, dedendum_coef=1.25,
                    profile_shift_pinion=x1, profile_shift_gear=x2, backlash_m=0.0, mesh_damping_ratio=0.05,
                    stagger_deg=0.0, material="gear_steel")


def _iso_ratio(pair, positions, seed=0):
    from webgear.physics.materials import builtin_materials
    g = helical_geometry(pair)
    m = MeshModel(pair, builtin_materials()["gear_steel"], 0.6 * g.root_diameter_pinion_m / 2,
                  0.6 * g.root_diameter_gear_m / 2)
    sw = m.sweep(positions, 200.0 * pair.face_width_m * 1e3)               # 200 N/mm line load
    return sw.stiffness_N_per_m.mean() / iso6336_stiffness(pair).mesh_normal_N_per_m


@pytest.mark.parametrize("geo", [(17, 68, 26.7, 0.22, -0.08, 3e-3, 15), (38, 88, 17.1, 0.35, -0.15, 2e-3, 12),
                                 (23, 51, 9.6, 0.31, -0.27, 4e-3, 10), (34, 95, 32.4, 0.37, 0.17, 2.5e-3, 20)])
def test_iso6336_agreement_across_geometries(geo):
    # observed 0.99-1.07 for these; the reference's bound is 25 %
    assert abs(_iso_ratio(_pair(*geo), 32) - 1) < 0.25


def test_iso6336_agreement_random_geometries():
    from webgear.physics.mesh.geometry import geometry_problems
    rng = np.random.default_rng(1)
    ratios = []
    while len(ratios) < 25:
        z1 = int(rng.integers(17, 40))
        pair = _pair(z1, int(rng.integers(z1, 100)), float(rng.uniform(8, 35)), float(rng.uniform(-0.2, 0.6)),
                     float(rng.uniform(-0.3, 0.4)), float(rng.uniform(1.5, 5)) * 1e-3, float(rng.uniform(8, 25)))
        if not geometry_problems(pair):
            ratios.append(_iso_ratio(pair, 48))
    assert 0.75 < min(ratios) and max(ratios) < 1.25                      # observed 0.97-1.11
