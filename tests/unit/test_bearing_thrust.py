"""Squeeze-film thrust plate (seed Eq. 20-24)."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad, solve_bvp

from webgear.physics.bearing.thrust import (seed_stiffness, squeeze_film_damping, squeeze_film_force,
                                    squeeze_film_pressure, supply_force, thrust_pair_force)
from webgear.physics.errors import InputError

MU = 0.02


def test_damping_matches_closed_form_annular_squeeze(ref):
    # B = 3 pi mu / (2 h^3) [R2^4 - R1^4 - (R2^2 - R1^2)^2 / ln(R2/R1)], and the seed's
    # Eq. 23/24 bracket gives D = -B; tolerance 1e-12 relative (same algebra, two forms)
    p = ref.bearing.thrust
    r1, r2, h = p.inner_radius_m, p.outer_radius_m, 37e-6
    closed = 3 * math.pi * MU / (2 * h ** 3) * (r2 ** 4 - r1 ** 4 - (r2 ** 2 - r1 ** 2) ** 2 / math.log(r2 / r1))
    lg = math.log(r1) - math.log(r2)
    seed_d = 6 * math.pi * MU / h ** 3 * (0.5 * (r1 ** 4 - r1 ** 2 * r2 ** 2) - (r1 ** 2 - r2 ** 2) ** 2 / 4 * (1 + 1 / lg))
    assert_allclose(squeeze_film_damping(p, MU, h), closed, rtol=1e-12)
    assert_allclose(-seed_d, closed, rtol=1e-12)


def test_pressure_and_force_match_independent_numerical_solution(ref):
    # Eq. 20 solved as a boundary-value problem (scipy solve_bvp) and integrated by quad;
    # tolerance 1e-4 relative on the pressure and the force
    p = ref.bearing.thrust
    h, hdot = 45e-6, -3e-3
    r1, r2 = p.inner_radius_m, p.outer_radius_m
    src = 12 * MU * hdot / h ** 3

    def rhs(r, y):  # y = (p, r dp/dr)
        return np.vstack([y[1] / r, src * r])

    def bc(ya, yb):
        return np.array([ya[0] - p.supply_pressure_Pa, yb[0]])

    r = np.linspace(r1, r2, 50)
    sol = solve_bvp(rhs, bc, r, np.zeros((2, r.size)), tol=1e-6, max_nodes=100000)
    assert sol.success
    rr = np.linspace(r1, r2, 200)
    scale = np.abs(sol.sol(rr)[0]).max()
    assert_allclose(squeeze_film_pressure(p, MU, h, hdot, rr), sol.sol(rr)[0], atol=1e-4 * scale)
    w_num = quad(lambda x: 2 * math.pi * x * sol.sol(x)[0], r1, r2, epsabs=0, epsrel=1e-10)[0]
    assert_allclose(squeeze_film_force(p, MU, h, hdot), w_num, rtol=1e-4)


def test_signs_supply_force_and_seed_stiffness(ref):
    p = ref.bearing.thrust
    h = p.film_m
    assert supply_force(p) > 0                                   # supply pressure pushes apart
    assert squeeze_film_force(p, MU, h, 1e-3) < supply_force(p)  # thickening film sucks together
    assert squeeze_film_force(p, MU, h, -1e-3) > supply_force(p)
    assert seed_stiffness(p, MU, h, 0.0) == 0.0                  # no static stiffness
    # seed K = dW/dh: check against a central difference (tolerance 1e-6 relative)
    dh = 1e-9
    fd = (squeeze_film_force(p, MU, h + dh, 2e-3) - squeeze_film_force(p, MU, h - dh, 2e-3)) / (2 * dh)
    assert_allclose(seed_stiffness(p, MU, h, 2e-3), fd, rtol=1e-6)


def test_vectorised_and_pair_force(ref):
    p = ref.bearing.thrust
    h = np.linspace(10e-6, 90e-6, 7)
    w = squeeze_film_force(p, MU, h[:, None], np.array([-1e-3, 0.0, 1e-3]))
    assert w.shape == (7, 3)
    z = np.array([-20e-6, 0.0, 20e-6])
    f = thrust_pair_force(p, MU, z, 1e-3)
    b = squeeze_film_damping(p, MU, p.film_m - z) + squeeze_film_damping(p, MU, p.film_m + z)
    assert_allclose(f, -b * 1e-3, rtol=1e-12)      # supply forces cancel: pure damping
    assert_allclose(thrust_pair_force(p, MU, 20e-6, 0.0), 0.0, atol=1e-9)


@pytest.mark.parametrize("h", [0.0, -1e-6, float("nan")])
def test_non_positive_film_is_rejected(ref, h):
    with pytest.raises(InputError, match="h_m"):
        squeeze_film_force(ref.bearing.thrust, MU, h, 0.0)
    with pytest.raises(InputError, match="z_m"):
        thrust_pair_force(ref.bearing.thrust, MU, ref.bearing.thrust.film_m, 0.0)
    with pytest.raises(InputError, match="viscosity"):
        squeeze_film_damping(ref.bearing.thrust, -1.0, 1e-5)
