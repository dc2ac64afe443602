"""The rounds of a campaign that searches on its own harmonic balance (``[budget] search_model =
"balance"``, no shipped surrogate): the search model's stages and the budget loop.

* ``surrogate``: the first dataset (``campaign_budget.dataset_designs``: Sobol' candidates of the
  search that can be built -- the exact ring checks, no full-model run spent on a ring that does
  not fit -- at every band point) and the balance's correction fit on it
  (``webgear.optimize.search_model``);
* round 0: the search on the balance over the whole search region, its ``top_k`` distinct
  feasible candidates verified;
* round r >= 1: a trust region around the verified incumbent (``campaign_budget.TrustRegion``:
  doubled after a round that improved the verified best by ``tolerance``, halved after one that
  did not), ``refine_points`` new full-model points in it (``data-rR``), the correction refit on
  every full-model point so far (``train-rR``: the datasets and every verified row), the search in
  the region and its best candidates verified -- none within ``min_distance`` of a design verified
  before.

The rounds go on after a verification that agrees (more candidates, a moved or shrunk region, a
refit correction) until the budget is spent, the region has converged, or ``refine_rounds`` is
reached (``campaign_budget.stop_reason``). Every stage is recorded in the manifest and read back on
``--resume``; the correction is refit from the points its stage records (the same points, the same
seed: the same model), so a resumed run follows the same rounds.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Protocol

from . import campaign_budget as cb
from .campaign_network import NetworkRunner

if TYPE_CHECKING:
    import os

    import pandas as pd

    from webgear.physics.design import Design
    from webgear.physics.space import DesignSpace

    from .campaign_stages import R, RoundContext, Stage
    from .problem import SearchProblem
    from .runfolder import RunFolder
    from .search_model import BalanceSearchModel
    from .specs import CampaignSpec, ExecutorSpec
    from .stage_records import Incumbent, Json, Params, VerificationRecord

    Folder = str | os.PathLike[str]


class BalanceRunner(NetworkRunner, Protocol):
    """What the balance's rounds ask of the campaign's runner (``webgear.optimize.campaign.Runner``),
    named by this protocol so that this module does not import the runner that imports it."""

    own_model: BalanceSearchModel | None
    round_top_k: int | None

    def run_or_load(self, st: Stage[R], ctx: RoundContext) -> R: ...


def buildable_sample(problem: SearchProblem, n: int, seed: int) -> list[Params]:
    """``n`` Sobol' candidates of ``problem`` whose ring can be built (the exact checks), in Sobol' order;
    fewer when fewer of 16 n can be."""
    from .data import sample_params
    from .evaluation import exact_of
    cands = sample_params(problem, 16 * n, seed)
    _, ok, _ = exact_of(problem, cands)
    return [c for c, good in zip(cands, ok) if good][:n] or cands[:n]


def frames_of(path: Folder, datasets: list[str], verified: list[str]) -> pd.DataFrame:
    """The full-model points of the run folder ``path``'s datasets ``data/NAME`` and its verified rows of
    the tags ``verified``, as one frame."""
    import pandas as pd

    from webgear.physics.datagen.store import load_dataset
    from webgear.physics.fileio import read_parquet
    out = [load_dataset(Path(path) / "data" / d)[0] for d in datasets]
    ver = Path(path) / "verified_points.parquet"
    if verified and ver.exists():
        df = read_parquet(ver, "--out", "delete it and run the campaign again with --resume")
        out.append(df[df["source"].isin([f"verification {t}" for t in verified])])
    return pd.concat(out, ignore_index=True)


def new_model(path: Folder, spec: CampaignSpec, space: DesignSpace, base: Design, datasets: list[str]
              ) -> BalanceSearchModel:
    """The campaign ``spec``'s search model over ``space`` and ``base`` at the settings of the run folder
    ``path``'s first dataset, not fitted."""
    from webgear.physics.datagen.store import load_dataset

    from .search_model import BalanceSearchModel, needed_outputs
    _, manifest = load_dataset(Path(path) / "data" / datasets[0])
    return BalanceSearchModel(space, base, manifest["evaluator"]["settings"], needed_outputs(spec),
                              flagged=spec.budget.flagged, seed=spec.seed, workers=_workers(spec.executor))


