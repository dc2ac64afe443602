"""Static deflection under the nominal load: the initial state of every simulation (as the seed
does) and the source of the journal-bearing loads.

The static problem is piecewise linear: each mesh is in drive-side contact, separated or in
back-side contact, each spline stop (and end-play stop) open or engaged (``Model.switching``, each
element's ``state`` and ``stamp_state``). Starting from drive-side contact and open stops, the
linear problem is solved, the states are read off the solution and the problem is
solved again until the states no longer change.

The meshes' unloaded separations are their mean e_i (``MeshLine.te_mean_m``), the design's
timing error included (the runouts have zero mean), so the static shares and the floating
pinion's axial position show the errors; the integrator uses the same e_i(t).

Each linear solve is a saddle-point system in the slot coordinates (``reduce``): K u = f with
the journal translations held at zero (their coordinates are measured from the static journal
position, so the multipliers are the bearing reactions), the free rotation fixed by
phi^T M u = 0 and the slots of a rigid rim-web joint's absorbed DOFs held at zero. A net static
torque on the free rotation would show up as a nonzero gauge multiplier; it is checked.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from ..errors import SolverError
from . import dofs


@dataclass(frozen=True)
class StaticState:
    """The static record of a model (``solve_statics``; ``Model.static``). Read by attribute or,
    as before it was a record, by key (``static["mesh_forces_N"]``, ``static.get(...)``): the
    journals' reactions (N, on the journal, per node), the mesh forces (N), contact states (1
    drive, 0 separated, -1 back) and deflections (m), the spline states and ring wind-ups (rad),
    the rims' lateral offsets (m), the net torque on the free rotation (N m), the halves' shares,
    the pinion's axial positions (m) and, with thrust films, their static thickness (m; None for
    a located pinion, and then no key), with end-play stops their states (1, 0, -1; else None)."""

    journal_reactions_N: dict[str, np.ndarray]
    mesh_forces_N: list[float]
    mesh_contact: list[int]
    spline_engaged: list[int]
    mesh_deflection_m: list[float]
    ring_windup_rad: list[float]
    rim_offset_m: list[float]
    net_torque_Nm: float
    mesh_share: list[float]
    pinion_axial_m: list[float]
    thrust_film_m: list[float] | None = None
    endplay_engaged: list[int] | None = None

    def keys(self) -> list[str]:
        """The names of the fields that are set (not None), as a mapping's keys."""
        return [f.name for f in fields(self) if getattr(self, f.name) is not None]

    def __contains__(self, key: str) -> bool:
        return key in self.keys()

    def __getitem__(self, key: str):
        if key not in self.keys():
            raise KeyError(key)
        return getattr(self, key)

    def get(self, key: str, default=None):
        """The field ``key``, or ``default`` when it is not set or no such field exists."""
        return getattr(self, key) if key in self.keys() else default


