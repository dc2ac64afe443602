"""Motion labels and the Lyapunov exponent of the compiled kernel on the Kahraman-Singh
oscillator (``oscillator``: one mesh element with backlash and time-varying stiffness, the
26-DOF model's kernel, ETDRK4 step and Benettin estimate), against independent computations.

x'' + 2 zeta x' + k(tau) g(x) = F_m + F_1 Omega^2 cos(Omega tau), k = 1 - a_1 cos(Omega tau),
g the unit dead zone; zeta = 0.05, F_m = 0.1, a_1 = 0.2, F_1 = 0.2 (``CASE``).

The independent reference is ``reference.ks_lyapunov_reference``: scipy's DOP853 at rtol 1e-10
with every contact switch x = +-1 located as an event, and the variational equations (not a
shadow trajectory) renormalised once per forcing period.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.dynamics.classify import CHAOS_THRESHOLD, classify, distinct_points, section_period
from webgear.physics.dynamics.oscillator import KSParameters, response, responses
from webgear.physics.dynamics.reference import floquet_exponents, ks_lyapunov_reference

CASE = KSParameters(zeta=0.05, Fm=0.1, F=(0.2, 0.0, 0.0), a=(0.2, 0.0, 0.0))
OMEGA_CHAOS = 1.0
# A finite-time exponent of a chaotic motion is a random number: a change in the last bits of
# one step (another CPU's vector kernels, another libm) sends the trajectory elsewhere within a
# few dozen periods, and the 4000-period estimate scatters about the exponent. One run's value
# therefore depends on the platform (on the machine that last stored one, 0.03786; on another,
# 0.03602 with the same code). What does not is the scatter's mean. Measured here over 16 starts
# 1e-9 apart (x0 = 1.1 + k 1e-9, k = 0..15; the platform's rounding does no more than that):
# ks_lyapunov_reference(CASE, 1.0, 4000, transient=200) gave 0.03735 on average, one run's std
# 0.0016 (min 0.0342, max 0.0402); the kernel (_kernel, 64 steps a period, 30 starts) gave
# 0.03740 on average, one run's std 0.0020 (0.0015 at 128 steps, 0.0014 at 256).
REF_LAMBDA = 0.03735     # per unit tau (lambda T = 0.235 per forcing period): the reference's mean
REF_MEAN_SE = 0.00041    # the standard error of that mean (0.0016 / sqrt(16))
REF_SCATTER = 0.0016     # the std of one reference run
KERNEL_SCATTER = 0.0020  # the std of one kernel run at 64 steps a period
TOL = 3 * math.hypot(KERNEL_SCATTER, REF_MEAN_SE)  # 3 std of one kernel run against the mean: 16 %
PERIODS = 4000
# Ten times longer kernel runs (benchmarks/lyapunov.py, 6 starts of 40000 periods after 100 of
# alignment, the tangent of the step with the switches located): mean 0.03808 at 64 steps, 0.03726
# at 128, 0.03761 at 256 (+1.9 %, -0.2 %, +0.7 % from REF_LAMBDA); one run's std 0.00046 at 128.
LONG_PERIODS = 40000
LONG_SCATTER = 0.00046
LONG_TOL = 3 * math.hypot(LONG_SCATTER, REF_MEAN_SE)  # 4.9 %, the reference mean's own 1.1 % included


def _kernel(omega, steps=64, periods=PERIODS, p=CASE, **kw):
    return response(p, omega, steps=steps, transient=400, window=64, lyapunov_periods=periods, **kw)


def _label(r, omega):
    pts = np.stack([r["poincare"], r["poincare_v"]], axis=1)
    return classify(r["steady"], r["period"], 1, r["lyapunov"], 2 * math.pi / omega, True, pts, 1.0)


def test_chaotic_case_exponent_matches_the_independent_method():
    """lambda_1 of the kernel (128 steps per forcing period, 40000 periods) against the
    event-located variational reference's mean 0.03735 +- ``LONG_TOL`` (the two follow different
    trajectories, so they agree only statistically: see ``REF_LAMBDA``)."""
    r = _kernel(OMEGA_CHAOS, steps=128, periods=LONG_PERIODS, lyapunov_align=100)
    assert not r["steady"]
    assert_allclose(r["lyapunov"], REF_LAMBDA, atol=LONG_TOL)
    label, n, _ = _label(r, OMEGA_CHAOS)
    assert label == "chaotic" and n == 0
    assert r["lyapunov"] * 2 * math.pi / OMEGA_CHAOS > 10 * CHAOS_THRESHOLD


@pytest.mark.parametrize("steps", [64, 256])
def test_chaotic_exponent_converges_with_the_step(steps):
    """The same at 64 and 256 steps (means of 6 starts +1.9 % and +0.7 %; 32 steps per period is not
    resolved, ``test_32_steps_is_not_resolved``)."""
    r = _kernel(OMEGA_CHAOS, steps=steps, periods=LONG_PERIODS, lyapunov_align=100)
    assert_allclose(r["lyapunov"], REF_LAMBDA, atol=LONG_TOL)


def test_32_steps_is_not_resolved():
    """At 32 steps per forcing period the step error changes the attractor: the estimate is far
    from the reference (which is why the kernel's step rule takes the mesh mode's 0.5 rad per step,
    here 2 pi / 64 ~ 0.1 rad at 64 steps). Measured over 10 starts: 0.0093 +- 0.0001, 0.028 from
    the reference, more than 4 ``TOL``."""
    r = _kernel(OMEGA_CHAOS, steps=32)
    assert abs(r["lyapunov"] - REF_LAMBDA) > 3 * TOL


def test_period_1_in_contact_has_exponent_minus_zeta():
    """Omega = 0.3: the teeth never separate (x > 1 throughout), so the motion is the linear Hill
    equation's: Liouville gives |mu_1 mu_2| = exp(-2 zeta T) and complex Floquet multipliers have
    |mu| = exp(-zeta T), i.e. lambda_1 = -zeta = -0.05 exactly. Tolerance 1 % (finite averaging of
    the rotating tangent vector over 500 periods)."""
    r = _kernel(0.3, periods=500)
    assert r["x_min"] > 1.0
    label, n, _ = _label(r, 0.3)
    assert label == "period-1" and n == 1
    assert_allclose(r["lyapunov"], -CASE.zeta, rtol=0.01)


def test_period_2_with_separation():
    """Omega = 0.55: the teeth separate (x_min < 1) and the motion is period-2: two section points,
    a negative exponent, and the same two points from the independent integrator started at the
    kernel's end state (after 60 periods for the flip mode to decay). The kernel crosses the
    backlash kink inside a step (an O(h^2) local error there), so its section points sit 6e-5 from
    the event-located ones at 64 steps: tolerance 2e-4."""
    r = _kernel(0.55, periods=500)
    assert r["x_min"] < 1.0
    label, n, _ = _label(r, 0.55)
    assert label == "period-2" and n == 2
    pts = np.stack([r["poincare"], r["poincare_v"]], axis=1)
    assert distinct_points(pts, 1.0) == 2
    ref = ks_lyapunov_reference(CASE, 0.55, 10, transient=60, y0=r["y_end"])
    sec = ref["section"][:, 0]
    assert_allclose(sec[2:], sec[:-2], atol=1e-6)             # repeats after 2 periods
    assert abs(sec[1] - sec[0]) > 0.1                          # not after 1
    assert_allclose(np.sort(sec[-2:]), np.sort(r["poincare"][np.isfinite(r["poincare"])][-2:]), atol=2e-4)


def test_period_2_exponent_is_the_largest_floquet_exponent():
    """Omega = 0.55 (period-2, the teeth separate twice a motion period): the kernel's exponent at
    256 steps against the largest Floquet exponent of the reference's monodromy over two forcing
    periods (-0.0200007 per unit tau): within 1 % (measured 0.34 %; 3.3 % at 64 steps, 0.64 % at
    128, 0.09 % at 512)."""
    T = 2 * math.pi / 0.55
    ref = ks_lyapunov_reference(CASE, 0.55, 40, transient=300, vectors=2)
    fl = floquet_exponents(ref["maps"], 2, T)
    assert_allclose(fl.sum(), -2 * CASE.zeta, atol=1e-9)
    r = _kernel(0.55, steps=256, periods=1000, lyapunov_align=100)
    assert r["steady"] and r["x_min"] < 1.0
    assert_allclose(r["lyapunov"], fl[0], rtol=0.01)


def test_period_2_label_is_the_section_period_not_the_kernel_lag():
    """A decaying flip mode (negative Floquet multiplier) lets samples match at lag 2 before lag 1;
    the label is the section's period: n = 1 for samples that repeat every period."""
    pts = np.column_stack([np.full(40, 1.2), np.full(40, 0.3)])
    assert section_period(pts, 1.0, 2) == 1
    assert classify(True, 2, 1, -0.05, 1.0, True, pts, 1.0)[0] == "period-1"


