"""Spline Fourier series: against scipy's periodic cubic spline integrated numerically, exact
reproduction of the samples, mean, chunked evaluation, bad input.

Tolerances: coefficients vs quadrature of the scipy spline 1e-8 relative to the largest;
sample reproduction with 4000 harmonics 1e-6 (the truncation tail of a C2 spline falls as k^-4).
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.interpolate import CubicSpline

from webgear.physics.errors import InputError
from webgear.physics.mesh.fourier import fourier_series_value, rms_error, spline_fourier


def samples(P=40, seed=3):
    rng = np.random.default_rng(seed)
    t = np.arange(P) / P
    return t, 1.0 + 0.1 * np.cos(2 * np.pi * t) + 0.05 * rng.normal(size=P)


def test_coefficients_match_periodic_cubic_spline():
    t, y = samples()
    km, A, B = spline_fourier(y, 60)
    cs = CubicSpline(np.append(t, 1.0), np.append(y, y[0]), bc_type="periodic")
    x = (np.arange(20000) + 0.5) / 20000                      # midpoint rule: spectrally accurate
    s = cs(x)
    k = np.arange(1, 61)
    A_ref = 2 * np.mean(s[None, :] * np.cos(2 * np.pi * k[:, None] * x), axis=1)
    B_ref = 2 * np.mean(s[None, :] * np.sin(2 * np.pi * k[:, None] * x), axis=1)
    assert_allclose(km, s.mean(), rtol=1e-10)
    assert_allclose(A, A_ref, atol=1e-8 * np.abs(A_ref).max())
    assert_allclose(B, B_ref, atol=1e-8 * np.abs(B_ref).max())


def test_mean_and_sample_reproduction():
    _, y = samples()
    km, A, B = spline_fourier(y, 4000)
    assert km == pytest.approx(y.mean(), rel=1e-15)
    assert rms_error(y, km, A, B) < 1e-6


def test_chunked_evaluation_and_shape():
    _, y = samples()
    km, A, B = spline_fourier(y, 50)
    phi = np.linspace(0, 4 * np.pi, 1001).reshape(7, 143)
    # the chunks change the shape of the matrix-vector products, so BLAS may sum the 50 terms in
    # another order: a few roundings of the terms, which the mean stiffness dominates (~1e-15)
    assert_allclose(fourier_series_value(km, A, B, phi, chunk=100), fourier_series_value(km, A, B, phi), rtol=1e-13)
    assert fourier_series_value(km, A, B, phi).shape == (7, 143)


@pytest.mark.parametrize("y, n", [(np.array([1.0, 2.0, np.nan, 1.0, 2.0]), 5), (np.ones(8), 0), (np.ones(3), 5)])
def test_bad_input(y, n):
    with pytest.raises(InputError):
        spline_fourier(y, n)