def reduce(model) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Aliasing matrix T (q = T u), slot masses and the slot rigid-body mode.

    Slots that no DOF maps to (a rigid ring's rim DOFs) get mass 1 and no forces."""
    n = dofs.NDOF
    T = np.zeros((n, n))
    T[np.arange(n), model.alias] = 1.0
    m = T.T @ model.M
    used = np.zeros(n, bool)
    used[model.alias] = True
    m[~used] = 1.0
    phi = np.zeros(n)
    phi[model.alias] = model.phi  # aliased DOFs share the same rigid-body factor
    return T, m, phi


def used_slots(model) -> np.ndarray:
    """The slots that some DOF maps to (``model.alias``), sorted."""
    return np.unique(model.alias)


def _linear_system(model, states: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """K (q-space, incl. mesh and engaged stops) and f for the states of ``model.switching``: the
    linear part and the mean loads, then each switching element's linear law in its state."""
    K = model.K0.copy()
    f = model.f0.copy()
    for ld in model.loads:
        f[ld.dof] += ld.mean
    for e, s in zip(model.switching, states):
        e.stamp_state(K, f, s)
    return K, f


def solve_statics(model, max_iter: int = 20) -> tuple[np.ndarray, StaticState]:
    """The static state q (26,) and the static record (forces, contact states, reactions, ...)
    of ``model`` (see module docstring); ``build_model`` stores both on the Model."""
    D = dofs.dof
    T, m_slot, phi = reduce(model)
    n = dofs.NDOF
    used = np.zeros(n, bool)
    used[model.alias] = True
    fixed = [D(node, a) for node in dofs.JOURNALS for a in ("x", "y")]
    dummies = [i for i in range(n) if not used[i]]
    switching = model.switching
    nm, ns = len(model.meshes), len(model.splines)
    states = [1] * nm + [0] * (len(switching) - nm)  # drive contact, stops open
    for _ in range(max_iter):
        K, f = _linear_system(model, states)
        Ks, fs = T.T @ K @ T, T.T @ f
        scale = float(np.max(np.abs(np.diag(Ks))))
        rows = [np.eye(n)[i] * scale for i in fixed + dummies]
        rows.append(phi * m_slot * scale / float(np.max(np.abs(phi * m_slot))))
        A = np.array(rows)
        nc = A.shape[0]
        kkt = np.block([[Ks, A.T], [A, np.zeros((nc, nc))]])
        sol = np.linalg.solve(kkt, np.concatenate([fs, np.zeros(nc)]))
        u, lam = sol[:n], sol[n:]
        res = np.linalg.norm(kkt @ sol - np.concatenate([fs, np.zeros(nc)])) / max(np.linalg.norm(fs), 1e-300)
        if not res < 1e-7:  # the saddle system mixes 1e10 N/m springs and unit constraints
            raise SolverError(f"static solve: relative residual {res:.2e} (system singular?)")
        q = T @ u
        new = [e.state(q) for e in switching]
        if new == states:
            break
        states = new
    else:
        contact, engaged = states[:nm], states[nm:nm + ns]
        raise SolverError(f"static contact states did not settle in {max_iter} iterations "
                          f"(meshes {contact}, splines {engaged})")
    contact, engaged, endplay = states[:nm], states[nm:nm + ns], states[nm + ns:]
    reactions = {}
    for k, node in enumerate(dofs.JOURNALS):
        reactions[node] = -scale * np.array([lam[2 * k], lam[2 * k + 1]])
    forces = [mline.static_force(q, s) for mline, s in zip(model.meshes, contact)]
    net_torque = float(phi @ fs)  # on the free rotation; zero when the mean torques balance
    films = None
    if model.thrust is not None:
        h0 = model.thrust.h0_m
        films = [h0 + float(q[D("p1", "z")]), h0 - float(q[D("p2", "z")])]
        if min(films) <= 0:
            op = model.operating
            raise SolverError(
                f"at operating.power_kW = {op.power_kW:g}, operating.speed_rpm = {op.speed_rpm:g} the static axial "
                "force on the floating pinion closes the film of a thrust plate (films "
                + ", ".join(f"{h * 1e6:.4g} um" for h in films) + f" of {h0 * 1e6:.4g} um): lower the power, or "
                "locate the pinion axially (bearing.pinion_axial)")
    static = StaticState(
        journal_reactions_N=reactions,
        mesh_forces_N=forces,
        mesh_contact=contact,
        spline_engaged=engaged,
        mesh_deflection_m=[float(mline.h @ q) for mline in model.meshes],
        ring_windup_rad=[float(q[sp.i] - q[sp.j]) for sp in model.splines] if model.splines else
        [float(q[D(g, "theta")] - q[D(e, "theta")]) for g, e in (("g1", "eg1"), ("g2", "eg2"))],
        rim_offset_m=[float(np.hypot(q[D(g, "x")] - q[D(e, "x")], q[D(g, "y")] - q[D(e, "y")]))
                      for g, e in (("g1", "eg1"), ("g2", "eg2"))],
        net_torque_Nm=net_torque,
        # what the errors do in statics: the halves' shares F_i / (F_1 + F_2) and the pinion's axial position
        mesh_share=[f / sum(forces) if sum(forces) > 0 else float("nan") for f in forces],
        pinion_axial_m=[float(q[D("p1", "z")]), float(q[D("p2", "z")])],
        thrust_film_m=films,
        endplay_engaged=endplay if model.axial_stops else None)
    # A timing error larger than a light load's mesh deflection leaves one half unloaded at rest
    # (the located pinion cannot shift to close it): a real static state, which the dynamics
    # start from. Only a pair in which no half carries the load in drive contact is refused.
    if 1 not in contact:
        raise SolverError(f"the nominal load closes neither mesh in drive contact in statics (states {contact})")
    return q, static
