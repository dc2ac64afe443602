"""Initial separations of the unloaded flanks: flank modifications and lead errors.

The modifications come from ``[gear_pair.modifications]``, the lead slopes from
``[gear_pair.errors]``.

All amounts are measured normal to the flank (along the normal line of action), in m, as
functions of the position on the plane of action (s from the start of active contact, zeta
across the face from the apex end of the half):

* linear tip relief C_a over a roll length L_a on both gears: the pinion tip meets the gear
  root at the end of contact (s = g_alpha), the gear tip at the start (s = 0),
      e += C_a max(0, 1 - (g_alpha - s) / L_a) + C_a max(0, 1 - s / L_a);
* lead crowning C_c (parabolic, C_c at each face end), e += C_c (2 zeta / b - 1)^2;
* lead slope or misalignment f_H (signed, this half's value): the separation grows linearly by
  f_H from the apex end to the outer end, e += f_H (zeta / b - 1/2). A positive value moves the
  load towards the apex.
"""

from __future__ import annotations

import numpy as np

from ..design import Errors, Modifications
from .geometry import PlaneOfAction


def lead_slope_m(errors: Errors, half: int) -> float:
    """The lead slope of half 1 or half 2 (``[gear_pair.errors]``), m."""
    return errors.lead_slope_m if half == 1 else errors.lead_slope_half2_m


def initial_separation_m(poa: PlaneOfAction, mods: Modifications, half: int, s_m: np.ndarray,
                         zeta_m: np.ndarray, errors: Errors = Errors()) -> np.ndarray:
    """Separation e (m) of the unloaded flanks at the points (s_m, zeta_m) of half ``half``.

    The timing error and the runouts are uniform over a half's flank (a rigid offset along the
    normal line of action): they do not change the contact pattern and enter the dynamics'
    mesh force and its statics as a separation of the whole half (``webgear.physics.dynamics.model``)."""
    s = np.asarray(s_m, dtype=float)
    z = np.asarray(zeta_m, dtype=float) / poa.face_width_m
    e = np.zeros(np.broadcast(s, z).shape)
    if mods.tip_relief_m > 0:
        La = mods.tip_relief_length_m
        e = e + mods.tip_relief_m * (np.maximum(0.0, 1.0 - (poa.length_m - s) / La)
                                     + np.maximum(0.0, 1.0 - s / La))
    if mods.crowning_m > 0:
        e = e + mods.crowning_m * (2.0 * z - 1.0) ** 2
    f = lead_slope_m(errors, half)
    if f != 0:
        e = e + f * (z - 0.5)
    return e
