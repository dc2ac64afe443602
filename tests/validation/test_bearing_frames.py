"""Global-frame coefficients against a direct solve of the Reynolds equation in the global
frame, and what the seed's Eq. 17 really assumes."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.bearing.film import solve_film
from webgear.physics.bearing.frames import load_direction, seed_eq17, to_global
from webgear.physics.bearing.grid import auto_cluster, plain_mesh
from webgear.physics.bearing.journal import DEFAULT_GRID, journal_coefficients


def _direct(jb, load_N, rpm, angle, rotation, grid=DEFAULT_GRID):
    """Equilibrium and coefficients solved with theta measured from the global x axis
    (counter-clockwise), the journal surface moving in the sense ``rotation``."""
    c, r = jb.radial_clearance_m, 0.5 * jb.diameter_m
    omega = rpm * math.pi / 30.0
    scale = jb.viscosity_Pa_s * omega * r * jb.length_m * (r / c) ** 2
    target = load_N / scale * load_direction(angle)   # load = scale * f
    q = 0.5 * load_direction(angle)
    for _ in range(40):
        e = float(np.hypot(*q))
        mesh = plain_mesh(grid, math.atan2(q[1], q[0]), auto_cluster(e))
        sol = solve_film(mesh, jb.length_m / jb.diameter_m, q[0], q[1], "reynolds", float(rotation))
        res = sol.f - target
        if np.hypot(*res) < 1e-10 * np.hypot(*target):
            break
        q = q - np.linalg.solve(sol.dfdq, res)
    return q, scale / c * sol.dfdq, scale / (c * omega) * sol.dfdv


@pytest.mark.parametrize("angle_deg,rotation", [(0.0, 1), (0.0, -1), (35.0, 1), (-120.0, -1)])
def test_global_coefficients_match_direct_solve(ref, angle_deg, rotation):
    # tolerance 1e-5 relative to the largest entry: both are the same grid problem, one
    # solved in the load frame and transformed, the other solved in place
    jb = ref.bearing.journal
    a = math.radians(angle_deg)
    q, k, cc = _direct(jb, 2000.0, 8000.0, a, rotation)
    r = journal_coefficients(jb, 2000.0, 8000.0, a, rotation)
    assert_allclose(r.journal_position_m, q * jb.radial_clearance_m, atol=1e-5 * jb.radial_clearance_m)
    assert_allclose(r.K_N_per_m, k, atol=2e-5 * np.abs(k).max())
    assert_allclose(r.C_Ns_per_m, cc, atol=2e-5 * np.abs(cc).max())


def test_load_frame_coefficients_do_not_depend_on_load_direction(ref):
    jb = ref.bearing.journal
    base = journal_coefficients(jb, 2000.0, 8000.0, 0.0, 1)
    for a in (0.7, 2.5, -1.9):
        r = journal_coefficients(jb, 2000.0, 8000.0, a, 1)
        assert_allclose(r.K_load_N_per_m, base.K_load_N_per_m, rtol=1e-9)  # same dimensionless solve
        assert_allclose(r.K_N_per_m, to_global(base.K_load_N_per_m, a, 1), rtol=1e-9)


def test_seed_eq17_holds_only_for_one_sense_of_rotation(ref):
    # Eq. 17 with theta = pi - a is our transform for rotation -1 (journal turning from +y
    # toward +x), checked against the direct global solve; for rotation +1 it gets the
    # cross-coupled terms wrong.
    jb = ref.bearing.journal
    a = math.radians(30.0)
    _, k_minus, _ = _direct(jb, 2000.0, 8000.0, a, -1)
    load = journal_coefficients(jb, 2000.0, 8000.0, a, -1).K_load_N_per_m
    assert_allclose(seed_eq17(load, math.pi - a), k_minus, atol=2e-5 * np.abs(k_minus).max())
    _, k_plus, _ = _direct(jb, 2000.0, 8000.0, a, 1)
    assert np.max(np.abs(seed_eq17(load, math.pi - a) - k_plus)) > 0.1 * np.abs(k_plus).max()
