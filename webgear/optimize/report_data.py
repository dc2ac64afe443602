"""What a campaign report needs beyond the run's own files, computed once from a finished run
folder and stored in it as records (``webgear.optimize.report_records``): ``report_data``.

``webgear report campaign RUN_DIR`` calls it before rendering; ``webgear.reports`` then only reads
records and draws. Each record is its own manifest stage (``report-problem``, ``report-sobol``,
``report-design``): written atomically, stamped (size, SHA-256) like every stage file, so a
missing or changed file is named by ``campaign status`` and made again by the next report; an
interrupted report keeps the records it finished. A record computed from another state of the
run (a campaign resumed since) is computed again. ``webgear campaign run`` does none of this (it
keeps its time for the campaign).

Cost on the shipped campaign's --quick run (two cores): the problem tables a few seconds (the
studies' importances), the Sobol' indices about five, the design record one to two minutes (two
full-model runs with series and two speed sweeps of ``SPEED_POINTS`` runs).
"""

from __future__ import annotations

import time
from collections import Counter
from pathlib import Path
from typing import Any, Callable

import numpy as np

from webgear.physics.datagen.store import write_json_atomic
from webgear.physics.errors import InputError, Problem

from .report_records import (REPORT_STAGES, BoundRow, DesignRecord, DesignSeries, ProblemTables, SpeedSweep,
                             StudyTable, TrialRow, inputs_digest, stored)
from .results import plain
from .runfolder import now, run_state, stamp
from .specs import CampaignSpec

SPEED_POINTS = 5
SPEED_SPAN = 0.15
"""The speed sweep: SPEED_POINTS speeds over the operating speed * (1 -+ SPEED_SPAN)."""

HISTORY_PERIODS = 30.0
"""Forcing periods of each series kept for the DLC histories."""

SPECTRUM_KHZ = 60.0
"""The mesh-force spectra are kept up to this frequency."""

SPECTRUM_POINTS = 2000
"""... in at most this many bins (each its largest amplitude: ``spectrum_peaks``)."""

RING_ROWS = (("torsional stiffness", "torsional_stiffness_Nm_per_rad", 1.0, "N m/rad"),
             ("axial stiffness", "axial_stiffness_N_per_m", 1.0, "N/m"),
             ("lateral stiffness", "lateral_stiffness_N_per_m", 1.0, "N/m"),
             ("static wind-up", "static_windup_deg", 1.0, "deg"),
             ("spline clearance", "spline_clearance_deg", 1.0, "deg"),
             ("max shear stress", "max_shear_stress_Pa", 1e-6, "MPa"),
             ("allowable shear stress", "allowable_shear_stress_Pa", 1e-6, "MPa"),
             ("shear stress margin (allowable / max - 1)", "shear_stress_margin", 1.0, "-"),
             ("ring mass", "mass_kg", 1.0, "kg"),
             ("ring torque", "torque_Nm", 1.0, "N m"))


def report_data(run_dir: str | Path, *, sobol: bool = True, full_model: bool = True,
                progress: Callable[[str], None] | None = None,
                on_write: Callable[[Path], None] | None = None) -> dict[str, Any]:
    """Compute and store in ``run_dir`` the report's records that are missing (see the module
    docstring); returns stage name -> record of every record the report can now read (those
    stored before included). ``sobol`` / ``full_model``: False leaves that record out (a later
    call with True adds it). ``on_write`` is called with each file written (the record, then
    the manifest)."""
    from .campaign_status import read_run
    from .runfolder import recover_hint
    say = progress or (lambda what: None)
    path, manifest, saved = read_run(run_dir)
    state, damage = run_state(path, manifest)
    damage = {k: v for k, v in damage.items() if k not in REPORT_STAGES}
    if damage:
        what = "; ".join(d for ds in damage.values() for d in ds)
        raise InputError(Problem("run_dir", str(path), f"is damaged: {what}; {recover_hint(path, manifest)}"))
    if state == "running":
        raise InputError(Problem("run_dir", str(path), "holds a campaign that is running: make its report when it "
                                 "has finished"))
    if not (path / "baseline.json").is_file():
        raise InputError(Problem("run_dir", str(path), "holds a campaign that has not passed its baseline stage: "
                                 "finish it with 'webgear campaign run --resume'"))
    spec = saved["spec"]
    wanted = {"report-problem": True, "report-sobol": sobol, "report-design": (path / "recommended.toml").is_file()}
    out: dict[str, Any] = {}
    ctx: dict[str, Any] = {}
    made: list[Path] = []
    for stage, want in wanted.items():
        if not want:
            continue
        have = stored(path, manifest, stage)
        if stage == "report-design" and have is not None and full_model and not have.series:
            have = None   # stored without the full model: the series and sweeps are wanted now
        if have is not None:
            out[stage] = have
            continue
        say({"report-problem": "computing the search problem's tables",
             "report-sobol": "computing the Sobol' indices on the surrogate",
             "report-design": "running the full model for the recommended design" if full_model else
                              "computing the designs' ring quantities"}[stage])
        t0 = time.perf_counter()
        started = now()
        if stage == "report-problem":
            record: Any = problem_tables(path, manifest, spec, ctx)
        elif stage == "report-sobol":
            from .sensitivity import sobol_indices
            problem, surrogate = _problem(path, manifest, spec, ctx)
            record = sobol_indices(problem, surrogate, seed=spec.seed)
        else:
            record = design_record(path, spec, full_model)
        _store(path, manifest, stage, record, t0, started)
        made.append(path / REPORT_STAGES[stage][0])
        out[stage] = record
    if on_write is not None and made:
        for f in made + [path / "manifest.json"]:
            on_write(f)
    return out


