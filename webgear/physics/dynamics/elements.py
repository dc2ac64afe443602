"""The elements of the 26-DOF model: one frozen record per physical kind, each defined once.

The pattern is ROSS's (``Element`` -> ``Rotor`` -> ``run_*``): ``build_model`` makes the elements
of a design and assembles them into a ``Model`` (``Model.elements``); the statics, the
linearisation (``modal``), the harmonic balance, the statics of a batch (``statics_batch``) and
the integrator's plan (``plan.model_system``) all read that one list. Every kind gives, from
its one definition:

* ``dofs()``: the DOFs it acts on (indices of ``dofs``);
* ``stamp(K, C)``: its linear stamp, added in place (the linear part K0, C0 of the model, or, for
  the switching kinds, the linearisation the integrator's linear part L carries);
* ``block(alias, ...)``: its kernel block, the tuple ``plan.model_system`` puts in the ``System``
  and ``system.pack`` in the flat arrays (``alias`` maps DOFs to slots);
* ``state(q)`` and ``force(q)``: the piecewise state it is in at the static state q (0 for the
  linear kinds) and its static law, the generalised force on the DOFs (26,);
* ``linearised(s)``: the linear law (K_s, f_s) of state s, force = f_s - K_s q inside the state's
  region (what the piecewise-linear statics solve);
* ``surfaces()`` (switching kinds): the switching surfaces a . q = c where the state changes, as
  (a (26,), c) pairs.

Generalised forces follow ``dofs``: an element's force on DOF i enters M q'' + ... = G with G_i.

Kinds: ``Spring`` (a linear spring-damper between two DOFs or to ground: relief grooves, rings,
shafts, axial supports), ``SplineStop``, ``AxialStop`` (the located pinion's end play),
``MeshLine``, ``ThrustPlate``, ``Journal`` and ``ExternalLoad`` (a torque with its harmonic). The kernel keeps one loop per nonlinear kind over
these blocks (``kernel``); ``KERNEL_LIMITS`` gives each block's capacity there.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from . import dofs
from .analytic_mesh import MeshHalf

if TYPE_CHECKING:
    from .components import BearingState, ThrustFilm

KERNEL_LIMITS = {"meshes": 2, "splines": 2, "thrust": 2, "harmonic": 4, "journals": 4, "rings": 2,
                 "ext_mean": 4, "runout": 2, "axial_stops": 2}
"""The most blocks of each kind one item of the compiled kernel holds (the fixed-size blocks of
``system.pack``'s layout)."""


def _unit(i: int, j: int | None) -> np.ndarray:
    a = np.zeros(dofs.NDOF)
    a[i] = 1.0
    if j is not None:
        a[j] = -1.0
    return a


def dead_zone(x: float, b: float) -> float:
    """x - b above b, x + b below -b, 0 between: the force law of a clearance of half-width b."""
    return x - b if x > b else (x + b if x < -b else 0.0)


def zone(x: float, b: float) -> int:
    """The piecewise state of a clearance of half-width b at x: 1 above b, -1 below -b, 0 between."""
    return 1 if x > b else (-1 if x < -b else 0)


@dataclass(frozen=True)
class Spring:
    """A linear spring-damper between DOFs i and j (j None: between i and the ground), stiffness
    ``k`` and damping ``c`` in the DOFs' units (N/m, N s/m; N m/rad, N m s/rad). ``name`` says what
    it is: ``groove.pinion.x``, ``ring.1.theta``, ``shaft.input``, ``support.eg1.z`` ..."""

    name: str
    i: int
    j: int | None
    k: float
    c: float

    def dofs(self) -> tuple[int, ...]:
        """The DOFs it acts on: (i,) to the ground, else (i, j)."""
        return (self.i,) if self.j is None else (self.i, self.j)

    def stamp_K(self, K: np.ndarray, k: float | None = None) -> None:
        """Add the stiffness ``k`` (default the spring's) in the spring's pattern."""
        k = self.k if k is None else k
        i, j = self.i, self.j
        if j is None:
            K[i, i] += k
            return
        K[i, i] += k
        K[j, j] += k
        K[i, j] -= k
        K[j, i] -= k

    def stamp(self, K: np.ndarray, C: np.ndarray) -> None:
        """Add the spring's stiffness to K and its damping to C, in place."""
        self.stamp_K(K)
        self.stamp_K(C, self.c)

    def pattern(self) -> np.ndarray:
        """The spring's stiffness pattern for k = 1 (26 x 26)."""
        P = np.zeros((dofs.NDOF, dofs.NDOF))
        self.stamp_K(P, 1.0)
        return P

    def stretch(self, q: np.ndarray) -> float:
        """The stretch q_i - q_j (q_i to the ground) at q, in the DOF's unit (m or rad)."""
        return float(q[self.i] - (0.0 if self.j is None else q[self.j]))

    def state(self, q: np.ndarray) -> int:
        """Always 0: a linear spring has one state."""
        return 0

    def force(self, q: np.ndarray) -> np.ndarray:
        """The spring's static force -k (q_i - q_j) on its DOFs (26,)."""
        return -self.k * self.stretch(q) * _unit(self.i, self.j)

    def linearised(self, s: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """The linear law (K_s, f_s): the spring's stiffness pattern times k, and no constant force."""
        return self.pattern() * self.k, np.zeros(dofs.NDOF)

    def surfaces(self) -> tuple:
        """None: a linear spring does not switch."""
        return ()

    def block(self, alias: np.ndarray) -> tuple[int, int, float, float]:
        """(slot i, slot j, k, c): the kernel's ring block (it reads the ring torque for the metrics)."""
        return (alias[self.i], alias[self.j], self.k, self.c)


@dataclass(frozen=True)
class SplineStop:
    """Spline stop of a ring: DOFs (theta_g, theta_eg), stiffness N m/rad, clearance rad. Beyond
    the clearance w_c of the wind-up w = q_i - q_j it adds the torque k (|w| - w_c) sign(w)."""

    i: int
    j: int
    k_Nm_per_rad: float
    clearance_rad: float

    def dofs(self) -> tuple[int, int]:
        """The DOFs (i, j) of the two sides of the spline."""
        return (self.i, self.j)

    def stamp(self, K: np.ndarray, C: np.ndarray | None = None, s: int = 0) -> None:
        """The stop in state s (0 open: nothing; +-1 engaged: its stiffness on the wind-up)."""
        if s == 0:
            return
        i, j, k = self.i, self.j, self.k_Nm_per_rad
        K[i, i] += k
        K[j, j] += k
        K[i, j] -= k
        K[j, i] -= k

    def stamp_state(self, K: np.ndarray, f: np.ndarray, s: int) -> None:
        """State s's linear law."""
        self.stamp(K, None, s)
        self.stamp_force(f, s)

    def stamp_force(self, f: np.ndarray, s: int) -> None:
        """The constant force of state s's linear law (the clearance's offset)."""
        if s == 0:
            return
        f[self.i] += s * self.k_Nm_per_rad * self.clearance_rad
        f[self.j] -= s * self.k_Nm_per_rad * self.clearance_rad

    def windup(self, q: np.ndarray) -> float:
        """The wind-up w = q_i - q_j at q, rad."""
        return float(q[self.i] - q[self.j])

    def torque(self, w: float) -> float:
        """The stop torque at wind-up w, N m (the kernel's law)."""
        return self.k_Nm_per_rad * dead_zone(w, self.clearance_rad)

    def state(self, q: np.ndarray) -> int:
        """The stop's state at q: 1 or -1 engaged beyond the clearance, 0 within it."""
        return zone(self.windup(q), self.clearance_rad)

    def force(self, q: np.ndarray) -> np.ndarray:
        """The stop's static torque on its DOFs (26,), N m."""
        return -self.torque(self.windup(q)) * _unit(self.i, self.j)

    def linearised(self, s: int) -> tuple[np.ndarray, np.ndarray]:
        """The linear law (K_s, f_s) of state s."""
        K, f = np.zeros((dofs.NDOF, dofs.NDOF)), np.zeros(dofs.NDOF)
        self.stamp(K, None, s)
        self.stamp_force(f, s)
        return K, f

    def surfaces(self) -> tuple[tuple[np.ndarray, float], ...]:
        """The switching surfaces w = +clearance and w = -clearance."""
        a = _unit(self.i, self.j)
        return ((a, self.clearance_rad), (a, -self.clearance_rad))

    def block(self, alias: np.ndarray) -> tuple[int, int, float, float]:
        """(slot i, slot j, k, clearance)."""
        return (alias[self.i], alias[self.j], self.k_Nm_per_rad, self.clearance_rad)


@dataclass(frozen=True)
class AxialStop:
    """An axial end-play stop of the located pinion on DOF ``dof`` (z_p1 or z_p2), to the ground:
    free within +-``clearance_m`` of the undeformed position, beyond it the force
    -k (|z| - c) sign(z) (``bearing.pinion_endplay``). The spline stop's law on one DOF."""

    dof: int
    k_N_per_m: float
    clearance_m: float

    def dofs(self) -> tuple[int]:
        """The one DOF ``dof`` of the stop."""
        return (self.dof,)

    def stamp(self, K: np.ndarray, C: np.ndarray | None = None, s: int = 0) -> None:
        """The stop in state s (0 free: nothing; +-1 engaged: its stiffness on the DOF)."""
        if s != 0:
            K[self.dof, self.dof] += self.k_N_per_m

    def stamp_state(self, K: np.ndarray, f: np.ndarray, s: int) -> None:
        """Add state s's linear law (stiffness to K, the clearance's offset force to f), in place."""
        if s != 0:
            K[self.dof, self.dof] += self.k_N_per_m
            f[self.dof] += s * self.k_N_per_m * self.clearance_m

    def load(self, z: float) -> float:
        """The stop's force against the motion at position z, N (the kernel's law)."""
        return self.k_N_per_m * dead_zone(z, self.clearance_m)

    def state(self, q: np.ndarray) -> int:
        """The stop's state at q: 1 or -1 engaged beyond the clearance, 0 within it."""
        return zone(float(q[self.dof]), self.clearance_m)

    def force(self, q: np.ndarray) -> np.ndarray:
        """The stop's static force on its DOF (26,), N."""
        return -self.load(float(q[self.dof])) * _unit(self.dof, None)

    def linearised(self, s: int) -> tuple[np.ndarray, np.ndarray]:
        """The linear law (K_s, f_s) of state s."""
        K, f = np.zeros((dofs.NDOF, dofs.NDOF)), np.zeros(dofs.NDOF)
        self.stamp_state(K, f, s)
        return K, f

    def surfaces(self) -> tuple[tuple[np.ndarray, float], ...]:
        """The switching surfaces z = +clearance and z = -clearance."""
        a = _unit(self.dof, None)
        return ((a, self.clearance_m), (a, -self.clearance_m))

    def block(self, alias: np.ndarray) -> tuple[int, float, float]:
        """(slot, k, clearance)."""
        return (alias[self.dof], self.k_N_per_m, self.clearance_m)


@dataclass(frozen=True)
class MeshLine:
    """One helical half's mesh: direction d(delta)/dq (26,), mean stiffness N/m, damping N s/m,
    half backlash m, and its stiffness / transmission error as functions of the mesh phase. Its
    static law is k_m f(delta - e_m) along -h (f the dead zone of the backlash, e_m the mean
    separation); the linear part carries k_m and c_m in drive contact."""

    h: np.ndarray
    km_N_per_m: float
    c_Ns_per_m: float
    half_backlash_m: float
    m_eq_kg: float
    half: MeshHalf
    stiffness_variation: bool
    transmission_error: bool
    error_m: float = 0.0   # constant separation of this half from the design's errors (timing), m

    def stiffness(self, phi: np.ndarray) -> np.ndarray:
        """The mesh stiffness at the mesh phases phi, N/m: the half's varying stiffness, or the mean if the
        setting switches the variation off."""
        phi = np.asarray(phi, float)
        return self.half.stiffness(phi) if self.stiffness_variation else np.full_like(phi, self.km_N_per_m)

    def te(self, phi: np.ndarray) -> np.ndarray:
        """Separation e(phi) of the unloaded flanks, m: the tooth contact's unloaded TE (unless the
        setting switches it off) plus the constant error of this half; the runouts are added by the
        kernel (they are not periodic in the mesh cycle)."""
        phi = np.asarray(phi, float)
        return (self.half.te(phi) if self.transmission_error else np.zeros_like(phi)) + self.error_m

    @property
    def te_mean_m(self) -> float:
        """The mean separation e_m of the unloaded flanks, m: the mean TE (if on) plus the constant error."""
        return (self.half.te_mean_m if self.transmission_error else 0.0) + self.error_m

    def dofs(self) -> tuple[int, ...]:
        """The DOFs the mesh direction h touches (its nonzero entries)."""
        return tuple(int(i) for i in np.flatnonzero(self.h))

    def stamp(self, K: np.ndarray, C: np.ndarray | None = None) -> None:
        """Drive contact at the mean stiffness, with the mesh damping (the linearisation)."""
        hh = np.outer(self.h, self.h)
        K += self.km_N_per_m * hh
        if C is not None:
            C += self.c_Ns_per_m * hh

    def stamp_state(self, K: np.ndarray, f: np.ndarray, s: int) -> None:
        """State s's linear law (0 separated: nothing; 1 drive, -1 back-side contact)."""
        if s == 0:
            return
        K += self.km_N_per_m * np.outer(self.h, self.h)
        f += self.km_N_per_m * (self.te_mean_m + s * self.half_backlash_m) * self.h

    def separation(self, q: np.ndarray) -> float:
        """delta - e_m at the state q, m."""
        return float(self.h @ q) - self.te_mean_m

    def state(self, q: np.ndarray) -> int:
        """The mesh's state at q: 1 drive contact, -1 back-side contact, 0 separated within the backlash."""
        return zone(self.separation(q), self.half_backlash_m)

    def static_force(self, q: np.ndarray, s: int | None = None) -> float:
        """The mesh force k_m (delta - e_m - s b) at q in state s (default the state at q), N."""
        s = self.state(q) if s is None else s
        return self.km_N_per_m * (float(self.h @ q) - self.te_mean_m - s * self.half_backlash_m) if s else 0.0

    def force(self, q: np.ndarray) -> np.ndarray:
        """The mesh's static force -k_m f(delta - e_m) h on the DOFs (26,), f the backlash's dead zone."""
        return -self.km_N_per_m * dead_zone(self.separation(q), self.half_backlash_m) * self.h

    def linearised(self, s: int) -> tuple[np.ndarray, np.ndarray]:
        """The linear law (K_s, f_s) of state s."""
        K, f = np.zeros((dofs.NDOF, dofs.NDOF)), np.zeros(dofs.NDOF)
        self.stamp_state(K, f, s)
        return K, f

    def surfaces(self) -> tuple[tuple[np.ndarray, float], ...]:
        """The switching surfaces h . q = e_m + b and h . q = e_m - b (b the half backlash)."""
        e, b = self.te_mean_m, self.half_backlash_m
        return ((self.h, e + b), (self.h, e - b))

    def block(self, alias: np.ndarray) -> tuple[np.ndarray, np.ndarray, float, float, float]:
        """(slot indices, values of h in the slots, k_m, half backlash, c_m)."""
        out = np.zeros(dofs.NDOF)
        np.add.at(out, alias, self.h)
        idx = np.nonzero(out)[0]
        return (idx, out[idx], self.km_N_per_m, self.half_backlash_m, self.c_Ns_per_m)


@dataclass(frozen=True)
class ThrustPlate:
    """One squeeze-film thrust plate of the floating pinion on DOF ``dof`` (z_p1 or z_p2): film
    h = h0 + sign q_dof, force on the DOF sign W(h, dh/dt), W = D0 (h0/h)^3 dh/dt + W_p
    (``components.ThrustFilm``). Statically it carries its supply force W_p; linearised at a
    film h_s it is the squeeze damping |D_s|, D_s = D0 (h0/h_s)^3 (no stiffness)."""

    dof: int
    sign: float
    film: ThrustFilm

    def dofs(self) -> tuple[int]:
        """The one DOF ``dof`` of the plate."""
        return (self.dof,)

    def thickness(self, q: np.ndarray) -> float:
        """The film thickness h = h0 + sign q_dof at q, m."""
        return self.film.h0_m + self.sign * float(q[self.dof])

    def damping(self, h: float) -> float:
        """D(h) = D0 (h0/h)^3, N s/m (negative: an opening film pulls)."""
        return self.film.D0_Ns_per_m * (self.film.h0_m / h) ** 3

    def stamp(self, K: np.ndarray, C: np.ndarray, h: float | None = None) -> None:
        """The squeeze damping at film h (default h0) on the plate's DOF."""
        C[self.dof, self.dof] += abs(self.damping(self.film.h0_m if h is None else h))

    def state(self, q: np.ndarray) -> int:
        """The plate's state at q: 0 with an open film, 1 closed (thickness <= 0)."""
        return 0 if self.thickness(q) > 0 else 1

    def force(self, q: np.ndarray) -> np.ndarray:
        """The plate's static force: its supply force W_p on the DOF, with its sign (26,), N."""
        g = np.zeros(dofs.NDOF)
        g[self.dof] = self.sign * self.film.supply_force_N
        return g

    def linearised(self, s: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """The linear law: no stiffness, and the supply force as the constant force."""
        return np.zeros((dofs.NDOF, dofs.NDOF)), self.force(np.zeros(dofs.NDOF))

    def surfaces(self, ratio: float = 0.0) -> tuple[tuple[np.ndarray, float], ...]:
        """The film at ``ratio`` of h0 (0: closed): sign q_dof = (ratio - 1) h0."""
        a = np.zeros(dofs.NDOF)
        a[self.dof] = self.sign
        return ((a, (ratio - 1.0) * self.film.h0_m),)

    def block(self, alias: np.ndarray, h_static: float) -> tuple[int, float, float, float, float]:
        """(slot, sign, h0, D_s, h_s) with D_s the damping at the static film h_s (the kernel's
        film ratio and explicit damping are relative to it)."""
        return (alias[self.dof], self.sign, self.film.h0_m, self.damping(h_static), h_static)


@dataclass(frozen=True)
class Journal:
    """A journal bearing on (x, y) of ``node`` at its static operating point: the 2x2 K and C of
    ``bearing`` (``components.BearingState``) and its static reaction R (N, on the journal), a
    constant force: the translations are measured from the static journal position."""

    node: str
    bearing: BearingState
    reaction_N: np.ndarray

    @property
    def ix(self) -> int:
        """The index of the node's x DOF."""
        return dofs.dof(self.node, "x")

    @property
    def iy(self) -> int:
        """The index of the node's y DOF."""
        return dofs.dof(self.node, "y")

    def dofs(self) -> tuple[int, int]:
        """The DOFs (x, y) of the journal's node."""
        return (self.ix, self.iy)

    def stamp(self, K: np.ndarray, C: np.ndarray) -> None:
        """Add the bearing's 2x2 stiffness to K and damping to C at (x, y), in place."""
        ix, iy = self.ix, self.iy
        K[np.ix_([ix, iy], [ix, iy])] += self.bearing.K
        C[np.ix_([ix, iy], [ix, iy])] += self.bearing.C

    def stamp_force(self, f: np.ndarray) -> None:
        """Add the static reaction (N) on (x, y) to f, in place."""
        f[self.ix] += self.reaction_N[0]
        f[self.iy] += self.reaction_N[1]

    def state(self, q: np.ndarray) -> int:
        """Always 0: the linearised journal has one state."""
        return 0

    def force(self, q: np.ndarray) -> np.ndarray:
        """The journal's static force: the reaction minus K q on (x, y) (26,), N."""
        g = np.zeros(dofs.NDOF)
        self.stamp_force(g)
        K = np.zeros((dofs.NDOF, dofs.NDOF))
        self.stamp(K, np.zeros_like(K))
        return g - K @ q

    def linearised(self, s: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """The linear law (K_s, f_s): the bearing's stiffness and its static reaction."""
        K = np.zeros((dofs.NDOF, dofs.NDOF))
        self.stamp(K, np.zeros_like(K))
        g = np.zeros(dofs.NDOF)
        self.stamp_force(g)
        return K, g

    def surfaces(self) -> tuple:
        """None: the journal does not switch."""
        return ()

    def block(self, alias: np.ndarray) -> tuple[int, int, float, float, float]:
        """(slot x, slot y, offset x, offset y, radial clearance): the kernel's eccentricity."""
        b = self.bearing
        return (alias[self.ix], alias[self.iy], b.offset_m[0], b.offset_m[1], b.clearance_m)


@dataclass(frozen=True)
class ExternalLoad:
    """A torque on DOF ``dof``: mean N m, and a harmonic amplitude sin(omega t + phase) (N m,
    rad/s, rad; amplitude 0: none)."""

    dof: int
    mean: float
    amplitude: float = 0.0
    omega_rad_per_s: float = 0.0
    phase_rad: float = 0.0

    def dofs(self) -> tuple[int]:
        """The one DOF ``dof`` the torque acts on."""
        return (self.dof,)

    def stamp(self, K: np.ndarray, C: np.ndarray) -> None:
        """Nothing: a load has no stiffness or damping."""
        return

    def state(self, q: np.ndarray) -> int:
        """Always 0: a load has one state."""
        return 0

    def force(self, q: np.ndarray) -> np.ndarray:
        """The mean torque on its DOF (26,), N m."""
        g = np.zeros(dofs.NDOF)
        g[self.dof] = self.mean
        return g

    def linearised(self, s: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """The linear law: no stiffness, and the mean torque as the constant force."""
        return np.zeros((dofs.NDOF, dofs.NDOF)), self.force(np.zeros(dofs.NDOF))

    def surfaces(self) -> tuple:
        """None: a load does not switch."""
        return ()

    def block(self, alias: np.ndarray) -> tuple[int, float, float, float] | None:
        """(DOF, amplitude, omega, phase) of the harmonic, None without one."""
        if not self.amplitude:
            return None
        return (self.dof, self.amplitude, self.omega_rad_per_s, self.phase_rad)


KINDS = (Spring, SplineStop, AxialStop, MeshLine, ThrustPlate, Journal, ExternalLoad)
"""Every element kind of the model."""


def of_kind(elements, kind: type) -> tuple:
    """The elements of one kind, in assembly order."""
    return tuple(e for e in elements if type(e) is kind)
