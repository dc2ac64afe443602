"""The independent reference's two tangent vectors on the Kahraman-Singh oscillator with tooth
separation: Floquet exponents of periodic orbits and the exact sum rule.

x'' + 2 zeta x' + (1 + alpha cos Omega tau) g(x) = F_m + F_a cos Omega tau, g the unit dead zone,
zeta 0.05, F_m 0.1, Omega 0.8; in ``KSParameters``' convention (forcing F_1 Omega^2 cos, stiffness
1 - a_1 cos): F_1 = F_a / Omega^2, a_1 = -alpha. Both cases below settle on a period-1 orbit that
separates twice a period (about 680 switches located over 340 periods).

The flow's divergence is -2 zeta in every zone (the dead zone changes the stiffness term only), and
the switches need no saltation (the force is continuous), so lambda_1 + lambda_2 = -2 zeta exactly:
measured to 2e-12 and 1e-12. On a periodic orbit the Benettin exponents are its Floquet exponents
(log |mu| / T of the monodromy matrix's eigenvalues), measured equal to 8 digits.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.dynamics.kernel import crossing_share
from webgear.physics.dynamics.oscillator import KSParameters, response
from webgear.physics.dynamics.reference import floquet_exponents, ks_lyapunov_reference

OMEGA = 0.8
T = 2 * math.pi / OMEGA
CASES = {  # (alpha, F_a): the reference's (lambda_1, lambda_2) per unit tau at rtol 1e-10, measured
    "constant stiffness": ((0.0, 0.12), (-0.0338204, -0.0661796)),
    "varying stiffness": ((0.2, 0.15), (-0.0191149, -0.0808851)),
}


def _params(alpha: float, Fa: float) -> KSParameters:
    return KSParameters(zeta=0.05, Fm=0.1, F=(Fa / OMEGA ** 2, 0.0, 0.0), a=(-alpha, 0.0, 0.0))


@pytest.fixture(scope="module", params=sorted(CASES))
def case(request):
    (alpha, Fa), expected = CASES[request.param]
    p = _params(alpha, Fa)
    return p, ks_lyapunov_reference(p, OMEGA, 40, transient=300, vectors=2), expected


def test_the_pair_sums_to_minus_two_zeta(case):
    p, r, _ = case
    assert r["switches"] > 600       # the orbit separates: the rule holds through the switches
    assert_allclose(r["lyapunov"] + r["lyapunov_2"], -2 * p.zeta, rtol=0, atol=1e-9)


def test_periodic_orbit_exponents_are_its_floquet_exponents(case):
    p, r, expected = case
    sec = r["section"]
    assert np.max(np.abs(sec[-1] - sec[-2])) < 1e-8 and np.max(np.abs(sec[-1] - sec[0])) < 1e-8   # period 1
    fl = floquet_exponents(r["maps"], 1, T)
    assert_allclose(fl, [r["lyapunov"], r["lyapunov_2"]], rtol=1e-6)
    assert_allclose(fl, expected, rtol=1e-5)
    assert_allclose(fl.sum(), -2 * p.zeta, atol=1e-9)


def test_one_and_two_vectors_and_a_tighter_tolerance_agree(case):
    """The single-vector Benettin estimate is the pair's first exponent, and the reference has
    converged in its own tolerance (rtol 1e-10 against 1e-12: measured within 1e-9 relative)."""
    p, r, _ = case
    one = ks_lyapunov_reference(p, OMEGA, 40, transient=300)
    assert_allclose(one["lyapunov"], r["lyapunov"], rtol=1e-7)
    tight = ks_lyapunov_reference(p, OMEGA, 40, transient=300, vectors=2, rtol=1e-12)
    assert_allclose([tight["lyapunov"], tight["lyapunov_2"]], [r["lyapunov"], r["lyapunov_2"]], rtol=1e-6)


@pytest.mark.parametrize("steps, rtol", [(48, 0.08), (128, 0.01), (512, 0.002)])
def test_kernel_exponent_is_the_largest_floquet_exponent(case, steps, rtol):
    """The compiled kernel's estimate (the tangent of its ETDRK4 step with the switches located,
    1000 forcing periods after 100 of alignment) against the reference's largest Floquet exponent,
    computed here. Measured error: 0.08 % and 6.2 % at 48 steps, 0.01 % and 0.51 % at 128, 0.00 %
    and 0.03 % at 512 (``benchmarks/lyapunov.py``, ``benchmarks/results/lyapunov.json``)."""
    p, r, _ = case
    fl = floquet_exponents(r["maps"], 1, T)
    k = response(p, OMEGA, steps=steps, transient=600, window=64, lyapunov_periods=1000, lyapunov_align=100)
    assert k["steady"] and k["x_min"] < 1.0     # settled, and the teeth separate
    assert_allclose(k["lyapunov"], fl[0], rtol=rtol)


def test_crossing_share_locates_the_switch_within_a_step():
    """The engaged share of a step over which a coordinate goes from x0 to x1 in another zone (dead
    zone of half-width 1), the crossing on the cubic Hermite interpolant of the ends and slopes.
    Straight lines (slopes x1 - x0): leaving contact a quarter of the way, entering it 5/7 of the
    way, crossing the whole gap either way. A parabola 1.25 - s^2 (slopes 0 and -2, reproduced
    exactly) leaves contact at s = 0.5, where the chord would put it at 0.25."""
    assert crossing_share(1.25, 0.25, -1.0, -1.0, 1.0) == pytest.approx(0.25)
    assert crossing_share(0.5, 1.2, 0.7, 0.7, 1.0) == pytest.approx(0.2 / 0.7)
    assert crossing_share(-0.5, 1.5, 2.0, 2.0, 1.0) == pytest.approx(0.25)
    assert crossing_share(1.5, -1.5, -3.0, -3.0, 1.0) == pytest.approx(1.0 / 3.0)
    assert crossing_share(1.25, 0.25, 0.0, -2.0, 1.0) == pytest.approx(0.5, abs=1e-12)


def test_the_sum_rule_holds_on_the_chaotic_case():
    """Chaos (the seed's case of test_dynamics_ks_chaos, Omega 1): lambda_1 > 0 over 100 periods,
    and the pair still sums to -2 zeta."""
    p = KSParameters(zeta=0.05, Fm=0.1, F=(0.2, 0.0, 0.0), a=(0.2, 0.0, 0.0))
    r = ks_lyapunov_reference(p, 1.0, 100, transient=100, vectors=2)
    assert r["lyapunov"] > 0.01
    assert_allclose(r["lyapunov"] + r["lyapunov_2"], -0.1, atol=1e-9)


def test_bad_arguments_are_refused():
    p = _params(0.0, 0.12)
    with pytest.raises(ValueError, match="vectors"):
        ks_lyapunov_reference(p, OMEGA, 1, transient=0, vectors=3)
    r = ks_lyapunov_reference(p, OMEGA, 2, transient=0, vectors=2)
    with pytest.raises(ValueError, match="must be 1 .. 2"):
        floquet_exponents(r["maps"], 3, T)
