"""The exact part of a response prediction: feasibility and the analytic ring quantities.

Neither is learned. ``webgear.physics.ring_batch.exact_batch`` computes both vectorised over columns of
a dataset's values, its columns parsed once (the keys of
``webgear.physics.datagen.response.ANALYTIC_OUTPUTS`` and the campaigns' extras; ``feasibility`` with
the fillet check of the model's mesh).
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from webgear.physics.ring_batch import exact_batch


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
    q, ok, reason = exact_batch(base, values, mesh)
    exact = {k: np.asarray(v, dtype=float) for k, v in q.items()}
    reason = np.asarray(["" if r is None else str(r) for r in np.asarray(reason, dtype=object)], dtype=object)
    return exact, np.asarray(ok, dtype=bool), reason
