"""The Ocvirk fixture against an independent numerical solution of the same short-bearing film.

Independent method: the short-bearing pressure p = 6 mu G (z^2 - L^2/4) / h^3 with
G = (omega/2) dh/dtheta + dh/dt, integrated over z in closed form and over theta numerically
(200,000 points, half-Sommerfeld clipping), for a journal placed at the fixture's eccentricity
and attitude; K and C by central differences of the film force in displacement and velocity.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.bearing.protocol import BearingModel
from webgear.physics.bearing.analytic import ShortBearing

MU, OMEGA, R, L, C = 1.0, 1.0, 1.0, 0.1, 1.0
TH = np.linspace(0.0, 2.0 * np.pi, 200_001)[:-1]


def film_force(x, y, xd, yd):
    h = C - x * np.cos(TH) - y * np.sin(TH)
    g = 0.5 * OMEGA * (x * np.sin(TH) - y * np.cos(TH)) - xd * np.cos(TH) - yd * np.sin(TH)
    p = np.maximum(-MU * L ** 3 * g / h ** 3, 0.0)  # axial integral of the pressure, cavitated below 0
    d = TH[1] - TH[0]
    return -R * d * np.array([np.sum(p * np.cos(TH)), np.sum(p * np.sin(TH))])


@pytest.mark.parametrize("e", [0.1, 0.5, 0.8])
def test_ocvirk_closed_forms_match_the_integrated_film(e):
    m = ShortBearing().dimensionless(L / (2 * R), e)
    phi = float(m.attitude_rad)
    state = np.array([e * C * np.cos(phi), e * C * np.sin(phi), 0.0, 0.0])
    F = film_force(*state)
    W = np.hypot(*F)
    # the film pushes straight back against a load along +x: attitude is right to 1e-9 rad
    assert_allclose(np.arctan2(F[1], -F[0]), 0.0, atol=1e-8)
    # Sommerfeld: rectangle rule on a periodic smooth integrand, exact to ~1e-9; tolerance 1e-7
    assert_allclose(MU * OMEGA / (2 * np.pi) * L * 2 * R * (R / C) ** 2 / W, m.sommerfeld, rtol=1e-7)
    K, Cm = np.empty((2, 2)), np.empty((2, 2))
    step = 1e-6
    for j in range(2):
        dx = np.zeros(4)
        dx[j] = step
        K[:, j] = -(film_force(*(state + dx)) - film_force(*(state - dx))) / (2 * step)
        dv = np.zeros(4)
        dv[2 + j] = step
        Cm[:, j] = -(film_force(*(state + dv)) - film_force(*(state - dv))) / (2 * step)
    # central differences at step 1e-6: error ~1e-6 relative to the matrix norm; tolerance 1e-4
    assert_allclose(K * C / W, m.K, atol=1e-4 * np.linalg.norm(m.K))
    assert_allclose(Cm * C * OMEGA / W, m.C, atol=1e-4 * np.linalg.norm(m.C))


def test_fixture_is_a_bearing_model_and_matches_the_published_short_bearing_limit():
    assert isinstance(ShortBearing(), BearingModel)
    e = np.array([0.2, 0.6])
    m = ShortBearing().dimensionless(0.5, e)
    # tan(phi) = pi sqrt(1 - e^2) / (4 e) (Friswell et al. 2010, sec. 5.5)
    assert_allclose(np.tan(m.attitude_rad), np.pi * np.sqrt(1 - e ** 2) / (4 * e), rtol=1e-12)
    assert_allclose(m.C[..., 0, 1], m.C[..., 1, 0], rtol=0)  # symmetric damping of a pi film
