"""The full model's Lyapunov renormalisation (``kernel.benettin_renormalise``, Benettin's method;
here on a shadow trajectory, in the kernel on a tangent vector) on flows with published largest
exponents.

Only the stepper is written here (classical RK4, the flows are smooth); the separation norm,
the renormalisation, the accumulation and the estimate are the kernel's compiled functions,
the same ones ``run_item`` calls after a window.
"""

import math

import numpy as np
from numba import njit
from numpy.testing import assert_allclose

from webgear.physics.dynamics.kernel import benettin_renormalise, shadow_start


@njit(cache=True)
def _lorenz(t, y, out):
    out[0] = 10.0 * (y[1] - y[0])
    out[1] = y[0] * (28.0 - y[2]) - y[1]
    out[2] = y[0] * y[1] - (8.0 / 3.0) * y[2]


@njit(cache=True)
def _ueda(t, y, out):
    """x'' + 0.05 x' + x^3 = 7.5 cos t as (x, x')."""
    out[0] = y[1]
    out[1] = -0.05 * y[1] - y[0] ** 3 + 7.5 * math.cos(t)


@njit(cache=True)
def _rk4(f, W, r, t, h, k):
    m = W.shape[1]
    y = W[r]
    f(t, y, k[0])
    for i in range(m):
        k[4, i] = y[i] + 0.5 * h * k[0, i]
    f(t + 0.5 * h, k[4], k[1])
    for i in range(m):
        k[4, i] = y[i] + 0.5 * h * k[1, i]
    f(t + 0.5 * h, k[4], k[2])
    for i in range(m):
        k[4, i] = y[i] + h * k[2, i]
    f(t + h, k[4], k[3])
    for i in range(m):
        y[i] += h * (k[0, i] + 2.0 * k[1, i] + 2.0 * k[2, i] + k[3, i]) / 6.0


@njit(cache=True)
def _largest_exponent(f, y0, h, per_interval, intervals, transient, d0):
    """Benettin on dy/dt = f(t, y) with RK4 steps h; renormalisation every ``per_interval`` steps."""
    m = y0.size
    W = np.zeros((1, m))
    Ws = np.zeros((1, m))
    W[0] = y0
    k = np.zeros((5, m))
    t = 0.0
    for _ in range(transient):
        _rk4(f, W, 0, t, h, k)
        t += h
    wts = np.ones(m)
    ydir = np.ones(m) / math.sqrt(m)
    d = shadow_start(W, 0, Ws, 0, ydir, d0, wts, m)
    acc = np.zeros(4)
    for _ in range(intervals):
        for _ in range(per_interval):
            _rk4(f, W, 0, t, h, k)
            _rk4(f, Ws, 0, t, h, k)
            t += h
        if not benettin_renormalise(W, 0, Ws, 0, wts, m, d, per_interval * h, acc):
            break
    return acc


def test_lorenz_largest_exponent():
    """Lorenz (sigma 10, rho 28, beta 8/3): lambda_1 = 0.9056 1/(time unit) (Sprott, Chaos and
    Time-Series Analysis, Oxford 2003, Appendix A.1; RK4, Gram-Schmidt, 1e6 time units).
    Here 5000 time units after 50 of transient: the finite-time estimate scatters by ~0.01
    (1/sqrt(T) with the exponent's correlation time), so rtol 2 %."""
    acc = _largest_exponent(_lorenz, np.array([1.0, 1.0, 20.0]), 0.005, 20, 50_000, 10_000, 1e-8)
    assert acc[2] == 50_000
    assert_allclose(acc[3], 0.9056, rtol=0.02)


def test_ueda_largest_exponent():
    """Ueda's oscillator x'' + 0.05 x' + x^3 = 7.5 cos t (Ueda, J. Stat. Phys. 20, 181, 1979):
    lambda_1 = 0.0999 1/(time unit) with exponents (0.0999, 0, -0.1499), whose sum is -0.05 as
    it must be (Sprott, Chaos and Time-Series Analysis, Oxford 2001, pp. 182-183 and 429, RK4);
    Sprott's own table gives 0.1034 for another run length, so the published value is known to
    3.5 %. Renormalised once per forcing period (2 pi, as the kernel does once per mesh period),
    over 40000 periods: measured from 4 starts 1e-9 apart 0.10312 on average, one run's std 0.00044
    (0.4 %; 4000 periods scatter ten times more). The estimate must lie between the two published
    values, widened by 3 std of one run (1.3 %)."""
    T = 2 * math.pi
    acc = _largest_exponent(_ueda, np.array([2.5, 0.0]), T / 200, 200, 40_000, 200 * 100, 1e-8)
    assert acc[2] == 40_000
    assert 0.0999 - 0.0013 < acc[3] < 0.1034 + 0.0013


def test_renormalisation_of_a_linear_flow_is_exact():
    """x' = a x (a = 0.3): the separation grows exactly as e^(a t), whatever d0 and interval."""
    @njit
    def grow(t, y, out):
        out[0] = 0.3 * y[0]
    acc = _largest_exponent(grow, np.array([1.0]), 0.01, 10, 100, 0, 1e-6)
    # RK4 error ~1e-15 per step; the separation is a difference of O(10) states at 1e-6: 1e-9 round-off
    assert_allclose(acc[3], 0.3, rtol=1e-7)
