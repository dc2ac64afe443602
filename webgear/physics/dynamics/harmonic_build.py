"""Many models built together for the harmonic balance: ``build_models(items, options, base, table)``.

``build_model`` one design at a time spends most of a row on two things the rows of a design
space share the structure of: the row's own tooth contact analysis (LTCA) and the four journal
bearings' equilibrium searches, each a few one-point calls of the bearing model. Here, for a list
of designs or a design space's points (made designs of ``base`` as a dataset makes them,
``datagen.response.design_of``):

* the mesh: with a ``table`` (``webgear.physics.mesh.harmonics_table.MeshHarmonicsTable``) every row
  the table applies to (the base's contact pair, gear material, pinion clamp radius and mesh
  options; its clamp radius and load inside the grid) takes both halves' stiffness series from
  the table (interpolated, with the table's stated error) and the unloaded TE series (exact); any
  other row, and every row without a table, runs its own LTCA as ``build_model`` does;
* the elements, the linear part and the statics: ``model.static_model`` per row, the code of
  ``build_model`` (the piecewise-linear static iteration of ``statics.solve_statics``);
* the journals: every row's static loads go to ``bearing.batch.journal_coefficients_many``, which
  for a bearing model with ``dimensionless`` only (the bundled surrogate) runs all the equilibrium
  searches in lockstep, one model call per step; any load that path does not take, and every
  load of the short bearing, the Reynolds solver or fixed matrices, is solved as ``build_model``
  solves it (``model.journals_of``, one fresh ``WarmStarts`` per row);
* ``model.with_journals`` stamps them, as ``build_model``.

Without a table every model is ``build_model``'s, bit for bit (tested, with the bundled bearing
surrogate and with the short bearing: the searches take the same steps and the surrogate answers a
point the same whatever points it is asked with). With a table the models differ from
``build_model``'s by the table's error in the mesh stiffness only (and what follows from it: the
statics, the bearing loads). A row's model does not depend on the rows built with it.
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np

from ..bearing.batch import batched_model, journal_coefficients_many
from ..bearing.warm import WarmStarts
from ..errors import InputError, Problem, WebgearError
from ..fit import known_geometry
from ..mesh.geometry import helical_geometry, same_geometry
from .analytic_mesh import MeshHalf
from .components import bearing_state, journal_query
from .model import journals_of, journal_loads, static_model, with_journals
from .settings import ModelOptions

__all__ = ["build_models"]


def build_models(items: Sequence[Any], options: ModelOptions | None = None, base: Any = None,
                 table: Any = None) -> tuple[list, list[str]]:
    """The models of ``items`` (designs, or space points with their ``base`` design) built with
    ``options`` (default ``ModelOptions()``) and, where it applies, the mesh ``table`` (see the
    module docstring); (models, messages): a row the design or the model refuses is None with the
    error's text."""
    from .. import arguments
    from ..datagen.response import design_of
    from ..design import Design
    options = arguments.instance(options, ModelOptions, "options") or ModelOptions()
    n = len(items)
    for r, it in enumerate(items):
        if not isinstance(it, (Design, Mapping)):
            raise InputError(Problem(f"items[{r}]", type(it).__name__, "must be a Design or a space point"))
        if isinstance(it, Mapping) and not isinstance(base, Design):
            raise InputError(Problem("base", type(base).__name__, "must be the Design the space points change"))
    models: list = [None] * n
    messages = [""] * n
    designs: list = [None] * n
    geoms: list = [None] * n
    # the space points of one base design share its gear pair's geometry (a space varies the ring, the
    # grooves, the web, the errors and the operating point): derived once for the base, once for a row
    # whose gear pair is its own (a Design given as it is)
    g_base = helical_geometry(base.gear_pair) if isinstance(base, Design) else None
    for r, it in enumerate(items):
        try:
            if isinstance(it, Mapping):
                with known_geometry(base.gear_pair, g_base):
                    designs[r] = design_of(base, it)
            else:
                designs[r] = it
            same = g_base is not None and same_geometry(designs[r].gear_pair, base.gear_pair)
            geoms[r] = g_base if same else helical_geometry(designs[r].gear_pair)  # the row's derived geometry, once
        except WebgearError as err:
            designs[r], messages[r] = None, str(err)
    meshes = _tabled(designs, geoms, options, table)
    statics: list = [None] * n
    for r, d in enumerate(designs):
        if d is None:
            continue
        try:
            statics[r] = static_model(d, options, geoms[r], meshes[r])
        except WebgearError as err:
            messages[r] = str(err)
    solved = _bearings(statics, options)
    for r, m in enumerate(statics):
        if m is None:
            continue
        try:
            models[r] = with_journals(m, journals_of(m, WarmStarts(), solved[r]))
        except WebgearError as err:
            messages[r] = str(err)
    return models, messages


def _tabled(designs: list, geoms: list, options: ModelOptions, table: Any) -> list:
    """Both halves of every row the table applies to (``MeshHalf`` pairs; None: its own LTCA)."""
    out: list = [None] * len(designs)
    if table is None or options.mesh != "ltca" or options.mesh_load_N is not None:
        return out
    from ..mesh.stiffness import body_radii_m, nominal_normal_load_N
    rows, radius, load = [], [], []
    for r, (d, g) in enumerate(zip(designs, geoms)):
        if d is None:
            continue
        try:
            if not table.applies(d, options, g):
                continue
            radius.append(body_radii_m(d, g)[1])
            load.append(nominal_normal_load_N(d, g))
        except WebgearError:  # the row's own LTCA says why
            continue
        rows.append(r)
    if rows:
        for r, halves in zip(rows, table.halves(radius, load)):
            if halves is not None:
                out[r] = tuple(MeshHalf(h.km_N_per_m, h.stiffness, h.unloaded_te, h.unloaded_te_mean_m, "table")
                               for h in halves)
    return out


def _bearings(statics: list, options: ModelOptions) -> list[dict]:
    """Each row's journal states by load key (``model.journal_loads``), from the lockstep searches;
    a load left out is solved alone by ``model.journals_of``."""
    out: list[dict] = [{} for _ in statics]
    if not batched_model(options.bearing):
        return out
    asked: list[tuple[int, tuple, float, float]] = []
    queries = []
    for r, m in enumerate(statics):
        if m is None:
            continue
        seen = set()
        for _node, R, w, rot, key in journal_loads(m):
            if key in seen:
                continue
            seen.add(key)
            W = -R
            load, angle = float(np.hypot(*W)), float(math.atan2(W[1], W[0]))  # as model._journal
            asked.append((r, key, load, angle))
            queries.append(journal_query(m.design, load, angle, w, rot))
    for (r, key, load, angle), bc in zip(asked, journal_coefficients_many(queries, options.bearing)):
        if bc is not None:
            out[r][key] = bearing_state(statics[r].design, load, angle, bc)
    return out
