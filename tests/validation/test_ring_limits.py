"""Elastic ring stiffness (seed Eq. 25-33) against independent closed forms and methods.

Tolerances: closed forms of the same integral 1e-10 (quadrature is exact to rounding for
these smooth integrands at the default 24 nodes); limits (thin wall, slender ring) as stated.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad, solve_ivp

from webgear.physics.design import ElasticRing
from webgear.physics.materials import builtin_materials
from webgear.physics.ring import (
    axial_stiffness_exact,
    axial_stiffness_seed_eq27,
    conical_ring_stiffness,
    cowper_kappa,
    max_shear_stress,
    ring_damping,
    ring_stiffness,
    torsional_stiffness_exact,
    torsional_stiffness_seed_eq29,
)

MATS = builtin_materials()
RUBBER, STEEL = MATS["silicone_rubber"], MATS["spring_steel"]


def test_cylinder_matches_tube_closed_forms():
    L, rho, h = 0.015, 0.024, 0.005
    k = conical_ring_stiffness(L, rho, h, 0.0, STEEL)
    A = math.pi * ((rho + h) ** 2 - rho ** 2)
    I = math.pi / 4 * ((rho + h) ** 4 - rho ** 4)
    kappa = float(cowper_kappa(rho, rho + h, STEEL.nu))
    assert_allclose(k.axial_N_per_m, STEEL.E * A / L, rtol=1e-12)
    assert_allclose(k.torsional_Nm_per_rad, STEEL.G * 2 * I / L, rtol=1e-12)
    assert_allclose(k.bending_euler_bernoulli_N_per_m, 3 * STEEL.E * I / L ** 3, rtol=1e-12)
    assert_allclose(k.bending_N_per_m, 1 / (L ** 3 / (3 * STEEL.E * I) + L / (kappa * STEEL.G * A)), rtol=1e-12)


@pytest.mark.parametrize("alpha_deg", [0.5, 3.0, 10.0, 25.0])
def test_cone_axial_and_torsion_match_closed_forms(alpha_deg, ref):
    a = math.radians(alpha_deg)
    L, h = ref.ring.length_m, ref.ring.thickness_m
    rho_b = 0.024 + L * math.tan(a)
    k = conical_ring_stiffness(L, rho_b, h, a, RUBBER)
    assert_allclose(k.axial_N_per_m, axial_stiffness_exact(L, rho_b, h, a, RUBBER.E), rtol=1e-10)
    assert_allclose(k.torsional_Nm_per_rad, torsional_stiffness_exact(L, rho_b, h, a, RUBBER.G), rtol=1e-10)


def test_alpha_to_zero_is_continuous(ref):
    # closed forms at alpha -> 0 approach the tube; the quadrature has no 1/tan(alpha)
    L, h, rho = ref.ring.length_m, ref.ring.thickness_m, 0.024
    tube = conical_ring_stiffness(L, rho, h, 0.0, RUBBER)
    tiny = conical_ring_stiffness(L, rho, h, 1e-9, RUBBER)
    assert_allclose(tiny.torsional_Nm_per_rad, tube.torsional_Nm_per_rad, rtol=1e-8)
    assert_allclose(torsional_stiffness_exact(L, rho, h, 1e-6, RUBBER.G), tube.torsional_Nm_per_rad, rtol=1e-5)


def test_seed_eq27_is_the_thin_wall_case(ref):
    r = ref.ring
    t = math.tan(r.cone_angle_rad)
    # the thin-wall integral int dz / (E 2 pi rho h), by adaptive quadrature, equals Eq. 27 (rtol 1e-9)
    c, _ = quad(lambda z: 1 / (RUBBER.E * 2 * math.pi * (r.big_inner_radius_m - z * t) * r.thickness_m),
                0, r.length_m, epsabs=0, epsrel=1e-13)
    assert_allclose(1 / c, axial_stiffness_seed_eq27(r, RUBBER), rtol=1e-9)
    # and the exact-annulus stiffness tends to Eq. 27 as h / rho -> 0, with error O(h / rho)
    errs = []
    for h in (1e-3, 1e-4, 1e-5):
        exact = conical_ring_stiffness(r.length_m, 0.024 + r.length_m * t, h, r.cone_angle_rad, RUBBER)
        thin = 2 * math.pi * h * RUBBER.E * t / math.log((0.024 + r.length_m * t) / 0.024)
        errs.append(abs(exact.axial_N_per_m / thin - 1))
    assert errs[-1] < 1e-3
    assert_allclose(errs[0] / errs[1], 10, rtol=0.05)  # first order in h / rho
    assert_allclose(errs[1] / errs[2], 10, rtol=0.05)


def test_seed_eq29_discrepancy_documented(ref):
    """Seed Eq. 29 is dimensionally wrong: it is ~800x too stiff for the reference ring and
    scales with length^1 instead of length^3 (G J / L)."""
    ours = ring_stiffness(ref.ring, RUBBER).torsional_Nm_per_rad
    seed = torsional_stiffness_seed_eq29(ref.ring, RUBBER)
    assert 500 < seed / ours < 2000  # about three orders of magnitude (measured 822)
    lam = 2.0
    r = ref.ring
    big = ElasticRing(r.material, lam * r.length_m, lam * r.min_aperture_m, lam * r.thickness_m, r.cone_angle_deg,
                      r.spline_engage_load_ratio)
    assert_allclose(ring_stiffness(big, RUBBER).torsional_Nm_per_rad / ours, lam ** 3, rtol=1e-10)
    assert_allclose(torsional_stiffness_seed_eq29(big, RUBBER) / seed, lam ** 1, rtol=1e-10)


def test_quadrature_converges(ref):
    exact_t = torsional_stiffness_exact(ref.ring.length_m, ref.ring.big_inner_radius_m, ref.ring.thickness_m,
                                        ref.ring.cone_angle_rad, RUBBER.G)
    errs = [abs(ring_stiffness(ref.ring, RUBBER, n_points=n).torsional_Nm_per_rad / exact_t - 1) for n in (2, 3, 4, 6)]
    assert all(b < a for a, b in zip(errs, errs[1:]))  # monotone, spectral convergence
    assert errs[-1] < 1e-12
    # bending has no closed form for a cone: successive refinements agree to 1e-12
    kb = [ring_stiffness(ref.ring, RUBBER, n_points=n).bending_N_per_m for n in (12, 24, 48)]
    assert_allclose(kb[1], kb[2], rtol=1e-12)


def test_bending_against_integrated_deflection_curve(ref):
    """Independent method: integrate seed Eq. 30, x'' = M(z) / (E I(z)), from the fixed big end
    (x = x' = 0) with solve_ivp; the tip deflection must match the unit-load integral (rtol 1e-8)."""
    r = ref.ring
    t = math.tan(r.cone_angle_rad)
    F = 1.0

    def rhs(z, y):
        rho = r.big_inner_radius_m - z * t
        inertia = math.pi / 4 * ((rho + r.thickness_m) ** 4 - rho ** 4)
        return [y[1], F * (r.length_m - z) / (STEEL.E * inertia)]

    sol = solve_ivp(rhs, (0, r.length_m), [0.0, 0.0], rtol=1e-12, atol=1e-20, method="DOP853")
    k = ring_stiffness(r, STEEL, shear=False)
    assert_allclose(F / sol.y[0, -1], k.bending_N_per_m, rtol=1e-8)
    assert_allclose(k.bending_N_per_m, k.bending_euler_bernoulli_N_per_m, rtol=1e-14)


def test_long_slender_ring_is_euler_bernoulli():
    # L / rho = 100: shear share ~ (rho / L)^2 -> the Timoshenko value tends to 3 E I / L^3
    L, rho, h = 2.4, 0.024, 0.005
    k = conical_ring_stiffness(L, rho, h, 0.0, STEEL)
    I = math.pi / 4 * ((rho + h) ** 4 - rho ** 4)
    assert k.shear_fraction < 1e-3
    assert_allclose(k.bending_N_per_m, 3 * STEEL.E * I / L ** 3, rtol=1e-3)


def test_short_reference_ring_is_shear_dominated(ref):
    k = ring_stiffness(ref.ring, RUBBER)
    assert k.shear_fraction > 0.9  # measured 0.964: Euler-Bernoulli alone is 27x too stiff
    assert k.bending_euler_bernoulli_N_per_m > 20 * k.bending_N_per_m


def test_cowper_kappa_limits():
    assert_allclose(float(cowper_kappa(0.0, 1.0, 0.3)), 6 * 1.3 / (7 + 1.8), rtol=1e-12)  # solid circle
    assert_allclose(float(cowper_kappa(1 - 1e-9, 1.0, 0.3)), 2 * 1.3 / (4 + 3 * 0.3), rtol=1e-6)  # thin tube


def _damping_ratio_from_eigenvalues(k: float, m: float, c: float) -> float:
    """zeta of m x'' + c x' + k x = 0 from the eigenvalues of its state matrix: for an
    underdamped pair lambda = -zeta w_n +- i w_n sqrt(1 - zeta^2), so zeta = -Re(lambda) / |lambda|."""
    lam = np.linalg.eigvals(np.array([[0.0, 1.0], [-k / m, -c / m]]))
    assert np.all(lam.imag != 0)  # underdamped: a complex pair
    return float(-lam[0].real / abs(lam[0]))


def _damping_ratio_from_log_decrement(k: float, m: float, c: float) -> float:
    """zeta from the logarithmic decrement of a free response (solve_ivp, released from x = 1 at
    rest): successive maxima (velocity zero crossings from + to -, found as events) fall by
    d = ln(x_n / x_n+1) = 2 pi zeta / sqrt(1 - zeta^2), so zeta = d / sqrt(4 pi^2 + d^2)."""
    wn = math.sqrt(k / m)

    def maximum(t, y):
        return y[1]
    maximum.direction = -1

    sol = solve_ivp(lambda t, y: [y[1], -(c * y[1] + k * y[0]) / m], (0.0, 4 * 2 * math.pi / wn), [1.0, 0.0],
                    method="DOP853", rtol=1e-12, atol=1e-15, events=maximum)
    peaks = sol.y_events[0][:, 0]
    peaks = peaks[peaks > 0]
    assert peaks.size >= 3
    d = np.log(peaks[:-1] / peaks[1:])
    assert_allclose(d, d[0], rtol=1e-8)  # a constant ratio: the response is exponentially damped
    return float(d[0] / math.sqrt(4 * math.pi ** 2 + d[0] ** 2))


def test_ring_damping_gives_the_damping_ratio_it_was_asked_for():
    """Seed Eq. 33 sets c so that each ring direction, on its equivalent mass (axial, bending) or
    inertia (torsion), is a single-DOF oscillator with damping ratio zeta. Checked through the
    oscillator it makes, not by retyping c = 2 zeta sqrt(k m): the eigenvalues of
    [[0, 1], [-k/m, -c/m]] (zeta = -Re(lambda) / |lambda|, rtol 1e-12: eigenvalues of a 2 x 2
    matrix to round-off) and the logarithmic decrement of a solve_ivp free response (rtol 1e-7:
    the integration at rtol 1e-12 over four periods, event times to ~1e-10)."""
    k = conical_ring_stiffness(0.015, 0.024, 0.005, 0.0, RUBBER)
    zeta, m, J = 0.15, 0.2, 1e-4
    c = ring_damping(k, zeta, m, J)
    for kk, mm, cc in ((k.axial_N_per_m, m, c.axial_Ns_per_m), (k.torsional_Nm_per_rad, J, c.torsional_Nms_per_rad),
                       (k.bending_N_per_m, m, c.bending_Ns_per_m)):
        assert_allclose(_damping_ratio_from_eigenvalues(kk, mm, cc), zeta, rtol=1e-12)
        assert_allclose(_damping_ratio_from_log_decrement(kk, mm, cc), zeta, rtol=1e-7)
    # zeta = 1 is critical damping: the pair of eigenvalues merges at -w_n (double root; the
    # eigenvalues of a defective matrix split by ~sqrt(eps), hence rtol 1e-7)
    crit = ring_damping(k, 1.0, m, J)
    lam = np.linalg.eigvals(np.array([[0.0, 1.0], [-k.axial_N_per_m / m, -crit.axial_Ns_per_m / m]]))
    assert_allclose(lam.real, -math.sqrt(k.axial_N_per_m / m), rtol=1e-7)
    assert np.all(np.abs(lam.imag) < 1e-7 * math.sqrt(k.axial_N_per_m / m))


def test_max_shear_stress_tube(ref):
    r = ref.updated({"ring.cone_angle_deg": 0.0}).ring
    ro, ri = r.small_inner_radius_m + r.thickness_m, r.small_inner_radius_m
    assert_allclose(max_shear_stress(r, 100.0), 100.0 * ro / (math.pi / 2 * (ro ** 4 - ri ** 4)), rtol=1e-12)
    # on a cone the peak is at the small end
    rc = ref.ring
    ro = rc.small_inner_radius_m + rc.thickness_m
    assert_allclose(max_shear_stress(rc, 100.0),
                    100.0 * ro / (math.pi / 2 * (ro ** 4 - rc.small_inner_radius_m ** 4)), rtol=1e-12)


def test_reference_ring_values_regression(ref):
    """Golden values of the reference ring (regenerate: webgear ring compare --json). rtol 1e-9.

    The numbers are the code's own output (a regression guard). The independent checks behind
    them are the closed forms above: the tube limits, the cone's axial and torsional closed forms,
    the integrated deflection curve for bending and the Euler-Bernoulli limit."""
    k = ring_stiffness(ref.ring, RUBBER)
    assert_allclose([k.axial_N_per_m, k.torsional_Nm_per_rad, k.bending_N_per_m],
                    [337924.07303830114, 83.81791448519799, 61012.4661396714], rtol=1e-9)
    assert np.isfinite(k.bending_euler_bernoulli_N_per_m)


def test_seed_eq29_at_zero_cone_angle_is_its_limit(ref):
    """A plain tube (cone angle 0, the design space's lower end) made the printed Eq. 29 divide
    0 by 0 (and `webgear design show` / the campaign verification crash); its value there is the
    limit alpha -> 0, which the printed form approaches at small angles (reference: the printed
    form at 0.01 deg, where it still has its digits; agreement to the O(alpha) term, 1e-3)."""
    tube = ref.ring.__class__(**{**ref.ring.__dict__, "cone_angle_deg": 0.0})
    small = ref.ring.__class__(**{**ref.ring.__dict__, "cone_angle_deg": 0.01})
    k0 = torsional_stiffness_seed_eq29(tube, RUBBER)
    assert math.isfinite(k0) and k0 > 0
    assert_allclose(k0, torsional_stiffness_seed_eq29(small, RUBBER), rtol=1e-3)
