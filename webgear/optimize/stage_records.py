"""What each stage of a campaign hands the next, as frozen, typed records with ``to_dict`` /
``from_dict`` (the way ``webgear.optimize.specs.CampaignSpec`` is saved and read back).

- ``SurrogateRecord``: where the search's surrogate came from (the manifest's ``surrogate`` info);
- ``Candidate``: one verified design (its params, trial, objective predicted +- std and verified,
  feasibility, disagreement, every constraint verified, the surrogate's nominal outputs);
- ``VerificationRecord``: a verification round (verification/rK.json): its candidates, bearing,
  settings, timing, the learned bearing's effect and the harmonic tier's ranking;
- ``BaselineRecord``: the base design and the best catalogue material verified, and the learned
  bearing's measured effect (baseline.json);
- ``SearchRecord``: a search round (the manifest's ``search-rK`` info);
- ``Incumbent``: the best verified feasible candidate so far (``better``);
- ``RecommendationRecord``: the campaign's end (the manifest's ``finish`` info and summary.json).

``to_dict`` writes exactly the keys, in the order, that the files of earlier runs hold, so run
folders written before these records existed read back unchanged (status, report, --resume),
and a new run's files are the same bytes as before.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, Mapping

Json = dict[str, Any]
"""A JSON object as a run folder's files hold it."""
Params = dict[str, float | str]
"""A design's searched (and held) values by variable name: a number, or a categorical level (a
ring material, a load path)."""
Folder = str | os.PathLike[str]

FIX = "delete it and run the campaign again with --resume"
"""How a run's own damaged file is made again."""


def _read(run_dir: Folder, name: str) -> Json:
    from webgear.physics.fileio import read_json
    return read_json(Path(run_dir) / name, "run_dir", FIX)


def _stage_info(run_dir: Folder, stage: str) -> Json:
    return ((_read(run_dir, "manifest.json").get("stages") or {}).get(stage) or {}).get("info") or {}


def _opt(x: float | None) -> float | None:
    return None if x is None else float(x)


@dataclass(frozen=True)
class SurrogateRecord:
    """The surrogate of the first search: ``source`` "shipped" or "trained", ``why``, and for a
    trained one its ``file``, data ``points``, ``candidates`` and active-learning points."""

    source: str
    why: str
    quality: Mapping[str, Any] = field(default_factory=dict)
    file: str | None = None
    points: int | None = None
    candidates: int | None = None
    active_points: tuple[int, ...] = ()

    def to_dict(self) -> Json:
        """The record's JSON form (what its file in the run folder holds)."""
        if self.source == "shipped":
            return {"source": self.source, "why": self.why, "quality": dict(self.quality)}
        return {"source": self.source, "why": self.why, "file": self.file, "points": self.points,
                "candidates": self.candidates, "active_points": list(self.active_points),
                "quality": dict(self.quality)}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> SurrogateRecord:
        """The record read back from its ``to_dict`` form."""
        return cls(str(d["source"]), str(d.get("why", "")), dict(d.get("quality") or {}), d.get("file"),
                   d.get("points"), d.get("candidates"), tuple(d.get("active_points") or ()))

    @classmethod
    def load(cls, run_dir: Folder) -> SurrogateRecord:
        """The surrogate stage of the run in ``run_dir`` (its manifest)."""
        return cls.from_dict(_stage_info(run_dir, "surrogate"))


