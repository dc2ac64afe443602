"""``campaign_status`` and ``join_worker``: reading a run folder back (``webgear campaign
status|worker``), and the campaign spec from its saved form."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

from webgear.physics.errors import InputError, Problem
from webgear.physics.fileio import folder_manifest, read_json

from .campaign_parts import complete_trials, shown_storage
from .stage_records import Folder, Json, VerificationRecord, better

if TYPE_CHECKING:
    from .specs import CampaignSpec


def spec_from_saved(d: Json) -> CampaignSpec:
    """A ``CampaignSpec`` from its ``to_dict`` form (RUN_DIR/campaign.json)."""
    from . import specs as S
    o, c, s = d["objective"], d["constraints"], d["search"]
    return S.CampaignSpec(
        name=d["name"], base_design=d["base_design"], space=d["space"], space_table=d["space_table"],
        objective=S.ObjectiveSpec(kind=o["kind"], output=o["output"], bands=tuple(S.Band(**b) for b in o["bands"]),
                                  envelope=tuple(S.Band(**b) for b in o["envelope"]), secondary=o["secondary"]),
        constraints=S.ConstraintsSpec(exact=S.ExactLimits(**c["exact"]),
                                      learned=tuple(S.LearnedLimit(**x) for x in c["learned"]), k_std=c["k_std"]),
        search=S.SearchSpec(variables=tuple(s["variables"]), bounds={k: tuple(v) for k, v in s["bounds"].items()},
                            fixed=dict(s["fixed"]), materials=tuple(s["materials"]),
                            include_unphysical=s["include_unphysical"]),
        budget=S.Budget(**d["budget"]), sampler=S.SamplerSpec(**d["sampler"]), storage=S.StorageSpec(**d["storage"]),
        executor=S.ExecutorSpec(**d["executor"]), verification=S.VerificationSpec(**d["verification"]),
        seed=d["seed"], description=d["description"], materials=d["materials"], source=d["source"],
        solver=dict(d.get("solver") or {}))   # a run saved before [solver] existed ran at the defaults


def read_run(run_dir: Folder) -> tuple[Path, Json, Json]:
    """(path, manifest, campaign.json) of a campaign run folder; a path that is not one (missing,
    another kind of folder, a damaged manifest or campaign.json) is an ``InputError``."""
    from .runfolder import FORMAT
    path = Path(run_dir)
    fix = "the run cannot be continued: start it again in a new folder"
    manifest = folder_manifest(path, "run_dir", FORMAT, fix)
    saved = read_json(path / "campaign.json", "run_dir", fix)
    try:
        saved["spec"] = spec_from_saved(saved["spec"])
    except (KeyError, TypeError, ValueError) as err:
        raise InputError(Problem("run_dir", str(path / "campaign.json"), f"is damaged: not a saved campaign "
                                 f"({type(err).__name__}: {err}); {fix}")) from None
    return path, manifest, saved


def campaign_status(run_dir: Folder) -> Json:
    """Stages done (status, wall time), the best verified design so far and the storage URL
    (without its password) of a run folder."""
    from webgear.physics.arguments import path as _path
    from .runfolder import recover_hint, run_state
    _path(run_dir, "run_dir", "a run folder's path")
    path, manifest, saved = read_run(run_dir)
    spec = saved["spec"]
    state, damage = run_state(path, manifest)
    best = None
    for f in sorted((path / "verification").glob("r*.json")):
        if not any(f"verification/{f.name}" in d for ds in damage.values() for d in ds):
            best = better(best, VerificationRecord.from_dict(read_json(f, "run_dir")))
    rec = path / "recommended.toml"
    stages = manifest.get("stages", {})
    budget = (stages.get("finish", {}).get("info") or {}).get("budget")
    if budget is None:   # still running (or interrupted): what the folder holds so far
        from .campaign_budget import spent
        used = spent(path, stages.get("baseline", {}).get("status") == "done")
        budget = {"full_model_evaluations": spec.budget.full_model_evaluations, "spent": used,
                  "left": spec.budget.full_model_evaluations - used, "stopped": None}
    problems = [f"{d} (stage {k})" for k, ds in damage.items() for d in ds]
    return {"name": spec.name, "run_dir": str(path), "state": state,
            "problems": problems, "recover": recover_hint(path, manifest) if problems else
            (recover_hint(path, manifest, "continue it") if state == "interrupted" else None),
            "stages": {k: {"status": "damaged" if k in damage else v.get("status"), "wall_s": v.get("wall_s")}
                       for k, v in manifest.get("stages", {}).items()},
            "objective": {"kind": spec.objective.kind, "output": spec.objective.output},
            "best_verified": None if best is None else {"objective": best.objective, "round": best.round,
                                                        "params": dict(best.params), "label": best.row.label,
                                                        "file": str(rec) if rec.exists() else None},
            "storage": shown_storage(spec.storage, path), "current_search": manifest.get("current_search"),
            "budget": budget}


def join_worker(run_dir: Folder, storage: str | None = None, study: str | None = None,
                progress: bool = True) -> Json:
    """Evaluate trials of a running campaign's current study (from its manifest, or ``study`` on
    ``storage``) on its surrogate until the study has its budget of complete trials."""
    import optuna
    from webgear.surrogates.response_io import bundled_response, load_response
    from .problem import SearchProblem
    from .search import make_batch_evaluator
    from .storage import open_storage, warn_unused_env
    from .workers import run_trials
    path, manifest, saved = read_run(run_dir)
    spec = saved["spec"]
    if storage is not None:
        from .specs import StorageSpec
        from .storage import check_no_password
        check_no_password(storage, "--storage")
        spec = replace(spec, storage=StorageSpec(kind="rdb", url=storage))
    warn_unused_env(spec.storage)
    cur = manifest.get("current_search")
    if cur is None:
        raise InputError(Problem("run_dir", str(path), "has no search running or done yet: start the campaign first "
                                 "(webgear campaign run)"))
    st = open_storage(spec.storage, path)
    name = study or cur["study"]
    try:
        s = optuna.load_study(study_name=name, storage=st)
    except KeyError:   # optuna: no such study on this storage
        from .storage import close_storage
        names = sorted(x.study_name for x in optuna.get_all_study_summaries(st, include_best_trial=False))
        close_storage(st)
        raise InputError(Problem("--study" if study else "--storage", name if study else shown_storage(spec.storage, path),
                                 f"{'is not a study' if study else f'holds no study {name!r}'} on that storage "
                                 f"(its studies: {', '.join(names) or 'none'})")) from None
    surrogate = bundled_response() if cur["surrogate"] in (None, "shipped") else load_response(path / cur["surrogate"])
    sr = cur["search"]
    spec_r = replace(spec, search=replace(spec.search, bounds={k: tuple(v) for k, v in sr["bounds"].items()},
                                          fixed=sr["fixed"], materials=tuple(sr["materials"])))
    problem = SearchProblem.from_spec(spec_r, surrogate.space, surrogate.base)
    before = complete_trials(s)
    evaluate_batch = make_batch_evaluator(problem, surrogate)
    try:
        run_trials(s, cur["budget"], evaluate_batch, spec.budget.batch_size, progress=progress)
        complete = complete_trials(s)
    finally:
        from .storage import close_storage
        close_storage(st)
    # the study's count of complete trials grew by this much while this worker ran (its own and others')
    return {"study": name, "evaluated": complete - before, "complete": complete, "budget": cur["budget"]}
