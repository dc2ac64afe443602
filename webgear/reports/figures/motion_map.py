"""The motion map (``webgear.physics.motion_map``) drawn: one panel per case, speed against power
(log), each point coloured by its motion label; a ring marks a point where different starts end
in different motions (coexisting attractors)."""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from .dynamics import save_png

COLOURS = {"period-1": "tab:green", "quasi-periodic": "tab:orange", "chaotic": "tab:red",
           "not settled": "tab:gray", "none": "black"}
"""Label colours; period-n (n > 1) is blue."""


def _colour(label: str) -> str:
    return COLOURS.get(label, "tab:blue" if label.startswith("period-") else "tab:purple")


def plot_motion_map(mm, path: str | Path, overwrite: bool = False) -> Path:
    """Draw ``mm`` (a ``MotionMap``) to the PNG ``path``."""
    from webgear.physics.motion_map import regions
    fin = mm.final()
    cases = list(dict.fromkeys(r["case"] for r in fin))
    cols = min(4, len(cases))
    rows = (len(cases) + cols - 1) // cols
    fig = Figure(figsize=(3.2 * cols + 1.0, 2.8 * rows + 0.6), constrained_layout=True)
    axes = fig.subplots(rows, cols, squeeze=False, sharex=True, sharey=True)
    coexist = {(r["case"], c["speed_rpm"], c["power_kW"]) for r in regions(mm) for c in r["coexisting"]}
    seen: dict[str, str] = {}
    for k, name in enumerate(cases):
        ax = axes[k // cols][k % cols]
        pts = [r for r in fin if r["case"] == name]
        for r in pts:
            lab = r["motion"] if r["status"] != "failed" else "none"
            ax.scatter(r["speed_rpm"] / 1000, r["power_kW"], s=22, color=_colour(lab),
                       marker="x" if lab == "none" else "o", linewidths=0.8)
            seen.setdefault(lab, _colour(lab))
            if (name, r["speed_rpm"], r["power_kW"]) in coexist:
                ax.scatter(r["speed_rpm"] / 1000, r["power_kW"], s=90, facecolors="none", edgecolors="black", lw=0.8)
        ax.set_yscale("log")
        ax.set_title(name, fontsize=9)
        ax.grid(alpha=0.3)
    for k in range(len(cases), rows * cols):
        axes[k // cols][k % cols].set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("speed, 1000 rpm")
    for row in axes:
        row[0].set_ylabel("power, kW")
    handles = [axes[0][0].scatter([], [], color=c, marker="x" if lab == "none" else "o",
                                  label="failed" if lab == "none" else lab) for lab, c in seen.items()]
    handles.append(axes[0][0].scatter([], [], s=90, facecolors="none", edgecolors="black", label="starts disagree"))
    fig.legend(handles=handles, loc="outside lower center", ncol=min(6, len(handles)), fontsize=8)
    return save_png(fig, path, overwrite)