def fit_model(runner: BalanceRunner, datasets: list[str], verified: list[str]) -> BalanceSearchModel:
    """The campaign's search model fit on the points of ``datasets`` and ``verified`` (``frames_of``)."""
    model = new_model(runner.folder.path, runner.spec, runner.space_spec.space, runner.base, datasets)
    previous = runner.own_model
    if previous is not None:
        model.take_balance(previous)   # a design's balance is solved once a run
    return model.fit(frames_of(runner.folder.path, datasets, verified), previous)


def model_of_folder(path: Folder, manifest: Json, spec: CampaignSpec) -> BalanceSearchModel:
    """The search model of a finished or interrupted run folder's last round (``webgear report campaign``):
    the chain of fits its stages record, each from the one before (as the run made them)."""
    from webgear.physics.design import load_design

    from .campaign_parts import space_spec_of
    base = load_design(spec.base_design)
    space = space_spec_of(spec, base).space
    stages = manifest.get("stages", {})
    fits = [(["initial"], [])] + [(list(v["info"]["datasets"]), list(v["info"]["verified"]))
                                  for k, v in sorted(((k, v) for k, v in stages.items() if k.startswith("train-r")
                                                      and v.get("status") == "done"), key=lambda kv: int(kv[0][7:]))]
    model = None
    for datasets, verified in fits:
        m = new_model(path, spec, space, base, datasets)
        if model is not None:
            m.take_balance(model)
        model = m.fit(frames_of(path, datasets, verified), model)
    return model


def _workers(executor: ExecutorSpec) -> int:
    """The balance's processes: the executor's workers (every core by default), 1 for a serial one."""
    import os
    if executor.kind == "serial":
        return 1
    return int(executor.workers or len(os.sched_getaffinity(0)))


def surrogate_stage(runner: BalanceRunner, why: str) -> BalanceSearchModel:
    """Stage 1 with the balance, run or read back: the first dataset and the correction fit on it."""
    from .problem import SearchProblem
    from .stage_records import SurrogateRecord
    if runner.folder.done("surrogate"):
        runner.own_model = fit_model(runner, ["initial"], [])
        return runner.own_model
    runner.begin_stage("surrogate")
    problem = SearchProblem.from_spec(runner.spec, runner.space_spec.space, runner.base)
    n_cand = cb.dataset_designs(runner.spec.budget, len(problem.scenarios), "balance")
    frame = runner.generate("initial", problem, buildable_sample(problem, n_cand, runner.seed_of("initial")))
    model = runner.own_model = fit_model(runner, ["initial"], [])
    runner.end_stage(SurrogateRecord("balance", why, model.quality_, None, len(frame), n_cand).to_dict())
    return model


def refine(runner: BalanceRunner, r: int, spec_r: CampaignSpec, n_designs: int, verified: list[str]) -> BalanceSearchModel:
    """Round ``r``'s trust-region points (``data-rR``, ``n_designs`` designs at every band point) and the
    correction refit on every point so far (``train-rR``), each run or read back."""
    from .campaign_parts import search_of
    from .problem import SearchProblem
    if runner.begin_stage(f"data-r{r}"):
        problem = SearchProblem.from_spec(spec_r, runner.space_spec.space, runner.base)
        frame = runner.generate(f"refine-{r}", problem, buildable_sample(problem, n_designs,
                                                                         runner.seed_of("refine", r))) \
            if n_designs else None
        runner.end_stage({"points": 0 if frame is None else len(frame), "search": search_of(spec_r)})
    datasets = [d for d in ["initial"] + [f"refine-{q}" for q in range(1, r + 1)]
                if runner.folder.file(f"data/{d}/manifest.json").exists()]
    if runner.folder.done(f"train-r{r}"):
        info = runner.folder.info(f"train-r{r}")
        runner.own_model = fit_model(runner, list(info["datasets"]), list(info["verified"]))
        return runner.own_model
    runner.begin_stage(f"train-r{r}")
    model = runner.own_model = fit_model(runner, datasets, verified)
    runner.end_stage({"datasets": datasets, "verified": verified, "quality": model.quality_})
    return model


