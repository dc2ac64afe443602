"""The campaign runner's small parts: its space as a dataset spec, study counts, the
verification table it keeps per candidate, and its progress bars (``webgear.optimize.campaign``)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from .results import plain, plain_number
from .stage_records import Json, Params, VerificationRecord

if TYPE_CHECKING:
    import numpy as np
    from optuna import Study

    from webgear.physics.datagen.spec import DatasetSpec
    from webgear.physics.design import Design
    from webgear.surrogates.response import ResponseSurrogate

    from .campaign_stages import SearchModel
    from .evaluation import Evaluation
    from .problem import SearchProblem
    from .specs import CampaignSpec, StorageSpec
    from .verify import VerificationResult


def space_spec_of(spec: CampaignSpec, base: Design) -> DatasetSpec:
    """The campaign's space as a ``dynamics.full`` dataset spec: the named spec file's settings
    (learned bearings, the solver settings of its data) with the campaign's base design and the
    campaign's solver settings (``spec.solver``) over its ``[settings.solver]``."""
    from webgear.physics.datagen.spec import DatasetSpec
    from webgear.physics.design import shipped_designs
    from webgear.physics.datagen.response import SOLVER_DEFAULTS, design_digest
    from .config_space import space_file
    settings: dict[str, Any] = {"bearing": "surrogate", "solver": dict(SOLVER_DEFAULTS)}
    src = space_file(spec.space)
    if src is not None:
        from webgear.physics.tomlio import read_toml
        settings = dict(read_toml(src).get("settings", settings))
    settings["solver"] = {**dict(settings.get("solver") or {}), **spec.solver}
    name = spec.base_design if spec.base_design in shipped_designs() else str(Path(spec.base_design).resolve())
    settings["base_design"] = name
    settings["base_design_digest"] = design_digest(base)
    table = {"dataset": {"name": spec.name, "evaluator": "dynamics.full", "n_points": 1, "seed": spec.seed},
             "settings": settings, "variables": spec.space_table}
    return DatasetSpec.from_dict(table, f"campaign {spec.name} space")


def quality_head(model: ResponseSurrogate) -> Json:
    """A surrogate's quality in brief: the ``headline`` and ``test_data`` of its ``quality_``, and the targets
    it missed."""
    from webgear.surrogates.response_io import missed_targets
    q = getattr(model, "quality_", None) or {}
    return {"headline": q.get("headline"), "test_data": q.get("test_data"), "missed_targets": missed_targets(model)}


def settings_note(model: ResponseSurrogate, solver: dict[str, Any], progress: bool) -> dict[str, Any]:
    """The solver settings (name -> [the surrogate's data, the campaign's]) at which the shipped
    ``model``'s data were made other than the campaign's; with ``progress``, one warning line on
    stderr saying so (the surrogate still guides the search; the full-model stages use the
    campaign's settings and judge it)."""
    import sys

    from .solver import surrogate_settings_differ
    differ = surrogate_settings_differ(model, solver)
    if differ and progress:
        shown = ", ".join(f"{k} {a} (campaign {b})" for k, (a, b) in differ.items())
        print(f"webgear: warning: the shipped response surrogate's data were made at other solver settings: {shown}; "
              "the verification runs at the campaign's", file=sys.stderr)
    return differ


def warn_missed_targets(model: ResponseSurrogate, name: str, progress: bool) -> None:
    """With ``progress``, one warning line on stderr naming the targets ``model`` missed."""
    import sys

    from webgear.surrogates.response_io import missed_targets_line
    line = missed_targets_line(model, name)
    if progress and line:
        print(f"webgear: warning: {line}", file=sys.stderr, flush=True)


def complete_trials(study: Study) -> int:
    """The number of complete trials of ``study``."""
    import optuna
    return len(study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,)))


def best_trial(study: Study) -> Json | None:
    """The feasible complete trial of least value (its number, value and params), None when there is none
    or the study has several objectives."""
    import optuna
    trials = [t for t in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
              if t.user_attrs.get("feasible", True) and all(c <= 0 for c in t.user_attrs.get("constraints", []))]
    if not trials or len(study.directions) > 1:
        return None
    t = min(trials, key=lambda t: t.value)
    return {"number": t.number, "value": t.value, "params": t.params}


