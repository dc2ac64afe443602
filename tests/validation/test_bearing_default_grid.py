"""The default film grid is converged to 0.5 % against an 800 x 112 reference grid."""

import numpy as np
import pytest

from webgear.physics.bearing.grid import Grid
from webgear.physics.bearing.journal import ReynoldsBearing

# the lattice points where the former 200 x 28 default was worst (0.45-0.76 %)
WORST = [(0.25, 0.95), (0.7, 0.3), (0.7, 0.95), (1.5, 0.3), (1.5, 0.9), (2.0, 0.9), (1.0, 0.95), (0.25, 0.02)]


@pytest.mark.parametrize("ld,ecc", WORST)
def test_default_grid_within_half_percent(ld, ecc):
    ref = ReynoldsBearing(grid=Grid(800, 112)).dimensionless(ld, ecc, "reynolds")
    d = ReynoldsBearing().dimensionless(ld, ecc, "reynolds")
    # tolerance 0.5 %: S relative, K and C relative to the largest entry of their matrix
    assert abs(float(d.sommerfeld / ref.sommerfeld) - 1) < 5e-3
    assert np.abs(d.K - ref.K).max() / np.abs(ref.K).max() < 5e-3
    assert np.abs(d.C - ref.C).max() / np.abs(ref.C).max() < 5e-3