def test_coexisting_attractors_found_by_two_starts():
    """Kahraman-Singh jump region (golden test: both branches coexist between the jumps 0.59875 and
    0.83625): at Omega = 0.7 two starts of one batch reach the small- and the large-amplitude
    period-1 motions. Each is confirmed by the independent integrator from the same start
    (100 periods). The kernel's peak-to-peak is taken at its 32 step points per period, which
    misses a sinusoid's peak by up to 1 - cos(pi / 32) = 0.5 % at each end: rtol 1 %."""
    p = KSParameters(zeta=0.05, Fm=0.1, F=(0.01, 0.004, 0.002), a=(0.2, 0.1, 0.05))
    starts = [None, (-1.0, 0.0)]
    rs = responses(p, 0.7, starts, steps=32, transient=400, window=20)
    p2p = [r["p2p"] for r in rs]
    assert all(r["steady"] for r in rs)
    assert p2p[1] > 4 * p2p[0]
    for y0, r in zip(((p.Fm + 1.0, 0.0), starts[1]), rs):
        ref = ks_lyapunov_reference(p, 0.7, 1, transient=99, y0=y0)
        assert_allclose(r["p2p"], ref["p2p"], rtol=1e-2)


@pytest.mark.slow
def test_reference_exponent_of_the_chaotic_case():
    """The reference recomputed here (about 30 s) against its stored mean and against the kernel's
    estimate from the same start, each within 3 standard deviations of the difference (the
    measured scatters of one run, ``REF_LAMBDA``); and the spread of its 10 blocks of 400 periods,
    an estimate of one run's std, against the measured one (over the 16 runs the block estimate
    was 0.6-1.6 times it: bounds 0.3-3)."""
    ref = ks_lyapunov_reference(CASE, OMEGA_CHAOS, PERIODS, transient=200)
    T = 2 * math.pi / OMEGA_CHAOS
    blocks = ref["log_growth"].reshape(10, -1).sum(axis=1) / (PERIODS // 10 * T)
    assert_allclose(ref["lyapunov"], REF_LAMBDA, atol=3 * math.hypot(REF_SCATTER, REF_MEAN_SE))
    kernel = _kernel(OMEGA_CHAOS)["lyapunov"]
    assert_allclose(kernel, ref["lyapunov"], atol=3 * math.hypot(REF_SCATTER, KERNEL_SCATTER))
    se = blocks.std(ddof=1) / math.sqrt(10)
    assert 0.3 * REF_SCATTER <= se <= 3 * REF_SCATTER
