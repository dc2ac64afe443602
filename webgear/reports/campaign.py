"""The campaign report: ``campaign_report(run_dir) -> Document`` from a campaign run folder
(``webgear campaign run``), rendered by ``webgear.reports.render``; ``webgear report campaign RUN_DIR``.

Sections: the answer (the recommended design against the baseline and the best material, the
objective predicted and verified, the limits and their margins, one comparison figure), the
problem, the data, the surrogate, the search, verification, the recommended design, provenance.

Everything is read from the run folder (``webgear.reports.campaign_data``): the campaign's own
files, and the records ``webgear.optimize.report_data`` computed from them and stored there (the
search problem's tables, the Sobol' indices of the objective on the surrogate, the baseline and
recommended designs' full-model series and speed sweep). Nothing here builds or solves a model,
makes a search problem or samples: a record that is not stored is named in its section, and
``webgear report campaign`` computes the missing ones before it renders. Numbers carry units in
the table headers (SI, degrees and rpm where people read them).
"""

from __future__ import annotations

import time
from collections import Counter
from pathlib import Path
from typing import Any, Callable

import numpy as np

from webgear.optimize.report_records import ProblemTables

from . import campaign_figs as F
from .campaign_answer import answer_section
from .campaign_data import MAKE_IT, RunRecords, load_run
from .campaign_tables import provenance_section, recommended_section, verification_section
from .document import Document, Figure, Section, Table


def campaign_report(run_dir: str | Path, *, sobol: bool = True, full_model: bool = True,
                    progress: Callable[[str], None] | None = None) -> Document:
    """The report of the campaign run in ``run_dir`` (see the module docstring), from its files
    and stored records alone.

    Parameters
    ----------
    run_dir : str or Path
        A campaign run folder (manifest.json, campaign.json, baseline.json, ...).
    sobol : bool
        Show the stored Sobol' indices.
    full_model : bool
        Show the stored full-model histories, spectra and speed sweep of the designs.
    progress : callable or None
        Called with the name of each section as its building starts (the CLI prints it).
    """
    t0 = time.perf_counter()
    say = progress or (lambda what: None)
    say("reading the run folder")
    R = load_run(run_dir)
    spec = R.spec
    doc = Document(title=f"Design campaign '{spec.name}'",
                   subtitle=f"{spec.description} -- run folder {R.path.name}, status: {R.status}")
    builders: list[tuple[str, Callable[[], Section]]] = [
        ("the answer", lambda: answer_section(R)),
        ("the problem", lambda: problem_section(R)), ("the data", lambda: data_section(R)),
        ("the surrogate's quality", lambda: surrogate_section(R)),
        ("the search" + (" and its Sobol' indices" if sobol else ""), lambda: search_section(R, sobol)),
        ("the verification", lambda: verification_section(R)),
        ("the recommended design", lambda: recommended_section(R, full_model)),
        ("the provenance", lambda: provenance_section(R))]
    doc.sections = []
    for what, build in builders:
        say(what)
        doc.sections.append(build())
    doc.provenance = _provenance(R, time.perf_counter() - t0)
    return doc


def _provenance(R: RunRecords, build_s: float) -> dict[str, Any]:
    m = R.manifest
    out: dict[str, Any] = {f"{k} version" if k != "git" else "git revision": v for k, v in m.get("versions", {}).items()}
    out.update({f"machine {k}": v for k, v in m.get("machine", {}).items()})
    out.update({"campaign": R.spec.name, "campaign digest": m.get("campaign_digest"), "created": m.get("created"),
                "seed": R.spec.seed, "quick budgets": bool(R.saved.get("quick")),
                "from scratch": bool(R.saved.get("from_scratch")), "surrogate": R.surrogate_source,
                "report sections built in (s)": round(build_s, 1)})
    return out


# --- 1. the problem -------------------------------------------------------------------------

def _bound_rows(R: RunRecords) -> list[list[Any]]:
    if R.tables is None:
        return []
    return [[b.name, b.scale, b.levels, b.low, b.high, b.unit] for b in R.tables.bounds]


_LIMIT_UNITS = {"shear_safety_factor": "-", "max_windup_deg": "deg", "ring_fits": "-", "spline_free": "-"}


