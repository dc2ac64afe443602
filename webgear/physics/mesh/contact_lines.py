"""Discretised contact lines: the potential contact points of one half at each mesh position.

The face of the half is cut into ``slices`` equal slices across zeta. Contact line j (see
``geometry``) crosses slice k over the part of the slice where the line lies inside the zone
0 <= s <= g_alpha. That part becomes one contact point: its length along the contact line is
the exact length of the line inside the slice (so the total contact length is exact for any
number of slices, and a point entering or leaving the zone grows from or shrinks to zero
length continuously), and it sits at the midpoint of that part. Arrays are indexed
(position, line j, slice k); a point with zero length is not in contact.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .geometry import PlaneOfAction


@dataclass(frozen=True)
class ContactPoints:
    """Potential contact points at a set of mesh positions; arrays of shape (P, J, K)."""

    tau: np.ndarray          # (P,) mesh positions, fraction of a mesh period
    length_m: np.ndarray     # length of contact line in the slice, m (0: no contact)
    s_m: np.ndarray          # position along the transverse path of contact, m
    zeta_m: np.ndarray       # position across the face from the apex end, m

    @property
    def in_contact(self) -> np.ndarray:
        """Per line, whether it lies inside the contact zone (a positive length)."""
        return self.length_m > 0.0


def contact_points(poa: PlaneOfAction, tau: np.ndarray, slices: int) -> ContactPoints:
    """Contact points of every line j in every slice at the positions ``tau`` (fractions)."""
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    z0, z1 = poa.segments(tau)                                  # (P, J)
    edges = np.linspace(0.0, poa.face_width_m, slices + 1)
    lo = np.maximum(z0[..., None], edges[:-1])                  # (P, J, K)
    hi = np.minimum(z1[..., None], edges[1:])
    dz = np.maximum(hi - lo, 0.0)
    zeta = np.where(dz > 0, 0.5 * (lo + hi), 0.5 * (edges[:-1] + edges[1:]))
    c = (tau[:, None] + np.arange(poa.lines))[..., None] * poa.base_pitch_m
    s = c - zeta * poa.tan_base_helix
    cos_bb = 1.0 / math.sqrt(1.0 + poa.tan_base_helix ** 2)
    # slivers far below round-off of the face width are not contact
    length = np.where(dz > 1e-12 * poa.face_width_m, dz / cos_bb, 0.0)
    return ContactPoints(tau=tau, length_m=length, s_m=np.clip(s, 0.0, poa.length_m), zeta_m=zeta)
