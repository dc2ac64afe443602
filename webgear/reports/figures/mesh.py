"""Mesh stiffness and transmission error of both halves over two mesh periods."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from webgear.physics.errors import InputError, Problem
from webgear.physics.fileio import atomic_output, output_problem


def plot_mesh(mesh, path: str | Path, overwrite: bool = False) -> Path:
    """Write a PNG of k(t) and TE(t) of both halves (series and LTCA samples) to ``path``.

    ``mesh`` is a ``webgear.physics.mesh.stiffness.HerringboneMesh``. The abscissa is time in mesh
    periods (phi / 2 pi of half 1); stiffness along the normal line of action in N/um, TE in um.
    """
    path = Path(path)
    problem = output_problem(path, force=overwrite)   # before the drawing (atomic_output checks again when writing)
    if problem:
        raise InputError(Problem("--plot", str(path), problem))
    fig = Figure(figsize=(8.0, 6.0), constrained_layout=True)
    ax_k, ax_t = fig.subplots(2, 1, sharex=True)
    t = np.linspace(0.0, 2.0, 801)
    for h, colour in zip(mesh.halves, ("tab:blue", "tab:red")):
        label = f"half {h.half}" + (f" (phase {h.phase:.3f})" if h.half == 2 else "")
        ax_k.plot(t, h.stiffness(2 * np.pi * t) / 1e6, color=colour, lw=1.4, label=label)
        ax_t.plot(t, h.te(2 * np.pi * t) * 1e6, color=colour, lw=1.4, label=label)
        # samples of this half at global time: own tau = t + phase
        ts = (h.position - h.phase) % 1.0
        for shift in (0.0, 1.0):
            ax_k.plot(ts + shift, h.stiffness_N_per_m / 1e6, ".", color=colour, ms=3)
            ax_t.plot(ts + shift, h.te_m * 1e6, ".", color=colour, ms=3)
    h1 = mesh.halves[0]
    ax_k.axhline(h1.iso6336_N_per_m / 1e6, color="k", ls="--", lw=0.8, label="ISO 6336 c_gamma_alpha b (normal)")
    ax_k.set_ylabel("mesh stiffness, normal line [N/um]")
    ax_t.set_ylabel("loaded static TE, normal line [um]")
    ax_t.set_xlabel("time [mesh periods]")
    ax_k.set_title(f"LTCA, n_k = {h1.n_harmonics} harmonics from {h1.position.size} positions, "
                   f"F_n = {h1.load_N:.0f} N per half")
    for ax in (ax_k, ax_t):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best", framealpha=0.9)
    with atomic_output(path, overwrite, field="--plot", suffix=".png") as tmp:
        fig.savefig(tmp, dpi=130)
    return path
