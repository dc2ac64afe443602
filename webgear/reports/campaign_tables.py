"""The campaign report's verification, recommended-design and provenance sections."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from webgear.optimize.stage_records import Candidate, VerificationRecord

from .campaign_data import MAKE_IT, RunRecords
from .document import Code, Figure, Section, Table

QUANTITY_UNITS = {"max_windup_deg": "deg", "shear_safety_factor": "-", "ring_fits": "-",
                  "spline_free": "-"}


def _pm(mean: Any, std: Any) -> str:
    if mean is None:
        return "-"
    return f"{mean:.4g}" + (f" +- {std:.2g}" if std is not None else "")


def _quantity_rows(label: str, cand: Candidate) -> list[list[Any]]:
    rows = []
    for q in cand.quantities:
        unit = QUANTITY_UNITS.get(q["quantity"], "-")
        rows.append([label, cand.trial, cand.label, f"{q['quantity']} ({unit})",
                     q["kind"], _pm(q.get("predicted"), q.get("predicted_std")), q.get("verified"),
                     (f"{q['sense']} {q['limit']:g}" if q.get("limit") is not None else "minimise"),
                     q.get("satisfied_verified"), q.get("disagrees")])
    return rows


HEAD = ["candidate", "trial", "ring", "quantity (unit)", "kind", "predicted +- std", "verified", "limit",
        "met (verified)", "disagrees"]


def _ranking_table(rnd: VerificationRecord) -> Table:
    """The round's ranking on the harmonic tier (``[budget] rank_pool``): the pool in search order,
    with each candidate's objective on both tiers and, for the chosen, the verified one."""
    rk = rnd.ranking or {}
    verified = {repr(sorted(c.params.items())): c.objective_verified for c in rnd.candidates}
    rows = [[c["search_rank"], c["params"].get("ring.material", ""), c["objective_search"],
             _pm(c["objective_harmonic"], c.get("objective_harmonic_std")), c["trusted"], c["feasible_harmonic"],
             c["chosen"], verified.get(repr(sorted(c["params"].items()))) if c["chosen"] else None]
            for c in rk["candidates"]]
    return Table(["search rank (-)", "ring (-)", "objective, search (-)", "objective, harmonic tier +- std (-)",
                  "trusted (-)", "feasible (-)", "verified next (-)", "objective, verified (-)"], rows,
                 f"Round {rnd.round}: the {rk['pool']} best distinct candidates of the search re-ranked on the "
                 f"response surrogate's harmonic tier ({rk['trusted']} trusted in every scenario; "
                 f"{rk.get('seconds', 0):.1f} s); its best {rk['top_k']} trusted and feasible ones were verified.",
                 digits=4)


def _ranking_quality(rk: dict[str, Any]) -> Table | None:
    """The ranking tier's held-out errors on the designs it trusts (its quality record, kept with
    the ranking); None for a record without one."""
    m = rk.get("model") or {}
    head = m.get("trusted_headline")
    if not head:
        return None
    from webgear.surrogates.response_quality import TARGETS
    conf = m.get("gate_confusion")
    gate = (f"; the gate against the full model: stops free {conf[0][0]} trusted / {conf[0][1]} flagged, a stop "
            f"engages {conf[1][0]} trusted / {conf[1][1]} flagged") if conf else ""
    return Table(["headline error, trusted designs (95th percentile)", "value (-)", "target (-)", "meets"],
                 [[k, v, TARGETS.get(k), None if TARGETS.get(k) is None or v is None else v <= TARGETS[k]]
                  for k, v in head.items()],
                 f"The harmonic tier that ranked: its own held-out errors on the {m.get('n_trusted_test')} of "
                 f"{m.get('n_period_1_test')} ok period-1 test designs it trusts (absolute for the imbalance, "
                 f"relative for DLC, LSC and RMS acceleration){gate}.", digits=4)


def verification_section(R: RunRecords) -> Section:
    """The report's verification section: how candidates are verified, the baseline's and each round's
    verified quantities (with the ranking when the round had one), and the refinement rounds' outcomes."""
    blocks: list[Any] = [
        "Each candidate is verified with the full model and "
        f"{R.spec.verification.bearing} bearings at every scenario of the objective's band; the objective is reduced "
        "over the scenarios as in the search, the constraints at their worst scenario. 'disagrees': the verified "
        f"value lies outside the prediction +- {R.spec.verification.z:g} std (plus the learned bearing's measured "
        "effect)."]
    base = R.baseline
    rows = _quantity_rows("baseline", base.baseline)
    if base.best_material is not None:
        rows += _quantity_rows("base geometry, best material", base.best_material)
    blocks.append(Table(HEAD, rows, "The baseline: the base design, and the base geometry with the catalogue material "
                                    "the surrogate predicts best.", digits=4))
    for rnd in R.rounds:
        if rnd.ranking:
            blocks.append(_ranking_table(rnd))
            quality = _ranking_quality(rnd.ranking)
            if quality is not None:
                blocks.append(quality)
        rows = []
        for c in rnd.candidates:
            rows += _quantity_rows(f"r{rnd.round} #{c.candidate}", c)
        blocks.append(Table(HEAD, rows, f"Round {rnd.round}: {len(rnd.candidates)} candidates, verified in "
                                        f"{rnd.seconds:.1f} s.", digits=4))
    rounds = (R.summary or {}).get("rounds", [])
    stages = R.manifest.get("stages", {})
    ref = [[f"r{r['round']}", r.get("stopped", "")] for r in rounds]
    for k, v in stages.items():
        if k.startswith(("data-r", "train-r")):
            info = v.get("info") or {}
            ref.append([k, f"{info.get('points', '')} points" if "points" in info else info.get("file", "")])
    blocks.append(Table(["round / stage", "outcome"], ref or [["-", "no refinement"]],
                        f"Refinement rounds (budget: {R.spec.budget.refine_rounds} rounds, stop when the verified best "
                        f"improves by less than {R.spec.budget.tolerance:g})."))
    return Section("verification", "Verification", blocks)


