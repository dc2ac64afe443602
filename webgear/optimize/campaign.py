"""``run_campaign``: the main job -- surrogate, search, verification, refinement, recommendation.

Stages (each recorded in the run folder's manifest, resumed where it stopped; see
``webgear.optimize.runfolder``):

1. ``surrogate``: the shipped response surrogate when the campaign's space and base design are
   the ones it was trained on (and not ``from_scratch``); else the campaign's own full-model
   points and on them its own harmonic balance's correction (``campaign_rounds``, the default
   ``budget.search_model``) or a network trained on them.
2. ``baseline``: the base design and the best catalogue material at the base geometry, verified
   with the full model (Reynolds bearings) at every scenario; the learned bearing's own effect
   on the responses, measured once at the base design.
3. ``search-rK``: an optuna study on the surrogate (``webgear.optimize.search``), trials asked and told in
   batches by ``webgear.optimize.storage.run_trials`` until the budget of complete trials.
4. ``verify-rK``: the top-k distinct feasible candidates verified with the full model
   (``webgear.optimize.verify``); the verified values are written back into the study (a study user
   attribute per trial) and into a second study ``NAME-verified``, and added to the data.
5. ``data-rK`` / ``train-rK``: on the balance, every round until the full-model budget is spent
   or the trust region converges (``campaign_rounds``, ``campaign_budget``); on a network, where
   verification disagreed (or a candidate was infeasible), trust-region points and a network
   trained on all the campaign's points -- until the verified best improves by less than
   ``budget.tolerance``, the rounds run out or the budget cannot pay a round.
6. ``finish``: the best verified feasible design as ``recommended.toml`` (with the base design's
   nominal errors) and ``summary.json``.

The stages hand each other frozen, typed records (``webgear.optimize.stage_records``); the
campaign is a list of stage objects (surrogate, baseline, each round's search and verification,
finish), each run or read back (``webgear.optimize.campaign_stages``). What a report
needs beyond them is ``webgear report campaign``'s (``webgear.optimize.report_data``).

Determinism: the sampler is re-created before every batch with a seed derived from the campaign
seed, the round and the number of complete trials, so a run interrupted at any point and resumed
asks the same trials as an uninterrupted one (trials left RUNNING by the interrupted process are
failed and asked again with the same parameters).
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import TYPE_CHECKING

from webgear.physics.datagen.store import write_json_atomic as write_json
from webgear.physics.errors import InputError, Problem

from .campaign_parts import (TrialBar, best_trial, complete_trials, feasible_mask, quality_head, search_of,
                             settings_note, shown_storage, space_spec_of, verification_table, warn_missed_targets)
from .campaign_points import add_verified_points
from .campaign_stages import (R, BaselineStage, FinishStage, RoundContext, SearchStage, Stage, SurrogateStage, VerifyStage,
                              round_stages)
from .config import constrained
from .solver import data_settings
from .runfolder import RunFolder
from .specs import CampaignSpec
from .stage_records import (BaselineRecord, Incumbent, Json, Params, RecommendationRecord, SearchRecord, SurrogateRecord,
                            VerificationRecord, better)
from .storage import StorageNotUsedWarning, warn_unused_env  # noqa: F401 (the CLI's)
from .campaign_files import SHIPPED, CampaignResult, campaign_digest, load, resolve_config  # noqa: F401 (re-exported)

if TYPE_CHECKING:
    import pandas as pd
    from optuna import Study
    from optuna.storages import BaseStorage

    from webgear.physics.datagen import DaskExecutor, InProcessExecutor, LocalPoolExecutor
    from webgear.surrogates.response import ResponseSurrogate

    from .campaign_stages import SearchModel
    from .problem import SearchProblem
    from .search_model import BalanceSearchModel
    from .verify import VerificationResult
    from .verify_full import FullRun

def _seed(*parts: int | str) -> int:
    """A 31-bit seed derived from the campaign seed and a stage's coordinates."""
    h = hashlib.sha256(json.dumps(parts, default=str).encode()).digest()
    return int.from_bytes(h[:4], "little") & 0x7FFFFFFF