def needs_full_model(run_dir: str | Path) -> bool:
    """Whether the next report of ``run_dir`` runs the full model (its design record with the
    series is not stored yet); False for a folder that is not a campaign run (the report says why)."""
    from .campaign_status import read_run
    try:
        path, manifest, _ = read_run(run_dir)
    except InputError:
        return False
    have = stored(path, manifest, "report-design")
    return (path / "recommended.toml").is_file() and (have is None or not have.series)


def _store(path: Path, manifest: dict[str, Any], stage: str, record: Any, t0: float, started: str) -> None:
    """The record's file (atomically), then its stage in the manifest (done, stamped)."""
    name = REPORT_STAGES[stage][0]
    (path / name).parent.mkdir(parents=True, exist_ok=True)
    write_json_atomic(path / name, record.to_dict())
    old = manifest.setdefault("stages", {}).get(stage) or {}
    manifest["stages"][stage] = {"status": "done", "attempts": old.get("attempts", 0) + 1, "started": started,
                                 "finished": now(), "wall_s": round(time.perf_counter() - t0, 3),
                                 "files": {name: stamp(path / name)}, "info": {"inputs": inputs_digest(manifest)}}
    write_json_atomic(path / "manifest.json", manifest)


# --- the search problem's tables ---------------------------------------------------------------

def _problem(path: Path, manifest: dict[str, Any], spec: CampaignSpec, ctx: dict[str, Any]) -> tuple[Any, Any]:
    """The SearchProblem of the last search (a refinement round's trust region included) and
    the surrogate that served it (the shipped one, the folder's surrogate-rK.pt, or the campaign's own
    balance and correction)."""
    if "problem" not in ctx:
        from dataclasses import replace

        from webgear.surrogates.response_io import bundled_response, load_response

        from .problem import SearchProblem
        cur = manifest.get("current_search") or {}
        name = cur.get("surrogate")
        if name is None:
            name = (manifest.get("stages", {}).get("surrogate", {}).get("info") or {}).get("file")
        if name == "balance":   # the campaign's own balance and correction, refit as the run did
            from .campaign_rounds import model_of_folder
            surrogate = model_of_folder(path, manifest, spec)
        else:
            surrogate = bundled_response() if name in (None, "shipped") else load_response(path / name)
        sr = cur.get("search")
        if sr:
            spec = replace(spec, search=replace(spec.search, bounds={k: tuple(v) for k, v in sr["bounds"].items()},
                                                fixed=sr["fixed"],
                                                materials=tuple(sr["materials"]) or spec.search.materials))
        ctx["problem"] = SearchProblem.from_spec(spec, surrogate.space, surrogate.base)
        ctx["surrogate"] = surrogate
        ctx["source"] = "shipped" if name in (None, "shipped") else str(name)
    return ctx["problem"], ctx["surrogate"]


def reason_kind(reason: str) -> str:
    """'dlc_max = 1.7 (must be <= 1.6); ...' -> 'dlc_max; ...' (the broken rules, without values)."""
    parts = [p.strip().split(" = ")[0].split(":")[0] for p in str(reason).split(";") if p.strip()]
    return "; ".join(dict.fromkeys(parts)) or "feasible"


