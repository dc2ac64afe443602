"""Equilibria of a sweep start from earlier solutions held in a ``WarmStarts`` the sweep owns;
the answer must not depend on that beyond the search tolerance."""

import numpy as np
from numpy.testing import assert_allclose

from webgear.physics.bearing.journal import ReynoldsBearing, journal_coefficients
from webgear.physics.bearing.warm import WarmStarts


def test_sweep_with_remembered_starts_matches_fresh_solves(ref):
    jb = ref.bearing.journal
    speeds = np.linspace(1500.0, 15000.0, 12)
    warm = WarmStarts()
    swept = [journal_coefficients(jb, 2000.0 * 8000.0 / n, n, warm=warm) for n in speeds]
    assert warm.remembered() == len(speeds)  # every equilibrium was kept as a start
    for n, a in zip(speeds[::4], swept[::4]):
        b = journal_coefficients(jb, 2000.0 * 8000.0 / n, n, model=ReynoldsBearing())  # cold
        # tolerance: the search converges ln S to 1e-8, so e agrees to ~1e-8 and K, C to ~1e-7
        assert_allclose(a.eccentricity, b.eccentricity, rtol=0, atol=1e-7)
        assert np.abs(a.K_N_per_m - b.K_N_per_m).max() < 1e-6 * np.abs(b.K_N_per_m).max()
        assert np.abs(a.C_Ns_per_m - b.C_Ns_per_m).max() < 1e-6 * np.abs(b.C_Ns_per_m).max()


def test_a_solver_without_warm_starts_remembers_nothing(ref):
    jb = ref.bearing.journal
    solver = ReynoldsBearing()
    journal_coefficients(jb, 2000.0, 8000.0, model=solver)
    assert solver.warm is None and not vars(solver).keys() - {"grooves", "grid", "warm"}
