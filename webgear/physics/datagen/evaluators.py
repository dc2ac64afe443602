"""The physics a dataset can be generated from: named evaluators with declared inputs.

An evaluator maps a batch of input values to a batch of outputs. It declares the inputs it
knows (with their domain), the outputs it returns (with their units), groups of outputs that
belong together (a 2x2 coefficient matrix) and its physics settings (grid, grooves) with their
defaults, so a dataset spec can be checked against it before any work is done.

Built in:

- ``bearing.reynolds`` -- the finite-difference Reynolds journal-bearing solver
  (``webgear.physics.bearing.journal.ReynoldsBearing``): Sommerfeld number, attitude angle and the 8
  dimensionless coefficients in Lund's load frame, for L/D, eccentricity ratio and cavitation
  model.
- ``dynamics.full`` -- the full dynamic model of a shipped design updated by each point
  (``webgear.physics.datagen.response``): DLC, LSC, imbalance, accelerations, motion and the exact ring
  quantities, with a status per point (ok / not_steady / diverged / infeasible / failed).
- ``bearing.ocvirk`` -- the same outputs from the Ocvirk short-bearing closed forms
  (``webgear.physics.bearing.analytic.ShortBearing``; Friswell et al., Dynamics of Rotating Machines,
  2010, sec. 5.5). Cheap and exact, it is the test
  fixture for the data-generation and training pipeline; it knows no finite-length effect (the
  coefficients do not depend on L/D and both cavitation levels give the pi-film solution).
  Tests that need runs long enough to interrupt use ``bearing.reynolds`` on a coarse grid.

Evaluators are rebuilt from ``(name, settings)`` inside each worker process, so only plain
data crosses process boundaries.
"""

from __future__ import annotations

from typing import Any, Callable, Mapping

import numpy as np

from ..errors import InputError, Problem
from ..space import Categorical, Continuous, DesignSpace
from .evaluator import Evaluator, checked_settings

BEARING_OUTPUTS = {"sommerfeld": "-", "attitude_rad": "rad",
                   "Kxx": "-", "Kxy": "-", "Kyx": "-", "Kyy": "-",
                   "Cxx": "-", "Cxy": "-", "Cyx": "-", "Cyy": "-"}
BEARING_GROUPS = {"K": ["Kxx", "Kxy", "Kyx", "Kyy"], "C": ["Cxx", "Cxy", "Cyx", "Cyy"]}
CAVITATION = ("reynolds", "gumbel")


def _bearing_domain() -> DesignSpace:
    return DesignSpace([Continuous("ld", 0.01, 10.0, "log", "-", "length-to-diameter ratio L/D"),
                        Continuous("eccentricity", 0.0, 0.99, "linear", "-", "eccentricity ratio e/c"),
                        Categorical("cavitation", CAVITATION, "cavitation model")])


def _per_cavitation(values: dict[str, np.ndarray], solve: Callable) -> dict[str, np.ndarray]:
    """Call ``solve(ld, e, cavitation) -> DimensionlessCoefficients`` once per cavitation level."""
    ld = np.asarray(values["ld"], dtype=float)
    e = np.asarray(values["eccentricity"], dtype=float)
    cav = np.asarray(values["cavitation"], dtype=object)
    out = {k: np.full(ld.shape, np.nan) for k in BEARING_OUTPUTS}
    for level in np.unique(cav):
        m = cav == level
        r = solve(ld[m], e[m], str(level))
        out["sommerfeld"][m] = r.sommerfeld
        out["attitude_rad"][m] = r.attitude_rad
        for i, a in enumerate("xy"):
            for j, b in enumerate("xy"):
                out[f"K{a}{b}"][m] = r.K[..., i, j]
                out[f"C{a}{b}"][m] = r.C[..., i, j]
    return out


