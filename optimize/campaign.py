"""``run_campaign``: the main job -- surrogate, search, verification, refinement, recommendation.

Stages (each recorded in the run folder's manifest, resumed where it stopped; see
``optimize.runfolder``):

1. ``surrogate``: the shipped response surrogate when the campaign's space and base design are
   the ones it was trained on (and not ``from_scratch``); else the campaign's own full-model
   points (``optimize.data``: Sobol' candidates of the search at every band point) and a
   surrogate trained on them.
2. ``baseline``: the base design and the best catalogue material at the base geometry, verified
   with the full model (Reynolds bearings) at every scenario; the learned bearing's own effect
   on the responses, measured once at the base design.
3. ``search-rK``: an optuna study on the surrogate (``optimize.search``), trials asked and told in
   batches by ``optimize.storage.run_trials`` until the budget of complete trials.
4. ``verify-rK``: the top-k distinct feasible candidates verified with the full model
   (``optimize.verify``); the verified values are written back into the study (a study user
   attribute per trial) and into a second study ``NAME-verified``, and added to the data.
5. ``data-rK`` / ``train-rK`` (refinement): where verification disagreed with the prediction
   beyond its uncertainty (plus the learned bearing's effect) or a verified candidate was
   infeasible, new full-model points in a trust region around the incumbent, a surrogate trained
   on all the campaign's points, and another search in that region -- until the verified best
   improves by less than ``budget.tolerance`` or the rounds run out.
6. ``finish``: the best verified feasible design as ``recommended.toml`` (with the base design's
   nominal errors) and ``summary.json``.

Determinism: the sampler is re-created before every batch with a seed derived from the campaign
seed, the round and the number of complete trials, so a run interrupted at any point and resumed
asks the same trials as an uninterrupted one (trials left RUNNING by the interrupted process are
failed and asked again with the same parameters).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from physics.errors import InputError, Problem

from .runfolder import RunFolder, write_json

SHIPPED = {"located": "optimize/campaigns/located.toml"}


@dataclass
class CampaignResult:
    """What ``run_campaign`` returns: the run folder, the summary (summary.json), the status
    ("complete", or "no feasible design" when nothing verified feasible) and stage timings."""

    run_dir: Path
    summary: dict[str, Any]
    status: str
    timings_s: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"run_dir": str(self.run_dir), "status": self.status, "timings_s": self.timings_s,
                "summary": self.summary}


def resolve_config(config: Any) -> Path:
    """A campaign file path, or a shipped campaign's name."""
    from importlib import resources
    text = str(config)
    if text in SHIPPED and not Path(text).exists():
        with resources.as_file(resources.files("optimize") / "campaigns" / f"{text}.toml") as p:
            return Path(p)
    p = Path(text)
    if not p.is_file():
        raise InputError(Problem("config", text, "is neither a campaign file nor a shipped campaign (" +
                                 ", ".join(SHIPPED) + ")"))
    return p


