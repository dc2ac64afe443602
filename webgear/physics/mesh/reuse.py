"""The LTCA of many designs that differ only in rim bore and load, exactly and three times faster.

Across a design space of ``dynamics.full`` the tooth contact analysis sees only two inputs that
change: the gear body's clamp radius (the rim bore = the ring's big-end outer radius,
``stiffness.body_radii_m``) and the normal load per half (power and speed through the pinion
torque). Everything else of its key -- gear pair and its modifications and lead slopes, gear
material, the pinion's journal radius, the mesh settings, the positions -- is the base design's.
(The timing error and the runouts are not part of it: ``Errors.contact_part``.)

Where they enter is exact and simple:

* the rim bore r_int only through the gear's fillet-foundation form of Sainsot et al.,
  v^T A(h) v / E with v = (u cos(a)/S_f, cos(a), sin(a)) per point and
  A = [[L, M/2, 0], [M/2, P, 0], [0, 0, P Q]], (L, M, P, Q) polynomials of h_fi = r_f / r_int
  (``tooth.sainsot_coefficients``); the contact points, their separations, the Hertzian and
  beam compliances and the pinion's fillet term do not depend on it;
* the load only in the contact solve (``contact.solve_active_set``).

So the compliance matrix at every mesh position is kept as its bore-independent part plus the
face-coupling mask and the gear's v vectors (``ContactBasis``, one per process and key), and a
design's sweep only adds the four fillet terms and solves the contact problem. The result is the
one ``MeshModel.sweep`` gives, to round-off (the sums are taken in another order):
``test_mesh_reuse`` compares them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..design import GearPair
from ..errors import InputError, Problem, SolverError
from ..materials import Material
from .contact import solve_active_set
from .geometry import HelicalGeometry, helical_geometry
from .ltca import LtcaSweep, MeshModel, MeshSettings
from .separations import initial_separation_m
from .tooth import ToothPoints, VirtualTooth


@dataclass(frozen=True, eq=False)
class _Position:
    idx: np.ndarray        # flat indices of the points in contact
    e_m: np.ndarray        # initial separations, m
    base: np.ndarray       # compliance without the gear's fillet term, m/N
    mask: np.ndarray       # same tooth pair x the gear's face kernel, 1/m
    gear: ToothPoints      # the gear tooth's points (for its fillet term)


@dataclass(frozen=True, eq=False)
class ContactBasis:
    """The bore- and load-independent parts of one half's LTCA at every mesh position."""

    model: MeshModel
    tau: np.ndarray
    shape: tuple[int, ...]
    contact_length_m: np.ndarray
    positions: tuple[_Position, ...]


def _gear_tooth(model: MeshModel, r_gear_m: float) -> VirtualTooth:
    """The gear's tooth clamped at ``r_gear_m``, validated as ``MeshModel`` validates it."""
    g, pair, t = model.geometry, model.pair, model.teeth[1]
    rf = 0.5 * g.root_diameter_gear_m
    if not (math.isfinite(r_gear_m) and 0 < r_gear_m < rf):
        raise InputError(Problem("bore_radius_gear_m", r_gear_m, f"must be in (0, {rf:.6g}): the gear body's "
                                 "clamp radius lies inside its root circle", "m"))
    return VirtualTooth(g.teeth_gear, pair.profile_shift_gear, normal_module_m=g.normal_module_m,
                        normal_pressure_angle_rad=g.normal_pressure_angle_rad, helix_angle_rad=g.helix_angle_rad,
                        base_helix_angle_rad=g.base_helix_angle_rad, addendum_coef=pair.addendum_coef,
                        dedendum_coef=pair.dedendum_coef, E_Pa=t.E, nu=t.nu, root_to_bore_ratio=rf / r_gear_m)


@lru_cache(maxsize=8)
def contact_basis(pair: GearPair, material: Material, r_pinion_m: float, settings: MeshSettings, positions: int,
                  half: int, geometry: HelicalGeometry | None = None) -> ContactBasis:
    """The basis of one half (cached per process; a few tens of MB at most).

    ``pair`` with ``errors.contact_part()`` (what the LTCA sees), ``r_pinion_m`` the pinion's
    clamp radius (m), ``positions`` equally spaced mesh positions of one period; ``geometry``:
    ``helical_geometry(pair)`` when the caller has it."""
    if settings.tooth_model != "pe":
        raise InputError(Problem("settings.tooth_model", settings.tooth_model,
                                 "must be 'pe' for the reuse path (the uniform model has no bore)"))
    # any valid gear bore builds the model: its fillet term is left out of the basis
    g = helical_geometry(pair) if geometry is None else geometry
    model = MeshModel(pair, material, r_pinion_m, 0.5 * g.root_diameter_gear_m / 1.2, settings=settings, geometry=g)
    pinion, gear = model.teeth
    tau = np.arange(positions) / positions
    pts = model.points(tau)
    out = []
    for i in range(tau.size):
        m = pts.in_contact[i]
        idx = np.flatnonzero(m)
        line, slc = np.nonzero(m)
        s, ln = pts.s_m[i][m], pts.length_m[i][m]
        e = initial_separation_m(model.poa, pair.modifications, half, s, pts.zeta_m[i][m], pair.errors)
        f1, f2 = model.fractions(s)
        same = line[:, None] == line[None, :]
        mask = same * model.kernels[1][np.ix_(slc, slc)]
        gp = gear.points(f2)
        F = np.diag(model.hertz / ln)
        F += same * pinion.cross_compliance(pinion.points(f1)) * model.kernels[0][np.ix_(slc, slc)]
        F += mask * gear.beam_compliance(gp)
        for a in (idx, e, F, mask):
            a.setflags(write=False)
        out.append(_Position(idx, e, F, mask, gp))
    return ContactBasis(model, tau, pts.length_m.shape, pts.length_m.sum(axis=(1, 2)), tuple(out))


def reused_sweep(basis: ContactBasis, r_gear_m: float, load_N: float, half: int) -> LtcaSweep:
    """``MeshModel(pair, material, r_pinion, r_gear_m).sweep(positions, load_N, half)`` from
    ``basis`` (see the module docstring), with the same checks of the bore and the solution."""
    if not (math.isfinite(load_N) and load_N > 0):
        raise InputError(Problem("load_N", load_N, "must be a finite normal load > 0", "N"))
    gear = _gear_tooth(basis.model, r_gear_m)
    loads = np.zeros(basis.shape)
    n = basis.tau.size
    delta, delta0 = np.empty(n), np.empty(n)
    res = 0.0
    for i, p in enumerate(basis.positions):
        F = p.base + p.mask * gear.fillet_compliance(p.gear)
        sol = solve_active_set(F, p.e_m, load_N)
        d0 = float(p.e_m.min())
        if not (sol.residual < 1e-8 and sol.approach_m > d0):
            raise SolverError(f"contact solution at mesh position {basis.tau[i]:.6f} of half {half} is not valid: "
                              f"KKT residual {sol.residual:.3e}, approach {sol.approach_m:.6e} m vs unloaded "
                              f"TE {d0:.6e} m")
        loads[i].flat[p.idx] = sol.load_N
        delta[i], delta0[i], res = sol.approach_m, d0, max(res, sol.residual)
    return LtcaSweep(tau=basis.tau, load_N=loads, approach_m=delta, unloaded_te_m=delta0,
                     stiffness_N_per_m=load_N / (delta - delta0), contact_length_m=basis.contact_length_m,
                     residual=res, load=load_N)
