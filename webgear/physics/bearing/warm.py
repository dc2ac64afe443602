"""Warm starts of the Reynolds solver: an object the caller owns, never a global.

The solver's iterations (the active-set cavitation method, the attitude-angle Newton of a
grooved bearing, the equilibrium search in ln S) converge faster from a good start, and a
sweep or a batch of designs that share a bearing has one: what it solved before. A
``WarmStarts`` holds those starts:

* the pressurised node set of the last film solved on each grid (the first guess of the
  active-set method, which then needs one or two iterations);
* the attitude angle of the last grooved solution (per L/D and cavitation model);
* the equilibria solved so far (ln S, logit e), whose interpolation starts the next search.

The answer depends on the start only within the iterations' tolerances (the equilibrium
search converges ln S to 1e-8, so e moves by about 1e-8), so a result computed with warm
starts depends on what the same object solved before. That is why nothing is remembered
unless the caller passes one: a solve without a ``WarmStarts`` is cold and gives bit for
bit the same result whatever ran before it, in this process or another. A sweep owns one for
its points (``webgear.physics.bearing.sweep.speed_sweep``, ``webgear.physics.dynamics.sweep.sweep``), so the
sweep, too, gives the same result every time it is run; it is about 1.5 times faster than the
same points solved cold.

Keys carry the groove layout and the grid, so one object can serve several solvers. It is
not thread-safe: one object per thread (or per sweep) of work.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from typing import Any, Hashable

import numpy as np

MAX_KEYS = 512
"""Entries kept (least recently used dropped): a long campaign over many L/D stays bounded
(a film's node set on the default grid is 12 kB)."""

MEMORY = 64
"""Equilibria remembered per (bearing, L/D, cavitation); beyond it the middle one goes (a
sweep keeps its ends)."""


class WarmStarts:
    """Starts remembered from earlier Reynolds solves (see the module docstring)."""

    def __init__(self) -> None:
        self._store: OrderedDict[Hashable, Any] = OrderedDict()

    def get(self, key: Hashable, default: Any = None) -> Any:
        """The start stored under ``key`` (``default`` if none)."""
        if key not in self._store:
            return default
        self._store.move_to_end(key)
        return self._store[key]

    def put(self, key: Hashable, value: Any) -> None:
        """Store ``value`` as the start for ``key``."""
        self._store[key] = value
        self._store.move_to_end(key)
        while len(self._store) > MAX_KEYS:
            self._store.popitem(last=False)

    def remember(self, key: Hashable, sommerfeld: float, eccentricity: float) -> None:
        """Record an equilibrium (S, e) of the bearing ``key``."""
        pts = self.get(("solved", key))
        if pts is None:
            pts = []
            self.put(("solved", key), pts)
        pts.append((math.log(sommerfeld), math.log(eccentricity / (1.0 - eccentricity))))
        pts.sort()
        if len(pts) > MEMORY:
            del pts[len(pts) // 2]

    def remembered(self) -> int:
        """How many equilibria are remembered, over every bearing."""
        return sum(len(v) for k, v in self._store.items() if isinstance(k, tuple) and k[:1] == ("solved",))

    def guess(self, key: Hashable, sommerfeld: float, lo: float, hi: float) -> float | None:
        """Start of the equilibrium search at ``sommerfeld`` from the equilibria remembered for
        ``key``, interpolated in (ln S, logit e), which is nearly linear; None when there are
        fewer than two or the nearest is too far (a sweep then pays one coarse-grid search)."""
        pts = self.get(("solved", key))
        if not pts or len(pts) < 2:
            return None
        ls = math.log(sommerfeld)
        xs = [p[0] for p in pts]
        i = int(np.clip(np.searchsorted(xs, ls), 1, len(pts) - 1))
        (s0, x0), (s1, x1) = pts[i - 1], pts[i]
        # interpolate between the neighbours, or extrapolate a little past the end of what was
        # solved (a sweep moves monotonically); too far from solved points: no guess
        if min(abs(ls - s0), abs(ls - s1)) > 0.5 or s1 - s0 > 1.0:
            return None
        if s1 - s0 < 1e-3:                # (nearly) the same load solved twice: take the nearer
            x = x0 if abs(ls - s0) < abs(ls - s1) else x1
        else:
            x = x0 + (x1 - x0) * (ls - s0) / (s1 - s0)
        e = 1.0 / (1.0 + math.exp(-float(np.clip(x, -30.0, 30.0))))
        return float(np.clip(e, lo + 1e-6, hi - 1e-6))
