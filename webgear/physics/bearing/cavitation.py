"""Cavitation: the film cannot hold sub-ambient pressure.

Two models, chosen by name:

``"reynolds"`` (Swift-Stieber, the default)
    The film ruptures where it would otherwise go sub-ambient and the pressure and its
    normal gradient vanish at the rupture boundary; the film reforms where the pressure
    rises again. Discretely: find P >= 0 with w = A P - b >= 0 and P w = 0, a linear
    complementarity problem (LCP), solved exactly (to round-off) by a primal-dual
    active-set method: solve on the pressurised set, move nodes with P < 0 to the
    cavitated set and cavitated nodes with w < 0 back. For an M-matrix A this converges
    in finitely many steps; the result satisfies the complementarity conditions exactly
    on the grid, so the cavitation boundary is where the physics puts it.

``"gumbel"`` (half-Sommerfeld)
    Solve the full film ignoring cavitation (it then has a sub-ambient lobe of equal
    size), and discard the negative pressure when forces are taken. Cheap and common in
    textbooks, but the clipped field violates continuity at the clipping line; it is kept
    for comparison with the classical closed forms.

Linear systems are solved with a banded Cholesky factorisation: the circumferential ring
is cut at a column that is entirely at ambient pressure (a groove edge, or a fully
cavitated column), which makes A banded with half-bandwidth n (the axial node count).
A full film around a grooveless bearing has no such column and uses a sparse LU.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg import lapack
from scipy.sparse.linalg import splu

from ..errors import SolverError
from .reynolds import Operator

MAX_ACTIVE_SET_ITERATIONS = 80


@dataclass
class Factor:
    """A factorised A restricted to the ``free`` nodes; ``solve`` takes right-hand sides
    of shape (m, n) or (m, n, r) and returns zero at every node that is not free."""

    free: np.ndarray
    _cols: np.ndarray | None = None
    _chol: np.ndarray | None = None
    _lu: object | None = None

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """The film pressure of the factorised system for ``rhs`` (one or several right-hand sides), zero
        on the cavitated nodes."""
        squeeze = rhs.ndim == 2
        r = rhs[..., None] if squeeze else rhs
        out = np.zeros_like(r)
        if self._lu is not None:
            x = self._lu.solve(np.ascontiguousarray(r[self.free]))
            out[self.free] = x
        else:
            m, n, nr = r.shape
            block = r[self._cols] * self.free[self._cols][..., None]
            x, info = lapack.dpbtrs(self._chol, block.reshape(-1, nr), lower=1)
            if info != 0:
                raise SolverError(f"banded Cholesky solve failed (LAPACK info {info})")
            out[self._cols] = x.reshape(len(self._cols), n, nr)
        return out[..., 0] if squeeze else out


def factorise(op: Operator, free: np.ndarray, extra_diag: np.ndarray | None = None) -> Factor:
    """Factorise A (+ ``extra_diag``) on the ``free`` (m, n) nodes; every other node is held at P = 0."""
    m, n = free.shape
    full_diag = op.diagonal() if extra_diag is None else op.diagonal() + extra_diag
    col_free = free.any(axis=1)
    empty = np.flatnonzero(~col_free)
    if empty.size == 0:
        return _sparse_factor(op, free, full_diag)
    cut = empty[0]
    order = (cut + 1 + np.arange(m - 1)) % m
    cols = order[col_free[order]]
    diag = np.where(free, full_diag, 1.0)[cols]
    fz = free[cols]
    sub1 = np.zeros_like(diag)
    sub1[:, :-1] = -op.gz[cols, :-1] * (fz[:, :-1] & fz[:, 1:])
    nxt = np.roll(cols, -1)
    adjacent = (nxt == (cols + 1) % m)
    adjacent[-1] = False
    subn = -op.gth[cols] * (fz & free[nxt]) * adjacent[:, None]
    size = cols.size * n
    ab = np.zeros((n + 1, size))
    ab[0] = diag.ravel()
    ab[1] = sub1.ravel()
    ab[n, :size - n] = subn[:-1].ravel()
    chol, info = lapack.dpbtrf(ab, lower=1)
    if info != 0:
        raise SolverError(f"Reynolds matrix is not positive definite (LAPACK dpbtrf info {info})")
    return Factor(free, _cols=cols, _chol=chol)


def _sparse_factor(op: Operator, free: np.ndarray, diag: np.ndarray) -> Factor:
    m, n = free.shape
    index = -np.ones((m, n), dtype=np.int64)
    index[free] = np.arange(free.sum())
    rows, cols, vals = [index[free]], [index[free]], [diag[free]]
    jn = (np.arange(m) + 1) % m
    for a, b, g in ((index, index[jn], op.gth), (index[:, :-1], index[:, 1:], op.gz[:, :-1])):
        ok = (a >= 0) & (b >= 0) & (g != 0.0)
        rows += [a[ok], b[ok]]
        cols += [b[ok], a[ok]]
        vals += [-g[ok], -g[ok]]
    size = int(free.sum())
    mat = sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(size, size))
    return Factor(free, _lu=splu(mat))


@dataclass
class FilmPressure:
    """Static pressure and the factor of the final (frozen) pressurised set."""

    p: np.ndarray            # P >= 0 used for forces (m, n)
    factor: Factor           # A on the frozen set, for the perturbation equations
    active: np.ndarray       # nodes whose perturbation pressure counts in the forces
    p_full: np.ndarray       # the full-film field (Gumbel) or p itself (Reynolds)
    iterations: int


def solve_reynolds(op: Operator, b: np.ndarray, open_nodes: np.ndarray,
                   start: np.ndarray | None = None) -> FilmPressure:
    """Swift-Stieber LCP by primal-dual active set; ``open_nodes`` are the non-fixed nodes."""
    scale = max(float(np.max(np.abs(b))), 1e-300)
    free = (b > 0) & open_nodes if start is None or start.shape != b.shape else (start & open_nodes)
    if not free.any():
        free = open_nodes.copy()
    for it in range(1, MAX_ACTIVE_SET_ITERATIONS + 1):
        fac = factorise(op, free)
        p = fac.solve(b)
        w = op.apply(p) - b
        new = open_nodes & ((free & (p > 0.0)) | (~free & (w < -1e-12 * scale)))
        if np.array_equal(new, free):
            return FilmPressure(p, fac, free, p, it)
        free = new
        if not free.any():
            raise SolverError("Reynolds cavitation: the whole film cavitated (no load-carrying pressure)")
    violation = max(float(np.max(-p, initial=0.0)), float(np.max(-w[~free & open_nodes], initial=0.0)) / scale)
    raise SolverError(f"Reynolds cavitation LCP did not converge in {MAX_ACTIVE_SET_ITERATIONS} active-set "
                      f"iterations (complementarity residual {violation:.3g})")


def solve_gumbel(op: Operator, b: np.ndarray, open_nodes: np.ndarray, clip: bool = True) -> FilmPressure:
    """Full (Sommerfeld) film on all open nodes, clipped at ambient for the forces
    (``clip=False``: the full film itself, sub-ambient pressure included)."""
    fac = factorise(op, open_nodes)
    p_full = fac.solve(b)
    if not clip:
        return FilmPressure(p_full, fac, open_nodes.copy(), p_full, 1)
    positive = p_full > 0.0
    return FilmPressure(np.where(positive, p_full, 0.0), fac, positive, p_full, 1)


def subcell_boundary(op: Operator, dth_link: np.ndarray, dz_link: np.ndarray, p: np.ndarray,
                     free: np.ndarray, open_nodes: np.ndarray) -> np.ndarray:
    """Extra diagonal of A that moves the perturbations' P = 0 condition from the first
    cavitated node to the cavitation boundary itself.

    The perturbation pressures do not vanish with zero slope at the boundary (only the
    static pressure does), so holding them at zero one node too far out costs a
    first-order error that flickers as the boundary crosses nodes. At the Reynolds
    boundary the static P grows as (distance)^2, so sqrt(P) is linear there: extrapolating
    it from the last two pressurised nodes of a grid line locates the crossing at a
    fraction alpha of the link to the cavitated neighbour, and the link's conductance g
    becomes g / alpha (the Shortley-Weller treatment of a Dirichlet point between nodes).
    """
    root = np.sqrt(np.where(free, np.maximum(p, 0.0), 0.0))
    cav = open_nodes & ~free
    extra = np.zeros_like(p)

    def add(g, nbr_cav, r_beyond, free_beyond, h1, h2):
        ok = free & nbr_cav & free_beyond & (r_beyond > root) & (g > 0.0)
        d = np.where(ok, root * h2 / np.where(ok, r_beyond - root, 1.0), h1)
        alpha = np.clip(np.divide(d, h1, out=np.ones_like(d), where=ok), 0.05, 1.0)
        extra[...] += np.where(ok, g * (1.0 / alpha - 1.0), 0.0)

    hn = np.where(np.isfinite(dth_link), dth_link, 0.0)[:, None] * np.ones_like(p)
    hp = np.roll(hn, 1, axis=0)
    add(op.gth, np.roll(cav, -1, 0), np.roll(root, 1, 0), np.roll(free, 1, 0), hn, hp)
    add(np.roll(op.gth, 1, 0), np.roll(cav, 1, 0), np.roll(root, -1, 0), np.roll(free, -1, 0), hp, hn)
    up_cav = np.zeros_like(cav)
    up_cav[:, :-1] = cav[:, 1:]
    dn_cav = np.zeros_like(cav)
    dn_cav[:, 1:] = cav[:, :-1]
    r_dn = np.zeros_like(root)
    r_dn[:, 1:] = root[:, :-1]
    f_dn = np.zeros_like(free)
    f_dn[:, 1:] = free[:, :-1]
    r_up = np.zeros_like(root)
    r_up[:, :-1] = root[:, 1:]
    f_up = np.zeros_like(free)
    f_up[:, :-1] = free[:, 1:]
    hz = np.broadcast_to(dz_link[None, :], p.shape)
    hz_dn = np.broadcast_to(np.concatenate(([dz_link[0]], dz_link[:-1]))[None, :], p.shape)
    gz_dn = np.zeros_like(op.gz)
    gz_dn[:, 1:] = op.gz[:, :-1]
    add(op.gz, up_cav, r_dn, f_dn, hz, hz_dn)
    add(gz_dn, dn_cav, r_up, f_up, hz_dn, hz)
    return extra
