"""The run folder of a campaign: everything one run makes, in one place, and its manifest.

``RUN_DIR/manifest.json`` records the campaign (its digest, so that ``--resume`` refuses another
campaign), the versions, the seed, and every stage with its status, its timings and what it
made. A stage is marked done only after its outputs are written (atomically), so an interrupted
run resumes at the first stage that is not done and repeats nothing that finished. The manifest
records the size and SHA-256 of every file a stage made; a done stage whose files are missing
or changed since is not done (``damage``): ``campaign status`` and ``report campaign`` name the
files, and ``--resume`` makes them again.

Layout::

    RUN_DIR/manifest.json        stages, timings, versions, seeds, the storage URL without password
    RUN_DIR/campaign.json        the checked campaign as run (after --quick)
    RUN_DIR/optuna.journal       optuna's JournalStorage (the default storage)
    RUN_DIR/data/NAME/           the campaign's full-model datasets (webgear dataset format)
    RUN_DIR/surrogate-rK.pt      the response surrogate of round K (when the campaign trains one)
    RUN_DIR/verification.csv     every verified (candidate, scenario) row of every round
    RUN_DIR/verification.json    the verification table (predicted +/- std against verified)
    RUN_DIR/recommended.toml     the recommended design (verified; `webgear simulate --design` it)
    RUN_DIR/summary.json         baseline against recommended, predicted and verified
"""

from __future__ import annotations

import hashlib
import os
import platform
import sys
import time
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from webgear.physics import __version__
from webgear.physics.errors import InputError, Problem
from webgear.physics.datagen.store import write_json_atomic
from webgear.physics.fileio import folder_manifest, git_revision, output_problem

FORMAT = "webgear-campaign/1"


def now() -> str:
    """The current UTC time, ISO 8601 to the second."""
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def versions() -> dict[str, str]:
    """The versions a campaign's results depend on."""
    import numpy
    import optuna
    import scipy
    import torch
    return {"webgear": __version__, "git": git_revision(), "python": sys.version.split()[0],
            "numpy": numpy.__version__, "scipy": scipy.__version__, "optuna": optuna.__version__,
            "torch": torch.__version__}