def problem_section(R: RunRecords) -> Section:
    """Section 1 of the campaign report, "The problem": the campaign, objective, bands, sampler and
    verification, and tables of the last search's design space, the constraints and the budgets."""
    spec, b = R.spec, R.spec.budget
    o = spec.objective
    bands = "; ".join(f"{x.variable} over [{x.low:g}, {x.high:g}] at {x.points} points" for x in o.bands) or "none"
    cons = [[k, "exact", ">=" if k == "shear_safety_factor" else ("<=" if k.startswith("max") else "holds"),
             v if not isinstance(v, bool) else ("required" if v else "not required"), _LIMIT_UNITS.get(k, "-")]
            for k, v in vars(spec.constraints.exact).items()]
    cons += [[c.name, f"learned (prediction {'-' if c.sense == '<=' else '+'} {spec.constraints.k_std:g} std)", c.sense,
              c.limit, "-"] for c in spec.constraints.learned]
    budget = [[k, v] for k, v in vars(b).items()]
    box: Any = (Table(["variable", "scale", "levels", "low", "high", "unit"], _bound_rows(R),
                      "Design space of the last search (its bounds; a refinement round narrows them to a trust "
                      "region).") if R.tables is not None else
                f"The design space of the last search is not stored in the run folder: {MAKE_IT}.")
    return Section("problem", "The problem", [
        f"Campaign '{spec.name}': {spec.description}. Base design '{spec.base_design}', design space "
        f"'{spec.space}'. Objective: {o.kind} {o.output} (minimised); bands: {bands}"
        + (f"; secondary objective {o.secondary}" if o.secondary else "") + ". "
        f"Sampler {spec.sampler.name}, seed {spec.seed}; candidates verified with the full model and "
        f"{spec.verification.bearing} bearings (disagreement beyond {spec.verification.z:g} std). "
        + ("The run used the --quick budgets (a smoke run, not a design decision). " if R.saved.get("quick") else ""),
        box,
        Table(["constraint", "kind", "sense", "limit", "unit"], cons,
              "Constraints: exact ones are computed from the design (ring formulas), learned ones from the surrogate "
              "with its uncertainty margin."),
        Table(["budget", "value"], budget, "Budgets as run (counts; tolerance in the objective's unit)."),
    ])


# --- 2. the data ----------------------------------------------------------------------------

def data_section(R: RunRecords) -> Section:
    """Section 2, "The data": the counts of the surrogate's training data (shipped) or of the campaign's data
    sets, the verified points by status and motion with the failed ones, the search trials by outcome, and the
    coverage of the search box."""
    blocks: list[Any] = []
    T = R.tables
    sur = T.surrogate if T is not None else {}
    q, info = sur.get("quality") or {}, sur.get("train_info") or {}
    if R.surrogate_source == "shipped":
        blocks.append("The campaign searched on the shipped response surrogate, so it made no full-model data set of "
                      "its own: the shipped model's training data is not in the run folder. Its counts, from the "
                      "model's own training and quality records, are in the table below.")
        rows = [["training points", info.get("n_points")], ["regression points (ok, period-1)", info.get("n_regression")],
                ["classifier points", info.get("n_classifier")], ["infeasible (exact part)", info.get("n_infeasible")]]
        rows += [[f"class '{k}'", v] for k, v in (info.get("class_counts") or {}).items()]
        rows += [["held-out test points", q.get("n_test")], ["held-out ok period-1", (q.get("period_1") or {}).get("n")]]
        blocks.append(Table(["shipped surrogate's data", "count (points)"], rows,
                            f"Training and test data of the shipped surrogate (data set "
                            f"'{sur.get('data_name', '?')}', test '{q.get('test_data', '?')}')."))
    for name, counts in (T.datasets.items() if T is not None else ()):
        blocks.append(Table(["data set", "status", "points"], [[name, k, v] for k, v in counts.items()],
                            f"Full-model points of the campaign's data set {name} by status."))
    if R.verified_points is not None and len(R.verified_points):
        vp = R.verified_points
        rows = [[src, st, mo or "-", int(n)] for (src, st, mo), n in
                vp.groupby(["source", "status", "motion"], dropna=False).size().items()]
        blocks.append(Table(["source", "status", "motion", "points"], rows,
                            "The campaign's verified (candidate, scenario) points, full model with "
                            f"{R.spec.verification.bearing} bearings, by status and motion."))
        errs = vp[vp["error"].astype(str) != ""]
        if len(errs):
            blocks.append(Table(["source", "error", "points"], [[s, e, int(n)] for (s, e), n in
                                                                errs.groupby(["source", "error"]).size().items()],
                                "Failed full-model points and their reasons."))
    if T is None:
        blocks.append(f"The data sets' counts, the search trials and the coverage of the search box are not stored "
                      f"in the run folder: {MAKE_IT}.")
        return Section("data", "The data", blocks)
    blocks += _trial_reasons(T)
    sets = {k: np.array([[np.nan if x is None else x for x in p] for p in v], float).reshape(len(v), len(T.variables))
            for k, v in T.coverage.items()}
    if sets:
        blocks.append(Figure(F.coverage(sets, list(T.variables)),
                             "Coverage of the search box: every searched variable's range (0 = low bound, 1 = high "
                             "bound; a categorical variable by its level index) with the position of each trial, data "
                             "point and verified point."))
    return Section("data", "The data", blocks)


