"""The contact / spline state iteration of ``webgear.physics.statics_batch``, compiled (numba), one row at a time.

The same piecewise-linear iteration as ``webgear.physics.dynamics.statics.solve_statics``, over the
same switching elements (the base model's meshes and spline stops, ``iterate_states``): every row
starts from drive contact on both meshes and open splines, is solved, its states read off the
solution (each element: x = a_j u - e_j against +-c_j; a mesh's direction h_i, separation e_i and
half backlash, a spline stop's wind-up and clearance) and solved again with the new states until
they no longer change (at most ``max_iter`` solves, as ``solve_statics``). A
row left with no mesh in drive contact, or with both meshes open (the system is singular, where
``solve_statics`` fails too), gets status 3; one not settled, 4.

Each solve assembles the row's reduced 15 x 15 matrix K = K_fixed + sum_j k_j P_j from the
patterns' non-zero entries only (the springs touch a few DOFs each: about 60 entries in all, not
13 full 225-entry products), scales it symmetrically, D^-1/2 K D^-1/2 (the unknowns mix metres
and radians: springs of 1e3-1e11 in their units; the scaling makes the pivots comparable), and
solves it by LU with partial pivoting (as LAPACK's dgesv) and one step of iterative refinement. Rows are
independent and run in parallel (``prange``), so the result does not depend on the thread count.
Written in numba rather than numpy because the batched numpy form spent most of its time building
the stacked matrices (a dense (n, 13) x (13, 225) product) and in per-matrix LAPACK overhead:
100,000 rows took 0.2-0.5 s, this about 0.03 s.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit, prange


@njit(cache=True, inline="always")
def _lu_factor(K, piv):
    """K overwritten by its LU factors with partial pivoting (row c swapped with piv[c]); False if
    singular."""
    m = K.shape[0]
    for c in range(m):
        p = c
        big = abs(K[c, c])
        for r in range(c + 1, m):
            if abs(K[r, c]) > big:
                big = abs(K[r, c])
                p = r
        if big == 0.0:
            return False
        piv[c] = p
        if p != c:
            for j in range(m):
                K[c, j], K[p, j] = K[p, j], K[c, j]
        inv = 1.0 / K[c, c]
        for r in range(c + 1, m):
            lr = K[r, c] * inv
            K[r, c] = lr
            if lr != 0.0:
                for j in range(c + 1, m):
                    K[r, j] -= lr * K[c, j]
    return True


@njit(cache=True, inline="always")
def _lu_apply(K, piv, f):
    """f overwritten by the solution of A x = f, A the matrix whose ``_lu_factor`` K holds."""
    m = K.shape[0]
    for c in range(m):  # the row swaps first, in order (L holds the finally swapped rows)
        p = piv[c]
        if p != c:
            f[c], f[p] = f[p], f[c]
    for c in range(m):
        for r in range(c + 1, m):
            f[r] -= K[r, c] * f[c]
    for c in range(m - 1, -1, -1):
        s = f[c]
        for j in range(c + 1, m):
            s -= K[c, j] * f[j]
        f[c] = s / K[c, c]


@njit(cache=True, parallel=True)
def _iterate(Kf, pj, pr, pc, pv, f_fixed, f_tq, t_in, k_spring, sw_a, sw_k, sw_e, sw_c, n_mesh, max_iter, u, states,
             status):
    """The rows' piecewise-linear iteration over the switching elements j (meshes first, then the
    spline stops): direction a_j (m,) in the unknowns, stiffness k_j, separation e_j and clearance
    c_j per row (n, J). In state s_j != 0 an element adds k_j P_j to K (its pattern, coefficient
    index n_spring + j) and k_j (e_j + s_j c_j) a_j to f; its state is that of x = a_j . u - e_j
    against +-c_j."""
    n, m = u.shape
    nsp = k_spring.shape[1]
    nsw = sw_a.shape[0]
    for row in prange(n):
        K = np.empty((m, m))
        A = np.empty((m, m))
        f = np.empty(m)
        f0 = np.empty(m)
        r = np.empty(m)
        d = np.empty(m)
        g = np.empty(nsw)
        piv = np.empty(m, np.int64)
        params = np.empty(nsp + nsw)
        st = np.empty(nsw, np.int64)
        for j in range(nsw):
            st[j] = 1 if j < n_mesh else 0  # drive contact, stops open
        settled = False
        for _ in range(max_iter):
            closed = False
            for j in range(n_mesh):
                closed = closed or st[j] != 0
            if not closed:  # every mesh open: singular (solve_statics fails too)
                status[row] = 3
                settled = True
                break
            for j in range(nsp):
                params[j] = k_spring[row, j]
            for j in range(nsw):
                params[nsp + j] = sw_k[row, j] * (st[j] != 0)
                g[j] = sw_k[row, j] * (st[j] != 0) * (sw_e[row, j] + st[j] * sw_c[row, j])
            for i in range(m):
                for j in range(m):
                    K[i, j] = Kf[i, j]
            for q in range(pj.shape[0]):
                K[pr[q], pc[q]] += params[pj[q]] * pv[q]
            for i in range(m):
                d[i] = 1.0 / np.sqrt(K[i, i])
            for i in range(m):
                fi = f_fixed[i] + t_in[row] * f_tq[i]
                for j in range(nsw):
                    fi += g[j] * sw_a[j, i]
                f[i] = fi * d[i]
                for j in range(m):
                    K[i, j] *= d[i] * d[j]
            for i in range(m):
                f0[i] = f[i]
                for j in range(m):
                    A[i, j] = K[i, j]
            if not _lu_factor(K, piv):
                # a zero pivot: not reached with a mesh in contact (K is then positive definite);
                # the row is NaN and counted not settled rather than divided by zero
                for i in range(m):
                    u[row, i] = np.nan
                break
            _lu_apply(K, piv, f)
            # one step of iterative refinement on the scaled system: the residual of the LU's
            # solution, solved with the same factors, makes the solution accurate to the
            # rounding of the residual rather than of the elimination (the mesh forces of nearly
            # balanced halves differ in their last digits otherwise)
            for i in range(m):
                s = f0[i]
                for j in range(m):
                    s -= A[i, j] * f[j]
                r[i] = s
            _lu_apply(K, piv, r)
            for i in range(m):
                u[row, i] = d[i] * (f[i] + r[i])
            changed = False
            for j in range(nsw):
                x = -sw_e[row, j]
                for i in range(m):
                    x += sw_a[j, i] * u[row, i]
                c = sw_c[row, j]
                new = 1 if x > c else (-1 if x < -c else 0)
                changed = changed or new != st[j]
                st[j] = new
            if not changed:
                settled = True
                break
        if not settled:
            status[row] = 4
        for j in range(nsw):
            states[row, j] = st[j]


def iterate_states(a: Any, k_spring: np.ndarray, km: np.ndarray, e: np.ndarray, t_in: np.ndarray,
                   clearance: np.ndarray, spline: bool, max_iter: int = 20) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """The static solution of n rows: ring / groove springs ``k_spring`` (n, 9; N/m, N m/rad in the
    assembly's pattern order), mesh stiffness ``km`` (n, 2; N/m), unloaded separations ``e`` (n, 2;
    m), input torque ``t_in`` (n,; N m), spline clearance (n,; rad). Returns the outputs (n,) and the
    status (0 ok, 3 no drive contact, 4 not settled; ``webgear.physics.statics_batch.STATUS``).

    The switching elements are the assembly's meshes (direction h, k_m, e, half backlash) and,
    with ``spline``, its spline stops (the wind-up, the stop stiffness, no separation, the
    clearance): each element's parameters per row, its wiring (direction and pattern) the base's."""
    n, b, ks = len(t_in), a.half_backlash_m, a.spline_k_Nm_per_rad
    m = a.K_fixed.shape[0]
    n_mesh = a.h.shape[0]
    n_stop = a.spline_vec.shape[0] if spline else 0
    patterns = a.patterns[:a.patterns.shape[0] - (a.spline_vec.shape[0] - n_stop)]  # the used elements' patterns
    pj, pr, pc = np.nonzero(patterns)
    pv = patterns[pj, pr, pc]
    sw_a = np.concatenate([a.h, a.spline_vec[:n_stop]])
    sw_k = np.concatenate([km, np.full((n, n_stop), ks)], axis=1)
    sw_e = np.concatenate([e, np.zeros((n, n_stop))], axis=1)
    sw_c = np.concatenate([np.full((n, n_mesh), b), np.broadcast_to(np.asarray(clearance, float)[:, None], (n, n_stop))],
                          axis=1)
    u = np.zeros((n, m))
    states = np.zeros((n, n_mesh + n_stop), np.int8)
    status = np.zeros(n, np.int8)
    f64 = lambda v: np.ascontiguousarray(v, dtype=float)  # noqa: E731
    if n:
        _iterate(f64(a.K_fixed), pj.astype(np.int64), pr.astype(np.int64), pc.astype(np.int64), f64(pv),
                 f64(a.f_fixed), f64(a.f_per_torque), f64(t_in), f64(k_spring), f64(sw_a), f64(sw_k), f64(sw_e),
                 f64(sw_c), int(n_mesh), int(max_iter), u, states, status)
    contact = states[:, :n_mesh]
    engaged = np.zeros((n, a.spline_vec.shape[0]), np.int8)
    engaged[:, :n_stop] = states[:, n_mesh:]
    return _outputs(a, u, contact, engaged, status, km, e)


def _outputs(a: Any, u: np.ndarray, contact: np.ndarray, engaged: np.ndarray, status: np.ndarray,
             km: np.ndarray, e: np.ndarray) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """The static outputs of the solved rows ``u`` in their final states."""
    b = a.half_backlash_m
    status[(status == 0) & ~np.any(contact == 1, axis=1)] = 3
    # the mesh deflections h_i u, summed in one fixed order for every row: a BLAS product
    # rounds a row alone, in a block's tail or inside a block differently, and the deflections'
    # cancellation against the separations turned that into 1e-12 of a mesh force and 3e-6 of
    # a near-zero mean-load imbalance that depended on the batch (measured)
    delta = np.zeros((len(u), a.h.shape[0]))
    for j in range(u.shape[1]):
        delta += u[:, j, None] * a.h[:, j]
    F = km * (delta - e - contact * b) * (contact != 0)
    total = F.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        share = np.where(total[:, None] > 0, F / total[:, None], np.nan)
        imb = np.abs(F[:, 0] - F[:, 1]) / (0.5 * total)
    w = u[:, a.windup[:, 0]] - u[:, a.windup[:, 1]]
    out = {"static_mesh_force_1_N": F[:, 0], "static_mesh_force_2_N": F[:, 1],
           "static_mesh_share_1": share[:, 0], "static_mesh_share_2": share[:, 1],
           "static_mean_load_imbalance": imb,
           "static_mesh_contact_1": contact[:, 0].astype(float), "static_mesh_contact_2": contact[:, 1].astype(float),
           "static_spline_engaged_1": engaged[:, 0].astype(float), "static_spline_engaged_2": engaged[:, 1].astype(float),
           "static_ring_windup_1_rad": w[:, 0], "static_ring_windup_2_rad": w[:, 1],
           "static_mesh_deflection_1_m": delta[:, 0], "static_mesh_deflection_2_m": delta[:, 1],
           "static_pinion_axial_1_m": u[:, a.pinion_z[0]], "static_pinion_axial_2_m": u[:, a.pinion_z[1]]}
    return out, status
