"""Loaded tooth contact analysis (LTCA) of one helical half over a mesh period.

At each mesh position the contact lines are cut into points (``contact_lines``), the
compliance matrix of those points is assembled from the tooth model (``tooth``): for two
points on the same tooth pair the structural compliance of the pinion tooth and of the gear
tooth (beam + fillet foundation, spread along the face by the coupling kernel), plus the local
Hertzian compliance on the diagonal; points on different tooth pairs do not interact. The
contact problem (``contact``) gives the load of every point and the approach delta along the
normal line of action: the loaded transmission error. With the unloaded transmission error
delta_0 = min e (the approach at first contact of the unloaded flanks), the mesh stiffness of
seed Eq. 13 is

    K = F_n / (delta_LTE - delta_0),

F_n the normal load of the half. (The seed prints F_n = (T / r_2) cos(alpha_n) cos(beta);
the force along the normal line of action in equilibrium with a torque T on the base radius is
T / (r_b cos(beta_b)) = F_t / (cos(alpha_n) cos(beta)), a quotient, not a product. We use it.)

The two halves are mirror images; each is described in its own coordinates (zeta from its
apex end), so they share this model and differ only in their lead slope and mesh phase.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, Problem, SolverError
from ..materials import Material
from .contact import ContactSolution, solve_active_set, solve_cvxpy
from .contact_lines import ContactPoints, contact_points
from .geometry import HelicalGeometry, helical_geometry, plane_of_action
from .separations import initial_separation_m
from .tooth import VirtualTooth, hertz_compliance

TOOTH_MODELS = ("pe", "uniform")
SOLVERS = ("active-set", "cvxpy")


@dataclass(frozen=True)
class MeshSettings:
    """Numerical and model settings of the LTCA.

    slices : number of slices across the face of one half (48: the slice-scale ripple of the
        stiffness curve has vanished into the curve's own harmonics; see docs/mesh.md).
    face_coupling : join neighbouring slices (plate-reduced foundation) or leave them independent.
    tooth_model : "pe" (potential-energy tooth + fillet foundation + Hertz) or "uniform" (only a
        uniform stiffness per unit contact length, the rigid-tooth limit used for validation).
    solver : "active-set" (fast, exact) or "cvxpy" (Clarabel interior point).
    """

    slices: int = 48
    face_coupling: bool = True
    tooth_model: str = "pe"
    solver: str = "active-set"

    def __post_init__(self) -> None:
        problems = []
        if isinstance(self.slices, bool) or not isinstance(self.slices, int) or not 1 <= self.slices <= 400:
            problems.append(Problem("slices", self.slices, "must be an integer in [1, 400]"))
        if self.tooth_model not in TOOTH_MODELS:
            problems.append(Problem("tooth_model", self.tooth_model, "must be one of " + ", ".join(TOOTH_MODELS)))
        if self.solver not in SOLVERS:
            problems.append(Problem("solver", self.solver, "must be one of " + ", ".join(SOLVERS)))
        if problems:
            raise InputError(problems, context="mesh settings")


@dataclass(frozen=True)
class LtcaSweep:
    """LTCA results at P mesh positions of one half; loads indexed (position, line, slice)."""

    tau: np.ndarray                 # (P,) mesh positions, fraction of the mesh period
    load_N: np.ndarray              # (P, J, K) contact force of each point, N
    approach_m: np.ndarray          # (P,) loaded transmission error along the normal line, m
    unloaded_te_m: np.ndarray       # (P,) unloaded (geometric) transmission error, m
    stiffness_N_per_m: np.ndarray   # (P,) Eq. 13 mesh stiffness along the normal line, N/m
    contact_length_m: np.ndarray    # (P,) total length of the contact lines, m
    residual: float                 # largest KKT residual of the contact solutions
    load: float                     # normal load of the half, N


class MeshModel:
    """The LTCA model of one helical half.

    Parameters
    ----------
    pair : GearPair
        Geometry, modifications and errors of the half.
    material : Material
        Gear material (both gears).
    bore_radius_pinion_m, bore_radius_gear_m : float
        Radius at which the fillet-foundation model clamps each gear body, m.
    settings : MeshSettings
    geometry : HelicalGeometry, optional
        ``helical_geometry(pair)`` when the caller has it (a model build does).
    """

    def __init__(self, pair, material: Material, bore_radius_pinion_m: float, bore_radius_gear_m: float,
                 settings: MeshSettings = MeshSettings(), geometry: HelicalGeometry | None = None):
        self.pair, self.settings = pair, settings
        self.geometry = g = helical_geometry(pair) if geometry is None else geometry
        self.poa = plane_of_action(g)
        self.hertz = hertz_compliance(material.E, material.nu)
        if settings.tooth_model == "pe":
            common = dict(normal_module_m=g.normal_module_m, normal_pressure_angle_rad=g.normal_pressure_angle_rad,
                          helix_angle_rad=g.helix_angle_rad, base_helix_angle_rad=g.base_helix_angle_rad,
                          addendum_coef=pair.addendum_coef, dedendum_coef=pair.dedendum_coef,
                          E_Pa=material.E, nu=material.nu)
            teeth = []
            for name, z, x, rf, rint in (("pinion", g.teeth_pinion, pair.profile_shift_pinion,
                                          g.root_diameter_pinion_m / 2, bore_radius_pinion_m),
                                         ("gear", g.teeth_gear, pair.profile_shift_gear,
                                          g.root_diameter_gear_m / 2, bore_radius_gear_m)):
                if not (math.isfinite(rint) and 0 < rint < rf):
                    raise InputError(Problem(f"bore_radius_{name}_m", rint,
                                             f"must be in (0, {rf:.6g}): the {name} body's clamp radius lies "
                                             "inside its root circle", "m"))
                teeth.append(VirtualTooth(z, x, root_to_bore_ratio=rf / rint, **common))
            self.teeth = tuple(teeth)
            # a slice of axial width b/K is b/(K cos(beta)) long along the tooth
            length = g.face_width_m / settings.slices / math.cos(g.helix_angle_rad)
            self.kernels = tuple(t.face_kernel(settings.slices, length, settings.face_coupling) for t in self.teeth)

    def points(self, tau: np.ndarray) -> ContactPoints:
        """The contact points of the slices at mesh phases ``tau`` (fractions of a mesh cycle)."""
        return contact_points(self.poa, tau, self.settings.slices)

    def fractions(self, s_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Height fractions (r - r_b) / (r_a - r_b) of the contact points on pinion and gear."""
        g = self.geometry
        r1, r2 = self.poa.radii_m(s_m)
        f1 = (r1 - g.base_radius_pinion_m) / (0.5 * g.tip_diameter_pinion_m - g.base_radius_pinion_m)
        f2 = (r2 - g.base_radius_gear_m) / (0.5 * g.tip_diameter_gear_m - g.base_radius_gear_m)
        return np.clip(f1, 0.0, 1.0), np.clip(f2, 0.0, 1.0)   # round-off at the zone ends only

    def compliance(self, line: np.ndarray, slc: np.ndarray, s_m: np.ndarray, length_m: np.ndarray) -> np.ndarray:
        """Compliance matrix (m/N) of the points (line j, slice k, s, contact length)."""
        F = np.diag(self.hertz / length_m)
        if self.settings.tooth_model == "uniform":
            return F
        same = line[:, None] == line[None, :]
        for tooth, G, frac in zip(self.teeth, self.kernels, self.fractions(s_m)):
            F += same * tooth.cross_compliance(tooth.points(frac)) * G[np.ix_(slc, slc)]
        return F

    def solve(self, pts: ContactPoints, i: int, load_N: float, half: int = 1,
              solver: str | None = None) -> tuple[np.ndarray, ContactSolution, float]:
        """Contact solution at position ``i`` of ``pts``: (flat point indices, solution, delta_0)."""
        mask = pts.in_contact[i]
        idx = np.flatnonzero(mask)
        line, slc = np.nonzero(mask)
        s, ln = pts.s_m[i][mask], pts.length_m[i][mask]
        e = initial_separation_m(self.poa, self.pair.modifications, half, s, pts.zeta_m[i][mask],
                                 self.pair.errors)
        F = self.compliance(line, slc, s, ln)
        run = solve_cvxpy if (solver or self.settings.solver) == "cvxpy" else solve_active_set
        return idx, run(F, e, load_N), float(e.min())

    def sweep(self, positions: int | np.ndarray, load_N: float, half: int = 1, solver: str | None = None) -> LtcaSweep:
        """LTCA at ``positions`` equally spaced mesh positions of one period (or at given tau)."""
        if not (math.isfinite(load_N) and load_N > 0):
            raise InputError(Problem("load_N", load_N, "must be a finite normal load > 0", "N"))
        if half not in (1, 2):
            raise InputError(Problem("half", half, "must be 1 or 2"))
        if np.ndim(positions) == 0:
            if isinstance(positions, bool) or int(positions) != positions or positions < 2:
                raise InputError(Problem("positions", positions, "must be an integer >= 2"))
            tau = np.arange(int(positions)) / int(positions)
        else:
            tau = np.asarray(positions, dtype=float).reshape(-1)
            if tau.size == 0 or not np.all(np.isfinite(tau)):
                raise InputError(Problem("positions", "array", "must be finite mesh positions (fractions)"))
            tau = np.mod(tau, 1.0)          # the mesh is periodic; lines are indexed over [0, 1)
        pts = self.points(tau)
        loads = np.zeros(pts.length_m.shape)
        delta, delta0 = np.empty(tau.size), np.empty(tau.size)
        res = 0.0
        for i in range(tau.size):
            idx, sol, d0 = self.solve(pts, i, load_N, half, solver)
            if not (sol.residual < 1e-8 and sol.approach_m > d0):
                raise SolverError(f"contact solution at mesh position {tau[i]:.6f} of half {half} is not valid: "
                                  f"KKT residual {sol.residual:.3e}, approach {sol.approach_m:.6e} m vs unloaded "
                                  f"TE {d0:.6e} m")
            loads[i].flat[idx] = sol.load_N
            delta[i], delta0[i], res = sol.approach_m, d0, max(res, sol.residual)
        return LtcaSweep(tau=tau, load_N=loads, approach_m=delta, unloaded_te_m=delta0,
                         stiffness_N_per_m=load_N / (delta - delta0), contact_length_m=pts.length_m.sum(axis=(1, 2)),
                         residual=res, load=load_N)