def _trial_reasons(T: ProblemTables) -> list[Any]:
    rows = []
    for st in T.studies:
        states = Counter(t.state for t in st.trials)
        kinds = Counter(t.outcome for t in st.trials if t.state == "complete")
        rows += [[st.name, f"state {k}", v] for k, v in sorted(states.items())]
        rows += [[st.name, k, v] for k, v in kinds.most_common()]
    if not rows:
        return []
    return [Table(["study", "outcome (predicted; broken rules)", "trials"], rows,
                  "Search trials by state, and the complete ones by the rules their prediction broke "
                  "('feasible': none; several rules: all of them).")]


# --- 3. the surrogate -----------------------------------------------------------------------

def surrogate_section(R: RunRecords) -> Section:
    """Section 3, "The surrogate": where it came from, its held-out headline errors against their targets,
    its parity, residual, calibration, learning-curve and confusion figures, and the parity of the campaign's
    verified points."""
    sur = R.tables.surrogate if R.tables is not None else {}
    q = sur.get("quality") or {}
    blocks: list[Any] = []
    if R.tables is None:
        blocks.append(f"The surrogate's quality record is not stored in the run folder: {MAKE_IT}.")
    if R.surrogate_source == "shipped":
        blocks.append("The campaign used the shipped response surrogate (its space and base design are the "
                      "campaign's). The parity, residual, calibration, learning-curve and confusion figures are from "
                      "the quality record shipped inside that model, measured on its own held-out data set; the "
                      "campaign's verified points follow as a parity plot of their own.")
    elif R.surrogate_source == "balance":
        outs = (q.get("headline") or {}).get("outputs") or {}
        blocks.append("The campaign searched on its own harmonic balance with a Gaussian-process correction fit on "
                      "its full-model points and refit every round (docs/optimize_search_model.md). The last fit's "
                      "calibration, by a 4-fold cross-validation by design, follows; the campaign's verified points, "
                      "below, are its test.")
        blocks.append(Table(["output", "points", "trusted", "std scale (trusted)", "std scale (flagged)",
                             "within 2 std (cross-validated)"],
                            [[k, v.get("points"), v.get("trusted"), (v.get("std_scale") or {}).get("trusted"),
                              (v.get("std_scale") or {}).get("flagged"), v.get("cv_within_2_std")]
                             for k, v in outs.items()],
                            "The correction of each output the campaign needs: the factor its GP std is scaled by "
                            "so that 95 % of the held-out z-scores lie within 2 std, per group."))
    else:
        blocks.append(f"The campaign trained its own surrogate ({R.surrogate_source}) on its full-model points. "
                      + ("Its quality record follows." if q.get("parity") else
                         "It carries no held-out quality record: the campaign's verified points, below, are its test."))
    head = (q.get("headline") or {}) if R.surrogate_source != "balance" else {}
    if head:
        from webgear.surrogates.response_quality import TARGETS
        blocks.append(Table(["headline error (95th percentile)", "value (-)", "target (-)", "meets"],
                            [[k, v, TARGETS.get(k), (q.get("meets") or {}).get(k)] for k, v in head.items()],
                            "Held-out headline errors: absolute for the imbalance, relative for DLC, LSC and RMS "
                            "acceleration, on the ok period-1 points."))
    if q.get("parity"):
        blocks.append(Figure(F.parity(q["parity"]), "Parity of each output on held-out points (surrogate mean "
                                                    "against the full model; line: y = x)."))
        blocks.append(Figure(F.residuals(q["parity"]), "Standardised residuals on held-out points against the "
                                                       "standard normal a calibrated surrogate follows."))
    if q.get("calibration") or q.get("learning_curve"):
        cov = (q.get("calibration") or {}).get("within_2std") or {}
        blocks.append(Figure(F.calibration_and_learning(q), "Calibration (coverage against the nominal level) and "
                                                            "learning curve."))
        if cov:
            blocks.append(Table(["output", "within 2 std (fraction, -)"], [[k, v] for k, v in cov.items()],
                                "Fraction of held-out points within 2 predicted std (nominal 0.954)."))
    if q.get("classifier"):
        c = q["classifier"]
        blocks.append(Figure(F.confusion(c), f"Classifier confusion matrix on held-out points (balanced accuracy "
                                             f"{_fmt(c.get('balanced_accuracy'))})."))
    rows = _verified_rows(R)
    if rows:
        outs = [o for o in sur.get("outputs") or [] if any(r.get(f"verified.{o}") is not None for r in rows)]
        blocks.append(Figure(F.verified_parity(rows, outs),
                             "The campaign's own verified points: surrogate prediction (+- 2 std) against the full model "
                             f"with {R.spec.verification.bearing} bearings, per output, per verification."))
    return Section("surrogate", "The surrogate", blocks)