def run_campaign(config: CampaignSpec | str | os.PathLike[str], out: str | os.PathLike[str] | None = None, *,
                 resume: bool = False, quick: bool = False, from_scratch: bool = False, progress: bool = True,
                 storage: str | None = None) -> CampaignResult:
    """Run (or with ``resume`` continue) the campaign ``config`` into the run folder ``out``
    (default ``runs/NAME``); see the module docstring. Every input is checked before any work.
    ``storage``: a database URL without its password (``postgresql+psycopg://user@host/db``) in
    place of the file's ``[storage]``; the password comes from the environment."""
    if isinstance(config, CampaignSpec):
        from .config import quick as quick_spec
        spec = quick_spec(config) if quick else config
    else:
        from webgear.physics.arguments import path as _path
        _path(config, "config", "a campaign file's path, a shipped campaign's name or a CampaignSpec")
        spec = load(config, quick)
    if storage is not None:
        from dataclasses import replace

        from .specs import StorageSpec
        from .storage import check_no_password
        check_no_password(storage, "--storage")
        spec = replace(spec, storage=StorageSpec(kind="rdb", url=storage))
    warn_unused_env(spec.storage)
    runner = Runner(spec, Path(out) if out is not None else Path("runs") / spec.name, resume=resume, quick=quick,
                    from_scratch=from_scratch, progress=progress)
    return runner.run()


