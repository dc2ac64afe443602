"""The exact part of a response prediction: feasibility and the analytic ring quantities.

Neither is learned. ``physics.ring_batch.exact_batch`` computes both vectorised over columns of
a dataset's values, its columns parsed once (the keys of
``physics.datagen.response.ANALYTIC_OUTPUTS`` and the campaigns' extras; ``feasibility`` with
the fillet check of the model's mesh). Where that module is not installed, each point is made
into its Design (``design_of``, the evaluator's own path) and ``analytic_of`` is asked -- the
same numbers, at about a millisecond a point instead of microseconds; ``VECTORISED`` says which
path is in use.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from physics.datagen.response import ANALYTIC_OUTPUTS, analytic_of, design_of
from physics.errors import InputError

try:  # the vectorised path (physics/ring_batch.py)
    from physics.ring_batch import exact_batch as _exact_batch
    VECTORISED = True
except ImportError:  # pragma: no cover - a physics without the vectorised ring
    _exact_batch = None
    VECTORISED = False


def exact_columns(base: Any, values: Mapping[str, np.ndarray], mesh: str = "ltca"
                  ) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
    """Exact ring quantities, feasibility and the reason of each infeasible point.

    Parameters
    ----------
    base : Design
        The model's base design.
    values : dict of arrays
        The dataset space's columns (SI units; the material as its properties).
    mesh : str
        The data's ``ModelOptions.mesh`` ('ltca' adds the tooth-fillet foundation check).

    Returns
    -------
    exact : dict of (n,) arrays, at least the keys of ``ANALYTIC_OUTPUTS`` (mask with ``feasible``)
    feasible : (n,) bool
    reason : (n,) object, ``""`` for a feasible point, else the design problem
    """
    n = len(next(iter(values.values())))
    if VECTORISED:
        q, ok, reason = _exact_batch(base, values, mesh)
        exact = {k: np.asarray(v, dtype=float) for k, v in q.items()}
        reason = np.asarray(["" if r is None else str(r) for r in np.asarray(reason, dtype=object)], dtype=object)
        return exact, np.asarray(ok, dtype=bool), reason
    exact = {k: np.full(n, np.nan) for k in ANALYTIC_OUTPUTS}
    ok = np.ones(n, dtype=bool)
    reason = np.array([""] * n, dtype=object)
    for i in range(n):
        try:
            d = design_of(base, {k: v[i] for k, v in values.items()})
            for k, v in analytic_of(d).items():
                exact[k][i] = v
        except InputError as err:  # DesignError included: geometry that cannot be built
            ok[i], reason[i] = False, str(err)
    return exact, ok, reason