class RunFolder:
    """A campaign's folder and its manifest (see the module docstring).

    Parameters
    ----------
    path : path
        The folder (made if missing).
    digest : str
        The campaign's digest: a new folder records it, an existing one must hold the same.
    resume : bool
        Continue an existing run. Without it an existing, non-empty folder is an error (nothing
        finished is overwritten by accident).
    """

    def __init__(self, path: str | os.PathLike[str], digest: str, resume: bool = False):
        self.path = Path(path)
        self.manifest_path = self.path / "manifest.json"
        problem = output_problem(self.path, folder=True, reuse=True)
        if problem:
            raise InputError(Problem("--out", str(self.path), problem))
        self.new = not self.manifest_path.exists()
        self.made_folder = not self.path.exists()
        if not self.new:
            if not resume:
                raise InputError(Problem("--out", str(self.path), "already holds a campaign run; pass --resume to "
                                         "continue it, or choose another folder"))
            self.manifest = folder_manifest(self.path, "--out", FORMAT, "start the run again in a new folder")
            if self.manifest.get("campaign_digest") != digest:
                if _before_budget(self.path):
                    raise InputError(Problem("--out", str(self.path), "holds a run made before campaigns had a "
                                             "full-model budget ([budget] full_model_evaluations) and searched on "
                                             "their own harmonic balance: it cannot be resumed (campaign status and "
                                             "report campaign still read it); start the campaign in a new folder"))
                raise InputError(Problem("--out", str(self.path), "holds a run of another campaign (or of other "
                                         "options: --quick, --from-scratch); a resumed run must be the same campaign"))
        elif resume:
            raise InputError(Problem("--resume", str(self.path), "there is nothing to resume: the folder "
                                     f"{'does not exist' if self.made_folder else 'holds no campaign run'}; run "
                                     "without --resume to start the campaign"))
        else:
            if self.path.exists() and any(self.path.iterdir()):
                raise InputError(Problem("--out", str(self.path), "exists and is not empty, and holds no campaign run; "
                                         "choose another folder"))
            self.manifest = {"format": FORMAT, "campaign_digest": digest, "created": now(),
                             "versions": versions(), "machine": {"host": platform.node(), "cpus": os.cpu_count(),
                                                                 "platform": platform.platform()},
                             "stages": {}, "runs": []}
        self._run = {"started": now(), "pid": os.getpid(), "host": platform.node(), "argv": sys.argv[1:],
                     "status": "running"}
        self.manifest.setdefault("runs", []).append(self._run)

    def open(self) -> None:
        """Make the folder and write the manifest (after every check of the run has passed)."""
        self.path.mkdir(parents=True, exist_ok=True)
        self.save()

    def discard(self) -> None:
        """Remove what a new run wrote before any stage started (a refusal leaves nothing)."""
        if not self.new or self.manifest["stages"]:
            return
        for name in ("manifest.json", "campaign.json"):
            (self.path / name).unlink(missing_ok=True)
        if self.made_folder and self.path.is_dir() and not any(self.path.iterdir()):
            self.path.rmdir()

    def save(self) -> None:
        """Write the manifest (atomically)."""
        write_json_atomic(self.manifest_path, self.manifest)

    def file(self, name: str) -> Path:
        """A path inside the folder (never outside it)."""
        p = (self.path / name).resolve()
        if self.path.resolve() not in p.parents and p != self.path.resolve():
            raise InputError(Problem("file", name, "must lie inside the run folder"))
        return p

    # --- stages ---------------------------------------------------------------------------
    def done(self, stage: str) -> bool:
        """The stage finished and its files are there as it wrote them."""
        return self.manifest["stages"].get(stage, {}).get("status") == "done" and not self.damage(stage)

    def damage(self, stage: str) -> list[str]:
        """What is wrong with the files a done stage made: 'NAME is missing' or 'NAME has changed'."""
        return stage_damage(self.path, stage, self.manifest["stages"].get(stage, {}))

    def info(self, stage: str) -> dict[str, Any]:
        """The info a stage recorded when it finished ({} when it has none)."""
        return self.manifest["stages"].get(stage, {}).get("info", {})

    def start(self, stage: str) -> float:
        """Mark ``stage`` running (one more attempt) and save the manifest; the start time for ``finish``
        (``time.perf_counter``, s)."""
        st = self.manifest["stages"].setdefault(stage, {"status": "running", "wall_s": 0.0, "attempts": 0})
        st["status"], st["attempts"], st["started"] = "running", st.get("attempts", 0) + 1, now()
        self.save()
        return time.perf_counter()

    def finish(self, stage: str, t0: float, info: dict[str, Any] | None = None, files: tuple[str, ...] = (),
               kept: tuple[str, ...] = ()) -> None:
        """Mark ``stage`` done, recording the size and SHA-256 of the ``files`` it made, and the
        files ``kept`` that later work adds to (the optuna journal): those must only be there."""
        st = self.manifest["stages"][stage]
        st["files"] = {**{name: stamp(self.path / name) for name in files}, **{name: {"kept": True} for name in kept}}
        st["status"], st["finished"] = "done", now()
        st["wall_s"] = round(st.get("wall_s", 0.0) + time.perf_counter() - t0, 3)
        st["info"] = info or {}
        self.save()

    def interrupted(self, stage: str | None, t0: float | None, why: str) -> None:
        """Record that the run stopped (``why``), and ``stage``, when one was running, as interrupted with its
        wall time so far."""
        if stage is not None and stage in self.manifest["stages"] and t0 is not None:
            st = self.manifest["stages"][stage]
            st["status"] = "interrupted"
            st["wall_s"] = round(st.get("wall_s", 0.0) + time.perf_counter() - t0, 3)
        self._run["status"], self._run["ended"], self._run["why"] = "interrupted", now(), why
        self.save()

    def close(self, status: str = "complete") -> None:
        """Record that the run ended with ``status``."""
        self._run["status"], self._run["ended"] = status, now()
        self.save()

    def timings(self) -> dict[str, float]:
        """The wall time of every stage so far, s."""
        return {k: v.get("wall_s", 0.0) for k, v in self.manifest["stages"].items()}