def _settings_text(s: dict[str, Any]) -> str:
    """The settings of the summary's verified values, in words: the bearing and the solver settings."""
    solver = s.get("solver") or {}
    shown = ", ".join(f"{k} = {v}" for k, v in solver.items()) or "default settings"
    return f"{shown}, {s.get('bearing') or 'reynolds'} bearings"


def recommended_section(R: RunRecords, full_model: bool) -> Section:
    """The report's section on the recommended design: its file, ring quantities and full-model values
    against the baseline's, and with ``full_model`` its histories, spectra and speed sweep; a note when none
    verified feasible."""
    from . import campaign_design as D
    rec_file = R.path / "recommended.toml"
    if not rec_file.is_file():
        return Section("recommended", "The recommended design",
                       ["No design verified feasible: the campaign made no recommendation (recommended.toml is "
                        "missing)."])
    s = R.summary or {}
    command = s.get("simulate_command") or "webgear simulate --design recommended.toml"   # a run from before it
    blocks: list[Any] = [Code(rec_file.read_text(encoding="utf-8"), f"recommended.toml ({command} reproduces its "
                                                                     "verified values)")]
    if R.design is not None:
        blocks.append(Table(["ring quantity", "unit", *R.design.names], [list(r) for r in R.design.ring_rows],
                            "Derived ring quantities at the design torque (webgear.physics.summary.ring_summary)."))
    rows = []
    for key, unit in (("imbalance", "fraction"), ("dlc", "-"), ("lsc", "-"),
                      ("rms_acceleration_m_per_s2", "m/s^2"), ("contact_loss_fraction", "-"),
                      ("static_ring_windup_deg", "deg"), ("motion", "-")):
        vals = [(s.get(w) or {}).get("verified", {}).get(key) for w in ("baseline", "recommended")]
        vals = [", ".join(f"{x:.4g}" for x in v) if isinstance(v, list) else v for v in vals]
        rows.append([key, unit, *vals])
    obj = [(s.get(w) or {}).get("objective", {}) for w in ("baseline", "recommended")]
    rows.insert(0, [f"objective {s.get('objective_name', '')} verified", "-", *[o.get("verified") for o in obj]])
    blocks.append(Table(["full model at the nominal point", "unit", "baseline", "recommended"], rows,
                        f"The full model ({_settings_text(s)}) at the design file's operating point and nominal "
                        "errors (summary.json; per half where two values)."))
    if not full_model:
        return Section("recommended", "The recommended design", blocks)
    if R.design is None or not R.design.series:
        blocks.append(f"The designs' full-model histories, spectra and speed sweep are not stored in the run folder: "
                      f"{MAKE_IT}.")
        return Section("recommended", "The recommended design", blocks)
    d = R.design
    blocks.append(Figure(D.histories(d.series), "DLC time histories of both halves (mesh force over the static "
                                                "mesh force), baseline and recommended, full model."))
    blocks.append(Figure(D.spectra(d.series), "Mesh-force amplitude spectra of both halves."))
    speeds = d.sweeps[0].speeds_rpm
    blocks.append(Figure(D.sweep_figure(d.sweeps, d.operating_rpm),
                         f"Speed sweep around the operating point ({speeds[0]:.0f}-{speeds[-1]:.0f} rpm, "
                         f"{len(speeds)} runs per design, full model, Reynolds bearings): DLC, imbalance and the "
                         "motion label of each run."))
    return Section("recommended", "The recommended design", blocks)


def provenance_section(R: RunRecords) -> Section:
    """The report's provenance: the stages (status, wall time in s, attempts, times), every run of the
    campaign in the folder, and the folder's files (without the data sets' own)."""
    stages = [[k, v.get("status"), v.get("wall_s"), v.get("attempts"), v.get("started"), v.get("finished")]
              for k, v in R.manifest.get("stages", {}).items()]
    runs = [["webgear " + " ".join(r.get("argv", [])), r.get("pid"), r.get("status"), r.get("started"), r.get("ended")]
            for r in R.manifest.get("runs", [])]
    files = sorted(p.relative_to(R.path).as_posix() for p in Path(R.path).rglob("*") if p.is_file()
                   and "data/" not in p.relative_to(R.path).as_posix())
    return Section("provenance", "Provenance", [
        Table(["stage", "status", "wall time (s)", "attempts", "started (UTC)", "finished (UTC)"], stages,
              "Stages of the run (manifest.json)."),
        Table(["command line", "pid", "status", "started (UTC)", "ended (UTC)"], runs,
              "Every run of the campaign in this folder (a resumed campaign has several)."),
        Code("\n".join(files), "Files of the run folder (data sets' own files left out)."),
    ])
