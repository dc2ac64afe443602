"""Journal-bearing solver: protocol, inputs, symmetries, batched use, equilibrium paths."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.bearing.film import solve_film
from webgear.physics.bearing.grid import AxialGrooves, Grid, plain_mesh
from webgear.physics.bearing.journal import (ReynoldsBearing, coefficients_at_eccentricity, journal_coefficients)
from webgear.physics.bearing.protocol import BearingModel
from webgear.physics.errors import InputError


@pytest.fixture(scope="module")
def model():
    return ReynoldsBearing()


def test_is_a_bearing_model_and_broadcasts(model):
    assert isinstance(model, BearingModel) and model.name == "reynolds"
    dc = model.dimensionless(np.array([[0.5], [1.0]]), np.array([0.3, 0.6, 0.9]))
    assert dc.sommerfeld.shape == (2, 3) and dc.K.shape == (2, 3, 2, 2) and dc.C.shape == (2, 3, 2, 2)
    single = model.solve_point(1.0, 0.6)
    assert_allclose(dc.K[1, 1], single["K"], rtol=1e-9)   # batching changes nothing
    assert np.all(np.diff(dc.sommerfeld, axis=1) < 0)     # S falls with e


def test_reynolds_damping_is_symmetric(model):
    # self-adjoint frozen-boundary problem: C_xy = C_yx to round-off (1e-10 relative)
    for e in (0.1, 0.5, 0.95):
        c = model.solve_point(0.75, e)["C"]
        assert_allclose(c[0, 1], c[1, 0], rtol=1e-10)


def test_zero_speed_gives_pure_squeeze_damping():
    # no rotation, centred journal, full film: K = 0 and C_xx = C_yy is the squeeze-film
    # damper, f'_x = 12 pi (1 - tanh(L/D) / (L/D)) X' (separable solution of the film
    # equation at H = 1); tolerance 0.5 %
    ld = 0.8
    mesh = plain_mesh(Grid(200, 40), 0.0, 0.0)
    sol = solve_film(mesh, ld, 0.0, 0.0, "none", spin=0.0)
    ref = 12 * math.pi * (1 - math.tanh(ld) / ld)
    assert_allclose(sol.dfdq, 0.0, atol=1e-12)
    assert_allclose(np.diag(sol.dfdv), [ref, ref], rtol=0.005)
    assert_allclose(sol.dfdv[0, 1], 0.0, atol=1e-9 * ref)


def test_stiffness_is_the_derivative_of_the_force():
    # Gumbel film: frozen-region perturbation = derivative of the clipped force; central
    # difference of the static force with step 1e-5 c (tolerance 1e-4 of the largest entry)
    mesh = plain_mesh(Grid(120, 16), 0.0, 0.3)
    base = solve_film(mesh, 0.5, 0.5, 0.1, "gumbel")
    step = 1e-5
    for j in range(2):
        dq = np.eye(2)[j] * step
        fp = solve_film(mesh, 0.5, 0.5 + dq[0], 0.1 + dq[1], "gumbel").f
        fm = solve_film(mesh, 0.5, 0.5 - dq[0], 0.1 - dq[1], "gumbel").f
        assert_allclose((fp - fm) / (2 * step), base.dfdq[:, j], atol=1e-4 * np.abs(base.dfdq).max())


def test_generic_equilibrium_matches_fast_path(ref):
    # a model with only ``dimensionless`` (as a surrogate would be) reaches the same point
    class Only:
        name = "only-dimensionless"

        def __init__(self):
            self._m = ReynoldsBearing()

        def dimensionless(self, ld, e, cavitation="reynolds"):
            return self._m.dimensionless(ld, e, cavitation)

    jb = ref.bearing.journal
    fast = journal_coefficients(jb, 2000.0, 8000.0)
    slow = journal_coefficients(jb, 2000.0, 8000.0, model=Only())
    assert_allclose(slow.eccentricity, fast.eccentricity, rtol=1e-6)
    assert_allclose(slow.K_N_per_m, fast.K_N_per_m, rtol=1e-5, atol=1e-5 * np.abs(fast.K_N_per_m).max())
    inverse = coefficients_at_eccentricity(jb, fast.eccentricity, 8000.0)
    assert_allclose(inverse.load_N, 2000.0, rtol=1e-6)


def test_grooved_equilibrium_keeps_the_load_on_the_load_line():
    m = ReynoldsBearing(AxialGrooves(2, math.radians(20), math.radians(90)))
    dc = m.equilibrium(0.5, 0.4)
    r = m.solve_point(0.5, float(dc.eccentricity))
    assert_allclose(r["sommerfeld"], 0.4, rtol=1e-6)
    assert_allclose(r["film"].f[1], 0.0, atol=1e-8 * abs(r["film"].f[0]))


@pytest.mark.parametrize("ld,e,field", [(0.5, 1.0, "eccentricity"), (0.5, -0.1, "eccentricity"),
                                        (0.5, 0.0, "eccentricity"), (-1.0, 0.5, "ld"), (0.5, float("nan"), "eccentricity")])
def test_bad_points_are_rejected(model, ld, e, field):
    with pytest.raises(InputError, match=field):
        model.solve_point(ld, e)


def test_bad_operating_inputs_are_rejected(ref):
    jb = ref.bearing.journal
    with pytest.raises(InputError, match="load_N"):
        journal_coefficients(jb, 1e7, 1000.0)            # cannot be carried within e < 0.99
    with pytest.raises(InputError, match="speed_rpm"):
        journal_coefficients(jb, 2000.0, 0.0)
    with pytest.raises(InputError, match="rotation"):
        journal_coefficients(jb, 2000.0, 8000.0, rotation=2)
    with pytest.raises(InputError, match="cavitation"):
        ReynoldsBearing().solve_point(0.5, 0.5, "elrod")
    with pytest.raises(InputError, match="grid too coarse"):
        Grid(10, 12)
    with pytest.raises(ValueError, match="viscosity_Pa_s"):
        ref.updated({"bearing.journal.viscosity_Pa_s": -1.0})
