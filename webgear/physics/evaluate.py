"""The full model in one call: ``evaluate(design, operating, options, settings) -> Response``.

Builds the 26-DOF model of each design at its operating point with the model choices
``options`` (``webgear.physics.dynamics.model.build_model``), integrates the batch to steady state with
the solver ``settings`` and analyses one window (``webgear.physics.dynamics.integrate.solve``).

One design at one operating point gives a Response of one item; a list of designs, a list of
operating points, or both (one operating point per design) give a batch Response, one item
per pair, in order. A list is a batch even with one element; ``Response.to_dict`` gives one
dict for a batch of one either way.

The same input gives bit for bit the same output: each model's bearings start from each other
only (a fresh ``webgear.physics.bearing.warm.WarmStarts`` per model) unless the caller passes its own as
``warm`` (faster for a batch of similar designs; the result then depends on what that object
solved before, to about 1e-8).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Sequence

from .bearing.warm import WarmStarts
from .dynamics.integrate import solve
from .dynamics.model import build_model
from .dynamics.response import Response
from .dynamics.settings import ModelOptions, SolverSettings
from . import arguments
from .design import Operating
from .errors import InputError, Problem

if TYPE_CHECKING:
    from .design import Design


def _pairs(design: Any, operating: Any) -> list[tuple[Any, Any]]:
    """(design, operating) per batch item; two lists must have the same length."""
    many_d = isinstance(design, (list, tuple))
    many_o = isinstance(operating, (list, tuple))
    designs = list(design) if many_d else [design]
    ops = list(operating) if many_o else [operating]
    if not designs:
        raise InputError(Problem("design", "[]", "must contain at least one Design"))
    if many_o and not ops:
        raise InputError(Problem("operating", "[]", "must contain at least one Operating (or be None)"))
    if many_d and many_o:
        if len(designs) != len(ops):
            raise InputError(Problem("operating", f"{len(ops)} operating points",
                                     f"must be one per design ({len(designs)} designs), or a single one"))
        return list(zip(designs, ops, strict=True))
    if many_o:
        return [(designs[0], op) for op in ops]
    return [(d, operating) for d in designs]


def evaluate(design: Design | Sequence[Design], operating: Operating | Sequence[Operating] | None = None,
             options: ModelOptions | None = None, settings: SolverSettings | None = None,
             warm: WarmStarts | None = None, **solve_kw: Any) -> Response:
    """Steady dynamic response of ``design`` (or a list of designs) at ``operating``.

    Parameters
    ----------
    design : Design or list of Design
    operating : Operating, list of Operating, or None
        None: each design's own operating point. One Operating applies to every design; a list
        of them to one design gives one item per operating point, to a list of designs one per
        design (the lengths must agree: a short list is an error, never cut).
    options : ModelOptions or None
        Model choices (mesh and bearing models, switches); default ``ModelOptions()``.
    settings : SolverSettings or None
        Integrator settings (steps, tolerances, window); default ``SolverSettings()``.
    warm : WarmStarts or None
        Warm starts of the Reynolds bearings owned by the caller; None: one per model, reproducible.
    **solve_kw
        Passed to ``solve``: ``initial``, ``labels``, ``chunk``, ``progress``, ``checkpoint``.

    Returns
    -------
    Response
        One item for one design at one operating point; one item per pair, in order, for lists.
    """
    arguments.designs(design)
    arguments.sequence_of(operating, Operating, "operating")
    options = arguments.instance(options, ModelOptions, "options") or ModelOptions()
    arguments.instance(settings, SolverSettings, "settings")
    arguments.instance(warm, WarmStarts, "warm")
    pairs = _pairs(design, operating)
    models = [build_model(d, op, options, warm) for d, op in pairs]
    return solve(models, settings, **solve_kw)
