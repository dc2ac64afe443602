"""The batched linear solves and the contact / spline state iteration of ``physics.statics_batch``.

The same piecewise-linear iteration as ``physics.dynamics.statics.solve_statics``: every row starts
from drive contact on both meshes and open splines, is solved, its states read off the solution
(mesh i: x = h_i u - e_i against +-b; spline i: wind-up against +-clearance) and solved again with
the new states -- only the rows whose states changed -- until no row changes (at most ``max_iter``
solves, as ``solve_statics``). A row left with no mesh in drive contact, or with both meshes open
(the system is singular, where ``solve_statics`` fails too), gets status 3; one not settled, 4.

Each solve stacks the rows' reduced 15 x 15 matrices K = K_fixed + sum_j k_j P_j (one matrix
product over the patterns) and calls ``numpy.linalg.solve`` on them in blocks, after a symmetric
Jacobi scaling D^-1/2 K D^-1/2 (the unknowns mix metres and radians: springs of 1e3-1e11 in their
units; the scaling makes the LU's pivots comparable and costs nothing).
"""

from __future__ import annotations

from typing import Any

import numpy as np


def _solve(a: Any, params: np.ndarray, force: np.ndarray, block: int) -> np.ndarray:
    """u (n, m) of K(params) u = force: params (n, J) the pattern weights.

    Blocks of rows run on one thread per core (numpy releases the GIL in its products and in the
    stacked LU solves), each block's BLAS on one thread (threadpoolctl, when installed: OpenBLAS's
    own threads only slow products this small). Each block is computed alone, so the result does
    not depend on the number of threads."""
    m = a.K_fixed.shape[0]
    P = a.patterns.reshape(len(a.patterns), m * m)
    u = np.empty_like(force)

    def run(s: int) -> None:
        p = params[s:s + block]
        K = (p @ P).reshape(-1, m, m)
        K += a.K_fixed
        d = 1.0 / np.sqrt(np.einsum("nii->ni", K))
        K *= d[:, :, None]
        K *= d[:, None, :]
        u[s:s + block] = d * np.linalg.solve(K, (force[s:s + block] * d)[..., None])[..., 0]

    starts = range(0, len(force), block)
    threads = min(len(starts), _cores())
    if threads <= 1:
        for s in starts:
            run(s)
        return u
    from concurrent.futures import ThreadPoolExecutor
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - scikit-learn brings it; without it BLAS keeps its threads
        from contextlib import nullcontext as threadpool_limits  # type: ignore[assignment]
    with threadpool_limits(1, user_api="blas"), ThreadPoolExecutor(threads) as pool:
        list(pool.map(run, starts))
    return u


def _cores() -> int:
    import os
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def iterate_states(a: Any, k_spring: np.ndarray, km: np.ndarray, e: np.ndarray, t_in: np.ndarray,
                   clearance: np.ndarray, spline: bool, block: int = 4096,
                   max_iter: int = 20) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """The static solution of n rows: ring / groove springs ``k_spring`` (n, 9; N/m, N m/rad in the
    assembly's pattern order), mesh stiffness ``km`` (n, 2; N/m), unloaded separations ``e`` (n, 2;
    m), input torque ``t_in`` (n,; N m), spline clearance (n,; rad). Returns the outputs (n,) and the
    status (0 ok, 3 no drive contact, 4 not settled; ``physics.statics_batch.STATUS``)."""
    n, b, ks = len(t_in), a.half_backlash_m, a.spline_k_Nm_per_rad
    contact = np.ones((n, 2), np.int8)
    engaged = np.zeros((n, 2), np.int8)
    u = np.zeros((n, a.K_fixed.shape[0]))
    status = np.zeros(n, np.int8)
    active = np.arange(n)
    for _ in range(max_iter):
        dead = np.all(contact[active] == 0, axis=1)  # both meshes open: singular (solve_statics fails too)
        status[active[dead]] = 3
        active = active[~dead]
        if active.size == 0:
            break
        c, s = contact[active], engaged[active]
        on = c != 0
        params = np.concatenate([k_spring[active], km[active] * on, ks * (s != 0)], axis=1)
        f = a.f_fixed + t_in[active, None] * a.f_per_torque
        f = f + ((km[active] * on * (e[active] + c * b)) @ a.h)
        f = f + ((s * (ks * clearance[active])[:, None]) @ a.spline_vec)
        ua = _solve(a, params, f, block)
        u[active] = ua
        x = ua @ a.h.T - e[active]
        nc = np.where(x > b, 1, np.where(x < -b, -1, 0)).astype(np.int8)
        w = ua[:, a.windup[:, 0]] - ua[:, a.windup[:, 1]]
        cl = clearance[active, None]
        ne = (np.where(w > cl, 1, np.where(w < -cl, -1, 0)) if spline else np.zeros_like(w)).astype(np.int8)
        changed = np.any(nc != c, axis=1) | np.any(ne != s, axis=1)
        contact[active], engaged[active] = nc, ne
        active = active[changed]
    else:
        status[active] = 4
    status[(status == 0) & ~np.any(contact == 1, axis=1)] = 3
    delta = u @ a.h.T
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
