"""The largest Lyapunov exponent of the full model (``lyapunov_per_s``) converges with the length
of the estimate, and on a model that is linear while no tooth separates (stiffness variation and
transmission error off) it is the least-damped mode of the linearised model (``modal``).

The drivetrain turns freely (the rigid-body mode phi that ``P_a`` removes from every force), so a
tangent vector's component along phi is never driven: it drifts, and left in it ends as a zero
exponent (before the projection, located at 8000 rpm read -101.6, -28.3, -8.2, -0.56 1/s over
100, 1000, 3000 and 30000 mesh periods). The kernel removes it at every renormalisation
(``kernel.project_free``). Measured (8000 rpm, 48 steps; ``benchmarks/lyapunov.py``): located
-40.45 / -40.25 1/s over 1000 / 10000 mesh periods (0.5 %), least-damped mode -40.40; reference
-0.06227 / -0.06227, mode -0.06227 (the floating pinion's slow axial mode on its squeeze films).
"""

from __future__ import annotations

import numpy as np
import pytest

from webgear.physics.design import shipped_design
from webgear.physics.dynamics import kernel
from webgear.physics.dynamics.integrate import solve
from webgear.physics.dynamics.modal import linearise
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.plan import lyapunov_split, model_system
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings

LINEAR = ModelOptions(stiffness_variation=False, transmission_error=False)


def _model(name, options=None):
    return build_model(shipped_design(name).updated({"operating.speed_rpm": 8000.0}), options=options)


def _exponent(model, periods):
    r = solve([model], SolverSettings(lyapunov_periods=periods, record_series=False))
    assert r.status[0] == "ok"
    return float(r.lyapunov_per_s[0])


def _least_damped(model):
    return float(np.max(linearise(model).eigenvalues.real))


@pytest.mark.parametrize("name", ["located", "reference"])
def test_exponent_converges_with_the_estimate_length(name):
    """1000 against 10000 mesh periods: within 5 % (measured 0.5 % and 1e-6)."""
    m = _model(name)
    short, long = _exponent(m, 1000), _exponent(m, 10000)
    assert long < 0
    np.testing.assert_allclose(short, long, rtol=0.05)


@pytest.mark.parametrize("name", ["located", "reference"])
def test_linear_model_exponent_is_its_least_damped_mode(name):
    """No stiffness variation, no transmission error and no tooth separating: the motion's tangent
    dynamics are the linear part's (the films near their static thickness), so lambda_1 is the
    largest real part of ``modal``'s eigenvalues (-40.40 and -0.0623 1/s): within 5 % over 1000
    mesh periods (measured 0.1 % and 1e-5)."""
    m = _model(name, LINEAR)
    np.testing.assert_allclose(_exponent(m, 1000), _least_damped(m), rtol=0.05)


def test_exponent_converges_through_tooth_separation():
    """Located at 16 kW, 8000 rpm: mesh 1 is apart 53 % of the time (the tangent crosses tooth
    separation twice a mesh period). Measured -88.8, -94.2, -94.3 1/s over 1000, 3000, 10000 mesh
    periods (before: -32.9, -9.7, -2.5, drifting to zero); 3000 against 10000 within 2 %. A single
    forcing period after different alignments reads -89 .. -101: the slowest Floquet pair rotates the
    tangent vector, so 1000 mesh periods (one forcing period here) are good to about 6 % only."""
    m = build_model(shipped_design("located").updated({"operating.power_kW": 16.0}))
    r = solve([m], SolverSettings(lyapunov_periods=3000, record_series=False))
    assert r.status[0] == "ok" and r.contact_loss_fraction[0][0] > 0.3
    np.testing.assert_allclose(float(r.lyapunov_per_s[0]), _exponent(m, 10000), rtol=0.02)
    assert float(r.lyapunov_per_s[0]) < -80.0


def test_free_rotation_is_projected_out_of_the_tangent_vector():
    """``project_free`` removes exactly the M-weighted component along phi from both halves of the
    separation and leaves the rest; with no free mode (1 / m_r = 0) nothing changes."""
    rng = np.random.default_rng(3)
    n = 4
    minv = 1.0 / rng.uniform(1.0, 3.0, n)
    phi = rng.standard_normal(n)
    inv_mr = 1.0 / float(phi @ (phi / minv))
    fp = np.concatenate([minv, phi])
    base = rng.standard_normal((1, 2 * n))
    rest = rng.standard_normal(2 * n)
    for half in (slice(0, n), slice(n, 2 * n)):
        rest[half] -= phi * (phi @ (rest[half] / minv)) * inv_mr
    sep = rest.copy()
    sep[:n] += 0.7 * phi
    sep[n:] -= 1.3 * phi
    shadow = base + sep
    kernel.project_free(base, 0, shadow, 0, fp, n, inv_mr, 0, n)
    np.testing.assert_allclose(shadow[0] - base[0], rest, atol=1e-12)
    untouched = base + sep
    kernel.project_free(base, 0, untouched, 0, fp, n, 0.0, 0, n)
    np.testing.assert_array_equal(untouched, base + sep)


def test_the_estimate_accumulates_whole_forcing_periods():
    """``lyapunov_periods`` 1000 on located (L0 = 850): 150 align, 850 accumulate; 10000: 9350
    accumulate; shorter than one forcing period (100 on the reference design, L0 = 425): the last
    90; the oscillator's single-frequency forcing (L0 = 1): all of them."""
    assert [lyapunov_split(p, L0) for p, L0 in ((1000, 850), (10000, 850), (100, 425), (37, 1))] == [850, 9350, 90, 37]
    m = _model("located")
    s = model_system(m, SolverSettings(lyapunov_periods=1000))
    assert (s.L0, s.lyapunov_periods, s.lyapunov_align) == (850, 850, 150)
