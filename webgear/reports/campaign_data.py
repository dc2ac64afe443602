"""A campaign run folder read back for its report: ``load_run(run_dir) -> RunRecords``.

Everything comes from the folder's own files (manifest.json, campaign.json, baseline.json,
verification/rK.json, summary.json, recommended.toml, the optuna journal, data/,
verified_points.parquet) and from the surrogate that served the last search: the shipped one
(``webgear.surrogates.response_io.bundled_response``) when the manifest says so, else the folder's
surrogate-rK.pt. Nothing in the folder is written.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from webgear.physics.errors import InputError, Problem
from webgear.physics.fileio import read_json, read_parquet


@dataclass
class RunRecords:
    """The records of one campaign run (see the module docstring)."""

    path: Path
    manifest: dict[str, Any]
    saved: dict[str, Any]          # campaign.json: {"spec" (the CampaignSpec), "quick", "from_scratch"}
    spec: Any                      # CampaignSpec
    baseline: dict[str, Any]
    rounds: list[dict[str, Any]]   # verification/rK.json, in round order
    summary: dict[str, Any] | None
    surrogate: Any
    surrogate_source: str          # "shipped" or the file name
    problem: Any                   # SearchProblem of the last search (its bounds)
    studies: dict[str, Any] = field(default_factory=dict)   # name -> optuna Study
    datasets: list[Any] = field(default_factory=list)       # (name, DataFrame) of data/*
    verified_points: Any = None                            # DataFrame or None

    @property
    def status(self) -> str:
        """The run's state from its stages' files and its last run (``runfolder.run_state``)."""
        from webgear.optimize.runfolder import run_state
        return run_state(self.path, self.manifest)[0]


def _json(path: Path) -> Any:
    return read_json(path, "run_dir")


def load_run(run_dir: Any) -> RunRecords:
    """Read a campaign run folder (an ``InputError`` when it is not one, or when a done stage's
    files are missing or changed: the report of a damaged run would show what is not there)."""
    from webgear.optimize.campaign_status import read_run
    from webgear.optimize.runfolder import recover_hint, run_state
    path, manifest, saved = read_run(run_dir)
    spec = saved["spec"]
    _, damage = run_state(path, manifest)
    if damage:
        what = "; ".join(d for ds in damage.values() for d in ds)
        raise InputError(Problem("run_dir", str(path), f"is damaged: {what}; {recover_hint(path, manifest)}"))
    if not (path / "baseline.json").is_file():
        raise InputError(Problem("run_dir", str(path), "holds a campaign that has not passed its baseline stage: "
                                 "finish it with 'webgear campaign run --resume'"))
    rounds = [_json(f) for f in sorted((path / "verification").glob("r*.json"), key=lambda f: int(f.stem[1:]))]
    summary = _json(path / "summary.json") if (path / "summary.json").is_file() else None
    surrogate, source = _surrogate(path, manifest)
    problem = _problem(spec, manifest, surrogate)
    return RunRecords(path=path, manifest=manifest, saved=saved, spec=spec, baseline=_json(path / "baseline.json"),
                      rounds=rounds, summary=summary, surrogate=surrogate, surrogate_source=source, problem=problem,
                      studies=_studies(path, spec), datasets=_datasets(path), verified_points=_verified(path))


def _surrogate(path: Path, manifest: dict[str, Any]) -> tuple[Any, str]:
    """The surrogate of the last search: the shipped one or the folder's surrogate-rK.pt."""
    from webgear.surrogates.response_io import bundled_response, load_response
    cur = manifest.get("current_search") or {}
    name = cur.get("surrogate")
    if name is None:
        name = (manifest.get("stages", {}).get("surrogate", {}).get("info") or {}).get("file")
    if name in (None, "shipped"):
        return bundled_response(), "shipped"
    return load_response(path / name), str(name)


def _problem(spec: Any, manifest: dict[str, Any], surrogate: Any) -> Any:
    """The SearchProblem of the last search (a refinement round's trust region included)."""
    from webgear.optimize.problem import SearchProblem
    sr = (manifest.get("current_search") or {}).get("search")
    if sr:
        spec = replace(spec, search=replace(spec.search, bounds={k: tuple(v) for k, v in sr["bounds"].items()},
                                            fixed=sr["fixed"], materials=tuple(sr["materials"]) or spec.search.materials))
    return SearchProblem.from_spec(spec, surrogate.space, surrogate.base)


def _studies(path: Path, spec: Any) -> dict[str, Any]:
    """The campaign's optuna studies (rK searches and NAME-verified), from its storage."""
    import optuna
    from webgear.optimize.storage import open_storage
    try:
        storage = open_storage(spec.storage, path)
        names = [s.study_name for s in optuna.get_all_study_summaries(storage, include_best_trial=False)]
    except Exception as err:  # an unreachable database: the report says so instead of failing
        return {"error": f"{type(err).__name__}: {err}"}
    return {n: optuna.load_study(study_name=n, storage=storage) for n in sorted(names)}


def _datasets(path: Path) -> list[Any]:
    from webgear.physics.datagen.store import load_dataset
    root = path / "data"
    out = []
    for d in sorted(root.iterdir()) if root.is_dir() else []:
        if (d / "manifest.json").is_file():
            out.append((d.name, load_dataset(d)[0]))
    return out


def _verified(path: Path) -> Any:
    f = path / "verified_points.parquet"
    return read_parquet(f, "run_dir") if f.is_file() else None
