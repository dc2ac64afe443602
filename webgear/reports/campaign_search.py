"""The search section's figures, drawn from stored records (``webgear.optimize.report_records``):
each search study's optimisation history, parallel coordinates, parameter importances (and its
Pareto front when it has two objectives), and the Sobol' indices of the objective.

Nothing is computed here: the importances (fANOVA) and the Sobol' indices (SALib on the
surrogate) were computed by ``webgear.optimize.report_data`` and stored in the run folder.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

from webgear.optimize.report_records import SobolRecord, StudyTable, TrialRow


def _style(fig: Figure) -> Figure:
    for a in fig.axes:
        a.title.set_fontsize(9)
        a.tick_params(labelsize=7)
        a.xaxis.label.set_fontsize(8)
        a.yaxis.label.set_fontsize(8)
        a.grid(alpha=0.3)
    return fig


def _complete(st: StudyTable) -> list[TrialRow]:
    return [t for t in st.trials if t.state == "complete" and t.values and t.values[0] is not None]


def history_figure(st: StudyTable, label: str) -> Figure:
    """The predicted objective of each complete trial and the best so far."""
    done = _complete(st)
    x = np.array([t.number for t in done])
    y = np.array([t.values[0] for t in done], float)
    fig = Figure(figsize=(6.5, 3.4), constrained_layout=True)
    ax = fig.subplots()
    ax.plot(x, y, ".", ms=3, color="tab:blue", label="trial", rasterized=len(x) > 200)
    if len(y):
        ax.step(x, np.minimum.accumulate(y), where="post", color="tab:red", lw=1.0, label="best so far")
    ax.set_xlabel("trial number (-)")
    ax.set_ylabel(f"{label} (-)")
    ax.set_title(f"optimisation history: {st.name}")
    ax.legend(fontsize=7)
    return _style(fig)


def parallel_figure(st: StudyTable, label: str) -> Figure:
    """Each complete trial's parameters (numeric ones scaled to their range, a categorical one
    by level), one line per trial coloured by its predicted objective."""
    done = _complete(st)
    names = sorted({k for t in done for k in t.params})
    cols = []
    ticks = []
    for n in names:
        vals = [t.params.get(n) for t in done]
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
            a = np.array(vals, float)
            lo, hi = float(np.min(a)), float(np.max(a))
            cols.append((a - lo) / (hi - lo) if hi > lo else np.full(len(a), 0.5))
            ticks.append(f"{n} [{lo:.3g}, {hi:.3g}]")
        else:
            levels = sorted({str(v) for v in vals})
            cols.append(np.array([levels.index(str(v)) / max(len(levels) - 1, 1) for v in vals], float))
            ticks.append(f"{n} ({len(levels)} levels)")
    fig = Figure(figsize=(6.5, 4.2), constrained_layout=True)
    ax = fig.subplots()
    if done and names:
        y = np.array([t.values[0] for t in done], float)
        Y = np.column_stack(cols)
        norm = (y - y.min()) / (np.ptp(y) or 1.0)
        import matplotlib
        cmap = matplotlib.colormaps["viridis_r"]
        for i in np.argsort(-y):
            ax.plot(range(len(names)), Y[i], color=cmap(norm[i]), lw=0.5, alpha=0.6, rasterized=True)
        sm = matplotlib.cm.ScalarMappable(cmap=cmap, norm=matplotlib.colors.Normalize(y.min(), y.max()))
        fig.colorbar(sm, ax=ax, label=f"{label} (-)")
    ax.set_xticks(range(len(names)), ticks, fontsize=5.5, rotation=40, ha="right", rotation_mode="anchor")
    ax.set_ylabel("position in the trials' range (-)")
    ax.set_title(f"parallel coordinates: {st.name}")
    return _style(fig)


def importance_figure(st: StudyTable, label: str) -> Figure:
    """The stored fANOVA importances of the predicted objective, largest first."""
    imp = dict(st.importances or {})
    names = sorted(imp, key=imp.get)
    fig = Figure(figsize=(6.5, min(8.0, 1.0 + 0.3 * len(names))), constrained_layout=True)
    ax = fig.subplots()
    ax.barh(range(len(names)), [imp[n] for n in names], color="tab:blue")
    ax.set_yticks(range(len(names)), names, fontsize=7)
    ax.set_xlabel(f"importance for the predicted {label} (fANOVA, -)")
    ax.set_title(f"parameter importances: {st.name}")
    return _style(fig)


def pareto_figure(st: StudyTable) -> Figure:
    """The predicted objectives of every complete trial, the non-dominated ones marked."""
    pts = np.array([t.values[:2] for t in _complete(st) if len(t.values) > 1 and None not in t.values[:2]], float)
    fig = Figure(figsize=(6.5, 3.4), constrained_layout=True)
    ax = fig.subplots()
    if len(pts):
        front = np.array([not np.any(np.all(pts <= p, axis=1) & np.any(pts < p, axis=1)) for p in pts])
        ax.plot(pts[~front, 0], pts[~front, 1], ".", ms=3, color="0.6", label="trial")
        ax.plot(pts[front, 0], pts[front, 1], "o", ms=4, color="tab:red", label="Pareto front")
        ax.legend(fontsize=7)
    ax.set_xlabel("objective 1 (-)")
    ax.set_ylabel("objective 2 (-)")
    ax.set_title(f"Pareto front: {st.name}")
    return _style(fig)


def study_figures(st: StudyTable, objective_label: str) -> list[tuple[str, Any]]:
    """(caption, Figure) for a search study: history, parallel coordinates, importances, and the
    Pareto front when it has two or more objectives. A view that cannot be drawn for this study
    comes back as (its reason, None)."""
    out: list[tuple[str, Any]] = []
    if not _complete(st):
        return [(f"Study {st.name}: no complete trial to draw.", None)]
    if st.n_objectives > 1:
        out.append(("Pareto front of the search (predicted objectives of every complete trial).", pareto_figure(st)))
    out.append((f"Optimisation history of study {st.name}: {objective_label} predicted by the surrogate per trial, "
                "and the best so far.", history_figure(st, objective_label)))
    out.append((f"Parallel coordinates of study {st.name}: every complete trial's parameters, coloured by its "
                f"predicted {objective_label}.", parallel_figure(st, objective_label)))
    caption = f"Parameter importances (fANOVA) for the predicted {objective_label} in study {st.name}."
    if st.importances:
        out.append((caption, importance_figure(st, objective_label)))
    else:
        out.append((f"{caption.split(' for ')[0]}: not drawn ({st.importances_note or 'none stored'}).", None))
    return out


def sobol_figure(s: SobolRecord, objective_label: str) -> Figure:
    """Bars of S1 and ST per variable, sorted by ST, with their confidence half-widths."""
    ST, S1 = np.asarray(s.ST, float), np.asarray(s.S1, float)
    order = np.argsort(ST)[::-1]
    names = [s.names[i] for i in order]
    y = np.arange(len(names))
    fig = Figure(figsize=(6.5, min(8.0, 1.0 + 0.3 * len(names))), constrained_layout=True)
    ax = fig.subplots()
    ax.barh(y - 0.2, ST[order], 0.4, xerr=np.asarray(s.ST_conf, float)[order], color="tab:red", alpha=0.8,
            label="total index S_T", error_kw={"lw": 0.6})
    ax.barh(y + 0.2, S1[order], 0.4, xerr=np.asarray(s.S1_conf, float)[order], color="tab:blue", alpha=0.8,
            label="first-order index S_1", error_kw={"lw": 0.6})
    ax.set_yticks(y, names, fontsize=7)
    ax.invert_yaxis()
    ax.axvline(0, color="k", lw=0.6)
    ax.set_xlabel(f"Sobol' index of the predicted {objective_label} (-)")
    ax.grid(alpha=0.3, axis="x")
    ax.legend(fontsize=7, loc="lower right")
    return fig
