"""Every element kind of the model (``webgear.physics.dynamics.elements``): its static law, its
linearisation, its linear stamp and the compiled kernel's force from its block agree.

References: the piecewise-linear laws themselves (a force linear in q inside each state, whose
derivative is the state's stiffness), and the kernel's ``nonlinear`` evaluated on the packed
System of the same model.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.design import load_design
from webgear.physics.dynamics import dofs, elements as el, kernel
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.plan import model_system
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.dynamics.system import pack

# a constant mesh stiffness and no transmission error: the kernel's tables are then the static
# law's k_m and e_m, so its mesh force is comparable with the static law at any state
OPT = ModelOptions(mesh="constant", bearing="short", transmission_error=False)


ENDPLAY = {"bearing.pinion_endplay.clearance_m": 1e-7, "bearing.pinion_endplay.stiffness_N_per_m": 1e9}


@pytest.fixture(scope="module", params=["reference", "located", "located_endplay"])
def model(request):
    name = request.param.split("_")[0]
    d = load_design(name)
    return build_model(d.updated(ENDPLAY) if request.param.endswith("endplay") else d, options=OPT)


def _points(e, q0: np.ndarray) -> list[np.ndarray]:
    """States in every piecewise state of a switching element (either side of and between its
    surfaces), the static state for the others."""
    surf = e.surfaces()
    if not surf or isinstance(e, el.ThrustPlate):
        return [q0]
    a = surf[0][0]
    c = sorted(s[1] for s in surf)
    lo, hi = c[0], c[-1]
    d = max(hi - lo, 1e-6)
    out = []
    for x in (lo - d, 0.5 * (lo + hi), hi + d):
        out.append(q0 + (x - float(a @ q0)) * a / float(a @ a))
    return out


def test_every_kind_is_in_the_models(model):
    kinds = {type(e) for e in model.elements}
    expected = {el.Spring, el.SplineStop, el.MeshLine, el.Journal, el.ExternalLoad}
    if model.thrust is not None:
        expected.add(el.ThrustPlate)
    if model.design.bearing.pinion_endplay is not None:
        expected.add(el.AxialStop)
    assert kinds == expected
    assert model.meshes == tuple(e for e in model.elements if isinstance(e, el.MeshLine))


def test_static_law_is_its_linearisation_in_each_state(model):
    rng = np.random.default_rng(3)
    seen = set()
    for e in model.elements:
        for q in _points(e, model.q_static):
            s = e.state(q)
            seen.add((type(e).__name__, s))
            Ks, fs = e.linearised(s)
            f = e.force(q)
            scale = max(np.abs(f).max(), np.abs(Ks @ q).max(), 1e-30)
            assert_allclose(f, fs - Ks @ q, rtol=0, atol=1e-9 * scale, err_msg=f"{e}")
            # the law's derivative is the state's stiffness: a step that stays in the state
            dq = rng.standard_normal(dofs.NDOF) * 1e-4 * max(np.abs(q).max(), 1e-9)
            while e.state(q + dq) != s:
                dq *= 0.1
            df = e.force(q + dq) - f
            assert_allclose(df, -Ks @ dq, rtol=0, atol=1e-7 * max(np.abs(Ks @ dq).max(), 1e-300), err_msg=f"{e}")
    # the switching kinds were seen open and in contact on both sides
    for kind in ("SplineStop", "MeshLine") + (("AxialStop",) if model.axial_stops else ()):
        assert {s for k, s in seen if k == kind} == {-1, 0, 1}


def test_linear_stamp_is_the_linearisation(model):
    n = dofs.NDOF
    for e in model.elements:
        K, C = np.zeros((n, n)), np.zeros((n, n))
        if isinstance(e, (el.SplineStop, el.AxialStop)):
            e.stamp(K, C, 1)  # the engaged stop (the step's stiffer state); open it stamps nothing
            assert_allclose(K, e.linearised(1)[0], rtol=0, atol=0)
            K0 = np.zeros((n, n))
            e.stamp(K0, C, 0)
            assert not K0.any()
        elif isinstance(e, el.MeshLine):
            e.stamp(K, C)  # drive contact, with the mesh damping
            assert_allclose(K, e.linearised(1)[0], rtol=1e-15, atol=0)
            assert_allclose(C, e.c_Ns_per_m * np.outer(e.h, e.h), rtol=1e-15)
        elif isinstance(e, el.ThrustPlate):
            e.stamp(K, C)
            assert not K.any() and C[e.dof, e.dof] == pytest.approx(-e.film.D0_Ns_per_m, rel=1e-15)
        else:
            e.stamp(K, C)
            assert_allclose(K, e.linearised(0)[0], rtol=0, atol=0)
    # the model's K0, C0 and f0 are exactly its linear elements' stamps, in the assembly's order:
    # the springs, then the journals at their static loads (added last)
    K, C, f = np.zeros((n, n)), np.zeros((n, n)), np.zeros(n)
    for e in model.springs:
        e.stamp(K, C)
    for p in model.thrust_plates:
        f[p.dof] += p.force(f)[p.dof]
    Kb, Cb, fb = np.zeros((n, n)), np.zeros((n, n)), np.zeros(n)
    for e in model.journals:
        e.stamp(Kb, Cb)
        e.stamp_force(fb)
    assert np.array_equal(K + Kb, model.K0) and np.array_equal(C + Cb, model.C0)
    assert np.array_equal(f + fb, model.f0)


def test_kernel_blocks_give_the_static_law(model):
    """The compiled kernel's forces from the packed blocks equal the elements' laws at a state with
    every spline engaged, the meshes in contact and the thrust films moving."""
    s = model_system(model, SolverSettings(steps_per_mesh=16))
    pk = pack([s])
    ip, fp = pk.ip[0], pk.fp[0]
    n = dofs.NDOF
    q = model.q_static.copy()
    for sp in model.splines:  # both stops 1.5 clearances wound up
        q[sp.i] += 1.5 * sp.clearance_rad - sp.windup(q)
    v = np.zeros(n)
    for p in model.thrust_plates:
        v[p.dof] = 1e-3 * p.sign
    for st in model.axial_stops:  # the stops 3 clearances out, either way
        q[st.dof] = 3 * st.clearance_m * (1 if st.dof == dofs.dof("p1", "z") else -1)
    u = np.zeros(n)
    u[model.alias] = q
    W = np.zeros((2, 2 * n))
    W[0, :n], W[0, n:] = u, v
    aux, G = np.zeros(16), np.zeros(n)
    kernel.nonlinear(W, 0, 0.0, 0, ip, fp, 1, aux, G)
    runout = sum(a * np.sin(ph) for a, w, ph in model.runout)
    fnl = []
    for i, ml in enumerate(model.meshes):
        x = ml.separation(q) - runout
        F = ml.km_N_per_m * el.dead_zone(x, ml.half_backlash_m)
        dd = float(ml.h @ v)
        assert aux[i] - ml.c_Ns_per_m * dd == pytest.approx(F, rel=1e-9)
        fnl.append(F - ml.km_N_per_m * (float(ml.h @ q) - ml.half_backlash_m))
    for i, sp in enumerate(model.splines):
        assert aux[8 + i] == pytest.approx(sp.torque(sp.windup(q)), rel=1e-12)
        assert aux[8 + i] > 0
    def axial(slot):  # G on an axial DOF less the constant forces and the meshes' share
        g = G[slot] - s.f0[slot]
        for f, ml in zip(fnl, model.meshes):
            idx, val = ml.block(model.alias)[:2]
            g += f * float(val[idx == slot].sum())
        return g

    for i, p in enumerate(model.thrust_plates):
        h_s = model.static["thrust_film_m"][i]
        assert aux[12 + i] == pytest.approx(p.thickness(q) / h_s, rel=1e-12)
        # kernel part + the linear part's squeeze damping at h_s = the film's law at h
        g = axial(model.alias[p.dof])
        assert g - abs(p.damping(h_s)) * v[p.dof] == pytest.approx(p.damping(p.thickness(q)) * v[p.dof], rel=1e-9)
    for st in model.axial_stops:
        g = axial(model.alias[st.dof])
        assert g == pytest.approx(st.force(q)[st.dof], rel=1e-9)
        assert abs(g) == pytest.approx(2 * st.k_N_per_m * st.clearance_m, rel=1e-9)
