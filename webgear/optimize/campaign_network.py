"""A campaign whose search model is a network trained on its own full-model points
(``[budget] search_model = "network"``): the first dataset and its active-learning rounds (stage 1),
and a refinement round's trust-region points and retraining (stage 5). The runner
(``webgear.optimize.campaign.Runner``) is named by ``NetworkRunner``, so this module does not import
the runner that imports it."""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

from .campaign_parts import EpochBar, quality_head, search_of, warn_missed_targets
from .stage_records import Json, Params, SurrogateRecord

if TYPE_CHECKING:
    import pandas as pd

    from webgear.physics.datagen.spec import DatasetSpec
    from webgear.physics.design import Design
    from webgear.surrogates.response import ResponseSurrogate

    from .problem import SearchProblem
    from .runfolder import RunFolder
    from .specs import CampaignSpec


class NetworkRunner(Protocol):
    """What the network's stages ask of the campaign's runner."""

    spec: CampaignSpec
    base: Design
    space_spec: DatasetSpec
    folder: RunFolder
    quick: bool
    progress: bool

    def seed_of(self, *parts: int | str) -> int: ...

    def generate(self, name: str, problem: SearchProblem, params: list[Params]) -> pd.DataFrame: ...

    def begin_stage(self, stage: str) -> bool: ...

    def end_stage(self, info: Json, files: tuple[str, ...] = (), kept: tuple[str, ...] = ()) -> None: ...


def trained_surrogate(runner: NetworkRunner, why: str) -> ResponseSurrogate:
    """Stage 1 on a network (begun by the runner): the first dataset (``campaign_budget.dataset_designs``
    Sobol' designs at every band point), a network trained on it, then ``active_rounds`` rounds of
    ``active_candidates`` and retraining; RUN_DIR/surrogate-r0.pt and the stage's record."""
    from .campaign_budget import dataset_designs
    from .data import sample_params
    from .problem import SearchProblem
    problem = SearchProblem.from_spec(runner.spec, runner.space_spec.space, runner.base)
    n_cand = dataset_designs(runner.spec.budget, len(problem.scenarios), "network")
    params = sample_params(problem, n_cand, runner.seed_of("initial"))
    frame = runner.generate("initial", problem, params)
    model = train(runner, [frame], 0)
    active = []
    for a in range(runner.spec.budget.active_rounds):
        picked = active_candidates(runner, problem, model, a)
        active.append(len(runner.generate(f"active-{a + 1}", problem, picked)))
        model = train(runner, frames(runner), 0)
    warn_missed_targets(model, "surrogate-r0.pt (trained for this campaign)", runner.progress)
    runner.end_stage(SurrogateRecord("trained", why, quality_head(model), "surrogate-r0.pt", len(frame), n_cand,
                                     tuple(active)).to_dict(), files=("surrogate-r0.pt",))
    return model


def active_candidates(runner: NetworkRunner, problem: SearchProblem, model: ResponseSurrogate, a: int) -> list[Params]:
    """Active learning inside the search region: of 16 x ``active_batch`` Sobol' candidates, the
    buildable ones where the surrogate is least sure of the objective (largest predicted std),
    kept ``min_distance`` apart (``webgear.surrogates.active.greedy_diverse``); each is evaluated at every
    band point."""
    import numpy as np

    from webgear.surrogates.active import greedy_diverse

    from .data import sample_params
    b = runner.spec.budget
    k = max(1, -(-b.active_batch // len(problem.scenarios)))
    cands = sample_params(problem, 16 * k, runner.seed_of("active", a))
    ev = problem.evaluate_surrogate(model, cands)
    score = np.where(ev.buildable, ev.objectives_std[:, 0], -np.inf)
    U = np.array([[problem.unit_params(c).get(n, 0.0) for n in problem.distributions()] for c in cands])
    return [cands[i] for i in greedy_diverse(score, U, k, b.min_distance)]


def frames(runner: NetworkRunner) -> list[pd.DataFrame]:
    """Every full-model point of the campaign so far (its datasets, and its verified rows)."""
    from webgear.physics.datagen.store import load_dataset
    from webgear.physics.fileio import read_parquet
    out = []
    root = runner.folder.file("data")
    for d in sorted(root.iterdir()) if root.exists() else []:
        if (d / "manifest.json").exists():
            df, _ = load_dataset(d)
            out.append(df)
    ver = runner.folder.file("verified_points.parquet")
    if ver.exists():
        out.append(read_parquet(ver, "--out", "delete it and run the campaign again with --resume"))
    return out


def train(runner: NetworkRunner, data: list[pd.DataFrame], r: int) -> ResponseSurrogate:
    """Train the response surrogate of round ``r`` on ``data`` and save it as RUN_DIR/surrogate-rR.pt."""
    from webgear.physics.datagen.store import load_dataset

    from .data import train as train_network
    _, manifest = load_dataset(runner.folder.file("data/initial" if r == 0 else f"data/refine-{r}"))
    bar = EpochBar(runner.progress, f"training surrogate r{r}")
    try:
        model = train_network(data, manifest, runner.seed_of("train", r), runner.quick, on_epoch=bar)
    finally:
        bar.close()
    model.save(runner.folder.file(f"surrogate-r{r}.pt"), overwrite=True)
    return model


def refine_stage(runner: NetworkRunner, r: int, spec_r: CampaignSpec) -> ResponseSurrogate:
    """Refinement round ``r``, run or read back: ``refine_points`` new full-model points in the trust region
    of ``spec_r`` (``data-rR``) and the network retrained on every point so far (``train-rR``,
    RUN_DIR/surrogate-rR.pt); the network."""
    from webgear.surrogates.response_io import load_response

    from .data import sample_params
    from .problem import SearchProblem
    if runner.folder.done(f"train-r{r}"):
        return load_response(runner.folder.file(f"surrogate-r{r}.pt"))
    if runner.begin_stage(f"data-r{r}"):
        problem = SearchProblem.from_spec(spec_r, runner.space_spec.space, runner.base)
        n = max(1, -(-runner.spec.budget.refine_points // len(problem.scenarios)))
        frame = runner.generate(f"refine-{r}", problem, sample_params(problem, n, runner.seed_of("refine", r)))
        runner.end_stage({"points": len(frame), "search": search_of(spec_r)})
    runner.begin_stage(f"train-r{r}")
    model = train(runner, frames(runner), r)
    runner.end_stage({"file": f"surrogate-r{r}.pt", "quality": quality_head(model)}, files=(f"surrogate-r{r}.pt",))
    return model