def problem_tables(path: Path, manifest: dict[str, Any], spec: CampaignSpec, ctx: dict[str, Any]) -> ProblemTables:
    """The last search's box, the data sets by status, the studies' trials and importances, the
    coverage of the box and the surrogate's records (see ``ProblemTables``)."""
    from optuna.distributions import CategoricalDistribution
    from webgear.physics.datagen.store import load_dataset
    from webgear.physics.fileio import read_parquet
    problem, surrogate = _problem(path, manifest, spec, ctx)
    dists = problem.distributions()
    units = {k: v.get("unit", "-") for k, v in (spec.space_table or {}).items()}
    bounds = tuple(BoundRow(n, "categorical", ", ".join(map(str, d.choices))) if isinstance(d, CategoricalDistribution)
                   else BoundRow(n, "log" if d.log else "linear", "", float(d.low), float(d.high),
                            units.get(n, "-")) for n, d in dists.items())
    studies, error = _studies(path, spec)
    datasets: dict[str, dict[str, int]] = {}
    coverage: dict[str, Any] = {}
    for st in studies:
        coverage[f"trials {st.name}"] = _unit(problem, [t.params for t in st.trials if t.params])
    root = path / "data"
    for d in sorted(root.iterdir()) if root.is_dir() else []:
        if (d / "manifest.json").is_file():
            df = load_dataset(d)[0]
            datasets[d.name] = dict(sorted(Counter(df["status"].astype(str)).items()))
            coverage[f"data {d.name}"] = _unit(problem, _frame_params(dists, df))
    vp = path / "verified_points.parquet"
    if vp.is_file():
        coverage["verified points"] = _unit(problem, _frame_params(dists, read_parquet(vp, "run_dir")))
    sur = {"source": ctx["source"], "quality": plain(getattr(surrogate, "quality_", None) or {}),
           "train_info": plain(getattr(surrogate, "train_info_", None) or {}),
           "data_name": (getattr(surrogate, "manifest_", None) or {}).get("name", "?"),
           "outputs": list(getattr(surrogate, "outputs_", []) or [])}
    return ProblemTables(bounds, tuple(dists), coverage, datasets, tuple(studies), sur, error)


def _studies(path: Path, spec: CampaignSpec) -> tuple[list[StudyTable], str | None]:
    """The campaign's search studies (not NAME-verified) from its storage, or why it could not
    be read (an unreachable database: the report says so instead of failing)."""
    import optuna

    from .storage import open_storage
    try:
        storage = open_storage(spec.storage, path)
        names = [s.study_name for s in optuna.get_all_study_summaries(storage, include_best_trial=False)]
    except Exception as err:
        return [], f"{type(err).__name__}: {err}"
    out = []
    for n in sorted(names):
        if n.endswith("-verified"):
            continue
        study = optuna.load_study(study_name=n, storage=storage)
        trials = tuple(TrialRow(t.number, t.state.name.lower(), None if t.values is None else tuple(t.values),
                                plain(t.params), reason_kind(t.user_attrs.get("reason", ""))
                                if t.state.name == "COMPLETE" else "")
                       for t in study.get_trials(deepcopy=False))
        imp, note = _importances(study, spec.seed)
        out.append(StudyTable(n, len(study.directions), trials, imp, note))
    return out, None


def _importances(study: Any, seed: int) -> tuple[dict[str, float] | None, str]:
    """fANOVA importances of the first objective (seeded), or why there are none."""
    import warnings

    import optuna
    from optuna.importance import FanovaImportanceEvaluator, get_param_importances
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            imp = get_param_importances(study, evaluator=FanovaImportanceEvaluator(seed=seed),
                                        target=(lambda t: t.values[0]) if len(study.directions) > 1 else None)
    except Exception as err:   # e.g. too few complete trials
        return None, f"{type(err).__name__}: {err}"
    return {k: float(v) for k, v in imp.items()}, ""


def _frame_params(dists: dict[str, Any], df: Any) -> list[dict[str, Any]]:
    names = [n for n in dists if n in df.columns]
    return [dict(zip(names, row)) for row in df[names].itertuples(index=False, name=None)]


def _unit(problem: Any, params_list: list[dict[str, Any]]) -> tuple[tuple[float | None, ...], ...]:
    """Points in the unit cube of the search box; a categorical variable by its level index."""
    from optuna.distributions import CategoricalDistribution
    dists = problem.distributions()
    out = []
    for p in params_list:
        u = problem.unit_params(p)
        row = []
        for n, d in dists.items():
            if isinstance(d, CategoricalDistribution):
                v = p.get(n)
                x = d.choices.index(v) / max(len(d.choices) - 1, 1) if v in d.choices else None
            else:
                x = u.get(n)
            row.append(None if x is None or not np.isfinite(x) else float(x))
        out.append(tuple(row))
    return tuple(out)


# --- the designs from the full model -------------------------------------------------------------