def verified_before(folder: RunFolder, r: int) -> list[Params]:
    """The designs verified before round ``r`` (the baseline's and every earlier round's)."""
    from webgear.physics.fileio import read_json

    from .stage_records import BaselineRecord, VerificationRecord
    base = BaselineRecord.from_dict(folder.info("baseline"))
    out = [dict(c.params) for c in (base.baseline, base.best_material) if c is not None]
    for q in range(r):
        rec = VerificationRecord.from_dict(read_json(folder.file(f"verification/r{q}.json"), "--out"))
        out += [dict(c.params) for c in rec.candidates]
    return out


def no_candidates(runner: BalanceRunner, r: int, path: Folder) -> VerificationRecord:
    """Round ``r``'s verification when the search offers no design it has not verified: an empty record
    (``verification/rR.json``), nothing run."""
    from webgear.physics.datagen.store import write_json_atomic

    from .stage_records import VerificationRecord
    table = VerificationRecord(r, runner.spec.verification.bearing, {}, 0.0, None, ())
    write_json_atomic(path, table.to_dict())
    runner.end_stage({"candidates": 0, "disagree": 0, "verified_feasible": 0, "spent": cb.spent(runner.folder.path, True)},
                files=(f"verification/r{r}.json",))
    return table


def run_rounds(runner: BalanceRunner, problem: SearchProblem, model: BalanceSearchModel
               ) -> tuple[Incumbent | None, list[Json], Json]:
    """The budget loop (module docstring): the best verified design, the rounds' notes and the budget's
    record (evaluations, spent, left, why it stopped)."""
    from .campaign_stages import RoundContext, round_stages
    from .data import trust_region
    from .problem import SearchProblem
    from .stage_records import better
    b = runner.spec.budget
    S = len(problem.scenarios)
    region = cb.TrustRegion(b.trust_radius, b.trust_radius)
    best: Incumbent | None = None
    notes: list[Json] = []
    verified = ["baseline"]
    r, k = 0, min(b.top_k, max(1, (b.full_model_evaluations - cb.spent(runner.folder.path, True)) // S))
    spec_r = runner.spec
    while True:
        runner.round_top_k = k
        table = [runner.run_or_load(st, RoundContext(r, problem, model)) for st in round_stages(r)][-1]
        verified.append(f"r{r}")
        prev = best
        best = better(best, table)
        improved = best is not None and (prev is None or prev.objective - best.objective >= b.tolerance)
        if r > 0:
            region.update(improved)
        # what the round had spent when it was done (a resumed run decides as the first did)
        used = runner.folder.info(f"verify-r{r}").get("spent")
        left = b.full_model_evaluations - (cb.spent(runner.folder.path, True) if used is None else int(used))
        note = {"round": r, "candidates": len(table.candidates), "improved": bool(improved),
                "radius": region.radius if r > 0 else None, "left": left}
        why = cb.stop_reason(b, r, left, S, region)
        if not table.candidates:
            why = ("no new candidate: every feasible design the round's search found (if any) lies within "
                   "min_distance of one verified before")
        pts, k = cb.round_plan(b, left, S)
        if why is None and k < 1:
            why = f"budget spent ({left} evaluations left, one design costs {S})"
        if why is not None:
            notes.append({**note, "stopped": why})
            break
        notes.append(note)
        centre = dict(best.params) if best is not None else dict(table.candidates[0].params)
        r += 1
        spec_r = trust_region(runner.spec, SearchProblem.from_spec(runner.spec, runner.space_spec.space, runner.base),
                              centre, region.radius)
        model = refine(runner, r, spec_r, pts, list(verified))
        problem = SearchProblem.from_spec(spec_r, runner.space_spec.space, runner.base)
    used = cb.spent(runner.folder.path, True)
    record = {"full_model_evaluations": b.full_model_evaluations, "spent": used,
              "left": b.full_model_evaluations - used, "rounds": r + 1, "stopped": notes[-1]["stopped"]}
    return best, notes, record