@dataclass(frozen=True)
class Candidate:
    """One verified candidate (see the module docstring); ``trial`` is its search trial, None for
    the baseline's; ``quantities`` the per-quantity rows of the verification table."""

    candidate: int
    trial: int | None
    params: Mapping[str, float | str]
    objective_predicted: float | None
    objective_std: float | None
    objective_verified: float | None
    objectives_verified: tuple[float | None, ...]
    verified_feasible: bool
    disagrees: bool
    status: tuple[str, ...]
    motion: tuple[str, ...]
    constraints_verified: tuple[Mapping[str, Any], ...]
    predicted_nominal: Mapping[str, float | None]
    predicted_nominal_std: Mapping[str, float | None]
    exact: Mapping[str, float | None]
    quantities: tuple[Mapping[str, Any], ...]

    def to_dict(self) -> Json:
        """The record's JSON form (what its file in the run folder holds)."""
        d = {f.name: getattr(self, f.name) for f in fields(self)}
        for k in ("objectives_verified", "status", "motion"):
            d[k] = list(d[k])
        d["constraints_verified"] = [dict(c) for c in self.constraints_verified]
        d["quantities"] = [dict(q) for q in self.quantities]
        for k in ("params", "predicted_nominal", "predicted_nominal_std", "exact"):
            d[k] = dict(d[k])
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Candidate:
        """The record read back from its ``to_dict`` form."""
        return cls(int(d["candidate"]), d.get("trial"), dict(d["params"]), _opt(d.get("objective_predicted")),
                   _opt(d.get("objective_std")), _opt(d.get("objective_verified")),
                   tuple(_opt(x) for x in d.get("objectives_verified", [])), bool(d["verified_feasible"]),
                   bool(d["disagrees"]), tuple(d.get("status", [])), tuple(d.get("motion", [])),
                   tuple(dict(c) for c in d.get("constraints_verified", [])), dict(d.get("predicted_nominal") or {}),
                   dict(d.get("predicted_nominal_std") or {}), dict(d.get("exact") or {}),
                   tuple(dict(q) for q in d.get("quantities", [])))

    @property
    def label(self) -> str:
        """The ring material, the name people know a design by."""
        return str(self.params.get("ring.material", ""))


@dataclass(frozen=True)
class VerificationRecord:
    """A verification round (verification/rK.json; ``round`` -1 for the baseline's)."""

    round: int
    bearing: str
    settings: Mapping[str, Any]
    seconds: float
    effect: Mapping[str, Any] | None
    candidates: tuple[Candidate, ...]
    ranking: Mapping[str, Any] | None = None

    def to_dict(self) -> Json:
        """The record's JSON form (what its file in the run folder holds)."""
        d = {"round": self.round, "bearing": self.bearing, "settings": self.settings, "seconds": self.seconds,
             "effect": self.effect, "candidates": [c.to_dict() for c in self.candidates]}
        if self.ranking is not None:
            d["ranking"] = self.ranking
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> VerificationRecord:
        """The record read back from its ``to_dict`` form."""
        return cls(int(d["round"]), str(d.get("bearing", "")), d.get("settings") or {}, float(d.get("seconds", 0.0)),
                   d.get("effect"), tuple(Candidate.from_dict(c) for c in d["candidates"]), d.get("ranking"))

    @classmethod
    def load(cls, run_dir: Folder, r: int) -> VerificationRecord:
        """Round ``r``'s verification of the run in ``run_dir`` (verification/rK.json)."""
        return cls.from_dict(_read(run_dir, f"verification/r{r}.json"))

    @classmethod
    def load_all(cls, run_dir: Folder) -> list[VerificationRecord]:
        """Every round's verification of the run in ``run_dir``, in round order."""
        files = sorted((Path(run_dir) / "verification").glob("r*.json"), key=lambda f: int(f.stem[1:]))
        return [cls.load(run_dir, int(f.stem[1:])) for f in files]

    @property
    def needs_refinement(self) -> bool:
        """A candidate disagreed with its prediction, or verified infeasible."""
        return any(c.disagrees or not c.verified_feasible for c in self.candidates)


