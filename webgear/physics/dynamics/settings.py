"""The two kinds of choice of a dynamic solve, kept apart: what the model is (``ModelOptions``,
given to ``build_model``) and how it is integrated (``SolverSettings``, given to ``solve``).

Changing a solver setting (a tolerance, the steps per mesh period, the window) never rebuilds
a model: a built ``Model`` can be solved again with other ``SolverSettings``.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Any, TypeVar

from ..errors import InputError, Problem

_T = TypeVar("_T", "ModelOptions", "SolverSettings")


def _updated(obj: _T, prefix: str, changes: dict[str, Any]) -> _T:
    known = {f.name for f in fields(obj)}
    bad = [Problem(f"{prefix}.{k}", v, f"is not a field of {type(obj).__name__}; valid: " + ", ".join(sorted(known)))
           for k, v in changes.items() if k not in known]
    if bad:
        raise InputError(bad)
    return replace(obj, **changes)


def _int_problems(obj: Any, prefix: str, minima: dict[str, int]) -> list[Problem]:
    """Integers >= their minimum and <= their ``MAXIMA`` bound (with its reason)."""
    out = []
    for k, lo in minima.items():
        v = getattr(obj, k)
        hi, why = MAXIMA.get(k, (None, ""))
        if isinstance(v, bool) or not isinstance(v, int) or v < lo or (hi is not None and v > hi):
            rule = f"must be an integer >= {lo}" + (f" and <= {hi} ({why})" if hi is not None else "")
            out.append(Problem(f"{prefix}.{k}", v, rule))
    return out


_PERIOD = "a mesh period of the reference takes about 1 ms at 48 steps on one core"
MAXIMA: dict[str, tuple[int, str]] = {
    "n_harmonics": (1000, "the series of a mesh stiffness converges long before (the seed uses 50), and every harmonic "
                          "is two terms at each integrator step"),
    "mesh_positions": (8192, "each is one contact problem of each half, about 3 ms: 8192 take about 25 s"),
    "steps_per_mesh": (8192, "the time grows with the steps: 8192 are about 170 times the default's"),
    "min_transient_periods": (1_000_000, f"{_PERIOD}: a million periods are about 20 min a design"),
    "max_transient_periods": (1_000_000, f"{_PERIOD}: a million periods are about 20 min a design"),
    "min_window_periods": (100_000, "the window's series are kept in memory: tens of kB a mesh period"),
    "max_common_period": (1_000_000, f"{_PERIOD}: a million periods are about 20 min a design"),
    "poincare_samples": (100_000, "one sample a mesh period of the window, kept in memory"),
    "lyapunov_periods": (1_000_000, f"{_PERIOD}, twice for the shadow trajectory"),
}
"""Upper bounds of the integer options and settings, from what they cost (``_int_problems``)."""


MESH_DAMPING = ("always", "contact")
"""Where the mesh damping may act (``ModelOptions.mesh_damping``)."""


def _bool_problems(obj: Any, prefix: str, names: tuple[str, ...]) -> list[Problem]:
    return [Problem(f"{prefix}.{k}", getattr(obj, k), "must be true or false")
            for k in names if not isinstance(getattr(obj, k), bool)]


@dataclass(frozen=True)
class ModelOptions:
    """What the dynamic model is made of (``build_model(design, operating, options)``).

    Parameters
    ----------
    mesh : str
        'ltca' (loaded tooth contact analysis of ``webgear.physics.mesh``), 'contact_line' (rigid-tooth
        contact-line-length model) or 'constant' (k = k_m, no transmission error).
    mesh_km_N_per_m : float or None
        Mean mesh stiffness of the closed-form meshes (None: ISO 6336-1 estimate), N/m.
    n_harmonics, mesh_positions : int
        Fourier terms of the mesh stiffness (seed: 50) and LTCA positions per mesh cycle.
    mesh_load_N : float or None
        Normal load per half the LTCA is run at (None: the operating point's nominal load), N.
        A sweep may fix it to share one tooth contact analysis between its points.
    mesh_reuse : bool
        Solve each design's LTCA from the parts no rim bore or load changes, kept per process
        (``webgear.physics.mesh.reuse``): the same mesh to round-off, about 4x faster after the first
        design; for data generation and sweeps (default off: a single run gains nothing).
    bearing : str or object
        'reynolds' (finite-difference Reynolds solver), 'short' (Ocvirk closed form), any
        ``BearingModel`` (e.g. a surrogate object) or a ``LinearBearing``.
    stiffness_variation, transmission_error, fluctuations, backlash, spline : bool
        Switch off the mesh-stiffness variation (k = k_m), the transmission error, the torque
        fluctuations of seed Eq. 34-35, tooth separation (f linear: the model becomes linear) and
        the ring's spline stop.
    mesh_damping : str
        Where the mesh damping c_m d(delta)/dt acts: 'always' (default; in the linear part, so also
        while the teeth are separated) or 'contact' (only while the half touches, drive or back
        side: no force while separated; ``docs/dynamics.md``). Without ``backlash`` the halves
        never separate and both are the same.
    """

    mesh: str = "ltca"
    mesh_km_N_per_m: float | None = None
    n_harmonics: int = 50
    mesh_positions: int = 64
    mesh_load_N: float | None = None
    mesh_reuse: bool = False
    bearing: Any = "reynolds"
    stiffness_variation: bool = True
    transmission_error: bool = True
    fluctuations: bool = True
    backlash: bool = True
    spline: bool = True
    mesh_damping: str = "always"

    def __post_init__(self) -> None:
        p = _int_problems(self, "options", {"n_harmonics": 1, "mesh_positions": 8})
        p += _bool_problems(self, "options", ("stiffness_variation", "transmission_error", "fluctuations",
                                              "backlash", "spline", "mesh_reuse"))
        if self.mesh not in ("ltca", "contact_line", "constant"):
            p.append(Problem("options.mesh", self.mesh, "must be 'ltca', 'contact_line' or 'constant'"))
        if self.mesh_damping not in MESH_DAMPING:
            p.append(Problem("options.mesh_damping", self.mesh_damping,
                             "must be 'always' (the damping acts also while the teeth are separated) or 'contact' "
                             "(only while they touch)"))
        if self.mesh_load_N is not None and not self.mesh_load_N > 0:
            p.append(Problem("options.mesh_load_N", self.mesh_load_N, "must be None or > 0", "N"))
        if self.mesh_km_N_per_m is not None and not self.mesh_km_N_per_m > 0:
            p.append(Problem("options.mesh_km_N_per_m", self.mesh_km_N_per_m, "must be None or > 0", "N/m"))
        if p:
            raise InputError(p)

    def updated(self, **changes: Any) -> "ModelOptions":
        """A copy with ``changes``; unknown names are an error."""
        return _updated(self, "options", changes)


@dataclass(frozen=True)
class SolverSettings:
    """How a built model is integrated and analysed (``solve(models, settings)``).

    Parameters
    ----------
    steps_per_mesh : int
        Least ETDRK4 steps per mesh period; raised where the mesh mode would turn more than
        ``plan.MAX_PHASE_PER_STEP`` per step, or a thrust film needs a finer step to stay stable
        (``plan.choose_step``). (An RK4-era ``stability_margin`` setting was never read by the
        exponential integrator and is gone: no accepted setting is ignored.)
    steady_tol : float
        Poincare samples repeat when they differ by less than this fraction of the static mesh
        deflection (and the matching velocity).
    min_transient_periods, max_transient_periods : int, int or None
        Mesh periods integrated before the steady-state test starts, and at most before it gives
        up (then one more window is integrated and analysed). None (default): max(3000, 3 L0)
        (``plan.transient_cap``), so the test at the true period L0 has room for its lag, its
        confirmation and a start-up transient whatever the period (3000 up to L0 = 1000, the
        shipped designs' 425 and 850 included). An integer is used as given; one below L0 + 10
        leaves the test no room (a run then says so).
    window_periods : int or None
        Mesh periods in the analysis window (None: whole periods of the combined forcing L0,
        at least ``min_window_periods`` and ``poincare_samples``).
    max_common_period : int
        The longest forcing period L0 (mesh cycles) a solve accepts: a design whose forcing
        repeats only after more (coprime "hunting-tooth" counts with both runouts repeat after
        z1 z2) is refused before any integration, naming its tooth counts and the period. The
        cost of a run grows linearly with L0 (about 2 L0 mesh periods for a steady one).
    poincare_samples : int
        Least number of Poincare samples (one per mesh period) the window must hold; the section
        keeps every sample of the verified periodic stretch, up to max(window, 4 L0).
    lyapunov : bool
        Estimate the largest Lyapunov exponent after the window (a tangent vector, Benettin's method).
    lyapunov_periods : int
        Mesh periods of the Lyapunov estimate (each costs about two periods of integration): the
        whole forcing periods among them accumulate it, the rest first align the tangent vector.
        The default 100 is for the motion labels (within 12 % on the located design, whose forcing
        period is 850 mesh periods); 1000 or more for an exponent to 1-2 % (``docs/lyapunov.md``).
    record_series : bool
        Keep the time series of the window (needed for spectra and plots); a window of more
        than ``plan.MAX_SERIES_STEPS`` steps keeps its last whole mesh periods that fit.
    initial : str
        'linear' (default): the static deflection plus the steady response of the linearised
        model to the first-order excitations; 'static': the static deflection alone (the seed).
    """

    steps_per_mesh: int = 48
    steady_tol: float = 2e-4
    min_transient_periods: int = 50
    max_transient_periods: int | None = None
    window_periods: int | None = None
    min_window_periods: int = 64
    max_common_period: int = 20_000
    poincare_samples: int = 200
    lyapunov: bool = True
    lyapunov_periods: int = 100
    record_series: bool = True
    initial: str = "linear"

    def __post_init__(self) -> None:
        p = _int_problems(self, "settings", {
            "steps_per_mesh": 8, "min_transient_periods": 0, "min_window_periods": 1,
            "max_common_period": 1, "poincare_samples": 1, "lyapunov_periods": 1})
        if self.max_transient_periods is not None:
            p += _int_problems(self, "settings", {"max_transient_periods": 0})
        p += _bool_problems(self, "settings", ("lyapunov", "record_series"))
        w = self.window_periods
        if w is not None and (isinstance(w, bool) or not isinstance(w, int) or not 1 <= w <= 100_000):
            p.append(Problem("settings.window_periods", w, "must be None or an integer in [1, 100000] (the window's "
                             "series are kept in memory: tens of kB a mesh period)"))
        if not 0 < self.steady_tol < 1:
            p.append(Problem("settings.steady_tol", self.steady_tol, "must be in (0, 1)"))
        if isinstance(self.max_transient_periods, int) and isinstance(self.min_transient_periods, int) \
                and self.max_transient_periods < self.min_transient_periods:
            p.append(Problem("settings.max_transient_periods", self.max_transient_periods,
                             f"must be >= min_transient_periods = {self.min_transient_periods}"))
        if self.initial not in ("linear", "static"):
            p.append(Problem("settings.initial", self.initial, "must be 'linear' or 'static'"))
        if p:
            raise InputError(p)

    def updated(self, **changes: Any) -> "SolverSettings":
        """A copy with ``changes``; unknown names are an error."""
        return _updated(self, "settings", changes)