def shown_storage(storage: StorageSpec, run_dir: Path) -> str:
    """The storage as a URL a user can give optuna-dashboard, without any password."""
    from .storage import journal_path, redact
    if storage.kind == "journal":
        return str(journal_path(storage, run_dir))
    return redact(storage.url)


def search_of(spec: CampaignSpec) -> Json:
    """The search region of ``spec``: the bounds, the fixed values and the materials."""
    s = spec.search
    return {"bounds": {k: list(v) for k, v in s.bounds.items()}, "fixed": dict(s.fixed), "materials": list(s.materials)}


class TrialBar:
    """A tqdm bar (stderr) that can jump to a count; nothing when progress is off."""

    def __init__(self, on: bool, total: int, desc: str):
        self.bar = None
        if on:
            from tqdm import tqdm
            self.bar = tqdm(total=total, desc=desc, unit="trial")

    def to(self, n: int) -> None:
        """Move the bar to ``n``."""
        if self.bar is not None:
            self.bar.update(n - self.bar.n)

    def close(self) -> None:
        """Close the bar."""
        if self.bar is not None:
            self.bar.close()


class EpochBar:
    """A tqdm bar (stderr) counting training epochs, called once per epoch; nothing when progress is off."""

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
        """Close the bar."""
        if self.bar is not None:
            self.bar.close()


def verification_table(res: VerificationResult, r: int, problem: SearchProblem, surrogate: SearchModel,
                       study: Study | None = None) -> VerificationRecord:
    """A verification as the campaign keeps it: one ``Candidate`` each (its params and trial
    number, the objective predicted +/- std and verified, feasibility, disagreement, every
    constraint verified, the surrogate's outputs at the design's nominal point)."""
    import numpy as np
    cands = res.candidates
    pred = surrogate.predict_all(problem.candidate_columns(cands))
    numbers = _trial_numbers(study, cands) if study is not None else [None] * len(cands)
    out = []
    for i, params in enumerate(cands):
        cons = [{"name": name, "value": plain_number(cv.value[i]), "limit": plain_number(cv.limit), "sense": cv.sense,
                 "satisfied": bool(cv.satisfied[i]), "exact": bool(cv.exact)}
                for name, cv in res.verified.constraints.items()]
        out.append({
            # the round's held values too (a trust region holds the material and the load path), so that
            # the params say the whole design whichever round's problem reads them
            "candidate": i, "trial": numbers[i], "params": plain({**problem.fixed, **params}),
            "objective_predicted": plain_number(res.predicted.objectives[i, 0]) if res.predicted is not None else None,
            "objective_std": plain_number(res.predicted.objectives_std[i, 0]) if res.predicted is not None else None,
            "objective_verified": plain_number(res.verified.objectives[i, 0]),
            "objectives_verified": [plain_number(x) for x in res.verified.objectives[i]],
            "verified_feasible": bool(res.verified_feasible[i]), "disagrees": bool(res.disagrees[i]),
            "status": [str(x) for x in res.run.status[i]], "motion": [str(x) for x in res.run.motion[i]],
            "constraints_verified": cons,
            "predicted_nominal": {k: plain_number(pred.mean[i, j]) for j, k in enumerate(pred.outputs)},
            "predicted_nominal_std": {k: plain_number(pred.std[i, j]) for j, k in enumerate(pred.outputs)},
            "exact": {k: plain_number(np.asarray(v)[i]) for k, v in pred.exact.items()},
            "quantities": [q for q in res.table if q["candidate"] == i]})
    return VerificationRecord.from_dict({"round": r, "bearing": res.run.bearing, "settings": res.run.settings,
                                         "seconds": res.seconds, "effect": res.effect, "candidates": out})


def _trial_numbers(study: Study, cands: list[Params]) -> list[int | None]:
    import optuna
    found: list[int | None] = []
    trials = study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
    for p in cands:
        t = next((t for t in trials if t.params == p), None)
        found.append(None if t is None else t.number)
    return found


def feasible_mask(ev: Evaluation) -> np.ndarray:
    """Which evaluated designs are feasible (``ev.feasible``) with no constraint violated (violation <= 0)."""
    import numpy as np
    return np.asarray(ev.feasible, dtype=bool) & np.all(np.asarray(ev.violations) <= 0, axis=1)
