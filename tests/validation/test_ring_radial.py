"""The ring's radial load path (bonded layer between web and rim) against bonded-bushing closed
forms, an independent numerical solve of the plane-strain Navier equations, and thin-layer limits.

References and tolerances are stated in each test. Closed forms of the same integral: 1e-12
(Gauss-Legendre is exact to rounding for these smooth integrands).
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad, solve_bvp

from webgear.physics.materials import Material, builtin_materials
from webgear.physics.ring import ring_stiffness
from webgear.physics.ring_radial import (
    compression_modulus,
    conical_layer_stiffness,
    radial_incompressible_long_bush,
    radial_max_shear_stress,
    radial_per_length,
    rocking_per_length,
    torsion_per_length,
)

MATS = builtin_materials()
RUBBER, STEEL = MATS["silicone_rubber"], MATS["spring_steel"]
A, B, L = 0.024, 0.029, 0.015  # reference-like tube: bore, outer radius, length (m)


def _rubber(nu: float) -> Material:
    return Material("r", 1100.0, shear_modulus_Pa=1e6, poisson_ratio=nu, damping_ratio=0.1,
                    allowable_shear_stress_Pa=5e5)


@pytest.mark.parametrize("mat", [RUBBER, STEEL], ids=["rubber", "steel"])
def test_tube_torsion_and_axial_shear_match_bonded_bushing(mat):
    """alpha = 0: torsion 4 pi G L / (1/r_i^2 - 1/r_o^2), axial shear 2 pi G L / ln(r_o/r_i)
    (the exact solutions of a bonded bush, e.g. Gent, Engineering with Rubber, 2012, ch. 8). rtol 1e-12."""
    k = conical_layer_stiffness(L, A, B - A, 0.0, mat)
    assert_allclose(k.torsional_Nm_per_rad, 4 * math.pi * mat.G * L / (1 / A ** 2 - 1 / B ** 2), rtol=1e-12)
    assert_allclose(k.axial_N_per_m, 2 * math.pi * mat.G * L / math.log(B / A), rtol=1e-12)


@pytest.mark.parametrize("beta", [1.05, 1.2, 1.5, 3.0])
def test_plane_strain_incompressible_is_adkins_gent(beta):
    """nu = 0.5 exactly (no division by zero): the long-bush radial stiffness of Adkins & Gent (1954),
    4 pi G L (b^2 + a^2) / ((b^2 + a^2) ln(b/a) - (b^2 - a^2)). Valid for L >> b. rtol 1e-9."""
    a = 0.02
    got = radial_per_length(a, beta * a, 1e6, 0.5)
    assert_allclose(got, radial_incompressible_long_bush(a, beta * a, 1e6, 1.0), rtol=1e-9)


def test_tube_radial_quadrature_tends_to_adkins_gent_as_nu_to_half():
    # materials need nu < 0.5; the stiffness is continuous there: the gap to the incompressible
    # closed form shrinks in proportion to 0.5 - nu (measured 7e-5 at 0.5 - 1e-7)
    ag = radial_incompressible_long_bush(A, B, 1e6, L)
    gaps = [abs(conical_layer_stiffness(L, A, B - A, 0.0, _rubber(0.5 - e)).radial_N_per_m / ag - 1)
            for e in (1e-5, 1e-6, 1e-7)]
    assert gaps[-1] < 2e-4
    assert_allclose(gaps[0] / gaps[1], 10, rtol=0.05)
    assert_allclose(gaps[1] / gaps[2], 10, rtol=0.05)


@pytest.mark.parametrize("nu", [0.0, 0.3, 0.47, 0.499])
def test_plane_strain_against_numerical_navier_solve(nu):
    """Independent method: solve_bvp on the plane-strain Navier equations for u_r = U cos(t),
    u_t = V sin(t), rigid core displaced by 1, outer face fixed; force from the traction. rtol 1e-6."""
    G, a, b = 1.0, 1.0, B / A  # dimensionless: k' / G depends on b / a and nu only
    lam = 2 * G * nu / (1 - 2 * nu)
    M = lam + 2 * G

    def rhs(r, y):
        U, dU, V, dV = y
        # (lam+2G) E' = 2G W / r  and  2G W' = (lam+2G) E / r, with
        # E = U' + (U+V)/r, W = (r V' + V + U) / (2 r); solved for U'' and V''
        E = dU + (U + V) / r
        W = (r * dV + V + U) / (2 * r)
        # E' = U'' + (dU + dV)/r - (U+V)/r^2 ; W' = (r V'' + 2 dV + dU)/(2r) - (r dV + V + U)/(2 r^2)
        d2U = 2 * G * W / (r * M) - (dU + dV) / r + (U + V) / r ** 2
        d2V = M * E / (r * G) - (2 * dV + dU) / r + (r * dV + V + U) / r ** 2
        return np.vstack([dU, d2U, dV, d2V])

    def bc(ya, yb):
        return np.array([ya[0] - 1, ya[2] + 1, yb[0], yb[2]])

    r = np.linspace(a, b, 200)
    guess = np.vstack([(b - r) / (b - a), -np.ones_like(r) / (b - a), -(b - r) / (b - a), np.ones_like(r) / (b - a)])
    sol = solve_bvp(rhs, bc, r, guess, tol=1e-9, max_nodes=20000)
    assert sol.success
    U, dU, V, dV = sol.sol(a)
    s_rr = lam * (dU + (U + V) / a) + 2 * G * dU
    s_rt = G * (dV - V / a - U / a)
    expected = -math.pi * a * (s_rr - s_rt)
    assert_allclose(radial_per_length(a, b, G, nu), expected, rtol=1e-6)
    assert_allclose(radial_per_length(A, B, 2e6, nu), 2e6 * expected, rtol=1e-6)  # scale-free


def test_thin_layer_limits_of_the_radial_stiffness():
    """Thin layer t << a: incompressible -> lubrication 12 pi G a^3 / t^3 (pressure-driven
    circumferential flow); compressible -> pi a (M + G) / t (confined compression plus shear)."""
    a, G = 1.0, 1.0
    for t, tol in ((1e-2, 0.03), (1e-3, 3e-3)):
        assert_allclose(radial_per_length(a, a + t, G, 0.5), 12 * math.pi * G * a ** 3 / t ** 3, rtol=tol)
    nu, t = 0.3, 1e-5
    M = 2 * G * (1 - nu) / (1 - 2 * nu)
    assert_allclose(radial_per_length(a, a + t, G, nu), math.pi * a * (M + G) / t, rtol=1e-3)


def test_rocking_and_tilting_of_a_tube():
    """Derived limit (no tilting closed form is cited): for a tube the slice model's tilting
    stiffness about the elastic centre is k_r' L^3 / 12 + m' L, with m' the antiplane rocking of a
    slice, pi G a^2 (a^2 + b^2) / (b^2 - a^2), whose thin-layer limit is pi G a^3 / t. rtol 1e-12;
    and for a long bush the radial term dominates (k_tilt -> k_r L^2 / 12)."""
    k = conical_layer_stiffness(L, A, B - A, 0.0, RUBBER)
    kr1 = radial_per_length(A, B, RUBBER.G, RUBBER.nu)
    m1 = float(rocking_per_length(A, B, RUBBER.G))
    assert_allclose(k.elastic_centre_m, L / 2, rtol=1e-12)
    assert_allclose(k.tilting_Nm_per_rad, kr1 * L ** 3 / 12 + m1 * L, rtol=1e-12)
    t = 1e-5
    assert_allclose(float(rocking_per_length(1.0, 1.0 + t, 1.0)), math.pi / t, rtol=1e-4)
    long = conical_layer_stiffness(100 * L, A, B - A, 0.0, RUBBER)
    assert_allclose(long.tilting_Nm_per_rad, long.radial_N_per_m * (100 * L) ** 2 / 12, rtol=1e-3)


@pytest.mark.parametrize("alpha_deg", [3.0, 10.0, 25.0])
def test_cone_quadrature_against_adaptive_integration(alpha_deg):
    """The Gauss slices against scipy's adaptive quad of the same slice integrals (rtol 1e-10), and
    the cone factors: torsion x (1 + tan^2 a), axial x (1 + E_c/G tan^2 a)."""
    a = math.radians(alpha_deg)
    t = math.tan(a)
    rho_b = A + L * t
    k = conical_layer_stiffness(L, rho_b, B - A, a, RUBBER)
    ri = lambda z: rho_b - z * t
    kt, _ = quad(lambda z: float(torsion_per_length(ri(z), ri(z) + B - A, RUBBER.G)), 0, L, epsrel=1e-13)
    kz, _ = quad(lambda z: 2 * math.pi * RUBBER.G / math.log((ri(z) + B - A) / ri(z)), 0, L, epsrel=1e-13)
    kr, _ = quad(lambda z: radial_per_length(ri(z), ri(z) + B - A, RUBBER.G, RUBBER.nu), 0, L, epsrel=1e-12)
    ec = compression_modulus(L / math.cos(a), (B - A) * math.cos(a), RUBBER)
    assert_allclose(k.torsional_Nm_per_rad, kt * (1 + t * t), rtol=1e-10)
    assert_allclose(k.axial_N_per_m, kz * (1 + ec / RUBBER.G * t * t), rtol=1e-10)
    assert_allclose(k.radial_N_per_m, kr, rtol=1e-10)


def test_compression_modulus_limits():
    """Bonded strip: incompressible -> 4 G (1 + S^2) (Gent & Lindley 1959 strip, rtol 1e-4 at
    nu = 0.5 - 1e-9); very wide strip -> confined modulus M = lambda + 2 G (rtol 1e-3)."""
    w, t = 0.015, 0.005
    S = w / (2 * t)
    inc = _rubber(0.5 - 1e-9)
    assert_allclose(compression_modulus(w, t, inc), 4 * inc.G * (1 + S * S), rtol=1e-4)
    nu = 0.3
    steelish = Material("s", 7800.0, shear_modulus_Pa=80e9, poisson_ratio=nu, allowable_shear_stress_Pa=1e8)
    M = 2 * steelish.G * (1 - nu) / (1 - 2 * nu)
    assert_allclose(compression_modulus(1e4 * t, t, steelish), M, rtol=1e-3)
    assert compression_modulus(w, t, RUBBER) < 2 * RUBBER.G * (1 - RUBBER.nu) / (1 - 2 * RUBBER.nu)


def test_radial_shear_stress_of_a_tube(ref):
    r = ref.updated({"ring.cone_angle_deg": 0.0, "ring.load_path": "radial"}).ring
    a = r.small_inner_radius_m
    assert_allclose(radial_max_shear_stress(r, 100.0), 100.0 / (2 * math.pi * a ** 2 * r.length_m), rtol=1e-12)


def test_reference_silicone_ring_both_paths(ref):
    """The expectation: the radial path is about 9 times stiffer in torsion for the
    reference silicone ring (measured 8.80). Golden values, rtol 1e-9 (regenerate: webgear ring
    compare --json)."""
    ax = ring_stiffness(ref.ring, RUBBER)
    rad = ring_stiffness(ref.updated({"ring.load_path": "radial"}).ring, RUBBER)
    assert 8.0 < rad.torsional_Nm_per_rad / ax.torsional_Nm_per_rad < 10.0
    assert_allclose([rad.axial_N_per_m, rad.torsional_Nm_per_rad, rad.radial_N_per_m, rad.tilting_Nm_per_rad],
                    [1058159.7202680698, 737.5177681208055, 9213783.395173078, 491.2741641479006], rtol=1e-9)
    assert_allclose(rad.bending_N_per_m, rad.radial_N_per_m, rtol=0)
    # the cone is 3 deg: the radial-path torsion is within 1 % of a tube of the mean bore
    tube = conical_layer_stiffness(ref.ring.length_m, 0.5 * (ref.ring.big_inner_radius_m + ref.ring.small_inner_radius_m),
                                   ref.ring.thickness_m, 0.0, RUBBER)
    assert_allclose(rad.torsional_Nm_per_rad, tube.torsional_Nm_per_rad, rtol=1e-2)