def _make_ocvirk(settings: Mapping[str, Any]) -> Evaluator:
    s = checked_settings("bearing.ocvirk", settings, {})
    from ..bearing.analytic import ShortBearing
    model = ShortBearing()

    def run(values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return _per_cavitation(values, model.dimensionless)

    return Evaluator("bearing.ocvirk", _bearing_domain(), dict(BEARING_OUTPUTS), s, run, BEARING_GROUPS,
                     "Ocvirk short-bearing closed forms (test fixture)")


_GRID_KEYS = ("n_circ", "n_axial", "cluster")
_GROOVE_KEYS = ("count", "width_deg", "first_deg")


def reynolds_from_settings(settings: Mapping[str, Any]) -> tuple[Any, dict[str, Any]]:
    """The Reynolds solver for ``settings`` (``grid = {n_circ, n_axial, cluster}``,
    ``grooves = {count, width_deg, first_deg}``, each optional) and the resolved settings."""
    import math
    from ..bearing.grid import AxialGrooves, Grid
    from ..bearing.journal import ReynoldsBearing
    problems = []
    tables = {}
    for key, keys in (("grid", _GRID_KEYS), ("grooves", _GROOVE_KEYS)):
        t = settings.get(key) or {}
        if not isinstance(t, Mapping):
            problems.append(Problem(f"settings.{key}", t, "must be a table with keys " + ", ".join(keys)))
            t = {}
        problems += [Problem(f"settings.{key}.{k}", v, "is not a key; valid: " + ", ".join(keys))
                     for k, v in t.items() if k not in keys]
        tables[key] = {k: v for k, v in t.items() if k in keys}
    if problems:
        raise InputError(problems, "dataset spec")
    g = tables["grid"]
    grid = None
    if g:
        from ..bearing.journal import DEFAULT_GRID
        grid = Grid(g.get("n_circ", DEFAULT_GRID.n_circ), g.get("n_axial", DEFAULT_GRID.n_axial), g.get("cluster"))
    gr = tables["grooves"]
    default = AxialGrooves()
    grooves = AxialGrooves(gr.get("count", default.count), math.radians(gr.get("width_deg", math.degrees(default.width_rad))),
                           math.radians(gr.get("first_deg", math.degrees(default.first_rad))))
    model = ReynoldsBearing(grooves, grid)
    resolved = {"grid": {"n_circ": model.grid.n_circ, "n_axial": model.grid.n_axial, "cluster": model.grid.cluster},
                "grooves": {"count": grooves.count, "width_deg": math.degrees(grooves.width_rad),
                            "first_deg": math.degrees(grooves.first_rad)}}
    return model, resolved


def _make_reynolds(settings: Mapping[str, Any]) -> Evaluator:
    s = checked_settings("bearing.reynolds", settings, {"grid": None, "grooves": None})
    model, resolved = reynolds_from_settings(s)
    return Evaluator("bearing.reynolds", _bearing_domain(), dict(BEARING_OUTPUTS), resolved,
                     lambda v: _per_cavitation(v, model.dimensionless), BEARING_GROUPS,
                     "finite-difference Reynolds journal bearing (webgear.physics.bearing.journal.ReynoldsBearing)")


REGISTRY: dict[str, Callable[[Mapping[str, Any]], Evaluator]] = {
    "bearing.reynolds": _make_reynolds,
    "bearing.ocvirk": _make_ocvirk,
    "dynamics.full": lambda settings: _make_full(settings),
}


def _make_full(settings: Mapping[str, Any]) -> Evaluator:
    from .response_run import make_full   # imported on first use: the full model's modules load only then
    return make_full(settings)

_CACHE: dict[str, Evaluator] = {}


def get_evaluator(name: str, settings: Mapping[str, Any] | None = None, fresh: bool = False) -> Evaluator:
    """The evaluator ``name`` built with ``settings`` (cached per process unless ``fresh``)."""
    if name not in REGISTRY:
        raise InputError(Problem("dataset.evaluator", name, "is not a known evaluator; choose one of "
                                 + ", ".join(sorted(REGISTRY))), "dataset spec")
    if fresh:
        return REGISTRY[name](dict(settings or {}))
    key = f"{name}|{sorted((settings or {}).items())!r}"
    if key not in _CACHE:
        _CACHE[key] = REGISTRY[name](dict(settings or {}))
    return _CACHE[key]