def design_record(path: Path, spec: CampaignSpec, full_model: bool) -> DesignRecord:
    """The baseline and the recommended design (RUN_DIR/recommended.toml): their ring quantities
    and, with ``full_model``, one full-model run each with recorded series (default model, Reynolds
    bearings, the campaign's solver settings) and a speed sweep around the baseline's operating speed."""
    from webgear.physics.design import load_design
    designs = {"baseline": load_design(spec.base_design)}
    if (path / "recommended.toml").is_file():
        designs["recommended"] = load_design(str(path / "recommended.toml"))
    n0 = float(designs["baseline"].operating.speed_rpm)
    rows = ring_rows(designs)
    if not full_model:
        return DesignRecord(tuple(designs), rows, n0)
    return DesignRecord(tuple(designs), rows, n0, full_series(designs, spec.solver),
                        speed_sweeps(designs, n0, spec.solver))


def ring_rows(designs: dict[str, Any]) -> tuple[tuple[Any, ...], ...]:
    """Rows (quantity, unit, value per design) of the derived ring quantities."""
    from webgear.physics.summary import ring_summary
    summ = {k: ring_summary(d) for k, d in designs.items()}
    rows: list[tuple[Any, ...]] = [("ring material", "-", *[s["material"] for s in summ.values()]),
                                   ("load path", "-", *[s["load_path"] for s in summ.values()])]
    for label, key, scale, unit in RING_ROWS:
        rows.append((label, unit, *[(s[key] * scale if s.get(key) is not None else None) for s in summ.values()]))
    return tuple(tuple(plain(list(r))) for r in rows)


def full_series(designs: dict[str, Any], solver: dict[str, Any] | None = None) -> tuple[DesignSeries, ...]:
    """One batch of full-model runs of the designs with recorded series, at the campaign's
    ``solver`` settings: the first HISTORY_PERIODS periods of each window and its spectra up to
    SPECTRUM_KHZ."""
    from webgear.physics.evaluate import evaluate
    from .solver import simulate_settings
    settings = simulate_settings(solver or {}).updated(record_series=True, lyapunov=False)
    r = evaluate(list(designs.values()), settings=settings)
    out = []
    for i, name in enumerate(designs):
        t, s = r.item_series(i)
        fs = r.static_mesh_force_N[i]
        n = min(len(t), int(HISTORY_PERIODS * len(t) / max(r.window_periods[i], 1)))
        f, amp = r.item_spectrum(i)
        keep = f / 1e3 <= SPECTRUM_KHZ
        fk, ak = spectrum_peaks(f[keep] / 1e3, np.asarray(amp)[:, keep])
        # plain: a value the run could not give is None (JSON null), never NaN
        out.append(DesignSeries(
            name, str(r.motion[i]), tuple(plain(list(r.dlc[i]))), tuple(plain(list((t[:n] - t[0]) * 1e3))),
            tuple(tuple(plain(list(s[f"mesh_force_{k + 1}_N"][:n] / fs))) for k in range(2)),
            tuple(plain(list(fk))), tuple(tuple(plain(list(a))) for a in ak)))
    return tuple(out)


def spectrum_peaks(f: np.ndarray, amp: np.ndarray, points: int = SPECTRUM_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """A spectrum cut to at most ``points`` bins of equal width, each the largest amplitude in it
    (per half) at the bin's centre frequency: every peak keeps its height, the file stays small."""
    n = len(f)
    if n <= points:
        return f, amp
    edges = np.linspace(0, n, points + 1).astype(int)
    fc = np.array([f[a:b].mean() for a, b in zip(edges[:-1], edges[1:])])
    ac = np.stack([np.maximum.reduceat(np.asarray(x, float), edges[:-1]) for x in amp])
    return fc, ac


def speed_sweeps(designs: dict[str, Any], n0: float, solver: dict[str, Any] | None = None) -> tuple[SpeedSweep, ...]:
    """A SPEED_POINTS speed sweep per design around the operating speed ``n0``, without the
    Lyapunov estimate (100 forcing periods more per run): the labels then come from the Poincare
    section and its spectrum alone (``webgear.physics.dynamics.classify``); the campaign's ``solver``
    settings."""
    from webgear.physics.dynamics.sweep import sweep
    from .solver import simulate_settings
    speeds = [float(v) for v in np.linspace(n0 * (1 - SPEED_SPAN), n0 * (1 + SPEED_SPAN), SPEED_POINTS)]
    out = []
    for name, d in designs.items():
        sr = sweep(d, "speed_rpm", speeds, settings=simulate_settings(solver or {}).updated(lyapunov=False),
                   shared_mesh=True)
        r = sr.response
        out.append(SpeedSweep(name, tuple(float(v) for v in sr.values),
                              tuple(tuple(plain(list(r.dlc[:, k]))) for k in range(2)), tuple(plain(list(r.imbalance))),
                              tuple(str(m) for m in r.motion), tuple((float(v), str(w)) for v, w in sr.failed)))
    return tuple(out)