def _fmt(v: Any) -> str:
    return "n/a" if v is None else f"{v:.3g}"


def _verified_rows(R: RunRecords) -> list[dict[str, Any]]:
    import csv
    rows = []
    for f in sorted((R.path / "verification").glob("*.csv")):
        with f.open(newline="", encoding="utf-8") as fh:
            for r in csv.DictReader(fh):
                rows.append({**{k: (v if v != "" else None) for k, v in r.items()}, "source": f.stem})
    return rows


# --- 4. the search --------------------------------------------------------------------------

def search_section(R: RunRecords, sobol: bool) -> Section:
    """Section 4, "The search": each study's trials and figures, and with ``sobol`` the Sobol' indices of the
    predicted objective over the search box."""
    from .campaign_search import sobol_figure, study_figures
    label = f"{R.spec.objective.output} ({R.spec.objective.kind})"
    blocks: list[Any] = []
    T = R.tables
    if T is None:
        blocks.append(f"The search studies' trials are not stored in the run folder: {MAKE_IT}.")
    elif T.storage_error:
        blocks.append(f"The optuna storage could not be read: {T.storage_error}.")
    for st in T.studies if T is not None else ():
        blocks.append(f"Study {st.name}: {len(st.trials)} trials on the surrogate.")
        for caption, fig in study_figures(st, label):
            blocks.append(Figure(fig, caption) if fig is not None else caption)
    if sobol and R.sobol is None:
        blocks.append(f"The Sobol' indices of the objective are not stored in the run folder: {MAKE_IT}.")
    elif sobol:
        s = R.sobol
        blocks.append(Figure(sobol_figure(s, label),
                             f"Sobol' indices of the predicted {label} over the search box (SALib, Saltelli sample of "
                             f"{s.n_candidates} candidates x {s.n_scenarios} scenarios on the surrogate; bars: "
                             "95 % bootstrap half-widths)."))
        blocks.append(f"Sensitivity sample: {s.buildable_fraction:.1%} of the candidates buildable, "
                      f"{s.feasible_fraction:.1%} feasible as predicted; the {s.non_finite} unbuildable ones "
                      "count as the worst buildable prediction (the search rejects them), so the indices include "
                      "what decides buildability. S_T - S_1 is the share a variable has through interactions.")
    return Section("search", "The search", blocks)
