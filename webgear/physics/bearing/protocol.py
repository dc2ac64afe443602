"""What the rest of webgear asks of a journal-bearing model.

The dynamics needs the eight linearised coefficients of each journal bearing at its static
load and running speed. They come from a ``BearingModel``: the finite-difference Reynolds
solver of ``webgear.physics.bearing.journal`` by default, or any object with the same interface
(a learned surrogate, for instance). Physics never imports ``surrogates``; a surrogate is
passed in as an argument that follows this protocol.

Conventions (Lund's): the load frame has x along the static load and y 90 degrees ahead of
it in the direction of rotation. Dimensionless coefficients are K_ij c / W and
C_ij c omega / W; the Sommerfeld number is S = mu N L D (R/c)^2 / W with N in rev/s.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike


@dataclass(frozen=True)
class DimensionlessCoefficients:
    """A (batch of) journal-bearing solution(s) in the load frame.

    Every array has the broadcast shape ``s`` of the inputs; ``K`` and ``C`` are ``s + (2, 2)``
    with rows/columns ordered (x, y).

    Attributes
    ----------
    ld : ndarray
        Length-to-diameter ratio L/D, -.
    eccentricity : ndarray
        Eccentricity ratio e/c, -.
    sommerfeld : ndarray
        S = mu N L D (R/c)^2 / W, N in rev/s, -.
    attitude_rad : ndarray
        Angle from the load line to the line of centres, in the direction of rotation, rad.
    K : ndarray
        K_ij c / W, -.
    C : ndarray
        C_ij c omega / W, -.
    cavitation : str
        ``"reynolds"`` or ``"gumbel"``.
    std : dict or None
        Predicted standard deviation of each output (surrogates only), same keys as above.
    from_solver : ndarray of bool or None
        Shape ``s``; True where the values are not a prediction but the answer of a solver
        (a surrogate's fallback for points outside its trained range). ``std`` there is 0: the
        surrogate adds no uncertainty, but the answer carries the solver's own discretisation
        error (about 0.5 % for the Reynolds solver's default grid, docs/bearing.md), so
        ``std == 0`` alone must not be read as certainty. None: no point is such an answer.
    """

    ld: np.ndarray
    eccentricity: np.ndarray
    sommerfeld: np.ndarray
    attitude_rad: np.ndarray
    K: np.ndarray
    C: np.ndarray
    cavitation: str
    std: dict | None = None
    from_solver: np.ndarray | None = None


@runtime_checkable
class BearingModel(Protocol):
    """Anything that maps (L/D, eccentricity, cavitation) to dimensionless coefficients."""

    name: str

    def dimensionless(self, ld: ArrayLike, eccentricity: ArrayLike,
                      cavitation: str = "reynolds") -> DimensionlessCoefficients:
        """Batched evaluation; ``ld`` and ``eccentricity`` broadcast against each other."""
        ...
