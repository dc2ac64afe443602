"""The one-DOF Kahraman-Singh oscillator through the 26-DOF model's kernel, ETDRK4 step and
backlash function.

Golden values regenerate with:
    PYTHONPATH=. python -c "from tests.golden.test_dynamics_kahraman_singh import regenerate; regenerate()"

The jump frequencies are the code's own output (a regression guard), not published numbers.
What backs them independently: ``test_linear_check_peak_to_peak`` (the closed-form linear
resonance, 2 F / (2 zeta)), and the coexistence of the two branches between the jumps that
Kahraman & Singh (1990) describe for this oscillator (checked in ``test_jump_frequencies_golden``).
"""

import numpy as np
from numpy.testing import assert_allclose

from webgear.physics.dynamics.oscillator import KSParameters, jumps, ks_frequency_sweep, response

SWEEP = KSParameters(zeta=0.05, Fm=0.1, F=(0.01, 0.004, 0.002), a=(0.2, 0.1, 0.05))
OMEGAS = np.round(np.arange(0.3, 1.2 + 1e-9, 0.0025), 6)
# golden (regenerate(), 32 steps per forcing period, 200-period transient limit, 20-period window)
JUMPS_UP = [0.45625, 0.83625]
JUMPS_DOWN = [0.43625, 0.59875]


def test_linear_check_peak_to_peak():
    """a = 0, F = (0.01, 0, 0), zeta = 0.05, F_m = 0.1: at Omega = 1 the response is the linear
    resonance, peak-to-peak 2 F / (2 zeta) = 0.2000 (x touches the gap edge, never separates)."""
    r = response(KSParameters(), 1.0, steps=64, transient=400)
    assert r["steady"]
    assert_allclose(r["p2p"], 0.2, rtol=1e-6)  # ETDRK4 error at 64 steps ~1e-7
    assert r["x_min"] >= 1.0 - 1e-6


def _sweeps():
    kw = dict(steps=32, transient=200, window=20)
    up = ks_frequency_sweep(SWEEP, OMEGAS, **kw)
    down = ks_frequency_sweep(SWEEP, OMEGAS[::-1], **kw)
    return np.array([r["p2p"] for r in up]), np.array([r["p2p"] for r in down])[::-1], up, down


def test_jump_frequencies_golden():
    pu, pd, up, down = _sweeps()
    assert all(r["steady"] for r in up + down)
    # tolerance: one sweep step (0.0025) either way
    assert_allclose(jumps(OMEGAS, pu), JUMPS_UP, atol=0.0025)
    assert_allclose(jumps(OMEGAS, pd), JUMPS_DOWN, atol=0.0025)
    # between the jumps the branches coexist: the down sweep stays on the large-amplitude branch
    band = (OMEGAS > 0.61) & (OMEGAS < 0.83)
    assert np.all(pd[band] > 2 * pu[band])


def regenerate() -> None:
    pu, pd, _, _ = _sweeps()
    print("JUMPS_UP =", [round(x, 6) for x in jumps(OMEGAS, pu)])
    print("JUMPS_DOWN =", [round(x, 6) for x in jumps(OMEGAS, pd)])