def stamp(path: Path) -> dict[str, Any]:
    """A file's size (bytes) and SHA-256, as a stage records its files."""
    return {"bytes": path.stat().st_size, "sha256": hashlib.sha256(path.read_bytes()).hexdigest()}


def stage_damage(run_dir: Path, name: str, stage: dict[str, Any]) -> list[str]:
    """What is wrong with the files a done stage recorded (none when it is not done). A stage of
    a run made before the files were recorded is checked by the files its kind makes: there,
    readable."""
    if stage.get("status") != "done":
        return []
    if "files" not in stage:
        return _unrecorded_damage(run_dir, name, stage.get("info") or {})
    out = []
    for file, want in (stage.get("files") or {}).items():
        f = Path(run_dir) / file
        if not f.is_file():
            out.append(f"{file} is missing")
        elif want.get("kept"):
            continue
        elif f.stat().st_size != want.get("bytes") or stamp(f)["sha256"] != want.get("sha256"):
            out.append(f"{file} has changed since the stage wrote it ({f.stat().st_size} bytes, not "
                       f"{want.get('bytes')})")
    return out


def _unrecorded_damage(run_dir: Path, name: str, info: dict[str, Any]) -> list[str]:
    from webgear.physics.fileio import read_csv, read_json
    kind, _, r = name.partition("-r")
    files = {"surrogate": [info.get("file")] if info.get("source") == "trained" else [],
             "baseline": ["baseline.json", "verification/baseline.csv"],
             "verify": [f"verification/r{r}.json", f"verification/r{r}.csv"], "train": [f"surrogate-r{r}.pt"],
             "finish": ["summary.json", "verification.csv"] + (["recommended.toml"] if info.get("recommended") else [])
             }.get(kind, [])
    out = []
    for file in filter(None, files):
        f = Path(run_dir) / file
        if not f.is_file():
            out.append(f"{file} is missing")
            continue
        try:
            if f.suffix == ".json":
                read_json(f)
            elif f.suffix == ".csv":
                read_csv(f)
        except InputError as err:
            out.append(f"{file} {err.problems[0].allowed.split(';')[0]}")
    return out


def run_state(run_dir: Path, manifest: dict[str, Any]) -> tuple[str, dict[str, list[str]]]:
    """The state of a run folder from its stages' files, and what is wrong with each damaged
    stage: "damaged" when a done stage's files are missing or changed, else the last run's
    status ("complete", "interrupted", "running", "no feasible design")."""
    damage = {k: d for k, v in manifest.get("stages", {}).items() if (d := stage_damage(run_dir, k, v))}
    if damage:
        return "damaged", damage
    runs = manifest.get("runs") or []
    last = runs[-1] if runs else {}
    status = str(last.get("status", "unknown"))
    if status == "running" and last.get("host") == platform.node() and not _alive(last.get("pid")):
        status = "interrupted"   # killed: its process is gone
    return status, {}


def _alive(pid: Any) -> bool:
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return False
    except (PermissionError, TypeError, ValueError):   # alive under another user, or no pid recorded
        return True
    return True


def recover_hint(run_dir: Path, manifest: dict[str, Any], what: str = "make them again") -> str:
    """How to make a run folder's missing files again (or continue it): its own command line
    with --resume."""
    argv = next((r.get("argv") for r in manifest.get("runs", []) if (r.get("argv") or [])[:2] == ["campaign", "run"]),
                None)
    if argv:
        args = [a for a in argv if a != "--resume"]
        return f"{what} with 'webgear " + " ".join(args) + " --resume'"
    return f"{what} with 'webgear campaign run CAMPAIGN --out {run_dir} --resume' (the run's campaign and options)"


def _before_budget(path: Path) -> bool:
    """Whether the run folder's campaign.json was written before ``[budget] full_model_evaluations``."""
    import json
    try:
        budget = json.loads((path / "campaign.json").read_text(encoding="utf-8"))["spec"]["budget"]
    except (OSError, ValueError, KeyError, TypeError):
        return False
    return isinstance(budget, dict) and "full_model_evaluations" not in budget
