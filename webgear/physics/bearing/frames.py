"""Load frame <-> global frame of the rotor model.

Global frame: x horizontal, y vertical (up), z along the shaft; right-handed.

- ``load_angle_rad`` a: the static load ON the journal points along
  u = (sin a, -cos a), i.e. a is measured from straight down, counter-clockwise seen from
  +z (a = 0: gravity-like, downward; a = pi/2: along +x).
- ``rotation`` r = +1: the journal spins counter-clockwise seen from +z (angular velocity
  along +z, surface moving from +x toward +y); r = -1: clockwise.
- Load frame (Lund): x_L = u, y_L = u turned 90 degrees in the direction of rotation,
  y_L = r (cos a, sin a). With T the matrix whose rows are x_L and y_L (global components),
  q_L = T q_G and the coefficient matrices transform as K_G = T^T K_L T, C_G = T^T C_L T.
  For r = -1 the load frame is left-handed in the global frame (det T = -1); the formula
  is the same.
- Force of the film on the journal about the static position: F = -K q - C dq/dt.

The seed's Eq. 17, K_G = M K_L M with M = [[sin t, cos t], [cos t, -sin t]], is this same
similarity with T = M: x_L = (sin t, cos t), y_L = (cos t, -sin t). That is our formula with
a = pi - t and r = -1 (load along (sin t, cos t), journal turning from +y toward +x). For
the other sense of rotation Eq. 17 gets the cross-coupling terms wrong; the tests check
both statements against a direct solve of the Reynolds equation in the global frame.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError, Problem


def check_rotation(rotation: int) -> None:
    """Refuse a rotation other than +1 (counter-clockwise seen from +z) or -1 (``InputError``)."""
    if rotation not in (1, -1):
        raise InputError(Problem("rotation", rotation, "must be +1 (counter-clockwise seen from +z) or -1"))


def load_direction(load_angle_rad: float) -> np.ndarray:
    """Unit vector of the load on the journal in the global frame."""
    return np.array([math.sin(load_angle_rad), -math.cos(load_angle_rad)])


def load_frame_matrix(load_angle_rad: float, rotation: int = 1) -> np.ndarray:
    """T with rows x_L, y_L in global components (q_L = T q_G)."""
    check_rotation(rotation)
    a = load_angle_rad
    return np.array([[math.sin(a), -math.cos(a)],
                     [rotation * math.cos(a), rotation * math.sin(a)]])


def to_global(matrix_load: np.ndarray, load_angle_rad: float, rotation: int = 1) -> np.ndarray:
    """K_G = T^T K_L T for a (..., 2, 2) load-frame matrix."""
    t = load_frame_matrix(load_angle_rad, rotation)
    return np.einsum("ki,...kl,lj->...ij", t, matrix_load, t)


def seed_eq17(matrix_load: np.ndarray, theta_rad: float) -> np.ndarray:
    """The seed's Eq. 17 as printed: M K_L M, M = [[sin t, cos t], [cos t, -sin t]]."""
    s, c = math.sin(theta_rad), math.cos(theta_rad)
    m = np.array([[s, c], [c, -s]])
    return m @ matrix_load @ m