class Runner:
    """One campaign run (``run_campaign``); each method is a stage, resumable from the manifest."""

    def __init__(self, spec: CampaignSpec, out: Path, *, resume: bool, quick: bool, from_scratch: bool, progress: bool):
        from webgear.physics.design import load_design
        from .storage import check_url
        self.spec, self.quick, self.from_scratch, self.progress = spec, quick, from_scratch, progress
        self.base = load_design(spec.base_design)
        self.space_spec = space_spec_of(spec, self.base)
        if spec.storage.kind == "rdb":
            check_url(spec.storage.url)   # an unreachable server is refused before any work
        self.folder = RunFolder(out, campaign_digest(spec, quick, from_scratch), resume=resume)
        self.stage: str | None = None
        self.t0: float | None = None
        self._storage: BaseStorage | None = None
        self._harmonic: ResponseSurrogate | None = None
        self._preflight: FullRun | None = None        # the base design's full-model run
        self.own_model: BalanceSearchModel | None = None   # the campaign's own search model (the balance and its correction)
        self.round_top_k: int | None = None      # the candidates the budget pays for this round
        self.check_budget()   # a budget its parts exceed is refused before any work
        if spec.budget.rank_pool and not self.own_balance():
            self.harmonic_tier()  # refused before any work when the shipped harmonic tier does not serve
        if spec.budget.prescreen:
            self.fast_screen()    # likewise the fast tier of a prescreen
        # every check has passed: only now is anything written
        self.folder.open()
        write_json(self.folder.file("campaign.json"), {"spec": spec.to_dict(), "quick": quick,
                                                        "from_scratch": from_scratch})

    def own_balance(self) -> bool:
        """Whether the campaign searches on its own harmonic balance (no shipped surrogate serves it, or
        ``--from-scratch``, and ``budget.search_model`` is "balance")."""
        if self.spec.budget.search_model != "balance":
            return False
        return self.from_scratch or self.shipped_match()[0] is None

    def check_budget(self) -> None:
        """Refuse a budget whose first parts exceed ``full_model_evaluations`` (``campaign_budget.check``)."""
        import optuna.distributions as od

        from .campaign_budget import check
        from .problem import SearchProblem
        problem = SearchProblem.from_spec(self.spec, self.space_spec.space, self.base)
        d = problem.distributions().get("ring.material")
        materials = isinstance(d, od.CategoricalDistribution) and len(d.choices) > 1
        own = self.from_scratch or self.shipped_match()[0] is None
        check(self.spec.budget, len(problem.scenarios), materials, own, self.spec.budget.search_model)

    def seed_of(self, *parts: int | str) -> int:
        """A seed derived from the campaign's seed and ``parts`` (a stage's coordinates)."""
        return _seed(self.spec.seed, *parts)

    def storage(self) -> BaseStorage:
        """The campaign's optuna storage, opened once per run (``close`` releases it)."""
        if self._storage is None:
            from .storage import open_storage
            self._storage = open_storage(self.spec.storage, self.folder.path)
        return self._storage

    def close(self) -> None:
        """Release the storage (a database's connections; a journal file holds none) and the search
        model's balance workers."""
        if self.own_model is not None:
            self.own_model.close()
        if self._storage is not None:
            from .storage import close_storage
            close_storage(self._storage)
            self._storage = None

    # --- plumbing ---------------------------------------------------------------------------
    def begin_stage(self, stage: str) -> bool:
        """True when ``stage`` must run (it is not done yet): its start is recorded in the run folder."""
        if self.folder.done(stage):
            return False
        self.stage, self.t0 = stage, self.folder.start(stage)
        return True

    def end_stage(self, info: Json, files: tuple[str, ...] = (), kept: tuple[str, ...] = ()) -> None:
        """Record the stage begun last as done, with its manifest ``info``, the ``files`` it made and the
        ones it keeps (``RunFolder.finish``)."""
        self.folder.finish(self.stage, self.t0, info, files, kept)
        self.stage = self.t0 = None

    def executor(self) -> InProcessExecutor | DaskExecutor | LocalPoolExecutor:
        """The executor of the campaign's ``[executor]``: in process (serial), a dask cluster, or a local
        pool."""
        from webgear.physics.datagen import DaskExecutor, InProcessExecutor, LocalPoolExecutor
        e = self.spec.executor
        if e.kind == "serial":
            return InProcessExecutor()
        if e.kind == "dask":
            return DaskExecutor(scheduler=e.address, local_workers=e.workers if e.address is None else None)
        return LocalPoolExecutor(e.workers)

    def run(self) -> CampaignResult:
        """Run every stage not done yet and return the result; an interrupted or failed run records why in the
        folder (resumable with ``--resume``) and the storage is released either way."""
        try:
            result = self._run()
        except KeyboardInterrupt:
            self.folder.interrupted(self.stage, self.t0, "interrupted (Ctrl-C): continue with --resume")
            self.folder.discard()
            raise
        except BaseException as err:
            self.folder.interrupted(self.stage, self.t0, f"{type(err).__name__}: {err}")
            self.folder.discard()   # a run refused before its first stage leaves nothing behind
            raise
        finally:
            self.close()
        self.folder.close(result.status)
        return result

    def _run(self) -> CampaignResult:
        from .problem import SearchProblem
        self.preflight()   # before any stage spends full-model time
        surrogate = self.surrogate_stage()
        spec_r = self.spec
        problem = SearchProblem.from_spec(spec_r, surrogate.space, surrogate.base)
        self.baseline_stage(problem, surrogate)
        if self.own_model is not None:
            from .campaign_rounds import run_rounds
            return self.finish_stage(*run_rounds(self, problem, surrogate))
        best: Incumbent | None = None
        frames_note: list[Json] = []
        for r in range(self.spec.budget.refine_rounds + 1):
            ctx = RoundContext(r, problem, surrogate)
            table = [self.run_or_load(st, ctx) for st in round_stages(r)][-1]   # search-rK, then verify-rK
            prev = best
            best = better(best, table)
            improved = prev is None or (best is not None and prev.objective - best.objective
                                        >= self.spec.budget.tolerance)
            need = table.needs_refinement
            from .campaign_budget import designs, spent
            b, n_s = self.spec.budget, len(problem.scenarios)
            left = b.full_model_evaluations - spent(self.folder.path, True)
            pays = left >= (designs(b.refine_points, n_s) + b.top_k) * n_s   # a network round is paid whole
            if r == b.refine_rounds or not need or (r > 0 and not improved) or not pays:
                frames_note.append({"round": r, "left": left, "stopped": "rounds used" if r == b.refine_rounds else
                                    ("verification agrees" if not need else "no improvement" if r > 0 and not
                                     improved else f"budget spent ({left} evaluations left)")})
                break
            centre = dict(best.params) if best is not None else dict(table.candidates[0].params)
            from .data import trust_region
            spec_r = trust_region(self.spec, problem, centre, self.spec.budget.trust_radius)
            surrogate = self.refine_stage(r + 1, spec_r)
            problem = SearchProblem.from_spec(spec_r, surrogate.space, surrogate.base)
        from .campaign_budget import spent
        used = spent(self.folder.path, True)
        return self.finish_stage(best, frames_note, {"full_model_evaluations": self.spec.budget.full_model_evaluations,
                                                     "spent": used, "left": self.spec.budget.full_model_evaluations
                                                     - used, "rounds": len(frames_note) and frames_note[-1]["round"]
                                                     + 1, "stopped": frames_note[-1]["stopped"]})

    def preflight(self) -> None:
        """The base design solved once at the campaign's settings (``webgear.optimize.preflight``), refused
        when it does not solve ok; the baseline stage reuses the run. Skipped when the baseline is done."""
        if self.folder.done("baseline"):
            return
        from .preflight import preflight
        from .problem import SearchProblem
        problem = SearchProblem.from_spec(self.spec, self.space_spec.space, self.base)
        self._preflight = preflight(problem, self.baseline_params(problem), self.spec, self.progress)

    # --- stage 1: the surrogate ----------------------------------------------------------------
    def shipped_match(self, tier: str = "fast") -> tuple[ResponseSurrogate | None, str]:
        """The shipped surrogate (``tier``: "fast", or "harmonic" for the ranking) if it serves this
        campaign, else None, and why."""
        from webgear.physics.datagen.response import design_digest
        from webgear.surrogates.response_io import bundled_response
        try:
            s = bundled_response(tier=tier)
        except InputError as err:
            return None, f"no shipped surrogate ({err})"
        if s.space != self.space_spec.space:
            return None, "the campaign's design space differs from the shipped surrogate's"
        if design_digest(s.base) != design_digest(self.base):
            return None, "the campaign's base design differs from the shipped surrogate's"
        return s, "the campaign's space and base design are the shipped surrogate's"

    def surrogate_stage(self) -> SearchModel:
        """Stage 1 (``SurrogateStage``), run or read back: the campaign's search model."""
        ctx = RoundContext(-1)
        record = self.run_or_load(SurrogateStage(), ctx)
        return ctx.surrogate if ctx.surrogate is not None else self.surrogate_of(record)

    def run_surrogate(self) -> tuple[SearchModel, SurrogateRecord]:
        """Stage 1's work: the shipped response surrogate when it serves (unless ``--from-scratch``), else
        the campaign's own balance and correction (``campaign_rounds``) or a network trained on a fresh
        dataset and its active-learning rounds (``campaign_network``); the model and its record."""
        self.begin_stage("surrogate")
        shipped, why = (None, "--from-scratch") if self.from_scratch else self.shipped_match()
        if shipped is not None:
            warn_missed_targets(shipped, "bundled (the shipped response surrogate)", self.progress)
            record = SurrogateRecord("shipped", why, quality_head(shipped))
            differ = settings_note(shipped, self.spec.solver, self.progress)
            self.end_stage({**record.to_dict(), "solver_differs": differ} if differ else record.to_dict())
            return shipped, record
        if self.spec.budget.search_model == "balance":
            from .campaign_rounds import surrogate_stage
            model = surrogate_stage(self, why)
        else:
            from .campaign_network import trained_surrogate
            model = trained_surrogate(self, why)
        return model, SurrogateRecord.from_dict(self.folder.info("surrogate"))

    def surrogate_of(self, record: SurrogateRecord) -> SearchModel:
        """The search model a done surrogate stage made, from its record."""
        from webgear.surrogates.response_io import load_response
        if record.source == "balance":
            from .campaign_rounds import surrogate_stage
            return surrogate_stage(self, record.why)
        if record.source == "shipped":
            model, name = self.shipped_match()[0], "bundled (the shipped response surrogate)"
        else:
            model, name = load_response(self.folder.file(record.file)), record.file
        warn_missed_targets(model, name, self.progress)
        return model

    def generate(self, name: str, problem: SearchProblem, params: list[Params]) -> pd.DataFrame:
        """The full model (dynamics.full, learned bearings) at every scenario of ``params``."""
        from .data import generate_points, points_of
        spec = self.space_spec.with_points(points_of(problem, params), name=f"{self.spec.name}-{name}")
        return generate_points(spec, self.folder.file(f"data/{name}"), self.executor(), progress=self.progress)

    # --- stage 3: the search ---------------------------------------------------------------------
    def study_name(self, r: int) -> str:
        """The name of round ``r``'s search study: ``NAME-rR``."""
        return f"{self.spec.name}-r{r}"

    def run_or_load(self, st: Stage[R], ctx: RoundContext) -> R:
        """The stage's record: read back when it is done, else made (``campaign_stages``)."""
        return st.load(self.folder) if self.folder.done(st.name) else st.run(self, ctx)

    def open_study(self, r: int) -> Study:
        """Round ``r``'s search study, from the campaign's storage."""
        import optuna
        return optuna.load_study(study_name=self.study_name(r), storage=self.storage())

    def search_stage(self, r: int, problem: SearchProblem, surrogate: SearchModel) -> Study:
        """Round ``r``'s search (``SearchStage``), run or read back; its study."""
        ctx = RoundContext(r, problem, surrogate)
        self.run_or_load(SearchStage(r), ctx)
        return ctx.study if ctx.study is not None else self.open_study(r)

    def run_search(self, r: int, problem: SearchProblem, surrogate: SearchModel) -> tuple[Study, SearchRecord]:
        """Run round ``r``'s search on the surrogate in batches (a sampler per batch, seeded so a resumed run
        asks the same trials) until the budget's trials are complete; the study and its record."""
        from .samplers import make_sampler
        from .search import create_study, make_batch_evaluator
        from .workers import run_trials
        storage = self.storage()
        name = self.study_name(r)
        self.begin_stage(f"search-r{r}")
        study = create_study(self.spec, storage, name, problem)
        evaluate_batch = make_batch_evaluator(problem, surrogate)
        b = self.spec.budget
        if r == 0 and self.own_model is not None and b.prescreen:
            from .prescreen import enqueue, prescreen_params
            enqueue(study, prescreen_params(self.spec, problem, self.fast_screen(), self.seed_of("prescreen")))
        n_trials = b.balance_trials if self.own_model is not None else b.trials
        multi = problem.spec.objective.multi
        is_constrained = constrained(self.spec.constraints)
        self.folder.manifest["current_search"] = {"round": r, "study": name, "storage": shown_storage(self.spec.storage,
                                                                                              self.folder.path),
                                                  "surrogate": "balance" if self.own_model is not None else
                                                  self.folder.info("surrogate").get("file") if r == 0 else
                                                  f"surrogate-r{r}.pt",
                                                  "search": search_of(problem.spec), "budget": n_trials}
        self.folder.save()
        bar = TrialBar(self.progress, n_trials, f"search r{r}")
        try:
            while True:
                done = complete_trials(study)
                bar.to(done)
                if done >= n_trials:
                    break
                # a sampler per batch, seeded by (seed, round, trials done): a resumed run asks the same trials
                study.sampler = make_sampler(self.spec.sampler, multi, is_constrained, _seed(self.spec.seed, r, done))
                run_trials(study, min(n_trials, done + b.batch_size), evaluate_batch, b.batch_size, progress=False)
        finally:
            bar.close()
        journal = ()
        if self.spec.storage.kind == "journal":
            from .storage import journal_path
            path = journal_path(self.spec.storage, self.folder.path)
            journal = (str(path.relative_to(self.folder.path)),) if self.folder.path in path.parents else ()
        record = SearchRecord(name, complete_trials(study), best_trial(study))
        self.end_stage(record.to_dict(), kept=journal)
        return study, record

    # --- stage 2: the baseline ---------------------------------------------------------------
    def baseline_params(self, problem: SearchProblem) -> Params:
        """The base design as a candidate of ``problem`` (its own values of the searched variables)."""
        return {name: problem.value(name, {}) for name in problem.distributions()}

    def best_material_params(self, problem: SearchProblem, surrogate: SearchModel) -> Params | None:
        """The catalogue material with the best predicted objective at the base geometry."""
        import optuna.distributions as od
        d = problem.distributions().get("ring.material")
        if not isinstance(d, od.CategoricalDistribution):
            return None
        base = self.baseline_params(problem)
        cands = [{**base, "ring.material": m} for m in d.choices]
        ev = problem.evaluate_surrogate(surrogate, cands)
        score = ev.objectives[:, 0].copy()
        score[~feasible_mask(ev)] = float("inf")
        i = int(score.argmin())
        return cands[i] if score[i] < float("inf") else None

    def baseline_stage(self, problem: SearchProblem, surrogate: SearchModel) -> BaselineRecord:
        """Stage 2 (``BaselineStage``), run or read back: the verified base design and best catalogue
        material."""
        return self.run_or_load(BaselineStage(), RoundContext(-1, problem, surrogate))   # run or read back

    def run_baseline(self, problem: SearchProblem, surrogate: SearchModel) -> BaselineRecord:
        """Verify the base design and the catalogue material predicted best at its geometry, measure the
        bearing model's effect, and write RUN_DIR/baseline.json; the record."""
        self.begin_stage("baseline")
        from .verify import bearing_effect
        base = self.baseline_params(problem)
        mat = self.best_material_params(problem, surrogate)
        cands = [base] + ([mat] if mat is not None and mat != base else [])
        table = self.verify_candidates("baseline", problem, surrogate, cands, -1, first=self._preflight)
        effect = bearing_effect(problem, problem.design(base), settings=data_settings(self.spec.solver),
                                executor_spec=self.spec.executor)
        rec = BaselineRecord(table.candidates[0], table.candidates[1] if len(table.candidates) > 1 else None, effect)
        write_json(self.folder.file("baseline.json"), rec.to_dict())
        self.end_stage(rec.to_dict(), files=("baseline.json", "verification/baseline.csv"))
        return rec

    # --- stage 4: verification -------------------------------------------------------------------
    def verify_candidates(self, tag: str, problem: SearchProblem, surrogate: SearchModel,
                          cands: list[Params], r: int, study: Study | None = None,
                          first: FullRun | None = None) -> VerificationRecord:
        """Verify ``cands`` with the full model at the campaign's solver settings, write
        RUN_DIR/verification/TAG.csv, add the rows to the verified points, and return the verification
        record of round ``r`` (-1: the baseline). ``first``: the first candidate's run, already made."""
        from .results import write_verification_csv
        from .verify import verify
        effect = self.folder.info("baseline").get("bearing_effect") if r >= 0 else None
        res = verify(problem, cands, self.spec.executor, self.spec.verification, data_settings(self.spec.solver),
                     progress=self.progress, surrogate=surrogate, effect=effect, first=first)
        path = self.folder.file(f"verification/{tag}.csv")
        path.parent.mkdir(parents=True, exist_ok=True)
        write_verification_csv(path, res, overwrite=True)
        self.add_verified_points(tag, res, problem)
        return verification_table(res, r, problem, surrogate, study)

    def verify_stage(self, r: int, problem: SearchProblem, surrogate: SearchModel,
                     study: Study) -> VerificationRecord:
        """Round ``r``'s verification (``VerifyStage``), run or read back."""
        return self.run_or_load(VerifyStage(r), RoundContext(r, problem, surrogate, study))

    def run_verify(self, r: int, problem: SearchProblem, surrogate: SearchModel,
                   study: Study) -> VerificationRecord:
        """Pick round ``r``'s candidates from the study (ranked by the harmonic tier when ``budget.rank_pool``
        is set), verify them, write RUN_DIR/verification/rR.json and the verified values back into the
        studies; the record."""
        path = self.folder.file(f"verification/r{r}.json")
        self.begin_stage(f"verify-r{r}")
        from .select import select_candidates
        b = self.spec.budget
        k = self.round_top_k or b.top_k
        ranking = None
        from .campaign_rounds import no_candidates, verified_before
        avoid = verified_before(self.folder, r) if self.own_model is not None else []   # the loop verifies new designs
        if b.rank_pool:
            pool = select_candidates(study, problem, max(b.rank_pool, k + 1), b.min_distance, avoid)
            from .rank import rank_candidates
            cands, ranking = rank_candidates(problem, surrogate, self.harmonic_tier(), pool, k, self.progress)
        else:
            cands = select_candidates(study, problem, k, b.min_distance, avoid)
        if not cands:   # every feasible trial lies near a design verified before: nothing new to verify
            return no_candidates(self, r, path)
        table = self.verify_candidates(f"r{r}", problem, surrogate, cands, r, study)
        if ranking is not None:
            from dataclasses import replace
            table = replace(table, ranking=ranking)
        write_json(path, table.to_dict())
        self.write_back(study, table)
        from .campaign_budget import spent
        self.end_stage({"candidates": len(cands), "disagree": sum(c.disagrees for c in table.candidates),
                   "verified_feasible": sum(c.verified_feasible for c in table.candidates),
                   "spent": spent(self.folder.path, True)},   # the budget loop's state after the round
                  files=(f"verification/r{r}.json", f"verification/r{r}.csv"))
        return table

    def fast_screen(self) -> ResponseSurrogate:
        """The shipped fast tier that screens round 0 of a search on the campaign's own balance
        (``budget.prescreen``, ``webgear.optimize.prescreen``); an ``InputError`` naming the field when the
        campaign does not search on its own balance or the fast tier does not serve its space and base."""
        n = self.spec.budget.prescreen
        if not self.own_balance():
            raise InputError(Problem("budget.prescreen", n, "screens a search on the campaign's own balance "
                                     "(budget.search_model = \"balance\", from scratch): this campaign searches on "
                                     "a network (set it to 0)"))
        fast, why = self.shipped_match("fast")
        if fast is None:
            raise InputError(Problem("budget.prescreen", n, f"needs the shipped fast tier: {why} (set it to 0)"))
        return fast

    def harmonic_tier(self) -> SearchModel:
        """The shipped harmonic tier of the response surrogate, when it serves this campaign;
        an ``InputError`` naming ``budget.rank_pool`` otherwise."""
        if self.own_model is not None:
            return self.own_model   # the campaign's own balance and correction rank
        if self._harmonic is None:
            h, why = self.shipped_match("harmonic")
            if h is None:
                raise InputError(Problem("budget.rank_pool", self.spec.budget.rank_pool,
                                         f"needs the shipped harmonic tier: {why} (set it to 0)"))
            self._harmonic = h
        return self._harmonic

    def write_back(self, study: Study, table: VerificationRecord) -> None:
        """Verified values into the search study and the campaign's study ``NAME-verified``
        (``campaign_points.write_back``)."""
        from .campaign_points import write_back
        write_back(self.storage(), self.spec.name, self.spec.verification.bearing, study, table)

    def add_verified_points(self, tag: str, res: VerificationResult, problem: SearchProblem) -> None:
        """The verified rows into RUN_DIR/verified_points.parquet (``campaign_parts.add_verified_points``)."""
        add_verified_points(self.folder.file("verified_points.parquet"), tag, res, problem)

    # --- stage 5: refinement (on a network; the balance's rounds are campaign_rounds') --------------
    def refine_stage(self, r: int, spec_r: CampaignSpec) -> ResponseSurrogate:
        """Network refinement round ``r``, run or read back (``campaign_network.refine_stage``)."""
        from .campaign_network import refine_stage
        return refine_stage(self, r, spec_r)

    # --- stage 6: the recommendation -----------------------------------------------------------
    def finish_stage(self, best: Incumbent | None, rounds: list[Json],
                     budget: Json | None = None) -> CampaignResult:
        """Stage 6 (``FinishStage``), run or read back; the campaign's result."""
        rec = self.run_or_load(FinishStage(best, tuple(rounds), budget), RoundContext(-1))
        return CampaignResult(self.folder.path, dict(rec.summary), rec.status, self.folder.timings())

    def run_finish(self, best: Incumbent | None, rounds: list[Json], budget: Json | None) -> RecommendationRecord:
        """Stage 6's work (``webgear.optimize.campaign_finish``): the recommendation's record."""
        from .campaign_finish import run_finish
        return run_finish(self, best, rounds, budget)


def campaign_status(run_dir: str | os.PathLike[str]) -> Json:
    """See ``webgear.optimize.campaign_status.campaign_status``."""
    from .campaign_status import campaign_status as _status
    return _status(run_dir)


def join_worker(run_dir: str | os.PathLike[str], **kw: str | bool | None) -> Json:
    """See ``webgear.optimize.campaign_status.join_worker``."""
    from .campaign_status import join_worker as _join
    return _join(run_dir, **kw)
