"""A campaign's stages as objects: each ``run(runner, ctx) -> Record`` (the work, when the stage
is not done) and ``load(folder) -> Record`` (the stage's record read back from the run folder,
when it is); ``Runner.run_or_load`` picks one of the two. A campaign is the list: the surrogate
(``SurrogateStage``), the baseline (``BaselineStage``), each round's ``round_stages(r)`` (search,
then verification; the refinement loop of ``webgear.optimize.campaign`` is a loop over them, with
the trust-region data and refits between rounds) and the recommendation (``FinishStage``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, TypeVar, Union

from .stage_records import (BaselineRecord, Incumbent, Json, RecommendationRecord, SearchRecord, SurrogateRecord,
                            VerificationRecord)

if TYPE_CHECKING:
    from optuna import Study

    from webgear.surrogates.response import ResponseSurrogate

    from .problem import SearchProblem
    from .runfolder import RunFolder
    from .search_model import BalanceSearchModel

SearchModel = Union["ResponseSurrogate", "BalanceSearchModel"]
"""What a round searches, ranks and verifies on: a response surrogate (shipped or trained on the
campaign's points) or the campaign's own harmonic balance with its learned correction."""

Record = Union[SurrogateRecord, BaselineRecord, SearchRecord, VerificationRecord, RecommendationRecord]
"""What a stage makes and reads back."""
R_co = TypeVar("R_co", bound=Record, covariant=True)
"""The record a stage makes and reads back."""
R = TypeVar("R", bound=Record)
"""The record of a stage run or read back (``Runner.run_or_load``)."""


class StageRunner(Protocol):
    """What a stage asks of the campaign's runner (``webgear.optimize.campaign.Runner``): the stages
    name the runner's work by this protocol, so they do not import the runner that imports them."""

    def run_surrogate(self) -> tuple[SearchModel, SurrogateRecord]: ...

    def run_baseline(self, problem: SearchProblem, surrogate: SearchModel) -> BaselineRecord: ...

    def run_search(self, r: int, problem: SearchProblem, surrogate: SearchModel
                   ) -> tuple[Study, SearchRecord]: ...

    def open_study(self, r: int) -> Study: ...

    def run_verify(self, r: int, problem: SearchProblem, surrogate: SearchModel,
                   study: Study) -> VerificationRecord: ...

    def run_finish(self, best: Incumbent | None, rounds: list[Json], budget: Json | None) -> RecommendationRecord: ...


@dataclass
class RoundContext:
    """What the stages of one round share: the round, its search problem (a trust region after
    round 0), its surrogate, and the round's study once the search has opened it. The stages
    around the rounds (the surrogate's, the recommendation's) have ``r`` -1, and the surrogate
    stage leaves its model here when it runs."""

    r: int
    problem: SearchProblem | None = None
    surrogate: SearchModel | None = None
    study: Study | None = None


class Stage(Protocol[R_co]):
    """One stage of a round (see the module docstring), making records of type ``R_co``."""

    @property
    def name(self) -> str: ...

    def run(self, runner: StageRunner, ctx: RoundContext) -> R_co: ...

    def load(self, folder: RunFolder) -> R_co: ...


@dataclass(frozen=True)
class SurrogateStage:
    """``surrogate``: the campaign's search model -- the shipped response surrogate, the campaign's own
    balance with its correction, or a network trained on its points (``Runner.run_surrogate``), left in
    ``ctx.surrogate``."""

    @property
    def name(self) -> str:
        """The stage's name in the run folder's manifest."""
        return "surrogate"

    def run(self, runner: StageRunner, ctx: RoundContext) -> SurrogateRecord:
        """Do the stage's work; its record (the model in ``ctx.surrogate``)."""
        ctx.surrogate, record = runner.run_surrogate()
        return record

    def load(self, folder: RunFolder) -> SurrogateRecord:
        """The stage's record read back from the run folder (the stage is done)."""
        return SurrogateRecord.from_dict(folder.info(self.name))


@dataclass(frozen=True)
class BaselineStage:
    """``baseline``: the base design and the best catalogue material on the full model, and the
    learned bearing's effect (``Runner.run_baseline``); ``ctx.r`` is -1."""

    @property
    def name(self) -> str:
        """The stage's name in the run folder's manifest."""
        return "baseline"

    def run(self, runner: StageRunner, ctx: RoundContext) -> BaselineRecord:
        """Do the stage's work; its record."""
        return runner.run_baseline(ctx.problem, ctx.surrogate)

    def load(self, folder: RunFolder) -> BaselineRecord:
        """The stage's record read back from the run folder (the stage is done)."""
        return BaselineRecord.from_dict(folder.info(self.name))


@dataclass(frozen=True)
class SearchStage:
    """``search-rK``: the optuna study on the surrogate (``Runner.run_search``)."""

    r: int

    @property
    def name(self) -> str:
        """The stage's name in the run folder's manifest."""
        return f"search-r{self.r}"

    def run(self, runner: StageRunner, ctx: RoundContext) -> SearchRecord:
        """Do the stage's work; its record."""
        ctx.study, record = runner.run_search(self.r, ctx.problem, ctx.surrogate)
        return record

    def load(self, folder: RunFolder) -> SearchRecord:
        """The stage's record read back from the run folder (the stage is done)."""
        return SearchRecord.from_dict(folder.info(self.name))


@dataclass(frozen=True)
class VerifyStage:
    """``verify-rK``: the round's best candidates on the full model (``Runner.run_verify``)."""

    r: int

    @property
    def name(self) -> str:
        """The stage's name in the run folder's manifest."""
        return f"verify-r{self.r}"

    def run(self, runner: StageRunner, ctx: RoundContext) -> VerificationRecord:
        """Do the stage's work; its record."""
        if ctx.study is None:
            ctx.study = runner.open_study(self.r)
        return runner.run_verify(self.r, ctx.problem, ctx.surrogate, ctx.study)

    def load(self, folder: RunFolder) -> VerificationRecord:
        """The stage's record read back from the run folder (the stage is done)."""
        from webgear.physics.fileio import read_json
        return VerificationRecord.from_dict(read_json(folder.file(f"verification/r{self.r}.json"), "--out"))


@dataclass(frozen=True)
class FinishStage:
    """``finish``: the best verified design ``best`` recommended, with the rounds' notes and the budget's
    record (``Runner.run_finish``: recommended.toml, summary.json, verification.csv)."""

    best: Incumbent | None
    rounds: tuple[Json, ...]
    budget: Json | None = None

    @property
    def name(self) -> str:
        """The stage's name in the run folder's manifest."""
        return "finish"

    def run(self, runner: StageRunner, ctx: RoundContext) -> RecommendationRecord:
        """Do the stage's work; its record."""
        return runner.run_finish(self.best, list(self.rounds), self.budget)

    def load(self, folder: RunFolder) -> RecommendationRecord:
        """The stage's record read back from the run folder (the stage is done)."""
        return RecommendationRecord.load(folder.path)


def round_stages(r: int) -> tuple[SearchStage, VerifyStage]:
    """The stages of round ``r``, in order."""
    return SearchStage(r), VerifyStage(r)