@dataclass(frozen=True)
class BaselineRecord:
    """The baseline stage (baseline.json)."""

    baseline: Candidate
    best_material: Candidate | None
    bearing_effect: Mapping[str, Any] | None

    def to_dict(self) -> Json:
        """The record's JSON form (what its file in the run folder holds)."""
        return {"baseline": self.baseline.to_dict(),
                "best_material": None if self.best_material is None else self.best_material.to_dict(),
                "bearing_effect": self.bearing_effect}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> BaselineRecord:
        """The record read back from its ``to_dict`` form."""
        bm = d.get("best_material")
        return cls(Candidate.from_dict(d["baseline"]), None if bm is None else Candidate.from_dict(bm),
                   d.get("bearing_effect"))

    @classmethod
    def load(cls, run_dir: Folder) -> BaselineRecord:
        """The baseline stage of the run in ``run_dir`` (baseline.json)."""
        return cls.from_dict(_read(run_dir, "baseline.json"))


@dataclass(frozen=True)
class SearchRecord:
    """A search round: its study, its complete trials, and its best feasible trial (number,
    value, params; None for a multi-objective search or when none is feasible)."""

    study: str
    trials: int
    best: Mapping[str, Any] | None

    def to_dict(self) -> Json:
        """The record's JSON form (what its file in the run folder holds)."""
        return {"study": self.study, "trials": self.trials, "best": None if self.best is None else dict(self.best)}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> SearchRecord:
        """The record read back from its ``to_dict`` form."""
        return cls(str(d.get("study", "")), int(d.get("trials", 0)), d.get("best"))

    @classmethod
    def load(cls, run_dir: Folder, r: int) -> SearchRecord:
        """Round ``r``'s search stage of the run in ``run_dir`` (its manifest)."""
        return cls.from_dict(_stage_info(run_dir, f"search-r{r}"))


@dataclass(frozen=True)
class Incumbent:
    """The best verified feasible candidate so far and the round that verified it."""

    objective: float
    params: Mapping[str, float | str]
    round: int
    row: Candidate

    def to_dict(self) -> Json:
        """The record's JSON form (what its file in the run folder holds)."""
        return {"objective": self.objective, "params": dict(self.params), "round": self.round,
                "row": self.row.to_dict()}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Incumbent:
        """The record read back from its ``to_dict`` form."""
        return cls(float(d["objective"]), dict(d["params"]), int(d["round"]), Candidate.from_dict(d["row"]))


def better(best: Incumbent | None, table: VerificationRecord) -> Incumbent | None:
    """The better of the incumbent and this round's best verified feasible candidate."""
    rows = [r for r in table.candidates if r.verified_feasible and r.objective_verified is not None]
    if not rows:
        return best
    top = min(rows, key=lambda r: r.objective_verified)
    cand = Incumbent(top.objective_verified, top.params, table.round, top)
    return cand if best is None or cand.objective < best.objective else best


@dataclass(frozen=True)
class RecommendationRecord:
    """The end of a campaign: its ``status`` ("complete" or "no feasible design"), the design
    file (``recommended``, None without one), the summary (summary.json's content) and the budget
    (evaluations given, spent and left, the rounds, why they stopped; None in a run folder written
    before campaigns kept it)."""

    status: str
    recommended: str | None
    summary: Mapping[str, Any] = field(default_factory=dict)
    budget: Mapping[str, Any] | None = None

    def to_dict(self) -> Json:
        """The record's JSON form (what its file in the run folder holds)."""
        out = {"status": self.status, "recommended": self.recommended, "summary": dict(self.summary)}
        return out if self.budget is None else {**out, "budget": dict(self.budget)}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> RecommendationRecord:
        """The record read back from its ``to_dict`` form."""
        return cls(str(d["status"]), d.get("recommended"), dict(d.get("summary") or {}), d.get("budget"))

    @classmethod
    def load(cls, run_dir: Folder) -> RecommendationRecord:
        """The finish stage of the run in ``run_dir`` (its manifest and summary.json)."""
        return cls.from_dict({**_stage_info(run_dir, "finish"), "summary": _read(run_dir, "summary.json")})

    def info(self) -> Json:
        """The finish stage's manifest info."""
        out = {"status": self.status, "recommended": self.recommended}
        return out if self.budget is None else {**out, "budget": dict(self.budget)}
