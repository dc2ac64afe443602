"""Finite-volume grid of the journal-bearing film.

The film is unwrapped onto (theta, zeta): theta is the circumferential angle from the
computational x axis in the direction of rotation, zeta = 2 z / L the axial coordinate.
An aligned journal gives a pressure field symmetric about the mid-plane, so only
zeta in [0, 1] is meshed (symmetry at 0, ambient pressure at the end 1).

Circumferentially the nodes follow a smooth map theta(s) = s - beta sin(s - s0) of a
uniform coordinate s: spacing (1 - beta) at the minimum film (theta = s0), where the
pressure peak of a highly eccentric journal lives, and (1 + beta) at the maximum film,
which lies in the cavitated zone. The map is periodic and monotone for beta < 1, so the
scheme stays second order. With axial grooves every land gets its own node row whose end
nodes sit exactly on the groove edges (pressure zero there), so the groove position is
represented without the first-order error of snapping it to a node.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, Problem

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class Grid:
    """Resolution of the film grid.

    Attributes
    ----------
    n_circ : int
        Nodes around the circumference (all lands together), -.
    n_axial : int
        Intervals from the mid-plane to a bearing end, -.
    cluster : float or None
        Clustering strength beta in [0, 1) toward the minimum film; None chooses it from
        the eccentricity ratio (``auto_cluster``).
    """

    n_circ: int = 96
    n_axial: int = 12
    cluster: float | None = None

    def __post_init__(self) -> None:
        problems = []
        if not (isinstance(self.n_circ, (int, np.integer)) and self.n_circ >= 24):
            problems.append(Problem("grid.n_circ", self.n_circ, "must be an integer >= 24 (grid too coarse)"))
        if not (isinstance(self.n_axial, (int, np.integer)) and self.n_axial >= 3):
            problems.append(Problem("grid.n_axial", self.n_axial, "must be an integer >= 3 (grid too coarse)"))
        if self.cluster is not None and not (0.0 <= self.cluster < 0.95):
            problems.append(Problem("grid.cluster", self.cluster, "must be in [0, 0.95) or None (automatic)"))
        if problems:
            raise InputError(problems)

    def scaled(self, factor: float) -> "Grid":
        """The same grid with every resolution multiplied by ``factor``."""
        return Grid(int(round(self.n_circ * factor)), int(round(self.n_axial * factor)), self.cluster)


def auto_cluster(eccentricity: float) -> float:
    """Clustering strength for an eccentricity ratio.

    Near the minimum film H ~ (1 - e) + e t^2 / 2, so the pressure peak has an angular
    width ~ sqrt(2 (1 - e) / e). Spacing there is (1 - beta) times the mean; beta grows
    smoothly with e so that the peak keeps about the same number of nodes up to e = 0.99.
    """
    e = float(eccentricity)
    return min(0.85, 0.9 * e ** 1.5)



@dataclass(frozen=True)
class Mesh:
    """Node and face geometry of one film grid (see the module docstring).

    Circumferential arrays have length m (one entry per node column); face/link entry j
    joins column j to column (j + 1) % m. Axial arrays have length n (unknown rows
    k = 0..n-1; row n is the ambient end and is not stored).
    """

    theta: np.ndarray        # node angles, rad
    theta_face: np.ndarray   # face between j and j+1, rad
    dth_cell: np.ndarray     # cell width around node j, rad
    dth_link: np.ndarray     # node spacing j -> j+1, rad (inf where no link)
    link: np.ndarray         # bool: column j is connected to j+1
    fixed: np.ndarray        # bool: column at ambient pressure (groove edge)
    zeta: np.ndarray         # axial node positions, - (0 = mid-plane)
    dz_cell: np.ndarray      # axial cell widths, -
    dz_link: np.ndarray      # spacing k -> k+1 (k = n-1: to the end), -

    @property
    def shape(self) -> tuple[int, int]:
        """(circumferential, axial) node counts."""
        return (self.theta.size, self.zeta.size)


def _map(s: np.ndarray, s0: float, beta: float) -> np.ndarray:
    return s - beta * np.sin(s - s0)


def _inverse_map(theta: np.ndarray, s0: float, beta: float) -> np.ndarray:
    s = np.array(theta, dtype=float)
    for _ in range(60):  # Newton on a monotone map converges in a handful of steps
        step = (_map(s, s0, beta) - theta) / (1.0 - beta * np.cos(s - s0))
        s -= step
        if np.max(np.abs(step)) < 1e-14:
            break
    return s


def _axial(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    zeta = np.arange(n) / n
    faces = (np.arange(n) + 0.5) / n
    dz_cell = np.diff(np.concatenate(([0.0], faces)))
    dz_link = np.full(n, 1.0 / n)
    return zeta, dz_cell, dz_link


def plain_mesh(grid: Grid, centre_rad: float, beta: float) -> Mesh:
    """Periodic mesh of a bearing without grooves, clustered at ``centre_rad``."""
    m = grid.n_circ
    s = centre_rad - math.pi + TWO_PI * (np.arange(m) + 0.5) / m
    theta = _map(s, centre_rad, beta)
    face = _map(s + math.pi / m, centre_rad, beta)
    dth_cell = face - np.roll(face, 1)
    dth_cell[0] += TWO_PI
    dth_link = np.roll(theta, -1) - theta
    dth_link[-1] += TWO_PI
    zeta, dz_cell, dz_link = _axial(grid.n_axial)
    return Mesh(theta, face, dth_cell, dth_link, np.ones(m, bool), np.zeros(m, bool),
                zeta, dz_cell, dz_link)


def grooved_mesh(grid: Grid, lands: list[tuple[float, float]], centre_rad: float, beta: float) -> Mesh:
    """Mesh of the lands between axial grooves; each land's end nodes are on groove edges.

    ``lands`` are (start, end) angles in rad with end > start, in increasing order around
    the circumference; nodes per land are shared out by land length (fixed, so that the
    mesh moves smoothly with ``centre_rad``).
    """
    lengths = np.array([b - a for a, b in lands])
    counts = np.maximum(4, np.round(grid.n_circ * lengths / lengths.sum()).astype(int))
    parts = {k: [] for k in ("theta", "face", "cell", "dlink", "link", "fixed")}
    for (a, b), cnt in zip(lands, counts):
        sa, sb = _inverse_map(np.array([a, b]), centre_rad, beta)
        s = np.linspace(sa, sb, cnt + 1)
        th = _map(s, centre_rad, beta)
        th[0], th[-1] = a, b
        fc = _map(0.5 * (s[1:] + s[:-1]), centre_rad, beta)
        cell = np.empty(cnt + 1)
        cell[1:-1] = np.diff(fc)
        cell[0] = fc[0] - a
        cell[-1] = b - fc[-1]
        parts["theta"].append(th)
        parts["face"].append(np.append(fc, b))
        parts["cell"].append(cell)
        parts["dlink"].append(np.append(np.diff(th), np.inf))
        parts["link"].append(np.append(np.ones(cnt, bool), False))
        fixed = np.zeros(cnt + 1, bool)
        fixed[[0, -1]] = True
        parts["fixed"].append(fixed)
    cat = {k: np.concatenate(v) for k, v in parts.items()}
    zeta, dz_cell, dz_link = _axial(grid.n_axial)
    return Mesh(cat["theta"], cat["face"], cat["cell"], cat["dlink"], cat["link"], cat["fixed"],
                zeta, dz_cell, dz_link)


@dataclass(frozen=True)
class AxialGrooves:
    """Equally spaced axial supply grooves at ambient pressure.

    Attributes
    ----------
    count : int
        Number of grooves (0: plain bearing), -.
    width_rad : float
        Angular width of each groove, rad.
    first_rad : float
        Centre of the first groove from the load line, in the direction of rotation, rad.
    """

    count: int = 0
    width_rad: float = math.radians(20.0)
    first_rad: float = math.radians(90.0)

    def __post_init__(self) -> None:
        if not (isinstance(self.count, (int, np.integer)) and self.count >= 0):
            raise InputError(Problem("grooves", self.count, "must be an integer >= 0"))
        if self.count and not (0.0 < self.width_rad and self.count * self.width_rad < TWO_PI - 0.1):
            raise InputError(Problem("groove_width_deg", math.degrees(self.width_rad),
                                     f"must be > 0 and leave lands between the {self.count} grooves", "deg"))

    def lands(self) -> list[tuple[float, float]]:
        """(start, end) of each land in rad, increasing, start in [first - pi, first + pi)."""
        pitch = TWO_PI / self.count
        ends = [(self.first_rad + i * pitch + 0.5 * self.width_rad,
                 self.first_rad + (i + 1) * pitch - 0.5 * self.width_rad) for i in range(self.count)]
        return ends


def transfer(coarse: Mesh, p: np.ndarray, fine: Mesh) -> np.ndarray:
    """Coarse pressure interpolated (linearly, periodic in theta) onto the fine nodes."""
    along = np.stack([np.interp(fine.theta, coarse.theta, p[:, k], period=TWO_PI) for k in range(p.shape[1])], 1)
    zc = np.append(coarse.zeta, 1.0)
    along = np.concatenate([along, np.zeros((along.shape[0], 1))], axis=1)
    idx = np.clip(np.searchsorted(zc, fine.zeta, side="right") - 1, 0, zc.size - 2)
    t = (fine.zeta - zc[idx]) / (zc[idx + 1] - zc[idx])
    return along[:, idx] * (1.0 - t) + along[:, idx + 1] * t
