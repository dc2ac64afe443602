"""Light and zero loads on a plain journal bearing (webgear.physics.bearing.light): the concentric
limits against the closed forms, continuity of the finite-difference solver down to e = 0,
and equilibria below the model's search range."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.bearing.analytic import ShortBearing, concentric_long, concentric_short, ocvirk
from webgear.physics.bearing.grid import Grid
from webgear.physics.bearing.journal import ReynoldsBearing, journal_coefficients
from webgear.physics.bearing.light import E_FLOOR, concentric, film_scaled
from webgear.physics.design import JournalBearing
from webgear.physics.errors import InputError

JB = JournalBearing(diameter_m=0.04, length_m=0.02, radial_clearance_m=40e-6, viscosity_Pa_s=0.02)
RPM = 3000.0


def _scales(jb, rpm):
    """mu omega R L (R/c)^2 / c (N/m) and mu R L (R/c)^2 / c (N s/m)."""
    r, c = 0.5 * jb.diameter_m, jb.radial_clearance_m
    film = jb.viscosity_Pa_s * r * jb.length_m * (r / c) ** 2 / c
    return film * rpm * math.pi / 30.0, film


def test_ocvirk_formulas_tend_to_the_concentric_closed_form():
    # analytic.ocvirk at e = 1e-6, film-scaled, against pi (L/D)^2 and 2 pi (L/D)^2; the
    # direct stiffness and cross damping vanish like e (Ocvirk: Kf_xx = 4 e (L/D)^2).
    # Tolerance 1e-9 relative (the O(e^2) corrections are ~1e-12).
    kf, cf = film_scaled(ocvirk(1e-6, 0.5))
    k0, c0 = concentric_short(0.5)
    assert_allclose([kf[0, 1], -kf[1, 0], cf[0, 0], cf[1, 1]], [k0, k0, c0, c0], rtol=1e-9)
    assert_allclose(kf[0, 0], 4e-6 * 0.25, rtol=1e-5)
    assert abs(cf[0, 1]) < 1e-5 * c0


def test_zero_load_short_bearing_is_the_dimensional_closed_form():
    # K_xy = -K_yx = pi mu omega R L^3 / (4 c^3), C_xx = C_yy = pi mu R L^3 / (2 c^3), both
    # rotation invariant; K_xx, K_yy, C_xy are O(E_FLOOR) of them. Tolerance 1e-9 relative.
    r, c, l, mu = 0.02, 40e-6, 0.02, 0.02
    omega = RPM * math.pi / 30.0
    kxy, cxx = math.pi * mu * omega * r * l ** 3 / (4 * c ** 3), math.pi * mu * r * l ** 3 / (2 * c ** 3)
    for rot, angle in ((1, 0.0), (-1, 1.0)):
        b = journal_coefficients(JB, 0.0, RPM, load_angle_rad=angle, rotation=rot, model=ShortBearing())
        k, cc = b.K_N_per_m, b.C_Ns_per_m
        assert_allclose([k[0, 1], -k[1, 0]], [rot * kxy] * 2, rtol=1e-9)
        assert_allclose([cc[0, 0], cc[1, 1]], [cxx, cxx], rtol=1e-9)
        assert abs(k[0, 0]) < 1e-6 * kxy and abs(k[0, 0] - k[1, 1]) < 1e-9 * kxy and abs(cc[0, 1]) < 1e-6 * cxx
        assert b.eccentricity == 0.0 and b.min_film_m == c and np.all(b.journal_position_m == 0.0)
        assert b.sommerfeld == math.inf and b.to_dict()["sommerfeld"] is None


@pytest.mark.parametrize("cavitation, tol", [("gumbel", 0.002), ("reynolds", 0.01)])
def test_finite_difference_concentric_short_bearing_matches_ocvirk(cavitation, tol):
    # L/D = 0.02 (finite-length correction ~ (L/D)^2). Measured: Gumbel 0.03 % on Kf_xy and Cf;
    # Reynolds 0.41 % (its rotation-averaged K_xy, C_xx: the Swift-Stieber film at e -> 0 is
    # not exactly the pi film). Tolerances 0.2 % and 1 %.
    kf, cf, _ = concentric(ReynoldsBearing(), 0.02, cavitation)
    k0, c0 = concentric_short(0.02)
    assert_allclose([kf[0, 1], cf[0, 0]], [k0, c0], rtol=tol)
    assert abs(kf[0, 0]) < 1e-5 * k0


def test_finite_difference_concentric_long_bearing_tends_to_half_sommerfeld():
    # Gumbel film at L/D = 4, 8, 16: Kf_xy(L/D) = a + b/(L/D) + c/(L/D)^2 extrapolated to
    # L/D -> infinity against 3 pi, and Cf_xx against 6 pi. Tolerance 1 %; the error must
    # shrink with L/D.
    lds = np.array([4.0, 8.0, 16.0])
    res = [concentric(ReynoldsBearing(grid=Grid(200, n)), ld, "gumbel") for ld, n in zip(lds, (40, 56, 80))]
    design = np.stack([np.ones(3), 1 / lds, 1 / lds ** 2], axis=1)
    for j, ref in enumerate(concentric_long()):
        v = np.array([(r[0][0, 1], r[1][0, 0])[j] for r in res])
        assert np.all(np.diff(np.abs(v / ref - 1)) < 0)
        assert_allclose(np.linalg.solve(design, v)[0], ref, rtol=0.01)


def test_finite_difference_coefficients_are_continuous_down_to_e_zero():
    # Reynolds film, L/D 0.5: the film-scaled coefficients at e = 1e-3 and 1e-4 against the
    # e -> 0 limit (the solve at E_FLOOR = 1e-7, itself O(1e-7) from it). The difference is
    # O(e): at most 2 e (measured max 1.75 e, on Kf_yy), and it shrinks tenfold from 1e-3 to 1e-4
    # (ratio 10 within 1 %). The leading terms (Kf_xy ~ 0.72, Cf ~ 1.44) move by O(e^2) only.
    rb = ReynoldsBearing()
    limit = np.concatenate([m.ravel() for m in film_scaled(rb.dimensionless(0.5, E_FLOOR))])
    diff = {}
    for e in (1e-3, 1e-4):
        v = np.concatenate([m.ravel() for m in film_scaled(rb.dimensionless(0.5, e))])
        diff[e] = np.abs(v - limit)
        assert diff[e].max() < 2.0 * e
        assert diff[e][[1, 2, 4, 7]].max() < 20.0 * e * e  # Kxy, Kyx, Cxx, Cyy
    big = diff[1e-3] > 1e-4
    assert_allclose(diff[1e-3][big] / diff[1e-4][big], 10.0, rtol=0.01)


def test_zero_load_is_the_rotation_average_of_the_vanishing_load_limit():
    # Swift-Stieber film, L/D 0.5: the load-frame limit is 0.33 % from rotation invariant
    # (Kf_xy 0.72255 vs -Kf_yx 0.72017, Cf 1.44513 vs 1.44036); the zero-load record is its
    # mean (tolerance 1e-12) and the anisotropy stays below 0.5 %.
    rb = ReynoldsBearing()
    kf, cf = film_scaled(rb.dimensionless(0.5, E_FLOOR))
    assert abs(kf[0, 1] + kf[1, 0]) < 0.005 * kf[0, 1] and abs(cf[0, 0] - cf[1, 1]) < 0.005 * cf[0, 0]
    b = journal_coefficients(JB, 0.0, RPM)
    ks, cs = _scales(JB, RPM)
    assert_allclose(b.K_load_N_per_m[0, 1], 0.5 * (kf[0, 1] - kf[1, 0]) * ks, rtol=1e-12)
    assert_allclose(b.C_load_Ns_per_m[0, 0], 0.5 * (cf[0, 0] + cf[1, 1]) * cs, rtol=1e-12)
    assert b.K_load_N_per_m[0, 1] == -b.K_load_N_per_m[1, 0]


def test_a_load_below_the_search_range_is_solved_at_its_own_eccentricity():
    # 0.05 N at 3000 rpm: S = 4000, above S(e = 1e-3) = 440.5, so e ~ 1.1e-4. The solution must
    # be the model's at that e (S matched to 1e-8), S e that at e = 1e-3 to 3e-6 (S e = const + O(e^2):
    # measured 1.95e-6 between e = 1e-3 and 1e-4),
    # and its dimensional K, C within 2 e of the film scale from the zero-load record.
    rb = ReynoldsBearing()
    b = journal_coefficients(JB, 0.05, RPM)
    assert 1e-5 < b.eccentricity < 1e-3 and b.eccentricity == float(b.dimensionless.eccentricity)
    assert_allclose(b.dimensionless.sommerfeld, b.sommerfeld, rtol=1e-8)
    s_lo = float(rb.dimensionless(0.5, 1e-3).sommerfeld)
    assert_allclose(b.sommerfeld * b.eccentricity, s_lo * 1e-3, rtol=3e-6)
    zero = journal_coefficients(JB, 0.0, RPM)
    ks, cs = _scales(JB, RPM)
    assert np.abs(b.K_N_per_m - zero.K_N_per_m).max() < (2 * b.eccentricity + 0.005) * ks
    assert_allclose(b.load_N, 0.05, rtol=1e-12)


def test_a_load_below_the_floor_takes_the_coefficients_at_the_floor():
    # 1e-9 N: e = 2.2e-12 < E_FLOOR. e from S e = S(E_FLOOR) E_FLOOR (tolerance 1e-12), the
    # coefficients those at E_FLOOR in the load frame (error O(E_FLOOR) of the film scale).
    rb = ReynoldsBearing()
    b = journal_coefficients(JB, 1e-9, RPM)
    floor = rb.dimensionless(0.5, E_FLOOR)
    assert_allclose(b.eccentricity * b.sommerfeld, E_FLOOR * float(floor.sommerfeld), rtol=1e-12)
    ks, _ = _scales(JB, RPM)
    assert_allclose(b.K_load_N_per_m, film_scaled(floor)[0] * ks, rtol=1e-12)


@pytest.mark.parametrize("load", [-1.0, float("nan"), float("inf")])
def test_negative_or_non_finite_load_is_an_error(load):
    with pytest.raises(InputError, match="load_N"):
        journal_coefficients(JB, load, RPM, model=ShortBearing())


def test_zero_load_on_a_grooved_bearing_is_an_error():
    grooved = JournalBearing(diameter_m=0.04, length_m=0.02, radial_clearance_m=40e-6, viscosity_Pa_s=0.02,
                             grooves=2)
    with pytest.raises(InputError, match="load line"):
        journal_coefficients(grooved, 0.0, RPM, model=ShortBearing())
