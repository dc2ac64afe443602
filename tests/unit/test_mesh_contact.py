"""Conry-Seireg contact solvers on small generated problems: agreement, KKT, edge cases.

Tolerance: 1e-6 relative between the solvers; KKT residuals 1e-9.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.errors import SolverError
from webgear.physics.mesh.contact import kkt_residual, solve_active_set, solve_cvxpy


def problem(n: int, seed: int, spread: float = 2e-6):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n))
    F = (A @ A.T / n + np.eye(n)) * 1e-9          # m/N, like an LTCA block
    e = rng.uniform(0.0, spread, n)                # m
    return F, e, 1000.0


@pytest.mark.parametrize("seed", range(6))
def test_solvers_agree(seed):
    F, e, P = problem(12 + 3 * seed, seed)
    a, b = solve_active_set(F, e, P), solve_cvxpy(F, e, P)
    assert_allclose(a.load_N.sum(), P, rtol=1e-12)
    assert a.load_N.min() >= 0 and a.residual < 1e-9
    assert np.max(np.abs(a.load_N - b.load_N)) / P < 1e-6
    assert_allclose(a.approach_m, b.approach_m, rtol=1e-6)
    assert 0 < (a.load_N > 0).sum() < e.size                    # some points stay open


def test_single_point_and_closed_form():
    F = np.array([[2e-9]])
    sol = solve_active_set(F, np.array([1e-6]), 500.0)
    assert_allclose(sol.load_N, [500.0], rtol=1e-15)
    assert_allclose(sol.approach_m, 2e-9 * 500 + 1e-6, rtol=1e-14)
    # two independent springs with no separations: loads in proportion to stiffness
    sol = solve_active_set(np.diag([1e-9, 3e-9]), np.zeros(2), 400.0)
    assert_allclose(sol.load_N, [300.0, 100.0], rtol=1e-13)


def test_far_point_carries_nothing_and_has_a_gap():
    F = np.diag([1e-9, 1e-9, 1e-9])
    e = np.array([0.0, 0.0, 1e-3])
    sol = solve_active_set(F, e, 1000.0)
    assert sol.load_N[2] == 0.0
    assert_allclose(sol.load_N[:2], 500.0, rtol=1e-13)
    assert kkt_residual(F, e, 1000.0, sol.load_N, sol.approach_m) < 1e-12


def test_non_convergence_is_reported():
    F, e, P = problem(30, 1, spread=5e-6)
    with pytest.raises(SolverError, match="did not converge.*KKT residual"):
        solve_active_set(F, e, P, max_iter=2)
