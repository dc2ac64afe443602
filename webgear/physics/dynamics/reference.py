"""The reference path: the same equations in NumPy, integrated by ``scipy.integrate.solve_ivp``.

``rhs(system_inputs)`` builds y' = L y + N(y, t) from the model directly (not from the packed
kernel arrays): the mesh stiffness and transmission error are evaluated at the exact mesh
phase w_m t from the model's functions at every call, the harmonic loads from their formulas.
It is the independent check of the compiled kernel (``test_dynamics_reference``) and the
baseline of ``benchmarks/dynamics.py``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from scipy.integrate import solve_ivp

from ..errors import SolverError
from . import dofs
from .excitation import torque_loads
from .plan import linear_part, model_system

if TYPE_CHECKING:
    from .model import Model


class ReferenceRHS:
    """Callable f(t, y) of the model in slot coordinates, plus the mesh forces at (t, y)."""

    def __init__(self, model):
        self.model = model
        lp = linear_part(model)
        self.L = lp["L"]
        self.Pa = lp["Pa"]
        self.T = lp["T"]
        self.n = dofs.NDOF
        f0 = model.f0.copy()
        mean, self.harm = torque_loads(model)
        for d, tq in mean:
            f0[d] += tq
        self.hs = [self.T.T @ ml.h for ml in model.meshes]
        for ml in model.meshes:
            f0 += ml.km_N_per_m * ml.half_backlash_m * ml.h
        self.f0 = self.T.T @ f0
        a = model.alias
        self.splines = [sp.block(a) for sp in model.splines]
        # squeeze films relative to their static thickness, as the linear part has them
        self.thrust = [p.block(a, h_s) for p, h_s in zip(model.thrust_plates, model.static.get("thrust_film_m", []))]
        self.deadzone = model.options.backlash
        self.contact_damping = self.deadzone and model.options.mesh_damping == "contact"

    def _f(self, x: float, b: float) -> float:
        if not self.deadzone:
            return x - b
        return x - b if x > b else (x + b if x < -b else 0.0)

    def forces(self, t: float, y: np.ndarray) -> tuple[np.ndarray, list[float]]:
        """Generalised nonlinear force G (slot space) and the mesh forces F_i (N)."""
        n = self.n
        u, v = y[:n], y[n:]
        G = self.f0.copy()
        for d, amp, w, ph in self.harm:
            G[self.model.alias[d]] += amp * math.sin(w * t + ph)
        phi = self.model.omega_mesh_rad_per_s * t
        F = []
        for ml, hs in zip(self.model.meshes, self.hs):
            d, dd = float(hs @ u), float(hs @ v)
            k = float(ml.stiffness(np.array([phi]))[0])
            x = d - float(ml.te(np.array([phi]))[0])
            fx = self._f(x, ml.half_backlash_m)
            damp = ml.c_Ns_per_m * dd
            if self.contact_damping and abs(x) <= ml.half_backlash_m:
                G -= hs * (-damp)   # separated: no damping (L has it, so it is taken back)
                damp = 0.0
            G -= hs * (k * fx - ml.km_N_per_m * (d - ml.half_backlash_m))
            F.append(k * fx + damp)
        for i, j, k, wc in self.splines:
            w = u[i] - u[j]
            ts = k * (w - wc) if w > wc else (k * (w + wc) if w < -wc else 0.0)
            G[i] -= ts
            G[j] += ts
        for dof, s, h0, D, hs in self.thrust:
            hf = h0 + s * u[dof]
            G[dof] += D * ((hs / hf) ** 3 - 1.0) * v[dof]
        for st in self.model.axial_stops:  # the element's own law
            slot = self.model.alias[st.dof]
            G[slot] -= st.load(float(u[slot]))
        return G, F

    def __call__(self, t: float, y: np.ndarray) -> np.ndarray:
        G, _ = self.forces(t, y)
        out = self.L @ y
        out[self.n:] += self.Pa @ G
        return out


def solve_reference(model: Model, periods: int, y0: np.ndarray | None = None, method: str = "DOP853",
                    rtol: float = 1e-10, samples_per_period: int = 48) -> dict:
    """Integrate ``periods`` mesh periods with solve_ivp; returns t, y and the mesh forces at
    ``samples_per_period`` points per mesh period."""
    rhs = ReferenceRHS(model)
    if y0 is None:
        y0 = model_system(model).y0
    Tm = model.mesh_period_s
    t_eval = np.arange(periods * samples_per_period + 1) * (Tm / samples_per_period)
    scale = np.abs(y0) + 1e-9
    sol = solve_ivp(rhs, (0.0, t_eval[-1]), y0, method=method, rtol=rtol, atol=rtol * scale, t_eval=t_eval)
    if not sol.success:
        raise SolverError(f"solve_ivp ({method}) failed: {sol.message}")
    F = np.array([rhs.forces(t, y)[1] for t, y in zip(sol.t, sol.y.T)])
    return {"t": sol.t, "y": sol.y.T, "F": F, "nfev": sol.nfev}


def ks_lyapunov_reference(p, omega: float, periods: int, transient: int = 200, rtol: float = 1e-10,
                          y0=(1.1, 0.0), vectors: int = 1) -> dict:
    """Lyapunov exponents of the Kahraman-Singh oscillator (``oscillator``) by an independent
    method: ``solve_ivp`` (DOP853) with the contact switches x = +-1 located as events (every
    segment is smooth; the dead zone is continuous, so the tangent map needs no saltation jump at a
    switch) and the variational equations integrated with the state; the tangent vectors are
    renormalised once per forcing period (Gram-Schmidt, i.e. a QR step, for two).

    ``vectors`` = 1: the largest exponent (Benettin). ``vectors`` = 2: both exponents, and the
    tangent map A_k of every forcing period after the transient (the 2 x 2 matrix that carries a
    tangent vector over period k), from which ``floquet_exponents`` gives the Floquet exponents of a
    periodic orbit. The flow's divergence is -2 zeta everywhere, separation included, so
    lambda_1 + lambda_2 = -2 zeta exactly (Liouville): the check of the pair.

    Returns the exponent per unit of tau (``lyapunov``; with two vectors also ``lyapunov_2`` and
    ``maps``), the per-period log growth (for its scatter), the number of switches, the section
    (x, x' at the end of every period after the transient), the peak-to-peak x of the last period
    (steps of at most T/200 there) and the state at the end."""
    if vectors not in (1, 2):
        raise ValueError(f"vectors = {vectors!r}: must be 1 or 2")
    z, Fm = p.zeta, p.Fm
    harm = [(Fj * ((j + 1) * omega) ** 2, (j + 1) * omega) for j, Fj in enumerate(p.F) if Fj]
    stiff = [(aj, (j + 1) * omega) for j, aj in enumerate(p.a) if aj]

    def rhs(t, y, zone):
        x, v = y[0], y[1]
        k = 1.0 - sum(a * math.cos(w * t) for a, w in stiff)
        g = (x - 1.0 if zone > 0 else x + 1.0) if zone != 0 else 0.0
        dg = 1.0 if zone != 0 else 0.0
        f = Fm + sum(A * math.cos(w * t) for A, w in harm)
        out = [v, -2 * z * v - k * g + f]
        for c in range(vectors):
            dx, dv = y[2 + 2 * c], y[3 + 2 * c]
            out += [dv, -2 * z * dv - k * dg * dx]
        return out

    def zone_of(x, v, side_hint=0):
        if x > 1.0 or (x == 1.0 and side_hint > 0):
            return 1
        if x < -1.0 or (x == -1.0 and side_hint < 0):
            return -1
        return 0

    T = 2 * math.pi / omega
    y = np.array([y0[0], y0[1], 1.0, 0.0] + ([0.0, 1.0] if vectors == 2 else []))
    zone = zone_of(y[0], y[1])
    logs, logs2, maps, switches, section = [], [], [], 0, []
    xs = []
    for k in range(transient + periods):
        t, t_end = k * T, (k + 1) * T
        last = k == transient + periods - 1
        start = y[2:].reshape(2, 2).T.copy() if vectors == 2 else None   # the tangent vectors at the period's start
        while t < t_end:
            edges = [lambda t, y, *_: y[0] - 1.0, lambda t, y, *_: y[0] + 1.0]
            for e in edges:
                e.terminal = True
            sol = solve_ivp(rhs, (t, t_end), y, method="DOP853", rtol=rtol, atol=rtol * 1e-2, args=(zone,),
                            events=edges, max_step=T / 200 if last else np.inf)
            if last:
                xs.extend(sol.y[0])
            if sol.status < 0:
                raise SolverError(f"solve_ivp failed: {sol.message}")
            y = sol.y[:, -1].copy()
            t = sol.t[-1]
            if sol.status == 1:  # a switch: cross into the next zone by the sign of the velocity
                switches += 1
                edge = 1.0 if abs(y[0] - 1.0) < abs(y[0] + 1.0) else -1.0
                y[0] = edge
                if edge > 0:
                    zone = 1 if y[1] > 0 else 0
                else:
                    zone = -1 if y[1] < 0 else 0
                # step just past the switch so the event does not fire again at its start
                sol2 = solve_ivp(rhs, (t, min(t + 1e-9 * T, t_end)), y, method="RK45", rtol=rtol,
                                 atol=rtol * 1e-2, args=(zone,))
                y = sol2.y[:, -1].copy()
                t = sol2.t[-1]
        if vectors == 1:
            nrm = math.hypot(y[2], y[3])
            if k >= transient:
                logs.append(math.log(nrm))
                section.append(y[:2].copy())
            y[2:] /= nrm
            continue
        V = y[2:].reshape(2, 2).T.copy()    # columns: the transported tangent vectors
        Q, R = np.linalg.qr(V)
        sign = np.sign(np.diag(R))
        Q, R = Q * sign, (R.T * sign).T     # R with a positive diagonal
        if k >= transient:
            logs.append(math.log(R[0, 0]))
            logs2.append(math.log(R[1, 1]))
            maps.append(V @ np.linalg.inv(start))
            section.append(y[:2].copy())
        y[2:] = Q.T.reshape(-1)
    logs = np.array(logs)
    out = {"lyapunov": float(logs.sum() / (periods * T)), "log_growth": logs, "switches": switches,
           "section": np.array(section), "p2p": float(np.ptp(xs)), "y_end": y[:2].copy()}
    if vectors == 2:
        out.update(lyapunov_2=float(np.sum(logs2) / (periods * T)), maps=np.array(maps))
    return out


def floquet_exponents(maps: np.ndarray, n: int, period: float) -> np.ndarray:
    """Floquet exponents (per unit time, descending real parts) of a periodic orbit of ``n``
    forcing periods of length ``period``: log|mu| / (n period) of the eigenvalues mu of the
    monodromy matrix, the product of the last ``n`` per-period tangent maps of
    ``ks_lyapunov_reference(..., vectors=2)["maps"]`` (latest on the left)."""
    if not 1 <= n <= len(maps):
        raise ValueError(f"n = {n}: must be 1 .. {len(maps)} (the maps recorded)")
    M = np.eye(maps.shape[1])
    for A in maps[len(maps) - n:]:
        M = A @ M
    mu = np.linalg.eigvals(M)
    return np.sort(np.log(np.abs(mu)) / (n * period))[::-1]
