"""The fast solver converges at its formal order and agrees with scipy's solve_ivp."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.dynamics.components import LinearBearing
from webgear.physics.dynamics.integrate import solve
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.plan import model_system
from webgear.physics.dynamics.reference import ReferenceRHS, solve_reference
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings

STEADY = ModelOptions(fluctuations=False)


def fixed(steps: int, transient: int, window: int) -> SolverSettings:
    """A run of exactly ``transient`` + ``window`` mesh periods (no steady-state test)."""
    return SolverSettings(steps_per_mesh=steps, lyapunov=False, record_series=False,
                          min_transient_periods=transient, max_transient_periods=transient, steady_tol=1e-15,
                          window_periods=window, poincare_samples=window)


@pytest.mark.parametrize("material", ["beryllium_copper", "silicone_rubber"])
def test_etdrk4_converges_at_fourth_order(ref, material):
    d = ref.updated({"ring.material": material})
    finals = {}
    m = build_model(d, options=STEADY)            # one model, solved with four step counts
    for N in (96, 192, 384, 1536):
        finals[N] = solve(m, fixed(N, 30, 2)).final_state[0]
    scale = np.abs(finals[1536]).max()
    err = {N: np.abs(finals[N] - finals[1536]).max() / scale for N in (96, 192, 384)}
    orders = [np.log2(err[96] / err[192]), np.log2(err[192] / err[384])]
    # formal order 4; observed 3.4-4.3 on the LTCA mesh (50 harmonics, some barely resolved at 96)
    assert all(3.0 < p < 5.0 for p in orders), (err, orders)
    assert err[96] < 1e-5


def test_agrees_with_solve_ivp(ref):
    """Same model, same start, same sampling: ETDRK4 (96 steps per mesh period) against DOP853
    (rtol 1e-10). Linear bearings keep DOP853 affordable (the oil films' damping is stiff)."""
    bearing = LinearBearing(((3e8, 0.0), (0.0, 3e8)), ((2e4, 0.0), (0.0, 2e4)))
    P, W, N = 6, 4, 96
    m = build_model(ref.updated({"ring.material": "beryllium_copper"}), options=STEADY.updated(bearing=bearing))
    fast = solve(m, fixed(N, P, W))
    s = model_system(m, fixed(N, P, W))
    ref_ = solve_reference(m, P + W, y0=s.y0, rtol=1e-10, samples_per_period=N)
    win = slice(P * N, (P + W) * N)
    F = ref_["F"][win]
    rhs = ReferenceRHS(m)
    acc = np.array([[h @ rhs(t, y)[26:] for h in rhs.hs] for t, y in zip(ref_["t"][win], ref_["y"][win])])
    dlc = F.max(axis=0) / m.F_static_N
    lsc = (2 * F / F.sum(axis=1, keepdims=True)).max(axis=0)
    rms = acc.std(axis=0)
    # tolerance: 0.1 % (the requirement); met to ~1e-6
    assert_allclose(fast.dlc[0], dlc, rtol=1e-3)
    assert_allclose(fast.lsc[0], lsc, rtol=1e-3)
    assert_allclose(fast.rms_acceleration_m_per_s2[0], rms, rtol=1e-3)
    for part in (slice(0, 26), slice(26, 52)):  # displacements, then velocities, each on its own scale
        y_ref = ref_["y"][-1][part]
        # 1e-4 of each scale: at 96 steps the slow torsional velocities carry ~5e-5 (1e-6 at 384)
        assert_allclose(fast.final_state[0][part], y_ref, rtol=0, atol=1e-4 * np.abs(y_ref).max())
