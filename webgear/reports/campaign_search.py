"""The search section's figures: optuna's own matplotlib views of each search study, and the
global sensitivity of the objective (Sobol' indices computed on the surrogate).

Sobol' indices: SALib's Saltelli/Jansen estimators (``SALib.sample.sobol``, ``SALib.analyze.sobol``)
-- the reference implementation the literature checks against, with bootstrap confidence
intervals, rather than a home-grown estimator that would need its own validation. The sample is
taken in the unit cube of the last search's box (log variables uniform in their log, a
categorical variable by level: the cube's coordinate cut into equal parts); the model is the
campaign's reduced objective (e.g. the worst imbalance over the timing-error band) predicted by
the surrogate over the whole box. An unbuildable design (the ring does not fit, a radial-path
rule broken: the exact part says so before any prediction) has no prediction; as the search
rejects it, it counts as the worst buildable point of the sample, so the indices measure what
decides the objective, buildability included (the buildable fraction is reported beside them).
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np
from matplotlib.figure import Figure

SOBOL_BASE_POINTS = 256
"""Saltelli base sample N (a power of two): N (D + 2) candidates, each at every band scenario."""


def _optuna_fig(plot: Any, *args: Any, size: tuple[float, float] = (6.5, 3.6), **kw: Any) -> Figure:
    """An optuna.visualization.matplotlib view as a Figure (its experimental warning silenced:
    the views are the report's, and their API is optuna's to change)."""
    import matplotlib
    import optuna
    # rc_context: optuna's views switch matplotlib to its 'ggplot' style globally; it stays theirs
    with warnings.catch_warnings(), matplotlib.rc_context():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        ax = plot(*args, **kw)
    ax0 = np.atleast_1d(ax).ravel()[0]
    fig = ax0.figure
    fig.set_size_inches(*size)
    for a in fig.axes:
        for c in a.collections:   # the parallel coordinates' hundreds of lines: an inline image
            c.set_rasterized(True)
        a.title.set_fontsize(9)
        a.tick_params(labelsize=7)
        a.xaxis.label.set_fontsize(8)
        a.yaxis.label.set_fontsize(8)
        if a.get_legend() is not None:
            for t in a.get_legend().get_texts():
                t.set_fontsize(7)
    return fig


def study_figures(study: Any, objective_label: str) -> list[tuple[str, Any]]:
    """(caption, Figure) for a search study: history, parallel coordinates, importances, and the
    Pareto front when it has two or more objectives. A view optuna cannot draw for this study
    comes back as (its reason, None)."""
    import optuna.visualization.matplotlib as ovm
    out: list[tuple[str, Any]] = []
    multi = len(study.directions) > 1
    views = []
    if multi:
        views.append(("Pareto front of the search (predicted objectives of every complete trial).",
                      ovm.plot_pareto_front, {}))
    target = (lambda t: t.values[0]) if multi else None
    views += [
        (f"Optimisation history of study {study.study_name}: {objective_label} predicted by the surrogate per "
         "trial, and the best so far.", ovm.plot_optimization_history, {"target": target, "target_name": objective_label}),
        (f"Parallel coordinates of study {study.study_name}: every complete trial's parameters, coloured by its "
         f"predicted {objective_label}.", ovm.plot_parallel_coordinate,
         {"target": target, "target_name": objective_label}),
        (f"Parameter importances (fANOVA) for the predicted {objective_label} in study {study.study_name}.",
         ovm.plot_param_importances, {"target": target, "target_name": objective_label}),
    ]
    for caption, plot, kw in views:
        kw = {k: v for k, v in kw.items() if not (k == "target" and v is None)}
        try:
            size = (6.5, 4.2) if plot is ovm.plot_parallel_coordinate else (6.5, 3.4)
            out.append((caption, _optuna_fig(plot, study, size=size, **kw)))
        except Exception as err:  # e.g. too few complete trials for importances
            out.append((f"{caption.split(':')[0]}: not drawn ({type(err).__name__}: {err}).", None))
    return out


def _from_unit(u: np.ndarray, dists: dict[str, Any]) -> list[dict[str, Any]]:
    """Candidates from points of the unit cube (one column per distribution)."""
    import optuna.distributions as od
    cols: dict[str, list[Any]] = {}
    for j, (name, d) in enumerate(dists.items()):
        x = np.clip(u[:, j], 0.0, 1.0)
        if isinstance(d, od.CategoricalDistribution):
            idx = np.minimum((x * len(d.choices)).astype(int), len(d.choices) - 1)
            cols[name] = [d.choices[i] for i in idx]
        elif getattr(d, "log", False):
            cols[name] = list(np.exp(math.log(d.low) + x * (math.log(d.high) - math.log(d.low))))
        else:
            v = d.low + x * (d.high - d.low)
            cols[name] = list(np.round(v).astype(int)) if isinstance(d, od.IntDistribution) else list(v)
    n = len(u)
    return [{k: cols[k][i] for k in dists} for i in range(n)]


def sobol_indices(problem: Any, surrogate: Any, n_base: int = SOBOL_BASE_POINTS, seed: int = 0) -> dict[str, Any]:
    """First-order and total Sobol' indices (with 95 % confidence half-widths) of the predicted
    objective over the search box (see the module docstring)."""
    from SALib.analyze import sobol as analyze
    from SALib.sample import sobol as sample
    dists = {k: d for k, d in problem.distributions().items()
             if not (hasattr(d, "choices") and len(d.choices) < 2)}
    names = list(dists)
    salib = {"num_vars": len(names), "names": names, "bounds": [[0.0, 1.0]] * len(names)}
    u = sample.sample(salib, n_base, calc_second_order=False, scramble=True, seed=seed)
    cands = _from_unit(u, dists)
    ev = problem.evaluate_surrogate(surrogate, cands)
    y = np.asarray(ev.objectives[:, 0], float)
    finite = np.isfinite(y)
    if not finite.all():  # an unbuildable design has no prediction: it counts as the worst buildable one
        y = np.where(finite, y, np.max(y[finite]) if finite.any() else 0.0)
    res = analyze.analyze(salib, y, calc_second_order=False, print_to_console=False, seed=seed)
    return {"names": names, "S1": np.asarray(res["S1"]), "S1_conf": np.asarray(res["S1_conf"]),
            "ST": np.asarray(res["ST"]), "ST_conf": np.asarray(res["ST_conf"]), "n_candidates": len(cands),
            "n_scenarios": len(problem.scenarios), "buildable_fraction": float(np.mean(ev.buildable)),
            "feasible_fraction": float(np.mean(ev.feasible)), "non_finite": int((~finite).sum()),
            "mean": float(np.mean(y)), "std": float(np.std(y))}


def sobol_figure(s: dict[str, Any], objective_label: str) -> Figure:
    """Bars of S1 and ST per variable, sorted by ST, with their confidence half-widths."""
    order = np.argsort(s["ST"])[::-1]
    names = [s["names"][i] for i in order]
    y = np.arange(len(names))
    fig = Figure(figsize=(6.5, min(8.0, 1.0 + 0.3 * len(names))), constrained_layout=True)
    ax = fig.subplots()
    ax.barh(y - 0.2, s["ST"][order], 0.4, xerr=s["ST_conf"][order], color="tab:red", alpha=0.8,
            label="total index S_T", error_kw={"lw": 0.6})
    ax.barh(y + 0.2, s["S1"][order], 0.4, xerr=s["S1_conf"][order], color="tab:blue", alpha=0.8,
            label="first-order index S_1", error_kw={"lw": 0.6})
    ax.set_yticks(y, names, fontsize=7)
    ax.invert_yaxis()
    ax.axvline(0, color="k", lw=0.6)
    ax.set_xlabel(f"Sobol' index of the predicted {objective_label} (-)")
    ax.grid(alpha=0.3, axis="x")
    ax.legend(fontsize=7, loc="lower right")
    return fig
