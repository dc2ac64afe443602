"""The located pinion's axial end-play stop (``bearing.pinion_endplay``, ``elements.AxialStop``).

Hand-solved statics: on z_p1 and z_p2 the stop adds k_e (|z| - c) sign(z) to the locating spring
k_a. With c = 0 the stop is a spring k_e in parallel (the located pinion with k_a + k_e, model
B); with c beyond the static travel it never engages (the pinion without it, model A). Engaged,
the statics are model B's K with the constant force -s k_e c on each stop DOF (s its sign), so
q(c) = q_B + c g is affine in c, and a stop opens where its travel s z(c) reaches c:
c* = s z_B / (1 - s g_z). Below c* both stay engaged, above it that stop is open.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.design import load_design
from webgear.physics.dynamics import dofs
from webgear.physics.dynamics.elements import AxialStop
from webgear.physics.dynamics.integrate import solve
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.errors import InputError

OPT = ModelOptions(mesh="contact_line", bearing="short")
Z = [dofs.dof("p1", "z"), dofs.dof("p2", "z")]


@pytest.fixture(scope="module")
def located():
    return load_design("located")


def _with_stop(d, c, k):
    return d.updated({"bearing.pinion_endplay.clearance_m": c, "bearing.pinion_endplay.stiffness_N_per_m": k})


def _z(m):
    return np.array(m.static["pinion_axial_m"])


def test_absent_by_default(located):
    for name in ("reference", "located"):
        d = load_design(name)
        assert d.bearing.pinion_endplay is None
        assert "pinion_endplay" not in d.to_toml()
        m = build_model(d, options=OPT)
        assert not m.axial_stops and "endplay_engaged" not in m.static.keys()


def test_needs_a_located_pinion():
    with pytest.raises(InputError) as err:
        _with_stop(load_design("reference"), 1e-6, 1e9)
    assert any(p.field == "bearing.pinion_endplay" for p in err.value.problems)


def test_hand_solved_statics(located):
    ka = located.bearing.pinion_axial.stiffness_N_per_m
    ke = 1.5 * ka
    model_a = build_model(located, options=OPT)
    model_b = build_model(located.updated({"bearing.pinion_axial.stiffness_N_per_m": ka + ke}), options=OPT)
    z_a, z_b = _z(model_a), _z(model_b)
    s = np.sign(z_a)
    # c = 0: a spring in parallel
    m0 = build_model(_with_stop(located, 0.0, ke), options=OPT)
    assert m0.static["endplay_engaged"] == s.astype(int).tolist()
    assert_allclose(m0.q_static, model_b.q_static, rtol=0, atol=1e-12 * np.abs(model_b.q_static).max())
    # beyond the static travel: never engaged
    m_open = build_model(_with_stop(located, 1.01 * np.abs(z_a).max(), ke), options=OPT)
    assert m_open.static["endplay_engaged"] == [0, 0]
    assert_allclose(m_open.q_static, model_a.q_static, rtol=0, atol=1e-12 * np.abs(model_a.q_static).max())
    # engaged: q(c) = q_B + c g, and the stop of the smaller travel opens at c*
    c1 = 0.2 * np.abs(z_b).min()
    m1 = build_model(_with_stop(located, c1, ke), options=OPT)
    assert m1.static["endplay_engaged"] == s.astype(int).tolist()
    g = (m1.q_static - model_b.q_static) / c1
    c2 = 0.5 * np.abs(z_b).min()
    m2 = build_model(_with_stop(located, c2, ke), options=OPT)
    assert_allclose(m2.q_static, model_b.q_static + c2 * g, rtol=0, atol=1e-9 * np.abs(model_b.q_static).max())
    c_star = s * z_b / (1 - s * g[Z])
    first = int(np.argmin(c_star))
    assert 0 < c_star[first] < np.abs(z_a).max()
    below = build_model(_with_stop(located, 0.99 * c_star[first], ke), options=OPT)
    above = build_model(_with_stop(located, 1.01 * c_star[first], ke), options=OPT)
    assert below.static["endplay_engaged"] == s.astype(int).tolist()
    assert above.static["endplay_engaged"][first] == 0
    # the stop's force at the engaged state is its law: k_e (|z| - c) against the travel
    st = m2.axial_stops[0]
    assert isinstance(st, AxialStop)
    z = m2.q_static[st.dof]
    assert st.load(z) == pytest.approx(ke * (z - s[0] * c2), rel=1e-12)


def test_the_static_state_is_an_equilibrium_of_the_dynamics(located):
    """Without excitation (constant mesh, no errors, no fluctuations) the integrator starting from
    the static state with the stops engaged stays there: the kernel's stop force balances the
    statics' (each half's peak mesh force is its static force)."""
    d = _with_stop(located.updated({"gear_pair.errors.timing_error_m": 0.0, "gear_pair.errors.runout_pinion_m": 0.0,
                                    "gear_pair.errors.runout_gear_m": 0.0}), 1e-8, 1e9)
    m = build_model(d, options=ModelOptions(mesh="constant", bearing="short", fluctuations=False))
    assert m.static["endplay_engaged"] != [0, 0]
    r = solve(m, SolverSettings(steps_per_mesh=32, min_window_periods=4, poincare_samples=4, initial="static"))
    assert r.status[0].value == "ok"
    # the peak mesh force of each half is its static force (DLC F_max / F_static)
    assert_allclose(r.dlc[0] * m.F_static_N, m.static["mesh_forces_N"], rtol=1e-9)
