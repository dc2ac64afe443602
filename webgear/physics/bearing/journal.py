"""The finite-difference Reynolds journal bearing as a ``BearingModel``.

``ReynoldsBearing(grooves, grid).dimensionless(ld, eccentricity, cavitation)`` returns
the Sommerfeld number, attitude angle and the eight coefficients in Lund's load frame
(x along the static load, y 90 degrees ahead in the direction of rotation; K c / W,
C c omega / W; S = mu N L D (R/c)^2 / W, N in rev/s) for any L/D and 0 < e < 1.

A plain bearing is rotationally symmetric, so the film is solved once with the journal
displaced along the computational x axis and the result is rotated into the load frame.
With grooves (fixed relative to the load line) the attitude angle psi is found by Newton
iteration on the direction of the film force, using the film stiffness as its Jacobian.

The first guess of the active-set method is the pressurised set of a solve on a grid half
as fine (recursively), or, within one call and with ``WarmStarts`` the caller owns
(``webgear.physics.bearing.warm``), the set of the previous solve on the same grid. Without a
``WarmStarts`` nothing outlives a call: the same input gives bit for bit the same output.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..design import JournalBearing
from ..errors import InputError, Problem, SolverError
from .equilibrium import LightLoad, scalar_coefficients, equilibrium_eccentricity, initial_guess, solve_sommerfeld
from .film import FilmSolution, check_cavitation, solve_film
from .frames import check_rotation, load_frame_matrix, to_global
from .light import concentric, film_scaled, light_equilibrium
from .grid import AxialGrooves, Grid, Mesh, auto_cluster, grooved_mesh, plain_mesh, transfer
from .protocol import BearingModel, DimensionlessCoefficients
from .threads import blas_single
from .warm import WarmStarts

# Default film grid. Checked against an 800 x 112 reference on a 6 x 6 lattice of
# L/D in {0.25, 0.4, 0.7, 1, 1.5, 2} x e in {0.02, 0.3, 0.6, 0.8, 0.9, 0.95} (Reynolds
# cavitation, the harder case): S, K and C (each relative to its matrix's largest entry)
# within 0.46 % everywhere. The coarser 200 x 28 grid reaches 0.76 % (L/D 0.7, e 0.95),
# because the Reynolds coefficients converge only at first order (see film.py).
DEFAULT_GRID = Grid(300, 40)
MAX_ECCENTRICITY = 0.99
_COARSEST = 40


def load_frame(f: np.ndarray, spin: float = 1.0) -> np.ndarray:
    """Rows: unit vectors of the load frame (x along the load, y ahead in rotation) in the
    computational frame, for pressure resultant ``f`` (the load on the journal is along +f)."""
    x = f / np.hypot(f[0], f[1])
    y = spin * np.array([-x[1], x[0]])
    return np.array([x, y])


def check_point(ld: float, eccentricity: float) -> None:
    """Refuse an L/D outside [0.01, 20] or an eccentricity ratio outside (0, MAX_ECCENTRICITY] (one
    ``InputError`` naming each)."""
    problems = []
    if not (np.isfinite(ld) and 0.01 <= ld <= 20.0):
        problems.append(Problem("ld", float(ld), "L/D must be in [0.01, 20]"))
    if not (np.isfinite(eccentricity) and 0.0 < eccentricity <= MAX_ECCENTRICITY):
        problems.append(Problem("eccentricity", float(eccentricity), f"must be in (0, {MAX_ECCENTRICITY}]"))
    if problems:
        raise InputError(problems)


class ReynoldsBearing:
    """Finite-difference Reynolds solver behind the ``BearingModel`` protocol.

    Parameters
    ----------
    grooves : AxialGrooves, optional
        Axial supply grooves, placed relative to the load line (default: none).
    grid : Grid, optional
        Film grid; the default (``DEFAULT_GRID``) is converged to about 0.5 % in every output
        over L/D in [0.25, 2] and e in [0.02, 0.95] (docs/bearing.md).
    warm : WarmStarts, optional
        Starts remembered across calls, owned by the caller (one per sweep or batch). None
        (default): every call starts cold and its result depends on its input alone.
    """

    name = "reynolds"
    eccentricity_range = (1e-3, MAX_ECCENTRICITY)

    def __init__(self, grooves: AxialGrooves | None = None, grid: Grid | None = None,
                 warm: WarmStarts | None = None):
        self.grooves = grooves or AxialGrooves()
        self.grid = grid or DEFAULT_GRID
        self.warm = warm

    def _starts(self, w: WarmStarts | None) -> WarmStarts:
        """The caller's warm starts, or a fresh set that lives for one call."""
        if w is not None:
            return w
        return self.warm if self.warm is not None else WarmStarts()

    def _key(self, ld: float, cavitation: str) -> tuple:
        return (self.grooves, self.grid, round(float(ld), 12), cavitation)

    # -- meshes and warm starts --------------------------------------------------------
    def _mesh(self, grid: Grid, eccentricity: float, centre: float) -> Mesh:
        beta = auto_cluster(eccentricity) if grid.cluster is None else grid.cluster
        if self.grooves.count == 0:
            return plain_mesh(grid, centre, beta)
        return grooved_mesh(grid, self.grooves.lands(), centre, beta)

    def _start(self, w: WarmStarts, key: tuple, grid: Grid, mesh: Mesh, ld: float, eps: float, centre: float,
               q: tuple[float, float], cavitation: str) -> np.ndarray | None:
        if cavitation != "reynolds":
            return None
        warm = w.get(("film",) + key)
        if warm is not None and warm.shape == mesh.shape:
            return warm
        if grid.n_circ // 2 < _COARSEST:
            return None
        coarse_grid = Grid(grid.n_circ // 2, max(3, grid.n_axial // 2), grid.cluster)
        coarse = self._mesh(coarse_grid, eps, centre)
        sol = self._film(w, ("coarse",) + key, coarse_grid, coarse, ld, eps, centre, q, cavitation)
        return transfer(coarse, sol.pressure, mesh) > 0.0

    def _film(self, w: WarmStarts, key: tuple, grid: Grid, mesh: Mesh, ld: float, eps: float, centre: float,
              q: tuple[float, float], cavitation: str, static_only: bool = False,
              start: np.ndarray | None = None) -> FilmSolution:
        if start is None:
            start = self._start(w, key, grid, mesh, ld, eps, centre, q, cavitation)
        sol = solve_film(mesh, ld, q[0], q[1], cavitation, 1.0, start, static_only)
        w.put(("film",) + key, sol.free)
        return sol

    # -- one point ---------------------------------------------------------------------
    @blas_single
    def solve_point(self, ld: float, eccentricity: float, cavitation: str = "reynolds",
                    warm: WarmStarts | None = None) -> dict:
        """Load-frame solution at one (L/D, e): S, attitude_rad, K, C, and the film
        (``warm``: starts to use and update, default the solver's own, see the class)."""
        check_cavitation(cavitation)
        check_point(ld, eccentricity)
        w = self._starts(warm)
        key = self._key(ld, cavitation)
        if self.grooves.count == 0:
            mesh = self._mesh(self.grid, eccentricity, 0.0)
            sol = self._film(w, key, self.grid, mesh, ld, eccentricity, 0.0, (eccentricity, 0.0), cavitation)
            frame = load_frame(sol.f)
            q = np.array([eccentricity, 0.0])
        else:
            sol, frame, q = self._grooved(w, key, ld, eccentricity, cavitation)
        fn = math.hypot(*sol.f)
        if not fn > 0.0:
            raise SolverError(f"film carries no load at L/D = {ld}, e = {eccentricity}")
        qf = frame @ q
        return {
            "sommerfeld": 1.0 / (math.pi * fn),
            "attitude_rad": math.atan2(qf[1], qf[0]),
            "K": frame @ sol.dfdq @ frame.T / fn,
            "C": frame @ sol.dfdv @ frame.T / fn,
            "film": sol,
        }

    def _grooved(self, w: WarmStarts, key: tuple, ld: float, eps: float, cavitation: str):
        """Attitude psi such that the film force lies on the load line (grooves fixed to it)."""
        centre = math.atan2(math.pi * math.sqrt(1.0 - eps * eps), 4.0 * eps)  # Ocvirk: mesh clustering only
        mesh = self._mesh(self.grid, eps, centre)
        psi = w.get(("psi",) + key, centre)
        for _ in range(40):
            q = (eps * math.cos(psi), eps * math.sin(psi))
            sol = self._film(w, key, self.grid, mesh, ld, eps, centre, q, cavitation)
            fx, fy = sol.f
            g = math.atan2(fy, fx)
            if abs(g) < 1e-7:
                w.put(("psi",) + key, psi)
                return sol, np.eye(2), np.array(q)
            dq = eps * np.array([-math.sin(psi), math.cos(psi)])
            df = sol.dfdq @ dq
            slope = (fx * df[1] - fy * df[0]) / (fx * fx + fy * fy)
            step = -g / slope if slope > 0.05 else -g  # the force turns with the journal
            psi += float(np.clip(step, -0.5, 0.5))
        raise SolverError(f"attitude angle iteration did not converge at L/D = {ld}, e = {eps} "
                          f"(force direction residual {g:.3g} rad)")

    # -- equilibrium (fast path; journal_coefficients falls back to the generic search) -------
    @blas_single
    def equilibrium(self, ld: float, sommerfeld: float, cavitation: str = "reynolds",
                    warm: WarmStarts | None = None) -> DimensionlessCoefficients:
        """Load-frame solution at Sommerfeld number ``sommerfeld``.

        The search uses static solves only (their frozen-set stiffness is the Newton
        Jacobian); the full coefficient set is computed once, at the converged position.
        Plain bearing: Newton-bisection on ln S(e). Grooved: Newton on the journal position
        (X, Y) against the target force, which settles e and the attitude together; if that
        does not converge the generic bracketed 1-D search takes over. The search starts from
        equilibria remembered in ``warm`` (default: the solver's own; none: cold).
        """
        check_cavitation(cavitation)
        check_point(ld, 0.5)
        w = self._starts(warm)
        key = self._key(ld, cavitation)
        lo, hi = self.eccentricity_range
        guess = initial_guess(ld, sommerfeld, lo, hi)
        if self.grooves.count == 0:
            e = self._plain_eccentricity(w, key, ld, sommerfeld, cavitation, guess)
        else:
            e = self._grooved_position(w, key, ld, sommerfeld, cavitation, guess)
            if e is None:
                return equilibrium_eccentricity(_Bound(self, w), ld, sommerfeld, cavitation)
        return scalar_coefficients(self.dimensionless(ld, e, cavitation, w))

    def _plain_eccentricity(self, w: WarmStarts, key: tuple, ld: float, sommerfeld: float, cavitation: str,
                            guess: float) -> float:
        """Two-level Newton on ln S(e): converge on the half-resolution grid, then polish."""
        lo, hi = self.eccentricity_range
        last = {}

        def evaluator(grid: Grid, level: tuple):
            def evaluate(e: float):
                mesh = self._mesh(grid, e, 0.0)
                start = None
                if level == () and "coarse" in last:  # first fine solve: start from the coarse film
                    cm, cp = last.pop("coarse")
                    start = transfer(cm, cp, mesh) > 0.0 if cavitation == "reynolds" else None
                sol = self._film(w, level + key, grid, mesh, ld, e, 0.0, (e, 0.0), cavitation, True, start)
                if level:
                    last["coarse"] = (mesh, sol.pressure)
                fn2 = float(sol.f @ sol.f)
                return 1.0 / (math.pi * math.sqrt(fn2)), -float(sol.f @ sol.dfdq[:, 0]) / fn2, None
            return evaluate

        # equilibria solved before (with warm starts) give the start by interpolation: a sweep
        # then skips the half-resolution level and needs one or two Newton steps
        remembered = w.guess(key, sommerfeld, lo, hi)
        if remembered is not None:
            guess = remembered
        elif self.grid.n_circ // 2 >= _COARSEST:
            coarse = Grid(self.grid.n_circ // 2, max(3, self.grid.n_axial // 2), self.grid.cluster)
            guess, _ = solve_sommerfeld(evaluator(coarse, ("coarse",)), sommerfeld, lo, hi, guess, rtol=1e-4)
        e, _ = solve_sommerfeld(evaluator(self.grid, ()), sommerfeld, lo, hi, guess, accept=True)
        w.remember(key, sommerfeld, e)
        return e

    def _grooved_position(self, w: WarmStarts, key: tuple, ld: float, sommerfeld: float, cavitation: str, e: float):
        """Newton on the journal position (X, Y): first on the half-resolution grid, then
        on the solver's grid from the coarse film; None if it does not converge."""
        target = np.array([1.0 / (math.pi * sommerfeld), 0.0])
        psi = w.get(("psi",) + key, math.atan2(math.pi * math.sqrt(1.0 - e * e), 4.0 * e))
        q = e * np.array([math.cos(psi), math.sin(psi)])
        levels = [(self.grid, (), 1e-9)]
        if self.grid.n_circ // 2 >= _COARSEST:
            coarse = Grid(self.grid.n_circ // 2, max(3, self.grid.n_axial // 2), self.grid.cluster)
            levels.insert(0, (coarse, ("coarse",), 1e-4))
        carry = None
        for grid, level, tol in levels:
            q, carry = self._newton_position(w, level + key, grid, ld, cavitation, q, target, tol, carry)
            if q is None:
                return None
        w.put(("psi",) + key, math.atan2(q[1], q[0]))
        return float(np.hypot(*q))

    def _newton_position(self, w, key, grid, ld, cavitation, q, target, tol, carry):
        hi = self.eccentricity_range[1]
        for _ in range(30):
            e = float(np.hypot(*q))
            centre = math.atan2(math.pi * math.sqrt(1.0 - e * e), 4.0 * e)
            mesh = self._mesh(grid, e, centre)
            start = None
            if carry is not None and cavitation == "reynolds":
                start = transfer(carry[0], carry[1], mesh) > 0.0
                carry = None
            sol = self._film(w, key, grid, mesh, ld, e, centre, tuple(q), cavitation, True, start)
            r = sol.f - target
            try:
                step = -np.linalg.solve(sol.dfdq, r)
            except np.linalg.LinAlgError:
                return None, None
            new = q + step
            limit = 0.5 * (hi + e)
            if np.hypot(*new) > limit:  # stay inside the bore; shrink the step toward it
                new = q + step * (limit - e) / max(np.hypot(*new) - e, 1e-12)
                if not 0 < np.hypot(*new) <= limit:
                    return None, None
            # quadratic convergence: a step from a residual below 1e-4 lands within ~1e-8
            if np.hypot(*r) < max(tol, 1e-4) * target[0] and np.hypot(*new) <= limit:
                return new, (mesh, sol.pressure)
            q = new
        return None, None

    # -- the protocol --------------------------------------------------------------------
    @blas_single
    def dimensionless(self, ld: ArrayLike, eccentricity: ArrayLike, cavitation: str = "reynolds",
                      warm: WarmStarts | None = None) -> DimensionlessCoefficients:
        """Batched load-frame solution; ``ld`` and ``eccentricity`` broadcast together.

        The points are solved in a fixed order (sorted by L/D, then e), each starting from its
        neighbour's film, so the batch's result depends on the batch alone (with ``warm``, or
        the solver's own warm starts, also on what those solved before)."""
        check_cavitation(cavitation)
        w = self._starts(warm)
        ld_b, e_b = np.broadcast_arrays(np.asarray(ld, float), np.asarray(eccentricity, float))
        shape = ld_b.shape
        flat_ld, flat_e = ld_b.ravel(), e_b.ravel()
        for v, e in zip(flat_ld, flat_e):
            check_point(v, e)
        somm = np.empty(flat_ld.size)
        att = np.empty(flat_ld.size)
        k = np.empty((flat_ld.size, 2, 2))
        c = np.empty((flat_ld.size, 2, 2))
        for i in np.lexsort((flat_e, flat_ld)):  # neighbours first: warm starts stay close
            r = self.solve_point(float(flat_ld[i]), float(flat_e[i]), cavitation, w)
            somm[i], att[i], k[i], c[i] = r["sommerfeld"], r["attitude_rad"], r["K"], r["C"]
        return DimensionlessCoefficients(ld_b.copy(), e_b.copy(), somm.reshape(shape), att.reshape(shape),
                                         k.reshape(shape + (2, 2)), c.reshape(shape + (2, 2)), cavitation)


class _Bound:
    """A solver with its warm starts fixed, for the generic equilibrium search."""

    def __init__(self, solver: ReynoldsBearing, warm: WarmStarts):
        self.solver, self.warm = solver, warm
        self.name, self.eccentricity_range = solver.name, solver.eccentricity_range

    def dimensionless(self, ld, eccentricity, cavitation="reynolds"):
        return self.solver.dimensionless(ld, eccentricity, cavitation, self.warm)


# -- dimensional: a design's bearing at a load and speed ------------------------------------

@dataclass(frozen=True)
class BearingCoefficients:
    """Static equilibrium and linearised coefficients of one journal bearing.

    Frames and signs are those of ``webgear.physics.bearing.frames``: global x horizontal, y
    vertical (up), z along the shaft; the film force on the journal about its static
    position is F = -K q - C dq/dt with q the journal-centre displacement.

    Attributes
    ----------
    eccentricity : float
        e / c, -.
    attitude_rad : float
        Angle from the load line to the line of centres, in the direction of rotation, rad.
    sommerfeld : float
        mu N L D (R/c)^2 / W with N in rev/s, -; infinite at zero load (``to_dict``: None).
    K_N_per_m, C_Ns_per_m : ndarray (2, 2)
        Stiffness and damping in the global frame (rows/columns x, y).
    K_load_N_per_m, C_load_Ns_per_m : ndarray (2, 2)
        The same in the load frame (x along the load, y ahead in rotation).
    journal_position_m : ndarray (2,)
        Static journal-centre offset from the bearing centre, global frame, m.
    min_film_m : float
        c (1 - e), m.
    dimensionless : DimensionlessCoefficients
        Load-frame K c / W, C c omega / W, S and attitude from the model; for a journal below
        ``webgear.physics.bearing.light.E_FLOOR`` (zero load included) the model's solution at E_FLOOR,
        from which the coefficients were taken.
    """

    eccentricity: float
    attitude_rad: float
    sommerfeld: float
    K_N_per_m: np.ndarray
    C_Ns_per_m: np.ndarray
    K_load_N_per_m: np.ndarray
    C_load_Ns_per_m: np.ndarray
    journal_position_m: np.ndarray
    min_film_m: float
    load_N: float
    speed_rpm: float
    load_angle_rad: float
    rotation: int
    model: str
    dimensionless: DimensionlessCoefficients

    def to_dict(self) -> dict:
        """The operating point as JSON-ready SI values (angles in degrees, speed in rpm, the 2 x 2 K and
        C)."""
        d = self.dimensionless
        return {
            "eccentricity": self.eccentricity, "attitude_deg": math.degrees(self.attitude_rad),
            "sommerfeld": self.sommerfeld if math.isfinite(self.sommerfeld) else None, "load_N": self.load_N, "speed_rpm": self.speed_rpm,
            "load_angle_deg": math.degrees(self.load_angle_rad), "rotation": self.rotation,
            "min_film_m": self.min_film_m, "journal_position_m": self.journal_position_m.tolist(),
            "K_N_per_m": self.K_N_per_m.tolist(), "C_Ns_per_m": self.C_Ns_per_m.tolist(),
            "K_load_N_per_m": self.K_load_N_per_m.tolist(), "C_load_Ns_per_m": self.C_load_Ns_per_m.tolist(),
            "dimensionless": {"K": np.asarray(d.K).tolist(), "C": np.asarray(d.C).tolist()},
            "model": self.model, "cavitation": d.cavitation,
        }


def grooves_of(bearing: JournalBearing) -> AxialGrooves:
    """The axial oil-supply grooves of a journal bearing's design record, angles in rad."""
    return AxialGrooves(bearing.grooves, math.radians(bearing.groove_width_deg), math.radians(bearing.groove_angle_deg))


def default_model(bearing: JournalBearing, warm: WarmStarts | None = None) -> ReynoldsBearing:
    """The Reynolds solver with the bearing's grooves, using ``warm`` (None: cold, nothing shared)."""
    return ReynoldsBearing(grooves_of(bearing), warm=warm)


def _model(bearing: JournalBearing, model: BearingModel | None, warm: WarmStarts | None) -> BearingModel:
    if model is None:
        return default_model(bearing, warm)
    if warm is not None:
        raise ValueError("warm starts belong to the solver: pass ReynoldsBearing(..., warm=warm) as the model, "
                         "or warm without a model")
    return model


OIL_DENSITY_KG_PER_M3 = 870.0
"""A mineral oil's density (the design gives the viscosity only), for the film's Reynolds number."""
TAYLOR_CONSTANT = 41.3
"""Taylor vortices set in between rotating cylinders at a Reynolds number rho U c / mu of 41.3 sqrt(R / c)."""


def max_laminar_speed_rpm(bearing: JournalBearing) -> float:
    """The journal speed at which the film's Reynolds number rho U c / mu (U = omega R) reaches
    Taylor's 41.3 sqrt(R / c): above it the film turns to Taylor vortices and turbulence, which
    the laminar Reynolds equation of this model leaves out."""
    r, c, mu = 0.5 * bearing.diameter_m, bearing.radial_clearance_m, bearing.viscosity_Pa_s
    u = TAYLOR_CONSTANT * math.sqrt(r / c) * mu / (OIL_DENSITY_KG_PER_M3 * c)
    return u / r * 60.0 / (2.0 * math.pi)


def check_journal_speed(bearing: JournalBearing, speed_rpm: float) -> None:
    """Refuse a speed (``speed_rpm`` problem) the laminar film model does not hold for."""
    check_operating(None, speed_rpm, 0.0, 1, bearing)


def check_operating(load_N: float | None, speed_rpm: float, load_angle_rad: float, rotation: int,
                    bearing: JournalBearing | None = None) -> None:
    """``journal_coefficients``' checks of an operating point (load N, speed rpm, load direction rad,
    rotation +-1; the laminar speed limit with ``bearing``): an ``InputError`` naming each problem."""
    check_rotation(rotation)
    problems = []
    if load_N is not None and not (np.isfinite(load_N) and load_N >= 0):
        problems.append(Problem("load_N", load_N, "must be finite and >= 0 (0: an unloaded, concentric journal)",
                                "N"))
    if not (np.isfinite(speed_rpm) and speed_rpm > 0):
        problems.append(Problem("speed_rpm", speed_rpm, "must be finite and > 0 (a journal at rest carries no "
                                "steady load)", "rpm"))
    elif bearing is not None and speed_rpm > max_laminar_speed_rpm(bearing):
        problems.append(Problem("speed_rpm", speed_rpm, f"must be <= {max_laminar_speed_rpm(bearing):.6g} for this "
                                "bearing: faster, its film's Reynolds number passes Taylor's 41.3 sqrt(R/c) and the "
                                "film turns turbulent, which the laminar Reynolds equation leaves out (an oil of "
                                f"{OIL_DENSITY_KG_PER_M3:g} kg/m^3)", "rpm"))
    if not np.isfinite(load_angle_rad):
        problems.append(Problem("load_angle_rad", load_angle_rad, "must be finite", "rad"))
    if problems:
        raise InputError(problems)


def dimensional_coefficients(bearing: JournalBearing, dc: DimensionlessCoefficients, speed_rpm: float,
                             load_angle_rad: float, rotation: int, model: str) -> BearingCoefficients:
    """The ``BearingCoefficients`` of an equilibrium's dimensionless solution ``dc`` (the load from
    its Sommerfeld number; speed rpm, load direction rad from straight down, rotation +-1, the
    model's name)."""
    c = bearing.radial_clearance_m
    r = 0.5 * bearing.diameter_m
    n_rev_s = speed_rpm / 60.0
    omega = 2.0 * math.pi * n_rev_s
    somm = float(dc.sommerfeld)
    load = bearing.viscosity_Pa_s * n_rev_s * bearing.length_m * bearing.diameter_m * (r / c) ** 2 / somm
    k_load = np.asarray(dc.K, float).reshape(2, 2) * load / c
    c_load = np.asarray(dc.C, float).reshape(2, 2) * load / (c * omega)
    return _record(bearing, dc, float(dc.eccentricity), somm, load, k_load, c_load, speed_rpm, load_angle_rad,
                   rotation, model)


def _film_dimensional(bearing: JournalBearing, dc: DimensionlessCoefficients, kf: np.ndarray, cf: np.ndarray,
                      eccentricity: float, load_N: float, speed_rpm: float, load_angle_rad: float, rotation: int,
                      model: str) -> BearingCoefficients:
    """Coefficients from the film-scaled Kf, Cf (``webgear.physics.bearing.light``): no division by the load."""
    c = bearing.radial_clearance_m
    r = 0.5 * bearing.diameter_m
    omega = 2.0 * math.pi * speed_rpm / 60.0
    film = bearing.viscosity_Pa_s * r * bearing.length_m * (r / c) ** 2 / c  # mu R L (R/c)^2 / c, N s/m
    somm = math.inf if load_N == 0.0 else (bearing.viscosity_Pa_s * speed_rpm / 60.0 * bearing.length_m
                                           * bearing.diameter_m * (r / c) ** 2 / load_N)
    return _record(bearing, dc, eccentricity, somm, load_N, kf * film * omega, cf * film, speed_rpm,
                   load_angle_rad, rotation, model)


def _record(bearing, dc, eps, somm, load, k_load, c_load, speed_rpm, load_angle_rad, rotation, model):
    c = bearing.radial_clearance_m
    phi = float(dc.attitude_rad)
    t = load_frame_matrix(load_angle_rad, rotation)
    pos = t.T @ (c * eps * np.array([math.cos(phi), math.sin(phi)]))
    return BearingCoefficients(eps, phi, somm, to_global(k_load, load_angle_rad, rotation),
                               to_global(c_load, load_angle_rad, rotation), k_load, c_load, pos, c * (1.0 - eps),
                               load, speed_rpm, load_angle_rad, rotation, model, dc)


@blas_single
def journal_coefficients(bearing: JournalBearing, load_N: float, speed_rpm: float, load_angle_rad: float = 0.0,
                         rotation: int = 1, model: BearingModel | None = None,
                         warm: WarmStarts | None = None) -> BearingCoefficients:
    """Static equilibrium and the 8 coefficients of ``bearing`` under a static load.

    Parameters
    ----------
    bearing : JournalBearing
        Geometry, clearance, viscosity, cavitation model and grooves (grooves are placed
        relative to the load line).
    load_N : float
        Magnitude of the static load on the journal, N (>= 0). Loads lighter than the model's
        eccentricity range and a zero load (a concentric journal, plain bearings only) are
        solved as ``webgear.physics.bearing.light`` describes.
    speed_rpm : float
        Journal speed, rpm (> 0).
    load_angle_rad : float
        Direction of the load, rad, from straight down, counter-clockwise seen from +z
        (0: downward, pi/2: along +x); see ``webgear.physics.bearing.frames``.
    rotation : int
        +1: journal spins counter-clockwise seen from +z; -1: clockwise.
    model : BearingModel, optional
        Source of the dimensionless solution (default: the Reynolds solver with the
        bearing's grooves); any object with ``dimensionless`` works.
    warm : WarmStarts, optional
        Warm starts of the default Reynolds solver, owned by the caller (e.g. one per sweep);
        None: a cold solve, whose result depends on the arguments alone. A ``model`` passed
        in carries its own (``ReynoldsBearing(..., warm=...)``).
    """
    check_operating(load_N, speed_rpm, load_angle_rad, rotation, bearing)
    model = _model(bearing, model, warm)
    r = 0.5 * bearing.diameter_m
    ld = bearing.length_m / bearing.diameter_m
    if load_N == 0.0:
        return _unloaded(bearing, model, ld, speed_rpm, load_angle_rad, rotation)
    somm = (bearing.viscosity_Pa_s * speed_rpm / 60.0 * bearing.length_m * bearing.diameter_m
            * (r / bearing.radial_clearance_m) ** 2 / load_N)
    try:
        if hasattr(model, "equilibrium"):
            dc = model.equilibrium(ld, somm, bearing.cavitation)
        else:
            dc = equilibrium_eccentricity(model, ld, somm, bearing.cavitation)
    except LightLoad as light:
        dc, eps = light_equilibrium(model, ld, somm, bearing.cavitation, light)
        if eps == float(dc.eccentricity):
            return dimensional_coefficients(bearing, dc, speed_rpm, load_angle_rad, rotation, model.name)
        kf, cf = film_scaled(dc)
        return _film_dimensional(bearing, dc, kf, cf, eps, load_N, speed_rpm, load_angle_rad, rotation, model.name)
    except InputError as err:
        if err.problems and err.problems[0].field == "sommerfeld":
            raise InputError(Problem("load_N", load_N, err.problems[0].allowed, "N")) from None
        raise
    return dimensional_coefficients(bearing, dc, speed_rpm, load_angle_rad, rotation, model.name)


def _unloaded(bearing: JournalBearing, model: BearingModel, ld: float, speed_rpm: float, load_angle_rad: float,
              rotation: int) -> BearingCoefficients:
    """The concentric journal of a zero load (``webgear.physics.bearing.light``)."""
    if bearing.grooves > 0:
        raise InputError(Problem("load_N", 0.0, "must be > 0 for a grooved bearing: its grooves are placed "
                                 "relative to the load line, which a zero load does not have", "N"))
    kf, cf, dc = concentric(model, ld, bearing.cavitation)
    return _film_dimensional(bearing, dc, kf, cf, 0.0, 0.0, speed_rpm, load_angle_rad, rotation, model.name)


def coefficients_at_eccentricity(bearing: JournalBearing, eccentricity: float, speed_rpm: float,
                                 load_angle_rad: float = 0.0, rotation: int = 1,
                                 model: BearingModel | None = None,
                                 warm: WarmStarts | None = None) -> BearingCoefficients:
    """The inverse problem: the load (and coefficients) that put the journal at ``eccentricity``.

    Same conventions, units and ``warm`` as ``journal_coefficients``; ``load_N`` of the result
    is W = mu N L D (R/c)^2 / S(e).
    """
    check_operating(None, speed_rpm, load_angle_rad, rotation, bearing)
    model = _model(bearing, model, warm)
    dc = scalar_coefficients(model.dimensionless(bearing.length_m / bearing.diameter_m, eccentricity, bearing.cavitation))
    return dimensional_coefficients(bearing, dc, speed_rpm, load_angle_rad, rotation, model.name)
