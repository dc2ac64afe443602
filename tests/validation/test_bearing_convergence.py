"""Mesh convergence of the journal-bearing solver at e = 0.5, L/D = 0.5.

Expected orders: the scheme is second order, and so is everything of the Gumbel film and
the static Reynolds solution (S, attitude: p and grad p vanish on the free boundary).
The Reynolds perturbation pressures vanish with a non-zero slope on a free boundary the
grid locates only to within a cell, which makes the Reynolds coefficients first order.
"""

import numpy as np
import pytest

from webgear.physics.bearing.grid import Grid
from webgear.physics.bearing.journal import DEFAULT_GRID, ReynoldsBearing

LEVELS = [Grid(40, 6), Grid(80, 12), Grid(160, 24)]
REFERENCE = Grid(480, 72)


def _vector(grid, cavitation):
    r = ReynoldsBearing(grid=grid).solve_point(0.5, 0.5, cavitation)
    return np.concatenate([[r["sommerfeld"]], r["K"].ravel(), r["C"].ravel()])


def _orders(cavitation):
    ref = _vector(REFERENCE, cavitation)
    err = np.array([np.abs(_vector(g, cavitation) - ref) for g in LEVELS])
    groups = {"S": err[:, 0], "K": err[:, 1:5].max(axis=1), "C": err[:, 5:].max(axis=1)}
    h = np.array([1.0 / g.n_circ for g in LEVELS])
    orders = {k: np.polyfit(np.log(h), np.log(v), 1)[0] for k, v in groups.items()}
    print(cavitation, "orders", orders, "errors", {k: v.tolist() for k, v in groups.items()})
    return orders, err, ref


@pytest.fixture(scope="module")
def gumbel():
    return _orders("gumbel")


@pytest.fixture(scope="module")
def reynolds():
    return _orders("reynolds")


def test_gumbel_converges_at_second_order(gumbel):
    # least-squares slope of log(error) against log(h) over three grids; tolerance +-0.3
    orders, _, _ = gumbel
    for name, p in orders.items():
        assert 1.7 < p < 2.5, (name, p)


def test_reynolds_static_second_order_coefficients_first_order(reynolds):
    orders, _, _ = reynolds
    assert 1.7 < orders["S"] < 2.5, orders  # tolerance +-0.3 about 2
    for name in ("K", "C"):
        assert 0.7 < orders[name] < 1.6, orders  # first order, with the free-boundary scatter


@pytest.mark.parametrize("cavitation", ["reynolds", "gumbel"])
def test_default_grid_is_converged_to_half_a_percent(cavitation, reynolds, gumbel):
    # Default grid against the 480 x 72 reference: S within 0.5 %, every coefficient within
    # 0.5 % of the largest entry of its matrix.
    ref = (reynolds if cavitation == "reynolds" else gumbel)[2]
    v = _vector(DEFAULT_GRID, cavitation)
    assert abs(v[0] / ref[0] - 1) < 0.005
    assert np.max(np.abs(v[1:5] - ref[1:5])) < 0.005 * np.abs(ref[1:5]).max()
    assert np.max(np.abs(v[5:] - ref[5:])) < 0.005 * np.abs(ref[5:]).max()
