"""The kernel's tangent of the ETDRK4 step (``tangent_step``) against a shadow trajectory: two
states d0 apart integrated by the same ``etd_step``, renormalised every mesh period (Benettin's
original finite-difference form, ``benettin_renormalise``), along the same stretch of the orbit.

The shadow needs no derivative, so it checks the tangent of the step through tooth separation,
with the mesh damping always on and only in contact (``ModelOptions.mesh_damping = 'contact'``,
where the tangent also takes the damping's derivative -c_m for the separated share of a step).
Located design at 16 kW, 8000 rpm, half 1 apart 53 % of the time (two switches a mesh period),
1000 mesh periods: measured relative differences 3.6e-5 ('always') and 1.3e-4 ('contact'); 100
periods: 1.6e-4 and 3.3e-4; the shadow's exponent is the same for a separation of 1e-8 and 1e-7.
With 'contact' the force jumps by c_m d(delta)/dt at a switch, and the step samples the switch
at its stages, so a vanishing shadow differentiates the step's smooth pieces: it misses the jump's
saltation as the tangent does, and this test does not measure that missing term.
"""

from __future__ import annotations

import numpy as np
import pytest

from webgear.physics.design import shipped_design
from webgear.physics.dynamics import kernel as K
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.plan import model_system
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.dynamics.system import pack, run_packed


def tangent_and_shadow(design, options: ModelOptions, periods: int, d0: float = 1e-7):
    """(tangent exponent, shadow exponent, share of steps half 1 was apart), 1/s, over ``periods``
    mesh periods from the end of a settled run; the shadow starts d0 (relative to the state's norm)
    along the kernel's Lyapunov direction."""
    m = build_model(design, options=options)
    s = model_system(m, SolverSettings(lyapunov=False, record_series=False))
    pk = pack([s])
    _, _, _, yend, res = run_packed(pk, s.n_poincare, parallel=False)
    assert res[0, 0] == K.ST_STEADY
    ip, fp, mat = pk.ip[0], pk.fp[0], pk.mat[0]
    n, mm = s.n, 2 * s.n
    lr = K._lowrank(ip, fp, mat)
    Z, Zs, ZT = (np.zeros((K.NZROWS, lr.shape[1])) for _ in range(3))
    ZB, share = np.zeros((5, K._sizes(ip)[0])), np.zeros(8)
    aux, aux_s, aux_t = np.zeros(16), np.zeros(16), np.zeros(16)
    W, Ws, X, O = np.zeros((2, mm)), np.zeros((2, mm)), np.zeros((2, mm)), np.zeros((1, mm))
    W[0] = yend[0]
    minv = fp[ip[K.O_MINV]:ip[K.O_MINV] + n]
    wts = np.concatenate([fp[K.S_WREF] ** 2 / minv, 1.0 / minv])
    ydir = pk.ydir[0] / np.sqrt(np.sum(wts * pk.ydir[0] ** 2))
    Ws[0] = W[0] + d0 * np.sqrt(np.sum(wts * W[0] ** 2)) * ydir
    X[0] = ydir
    dS = K.weighted_distance(W, 0, Ws, 0, wts, mm)
    dT = K.weighted_distance(O, 0, X, 0, wts, mm)
    accT, accS = np.zeros(4), np.zeros(4)
    N, h, t0 = s.n_steps, s.h, res[0, 4]
    yr, apart = 0, 0
    for kp in range(periods):
        for j in range(N):
            t = t0 + (kp * N + j) * h
            K.etd_step(Ws, yr, 1 - yr, t, 2 * j, h, ip, fp, lr, aux_t, aux_s, Zs)
            K.etd_step(W, yr, 1 - yr, t, 2 * j, h, ip, fp, lr, aux, aux_s, Z)
            K.tangent_step(W, yr, 1 - yr, X, yr, 1 - yr, 2 * j, h, ip, fp, lr, Z, ZT, ZB, share)
            apart += abs(aux[6]) <= fp[ip[K.O_MB]]
            yr = 1 - yr
        for base, row, vec in ((W, yr, Ws), (O, 0, X)):
            K.project_free(base, row, vec, yr, fp, ip[K.O_PHI], fp[K.S_INVMR], ip[K.O_MINV], n)
        assert K.benettin_renormalise(W, yr, Ws, yr, wts, mm, dS, N * h, accS)
        assert K.benettin_renormalise(O, 0, X, yr, wts, mm, dT, N * h, accT)
    return accT[3], accS[3], apart / (periods * N)


@pytest.mark.parametrize("damping,rtol", [("always", 5e-4), ("contact", 1e-3)])
def test_tangent_exponent_matches_a_shadow_trajectory_through_separation(damping, rtol):
    d = shipped_design("located").updated({"operating.power_kW": 16.0})
    lam_t, lam_s, apart = tangent_and_shadow(d, ModelOptions(mesh_damping=damping), 1000)
    assert 0.3 < apart < 0.8           # the stretch crosses tooth separation twice a mesh period
    assert lam_s < -50.0               # a decaying orbit (-96 1/s measured)
    np.testing.assert_allclose(lam_t, lam_s, rtol=rtol)
