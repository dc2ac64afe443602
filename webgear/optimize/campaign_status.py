"""``campaign_status`` and ``join_worker``: reading a run folder back (``webgear campaign
status|worker``), and the campaign spec from its saved form."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path
from typing import Any

from webgear.physics.errors import InputError, Problem

from .campaign_parts import _better, _complete, _shown

def spec_from_saved(d: dict[str, Any]) -> Any:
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
        seed=d["seed"], description=d["description"], materials=d["materials"], source=d["source"])


def _read_run(run_dir: Any) -> tuple[Path, dict[str, Any], dict[str, Any]]:
    path = Path(run_dir)
    m = path / "manifest.json"
    if not m.is_file():
        raise InputError(Problem("run_dir", str(path), "holds no campaign run (no manifest.json)"))
    manifest = json.loads(m.read_text(encoding="utf-8"))
    saved = json.loads((path / "campaign.json").read_text(encoding="utf-8"))
    return path, manifest, saved


def campaign_status(run_dir: Any) -> dict[str, Any]:
    """Stages done (status, wall time), the best verified design so far and the storage URL
    (without its password) of a run folder."""
    from webgear.physics.arguments import path as _path
    _path(run_dir, "run_dir", "a run folder's path")
    path, manifest, saved = _read_run(run_dir)
    spec = spec_from_saved(saved["spec"])
    runs = manifest.get("runs", [])
    state = runs[-1]["status"] if runs else "unknown"
    best = None
    for f in sorted((path / "verification").glob("r*.json")):
        table = json.loads(f.read_text(encoding="utf-8"))
        best = _better(best, table)
    rec = path / "recommended.toml"
    return {"name": spec.name, "run_dir": str(path), "state": state,
            "stages": {k: {"status": v.get("status"), "wall_s": v.get("wall_s")} for k, v in manifest["stages"].items()},
            "best_verified": None if best is None else {"objective": best["objective"], "round": best["round"],
                                                        "params": best["params"],
                                                        "label": str(best["params"].get("ring.material", "")),
                                                        "file": str(rec) if rec.exists() else None},
            "storage": _shown(spec.storage, path), "current_search": manifest.get("current_search")}


def join_worker(run_dir: Any, storage: str | None = None, study: str | None = None,
                progress: bool = True) -> dict[str, Any]:
    """Evaluate trials of a running campaign's current study (from its manifest, or ``study`` on
    ``storage``) on its surrogate until the study has its budget of complete trials."""
    import optuna
    from webgear.surrogates.response_io import bundled_response, load_response
    from .problem import SearchProblem
    from .search import make_batch_evaluator
    from .storage import open_storage
    from .workers import run_trials
    path, manifest, saved = _read_run(run_dir)
    spec = spec_from_saved(saved["spec"])
    cur = manifest.get("current_search")
    if cur is None:
        raise InputError(Problem("run_dir", str(path), "has no search running or done yet: start the campaign first "
                                 "(webgear campaign run)"))
    if storage is not None:
        from .specs import StorageSpec
        spec = replace(spec, storage=StorageSpec(kind="rdb", url=storage))
    st = open_storage(spec.storage, path)
    name = study or cur["study"]
    s = optuna.load_study(study_name=name, storage=st)
    surrogate = bundled_response() if cur["surrogate"] in (None, "shipped") else load_response(path / cur["surrogate"])
    sr = cur["search"]
    spec_r = replace(spec, search=replace(spec.search, bounds={k: tuple(v) for k, v in sr["bounds"].items()},
                                          fixed=sr["fixed"], materials=tuple(sr["materials"])))
    problem = SearchProblem.from_spec(spec_r, surrogate.space, surrogate.base)
    before = _complete(s)
    evaluate_batch = make_batch_evaluator(problem, surrogate)
    try:
        run_trials(s, cur["budget"], evaluate_batch, spec.budget.batch_size, progress=progress)
        complete = _complete(s)
    finally:
        from .storage import close_storage
        close_storage(st)
    # the study's count of complete trials grew by this much while this worker ran (its own and others')
    return {"study": name, "evaluated": complete - before, "complete": complete, "budget": cur["budget"]}