def campaign_digest(spec: Any, quick: bool, from_scratch: bool) -> str:
    d = spec.to_dict()
    d.pop("source", None)
    d.pop("storage", None)   # where the trials live is not what the campaign is
    text = json.dumps({"spec": d, "quick": quick, "from_scratch": from_scratch}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def load(config: Any, quick: bool = False) -> Any:
    """The checked campaign of ``config`` (a path or a shipped name), shrunk by ``--quick``."""
    from .config import load_campaign
    return load_campaign(resolve_config(config), quick=quick)


def _seed(*parts: Any) -> int:
    """A 31-bit seed derived from the campaign seed and a stage's coordinates."""
    h = hashlib.sha256(json.dumps(parts, default=str).encode()).digest()
    return int.from_bytes(h[:4], "little") & 0x7FFFFFFF


def run_campaign(config: Any, out: Any = None, *, resume: bool = False, quick: bool = False,
                 from_scratch: bool = False, progress: bool = True) -> CampaignResult:
    """Run (or with ``resume`` continue) the campaign ``config`` into the run folder ``out``
    (default ``runs/NAME``); see the module docstring. Every input is checked before any work."""
    spec = config if hasattr(config, "budget") else load(config, quick)
    if hasattr(config, "budget") and quick:
        from .config import quick as quick_spec
        spec = quick_spec(spec)
    runner = Runner(spec, Path(out) if out is not None else Path("runs") / spec.name, resume=resume, quick=quick,
                    from_scratch=from_scratch, progress=progress)
    return runner.run()


class Runner:
    """One campaign run (``run_campaign``); each method is a stage, resumable from the manifest."""

    def __init__(self, spec: Any, out: Path, *, resume: bool, quick: bool, from_scratch: bool, progress: bool):
        from physics.design import load_design
        from .storage import check_url
        self.spec, self.quick, self.from_scratch, self.progress = spec, quick, from_scratch, progress
        self.base = load_design(spec.base_design)
        self.space_spec = _space_spec(spec, self.base)
        if spec.storage.kind == "rdb":
            check_url(spec.storage.url)   # an unreachable server is refused before any work
        self.folder = RunFolder(out, campaign_digest(spec, quick, from_scratch), resume=resume)
        write_json(self.folder.file("campaign.json"), {"spec": spec.to_dict(), "quick": quick,
                                                        "from_scratch": from_scratch})
        self.stage: str | None = None
        self.t0: float | None = None

    # --- plumbing ---------------------------------------------------------------------------
    def _begin(self, stage: str) -> bool:
        """True when ``stage`` must run (it is not done yet)."""
        if self.folder.done(stage):
            return False
        self.stage, self.t0 = stage, self.folder.start(stage)
        return True

    def _end(self, info: dict[str, Any]) -> None:
        self.folder.finish(self.stage, self.t0, info)
        self.stage = self.t0 = None

    def executor(self) -> Any:
        from physics.datagen import DaskExecutor, InProcessExecutor, LocalPoolExecutor
        e = self.spec.executor
        if e.kind == "serial":
            return InProcessExecutor()
        if e.kind == "dask":
            return DaskExecutor(scheduler=e.address, local_workers=e.workers if e.address is None else None)
        return LocalPoolExecutor(e.workers)

    def run(self) -> CampaignResult:
        try:
            result = self._run()
        except KeyboardInterrupt:
            self.folder.interrupted(self.stage, self.t0, "interrupted (Ctrl-C): continue with --resume")
            raise
        except BaseException as err:
            self.folder.interrupted(self.stage, self.t0, f"{type(err).__name__}: {err}")
            raise
        self.folder.close(result.status)
        return result

    def _run(self) -> CampaignResult:
        from .problem import SearchProblem
        surrogate = self.surrogate_stage()
        spec_r = self.spec
        problem = SearchProblem.from_spec(spec_r, surrogate.space, surrogate.base)
        self.baseline_stage(problem, surrogate)
        best = None
        frames_note = []
        for r in range(self.spec.budget.refine_rounds + 1):
            study = self.search_stage(r, problem, surrogate)
            table = self.verify_stage(r, problem, surrogate, study)
            prev = best
            best = _better(best, table)
            improved = prev is None or (best is not None and prev["objective"] - best["objective"]
                                        >= self.spec.budget.tolerance)
            need = any(row["disagrees"] or not row["verified_feasible"] for row in table["candidates"])
            if r == self.spec.budget.refine_rounds or not need or (r > 0 and not improved):
                frames_note.append({"round": r, "stopped": "rounds used" if r == self.spec.budget.refine_rounds else
                                    ("verification agrees" if not need else "no improvement")})
                break
            centre = best["params"] if best is not None else table["candidates"][0]["params"]
            from .data import trust_region
            spec_r = trust_region(self.spec, problem, centre, self.spec.budget.trust_radius)
            surrogate = self.refine_stage(r + 1, spec_r, surrogate)
            problem = SearchProblem.from_spec(spec_r, surrogate.space, surrogate.base)
        return self.finish_stage(best, frames_note)

    # --- stage 1: the surrogate ----------------------------------------------------------------
    def shipped_match(self) -> tuple[Any, str]:
        """The shipped surrogate if it serves this campaign, else None, and why."""
        from physics.datagen.response import design_digest
        from surrogates.response_io import bundled_response
        try:
            s = bundled_response()
        except InputError as err:
            return None, f"no shipped surrogate ({err})"
        if s.space != self.space_spec.space:
            return None, "the campaign's design space differs from the shipped surrogate's"
        if design_digest(s.base) != design_digest(self.base):
            return None, "the campaign's base design differs from the shipped surrogate's"
        return s, "the campaign's space and base design are the shipped surrogate's"

    def surrogate_stage(self) -> Any:
        from surrogates.response_io import load_response
        if self.folder.done("surrogate"):
            info = self.folder.info("surrogate")
            if info["source"] == "shipped":
                return self.shipped_match()[0]
            return load_response(self.folder.file(info["file"]))
        self._begin("surrogate")
        shipped, why = (None, "--from-scratch") if self.from_scratch else self.shipped_match()
        if shipped is not None:
            self._end({"source": "shipped", "why": why, "quality": _quality_head(shipped)})
            return shipped
        from .problem import SearchProblem
        from .data import sample_params
        problem = SearchProblem.from_spec(self.spec, self.space_spec.space, self.base)
        n_scen = len(problem.scenarios)
        n_cand = max(1, -(-self.spec.budget.dataset_points // n_scen))
        params = sample_params(problem, n_cand, _seed(self.spec.seed, "initial"))
        frame = self.generate("initial", problem, params)
        model = self.train([frame], 0)
        self._end({"source": "trained", "why": why, "file": "surrogate-r0.pt", "points": len(frame),
                   "candidates": n_cand, "quality": _quality_head(model)})
        return model

    def generate(self, name: str, problem: Any, params: list[dict[str, Any]]) -> Any:
        """The full model (dynamics.full, learned bearings) at every scenario of ``params``."""
        from .data import generate_points, points_of
        spec = self.space_spec.with_points(points_of(problem, params), name=f"{self.spec.name}-{name}")
        return generate_points(spec, self.folder.file(f"data/{name}"), self.executor(), progress=self.progress)

    def frames(self) -> list[Any]:
        """Every full-model point of the campaign so far (its datasets, and its verified rows)."""
        import pandas as pd
        from physics.datagen.store import load_dataset
        out = []
        root = self.folder.file("data")
        for d in sorted(root.iterdir()) if root.exists() else []:
            if (d / "manifest.json").exists():
                df, _ = load_dataset(d)
                out.append(df)
        ver = self.folder.file("verified_points.parquet")
        if ver.exists():
            out.append(pd.read_parquet(ver))
        return out

    def train(self, frames: list[Any], r: int) -> Any:
        from physics.datagen.store import load_dataset
        from .data import train
        _, manifest = load_dataset(self.folder.file("data/initial" if r == 0 else f"data/refine-{r}"))
        bar = _EpochBar(self.progress, f"training surrogate r{r}")
        try:
            model = train(frames, manifest, _seed(self.spec.seed, "train", r), self.quick, on_epoch=bar)
        finally:
            bar.close()
        model.save(self.folder.file(f"surrogate-r{r}.pt"), overwrite=True)
        return model

    # --- stage 3: the search ---------------------------------------------------------------------
    def study_name(self, r: int) -> str:
        return f"{self.spec.name}-r{r}"

    def search_stage(self, r: int, problem: Any, surrogate: Any) -> Any:
        import optuna
        from .samplers import make_sampler
        from .search import create_study, make_batch_evaluator
        from .storage import open_storage, run_trials
        storage = open_storage(self.spec.storage, self.folder.path)
        name = self.study_name(r)
        if self.folder.done(f"search-r{r}"):
            return optuna.load_study(study_name=name, storage=storage)
        self._begin(f"search-r{r}")
        study = create_study(self.spec, storage, name, problem)
        evaluate_batch = make_batch_evaluator(problem, surrogate)
        b = self.spec.budget
        multi = problem.spec.objective.multi
        constrained = _constrained(self.spec)
        self.folder.manifest["current_search"] = {"round": r, "study": name, "storage": _shown(self.spec.storage,
                                                                                              self.folder.path),
                                                  "surrogate": self.folder.info("surrogate").get("file")
                                                  if r == 0 else f"surrogate-r{r}.pt",
                                                  "search": _search_of(problem.spec), "budget": b.trials}
        self.folder.save()
        bar = _Bar(self.progress, b.trials, f"search r{r}")
        try:
            while True:
                done = _complete(study)
                bar.to(done)
                if done >= b.trials:
                    break
                # a sampler per batch, seeded by (seed, round, trials done): a resumed run asks the same trials
                study.sampler = make_sampler(self.spec.sampler, multi, constrained, _seed(self.spec.seed, r, done))
                run_trials(study, min(b.trials, done + b.batch_size), evaluate_batch, b.batch_size, progress=False)
        finally:
            bar.close()
        self._end({"study": name, "trials": _complete(study), "best": _best_trial(study)})
        return study


    # --- stage 2: the baseline ---------------------------------------------------------------
    def baseline_params(self, problem: Any) -> dict[str, Any]:
        """The base design as a candidate of ``problem`` (its own values of the searched variables)."""
        return {name: problem.value(name, {}) for name in problem.distributions()}

    def best_material_params(self, problem: Any, surrogate: Any) -> dict[str, Any] | None:
        """The catalogue material with the best predicted objective at the base geometry."""
        import optuna.distributions as od
        d = problem.distributions().get("ring.material")
        if not isinstance(d, od.CategoricalDistribution):
            return None
        base = self.baseline_params(problem)
        cands = [{**base, "ring.material": m} for m in d.choices]
        ev = problem.evaluate_surrogate(surrogate, cands)
        score = ev.objectives[:, 0].copy()
        score[~_feasible(ev)] = float("inf")
        i = int(score.argmin())
        return cands[i] if score[i] < float("inf") else None

    def baseline_stage(self, problem: Any, surrogate: Any) -> dict[str, Any]:
        if not self._begin("baseline"):
            return self.folder.info("baseline")
        from .verify import bearing_effect
        base = self.baseline_params(problem)
        mat = self.best_material_params(problem, surrogate)
        cands = [base] + ([mat] if mat is not None and mat != base else [])
        table = self.verify_candidates("baseline", problem, surrogate, cands, -1)
        effect = bearing_effect(problem, problem.design(base), executor_spec=self.spec.executor)
        info = {"baseline": table["candidates"][0], "best_material": table["candidates"][1] if mat is not None
                and mat != base else None, "bearing_effect": effect}
        write_json(self.folder.file("baseline.json"), info)
        self._end(info)
        return info

    # --- stage 4: verification -------------------------------------------------------------------
    def verify_candidates(self, tag: str, problem: Any, surrogate: Any, cands: list[dict[str, Any]],
                          r: int, study: Any = None) -> dict[str, Any]:
        from .results import write_verification_csv
        from .verify import verify
        effect = self.folder.info("baseline").get("bearing_effect") if r >= 0 else None
        res = verify(problem, cands, self.spec.executor, self.spec.verification, progress=self.progress,
                     surrogate=surrogate, effect=effect)
        path = self.folder.file(f"verification/{tag}.csv")
        path.parent.mkdir(parents=True, exist_ok=True)
        write_verification_csv(path, res, overwrite=True)
        self.add_verified_points(tag, res, problem)
        return _table_of(res, r, problem, surrogate, study)

    def verify_stage(self, r: int, problem: Any, surrogate: Any, study: Any) -> dict[str, Any]:
        path = self.folder.file(f"verification/r{r}.json")
        if self.folder.done(f"verify-r{r}"):
            return json.loads(path.read_text(encoding="utf-8"))
        self._begin(f"verify-r{r}")
        from .select import select_candidates
        b = self.spec.budget
        cands = select_candidates(study, problem, b.top_k, b.min_distance)
        table = self.verify_candidates(f"r{r}", problem, surrogate, cands, r, study)
        write_json(path, table)
        self.write_back(study, table)
        self._end({"candidates": len(cands), "disagree": sum(c["disagrees"] for c in table["candidates"]),
                   "verified_feasible": sum(c["verified_feasible"] for c in table["candidates"])})
        return table

    def write_back(self, study: Any, table: dict[str, Any]) -> None:
        """Verified values into the search study (a study user attribute per trial) and into the
        campaign's second study ``NAME-verified`` (one trial per verified candidate)."""
        import optuna
        from .storage import open_storage
        verified = dict(study.user_attrs.get("verified", {}))
        for c in table["candidates"]:
            if c.get("trial") is not None:
                verified[str(c["trial"])] = {k: c[k] for k in ("objective_verified", "verified_feasible", "disagrees")}
        study.set_user_attr("verified", verified)
        vs = optuna.create_study(study_name=f"{self.spec.name}-verified", storage=open_storage(
            self.spec.storage, self.folder.path), load_if_exists=True, direction="minimize")
        seen = {(t.user_attrs.get("round"), t.user_attrs.get("trial")) for t in vs.get_trials(deepcopy=False)}
        dists = study.trials[0].distributions if study.trials else {}
        for c in table["candidates"]:
            if (table["round"], c.get("trial")) in seen or c.get("objective_verified") is None:
                continue
            params = {k: v for k, v in c["params"].items() if k in dists}
            vs.add_trial(optuna.trial.create_trial(
                params=params, distributions={k: dists[k] for k in params}, value=c["objective_verified"],
                user_attrs={"round": table["round"], "trial": c.get("trial"), "verified_feasible": c["verified_feasible"],
                            "objective_predicted": c["objective_predicted"], "objective_std": c["objective_std"],
                            "bearing": self.spec.verification.bearing}))

    def add_verified_points(self, tag: str, res: Any, problem: Any) -> None:
        """The verified (candidate, scenario) rows as dataset rows (the space's columns and the
        full model's outputs, as ``dynamics.full`` stores them), marked with the bearing model
        that made them, appended to RUN_DIR/verified_points.parquet: the campaign's data."""
        import numpy as np
        import pandas as pd
        from physics.fileio import atomic_output
        cols = problem.columns(res.candidates)
        n, sc = res.run.status.shape
        df = pd.DataFrame({k: np.asarray(v) for k, v in cols.items()})
        for k, v in res.run.columns.items():
            df[k] = np.asarray(v, dtype=float).reshape(n * sc)
        for k in ("status", "motion", "error"):
            df[k] = np.asarray(getattr(res.run, k), dtype=object).reshape(n * sc)
        df["motion"] = df["motion"].where(df["motion"].notna(), "")
        df["error"] = df["error"].where(df["error"].notna(), "")
        df = df.assign(bearing=res.run.bearing, source=f"verification {tag}")
        path = self.folder.file("verified_points.parquet")
        if path.exists():
            old = pd.read_parquet(path)
            df = pd.concat([old[old["source"] != f"verification {tag}"], df], ignore_index=True)
        with atomic_output(path, overwrite=True) as tmp:
            df.to_parquet(tmp)

    # --- stage 5: refinement ------------------------------------------------------------------
    def refine_stage(self, r: int, spec_r: Any, surrogate: Any) -> Any:
        from surrogates.response_io import load_response
        from .data import sample_params
        from .problem import SearchProblem
        if self.folder.done(f"train-r{r}"):
            return load_response(self.folder.file(f"surrogate-r{r}.pt"))
        if self._begin(f"data-r{r}"):
            problem = SearchProblem.from_spec(spec_r, self.space_spec.space, self.base)
            n = max(1, -(-self.spec.budget.refine_points // len(problem.scenarios)))
            frame = self.generate(f"refine-{r}", problem, sample_params(problem, n, _seed(self.spec.seed, "refine", r)))
            self._end({"points": len(frame), "search": _search_of(spec_r)})
        self._begin(f"train-r{r}")
        model = self.train(self.frames(), r)
        self._end({"file": f"surrogate-r{r}.pt", "quality": _quality_head(model)})
        return model

    # --- stage 6: the recommendation -----------------------------------------------------------
    def finish_stage(self, best: dict[str, Any] | None, rounds: list[dict[str, Any]]) -> CampaignResult:
        from .results import DesignReport, simulate_dict, summary, write_recommended, write_summary
        from .problem import SearchProblem
        self._begin("finish")
        base_info = self.folder.info("baseline")
        problem = SearchProblem.from_spec(self.spec, self.space_spec.space, self.base)
        reports = {}
        for who, row in (("baseline", base_info["baseline"]), ("best_material", base_info.get("best_material")),
                         ("recommended", best["row"] if best else None)):
            if row is None:
                continue
            design = problem.design(row["params"])
            path = None
            if who == "recommended":
                path = self.folder.file("recommended.toml")
                write_recommended(path, design, made_by=f"webgear campaign {self.spec.name} (round {best['round']})",
                                  base=self.base)
            reports[who] = DesignReport(name=who, predicted=row.get("predicted_nominal", {}),
                                        predicted_std=row.get("predicted_nominal_std"), verified=simulate_dict(design),
                                        objective={"predicted": row["objective_predicted"],
                                                   "predicted_std": row["objective_std"],
                                                   "verified": row["objective_verified"]},
                                        constraints=row.get("constraints_verified", []), exact=row.get("exact"),
                                        path=str(path) if path else None,
                                        extra={"label": row["params"].get("ring.material", ""), "params": row["params"]})
        from physics.dynamics.settings import SolverSettings
        data = summary(reports["baseline"], reports.get("recommended", reports["baseline"]), SolverSettings(),
                       extra={"campaign": self.spec.name, "seed": self.spec.seed, "objective_name": self.spec.objective.output
                              + f" ({self.spec.objective.kind})", "rounds": rounds,
                              "timings_s": self.folder.timings()})
        if "recommended" not in reports:
            data["recommended"] = None
        if "best_material" in reports:
            data["best_material"] = reports["best_material"].to_dict()
        write_summary(self.folder.file("summary.json"), data, overwrite=True)
        status = "complete" if best is not None else "no feasible design"
        self._end({"status": status, "recommended": "recommended.toml" if best else None})
        data["timings_s"] = self.folder.timings()
        return CampaignResult(self.folder.path, data, status, self.folder.timings())


# --- small helpers --------------------------------------------------------------------------------
def _space_spec(spec: Any, base: Any) -> Any:
    """The campaign's space as a ``dynamics.full`` dataset spec: the named spec file's settings
    (learned bearings, the solver settings of its data) with the campaign's base design."""
    from physics.datagen.spec import DatasetSpec
    from physics.design import shipped_designs
    from physics.datagen.response import design_digest
    settings: dict[str, Any] = {"bearing": "surrogate", "solver": {"lyapunov": False, "record_series": False}}
    src = _spec_file(spec.space)
    if src is not None:
        from physics.tomlio import read_toml
        settings = dict(read_toml(src).get("settings", settings))
    name = spec.base_design if spec.base_design in shipped_designs() else str(Path(spec.base_design).resolve())
    settings["base_design"] = name
    settings["base_design_digest"] = design_digest(base)
    table = {"dataset": {"name": spec.name, "evaluator": "dynamics.full", "n_points": 1, "seed": spec.seed},
             "settings": settings, "variables": spec.space_table}
    return DatasetSpec.from_dict(table, f"campaign {spec.name} space")


def _spec_file(space: str) -> Path | None:
    if space == "inline":
        return None
    p = Path(space)
    if p.is_file():
        return p
    root = Path(__file__).resolve().parents[1] / "datasets" / "specs" / f"{space}.toml"
    return root if root.is_file() else None


def _quality_head(model: Any) -> dict[str, Any]:
    q = getattr(model, "quality_", None) or {}
    return {"headline": q.get("headline"), "test_data": q.get("test_data")}


def _constrained(spec: Any) -> bool:
    e = spec.constraints.exact
    return bool(spec.constraints.learned) or any(
        v not in (None, False) for v in (e.shear_safety_factor, e.max_windup_deg, e.ring_fits, e.spline_free))


def _complete(study: Any) -> int:
    import optuna
    return len(study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,)))


def _best_trial(study: Any) -> dict[str, Any] | None:
    import optuna
    trials = [t for t in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
              if t.user_attrs.get("feasible", True) and all(c <= 0 for c in t.user_attrs.get("constraints", []))]
    if not trials or len(study.directions) > 1:
        return None
    t = min(trials, key=lambda t: t.value)
    return {"number": t.number, "value": t.value, "params": t.params}


def _shown(storage: Any, run_dir: Path) -> str:
    """The storage as a URL a user can give optuna-dashboard, without any password."""
    from .storage import journal_path, redact
    if storage.kind == "journal":
        return str(journal_path(storage, run_dir))
    return redact(storage.url)


def _search_of(spec: Any) -> dict[str, Any]:
    s = spec.search
    return {"bounds": {k: list(v) for k, v in s.bounds.items()}, "fixed": dict(s.fixed), "materials": list(s.materials)}


def _better(best: dict[str, Any] | None, table: dict[str, Any]) -> dict[str, Any] | None:
    """The better of the incumbent and this round's best verified feasible candidate."""
    rows = [r for r in table["candidates"] if r["verified_feasible"] and r.get("objective_verified") is not None]
    if not rows:
        return best
    top = min(rows, key=lambda r: r["objective_verified"])
    cand = {"objective": top["objective_verified"], "params": top["params"], "round": table["round"], "row": top}
    return cand if best is None or cand["objective"] < best["objective"] else best


class _Bar:
    """A tqdm bar (stderr) that can jump to a count; nothing when progress is off."""

    def __init__(self, on: bool, total: int, desc: str):
        self.bar = None
        if on:
            from tqdm import tqdm
            self.bar = tqdm(total=total, desc=desc, unit="trial")

    def to(self, n: int) -> None:
        if self.bar is not None:
            self.bar.update(n - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


class _EpochBar:
    def __init__(self, on: bool, desc: str):
        self.bar = None
        if on:
            from tqdm import tqdm
            self.bar = tqdm(desc=desc, unit="epoch")

    def __call__(self, tag: str, epoch: int, val: float) -> None:
        if self.bar is not None:
            self.bar.set_description(f"training {tag}")
            self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _table_of(res: Any, r: int, problem: Any, surrogate: Any, study: Any = None) -> dict[str, Any]:
    """A verification as the campaign keeps it: one dict per candidate (its params and trial
    number, the objective predicted +/- std and verified, feasibility, disagreement, every
    constraint verified, the surrogate's outputs at the design's nominal point)."""
    import numpy as np
    cands = res.candidates
    pred = surrogate.predict_all(problem.candidate_columns(cands))
    numbers = _trial_numbers(study, cands) if study is not None else [None] * len(cands)
    out = []
    for i, params in enumerate(cands):
        cons = [{"name": name, "value": _f(cv.value[i]), "limit": _f(cv.limit), "sense": cv.sense,
                 "satisfied": bool(cv.satisfied[i]), "exact": bool(cv.exact)}
                for name, cv in res.verified.constraints.items()]
        out.append({
            "candidate": i, "trial": numbers[i], "params": _plain(params),
            "objective_predicted": _f(res.predicted.objectives[i, 0]) if res.predicted is not None else None,
            "objective_std": _f(res.predicted.objectives_std[i, 0]) if res.predicted is not None else None,
            "objective_verified": _f(res.verified.objectives[i, 0]),
            "objectives_verified": [_f(x) for x in res.verified.objectives[i]],
            "verified_feasible": bool(res.verified_feasible[i]), "disagrees": bool(res.disagrees[i]),
            "status": [str(x) for x in res.run.status[i]], "motion": [str(x) for x in res.run.motion[i]],
            "constraints_verified": cons,
            "predicted_nominal": {k: _f(pred.mean[i, j]) for j, k in enumerate(pred.outputs)},
            "predicted_nominal_std": {k: _f(pred.std[i, j]) for j, k in enumerate(pred.outputs)},
            "exact": {k: _f(np.asarray(v)[i]) for k, v in pred.exact.items()},
            "quantities": [q for q in res.table if q["candidate"] == i]})
    return {"round": r, "bearing": res.run.bearing, "settings": res.run.settings, "seconds": res.seconds,
            "effect": res.effect, "candidates": out}


def _trial_numbers(study: Any, cands: list[dict[str, Any]]) -> list[int | None]:
    import optuna
    found: list[int | None] = []
    trials = study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
    for p in cands:
        t = next((t for t in trials if t.params == p), None)
        found.append(None if t is None else t.number)
    return found


def _f(x: Any) -> float | None:
    import math
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _plain(d: Any) -> Any:
    import numpy as np
    return {k: (v.item() if isinstance(v, np.generic) else v) for k, v in d.items()}


def _feasible(ev: Any) -> Any:
    import numpy as np
    return np.asarray(ev.feasible, dtype=bool) & np.all(np.asarray(ev.violations) <= 0, axis=1)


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
    from surrogates.response_io import bundled_response, load_response
    from .problem import SearchProblem
    from .search import make_batch_evaluator
    from .storage import open_storage, run_trials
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
    run_trials(s, cur["budget"], evaluate_batch, spec.budget.batch_size, progress=progress)
    # the study's count of complete trials grew by this much while this worker ran (its own and others')
    return {"study": name, "evaluated": _complete(s) - before, "complete": _complete(s), "budget": cur["budget"]}
