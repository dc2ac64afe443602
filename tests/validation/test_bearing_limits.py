"""Journal bearing against its analytic limits: Ocvirk's short bearing and the long
half-Sommerfeld bearing."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.bearing.analytic import half_sommerfeld_long, ocvirk
from webgear.physics.bearing.grid import Grid
from webgear.physics.bearing.journal import ReynoldsBearing

ECC = [0.1, 0.3, 0.5, 0.7]


@pytest.fixture(scope="module")
def short():
    return ReynoldsBearing()


@pytest.mark.parametrize("e", ECC)
def test_gumbel_short_bearing_matches_ocvirk(short, e):
    # Ocvirk (Friswell et al. 2010, sec. 5.5) is the pi-film short bearing, i.e. the Gumbel
    # film as L/D -> 0; at L/D = 0.02 the finite-length correction is ~(L/D)^2.
    # Tolerance: 1 % on S, on every one of the 8 coefficients, and 1 % of phi on the attitude.
    r = short.solve_point(0.02, e, "gumbel")
    ref = ocvirk(e, 0.02)
    assert_allclose(r["sommerfeld"], ref.sommerfeld, rtol=0.01)
    assert_allclose(r["attitude_rad"], ref.attitude_rad, rtol=0.01)
    assert_allclose(r["K"], ref.K, rtol=0.01)
    assert_allclose(r["C"], ref.C, rtol=0.01)


@pytest.mark.parametrize("e", ECC)
def test_reynolds_short_bearing_matches_ocvirk(short, e):
    # In the short-bearing limit the Swift-Stieber film ruptures where the Ocvirk pressure
    # changes sign, so the Reynolds solution tends to Ocvirk too. Tolerance: 1 % on S and
    # attitude; 1 % of the largest entry of each matrix for the coefficients (K_yx crosses
    # zero at e = 0.663, so a per-entry relative tolerance is meaningless there).
    r = short.solve_point(0.02, e, "reynolds")
    ref = ocvirk(e, 0.02)
    assert_allclose(r["sommerfeld"], ref.sommerfeld, rtol=0.01)
    assert_allclose(r["attitude_rad"], ref.attitude_rad, rtol=0.01)
    assert_allclose(r["K"], ref.K, atol=0.01 * np.abs(ref.K).max())
    assert_allclose(r["C"], ref.C, atol=0.01 * np.abs(ref.C).max())


def test_gumbel_long_bearing_tends_to_half_sommerfeld():
    # The end leakage of a finite bearing falls as D/L; fitting S(L/D) = S_inf + a/(L/D) + b/(L/D)^2
    # through L/D = 4, 8, 16 extrapolates to the infinitely long bearing.
    # Tolerance: 1 % on S_inf and 0.3 deg on the attitude; the error must shrink with L/D.
    e = 0.5
    s_ref, att_ref = half_sommerfeld_long(e)
    lds = np.array([4.0, 8.0, 16.0])
    res = [ReynoldsBearing(grid=Grid(200, n)).solve_point(ld, e, "gumbel") for ld, n in zip(lds, (40, 56, 80))]
    s = np.array([r["sommerfeld"] for r in res])
    att = np.array([r["attitude_rad"] for r in res])
    assert np.all(np.diff(np.abs(s / s_ref - 1)) < 0)
    design = np.stack([np.ones(3), 1 / lds, 1 / lds ** 2], axis=1)
    s_inf = np.linalg.solve(design, s)[0]
    att_inf = np.linalg.solve(design, att)[0]
    assert_allclose(s_inf, s_ref, rtol=0.01)
    assert_allclose(math.degrees(att_inf), math.degrees(att_ref), atol=0.3)
