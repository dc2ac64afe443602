"""``ModelOptions.mesh_damping``: the mesh damping c_m d(delta)/dt in the linear part at all times
('always', the default) or only while a half is in contact ('contact')."""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from webgear.physics.design import shipped_design
from webgear.physics.dynamics import kernel as K
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.plan import model_system
from webgear.physics.dynamics.reference import ReferenceRHS
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.dynamics.system import pack
from webgear.physics.errors import InputError
from webgear.physics.evaluate import evaluate

FAST = SolverSettings(record_series=False)


def test_bad_value_is_refused_naming_the_field():
    with pytest.raises(InputError) as e:
        ModelOptions(mesh_damping="sometimes")
    p = e.value.problems
    assert len(p) == 1 and p[0].field == "options.mesh_damping" and p[0].value == "sometimes"
    assert "'always'" in p[0].allowed and "'contact'" in p[0].allowed
    assert ModelOptions().mesh_damping == "always"
    assert ModelOptions().updated(mesh_damping="contact").mesh_damping == "contact"


def _separated_state(m, s, v0):
    """Every displacement zero (|delta - e| = |e| is far inside the backlash) and the velocity
    along mesh 1's direction with d(delta_1)/dt = v0 exactly and d(delta_2)/dt = 0."""
    n = s.n
    idx, val, km, b, c = s.meshes[0]
    idx2 = s.meshes[1][0]
    assert not set(idx) & set(idx2)          # the halves' directions touch different DOFs
    y = np.zeros(2 * n)
    y[n + np.asarray(idx)] = np.asarray(val) * v0 / float(np.dot(val, val))
    return y, b, c


@pytest.mark.parametrize("mode", ["always", "contact"])
def test_separated_mesh_force_by_hand(ref, mode):
    """One half separated (u = 0) moving at d(delta_1)/dt = v0 = 0.01 m/s: its mesh force is
    c_m v0 with 'always' and exactly 0 with 'contact'; the generalised force of 'contact' differs
    from 'always' by + c_m v0 h_1 (the linear part's damping taken back), nothing else."""
    v0 = 0.01
    out = {}
    for md in ("always", mode):
        m = build_model(ref, options=ModelOptions(mesh="contact_line", bearing="short", mesh_damping=md))
        s = model_system(m)
        y, b, c = _separated_state(m, s, v0)
        pk = pack([s])
        W = np.zeros((3, 2 * s.n))
        W[0] = y
        aux, G = np.zeros(16), np.zeros(s.n)
        K.nonlinear(W, 0, 0.0, 0, pk.ip[0], pk.fp[0], 2, aux, G)
        assert abs(aux[6]) <= b and aux[4] == pytest.approx(v0, rel=1e-12)  # separated, at v0
        out[md] = (aux.copy(), G.copy(), c, s, ReferenceRHS(m).forces(0.0, y)[1])
    a_aux, a_G, c, s, a_ref = out["always"]
    m_aux, m_G, _, _, m_ref = out[mode]
    assert c > 0
    assert_allclose(a_aux[0], c * v0, rtol=1e-12)
    assert_allclose(a_ref[0], c * v0, rtol=1e-12)      # the NumPy reference says the same
    if mode == "always":
        return
    assert m_aux[0] == 0.0 and m_ref[0] == 0.0
    assert m_aux[1] == a_aux[1]                         # half 2 (no velocity) is untouched
    expect = a_G.copy()
    idx, val = s.meshes[0][0], s.meshes[0][1]
    expect[np.asarray(idx)] += c * v0 * np.asarray(val)
    assert_allclose(m_G, expect, rtol=0, atol=1e-12 * np.abs(a_G).max())


def test_no_separation_gives_the_same_run_bit_for_bit(ref):
    """The reference design at its 100 kW point never separates: 'contact' changes nothing, to the
    last bit (the same step, the same forces, the same exponent)."""
    ra = evaluate(ref, options=ModelOptions(mesh_damping="always"), settings=FAST)
    rc = evaluate(ref, options=ModelOptions(mesh_damping="contact"), settings=FAST)
    assert np.all(ra.contact_loss_fraction == 0.0)
    assert_array_equal(ra.final_state, rc.final_state)
    assert_array_equal(ra.dlc, rc.dlc)
    assert_array_equal(ra.lyapunov_per_s, rc.lyapunov_per_s)


def test_located_light_load_half_apart_all_the_time():
    """The located design at 1 kW: half 1 never touches (its 5 um timing error exceeds the light
    load's deflection). With 'always' its only force is the damping's, DLC_1 about 0.48; with
    'contact' it is exactly 0. Both runs settle and their power balances close to 1e-4 (the
    mesh damping's loss counted only while in contact)."""
    d = shipped_design("located").updated({"operating.power_kW": 1.0})
    ra = evaluate(d, options=ModelOptions(mesh_damping="always"), settings=FAST)
    rc = evaluate(d, options=ModelOptions(mesh_damping="contact"), settings=FAST)
    for r in (ra, rc):
        assert r.status == ["ok"], r.message
        assert r.contact_loss_fraction[0, 0] == 1.0
        assert abs(r.power_W["residual"][0]) < 1e-4
    assert ra.dlc[0, 0] > 0.3
    assert rc.dlc[0, 0] == 0.0 and rc.max_mesh_force_N[0, 0] == 0.0


def test_power_balance_closes_with_contact_damping_through_separation():
    """The located design at 16 kW, apart about 53 % of the time on half 1: with 'contact' the
    power balance still closes within 1e-3 of the dissipated power (measured 2.5e-4)."""
    d = shipped_design("located").updated({"operating.power_kW": 16.0})
    r = evaluate(d, options=ModelOptions(mesh_damping="contact"), settings=FAST)
    assert r.status == ["ok"], r.message
    assert 0.3 < r.contact_loss_fraction[0, 0] < 0.8
    assert r.power_W["dissipated"][0] > 0
    assert abs(r.power_W["residual"][0]) < 1e-3
