"""The run folder of a campaign: everything one run makes, in one place, and its manifest.

``RUN_DIR/manifest.json`` records the campaign (its digest, so that ``--resume`` refuses another
campaign), the versions, the seed, and every stage with its status, its timings and what it
made. A stage is marked done only after its outputs are written (atomically), so an interrupted
run resumes at the first stage that is not done and repeats nothing that finished.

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

import json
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
from webgear.physics.fileio import git_revision

FORMAT = "webgear-campaign/1"


def _now() -> str:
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
        if self.manifest_path.exists():
            if not resume:
                raise InputError(Problem("--out", str(self.path), "already holds a campaign run; pass --resume to "
                                         "continue it, or choose another folder"))
            self.manifest = json.loads(self.manifest_path.read_text(encoding="utf-8"))
            if self.manifest.get("campaign_digest") != digest:
                raise InputError(Problem("--out", str(self.path), "holds a run of another campaign (or of other "
                                         "options: --quick, --from-scratch); a resumed run must be the same campaign"))
        else:
            if self.path.exists() and any(self.path.iterdir()) and not resume:
                raise InputError(Problem("--out", str(self.path), "exists and is not empty, and holds no campaign run; "
                                         "choose another folder"))
            self.path.mkdir(parents=True, exist_ok=True)
            self.manifest = {"format": FORMAT, "campaign_digest": digest, "created": _now(),
                             "versions": versions(), "machine": {"host": platform.node(), "cpus": os.cpu_count(),
                                                                 "platform": platform.platform()},
                             "stages": {}, "runs": []}
            self.save()
        self._run = {"started": _now(), "pid": os.getpid(), "argv": sys.argv[1:], "status": "running"}
        self.manifest.setdefault("runs", []).append(self._run)
        self.save()

    def save(self) -> None:
        write_json_atomic(self.manifest_path, self.manifest)

    def file(self, name: str) -> Path:
        """A path inside the folder (never outside it)."""
        p = (self.path / name).resolve()
        if self.path.resolve() not in p.parents and p != self.path.resolve():
            raise InputError(Problem("file", name, "must lie inside the run folder"))
        return p

    # --- stages ---------------------------------------------------------------------------
    def done(self, stage: str) -> bool:
        return self.manifest["stages"].get(stage, {}).get("status") == "done"

    def info(self, stage: str) -> dict[str, Any]:
        return self.manifest["stages"].get(stage, {}).get("info", {})

    def start(self, stage: str) -> float:
        st = self.manifest["stages"].setdefault(stage, {"status": "running", "wall_s": 0.0, "attempts": 0})
        st["status"], st["attempts"], st["started"] = "running", st.get("attempts", 0) + 1, _now()
        self.save()
        return time.perf_counter()

    def finish(self, stage: str, t0: float, info: dict[str, Any] | None = None) -> None:
        st = self.manifest["stages"][stage]
        st["status"], st["finished"] = "done", _now()
        st["wall_s"] = round(st.get("wall_s", 0.0) + time.perf_counter() - t0, 3)
        st["info"] = info or {}
        self.save()

    def interrupted(self, stage: str | None, t0: float | None, why: str) -> None:
        if stage is not None and stage in self.manifest["stages"] and t0 is not None:
            st = self.manifest["stages"][stage]
            st["status"] = "interrupted"
            st["wall_s"] = round(st.get("wall_s", 0.0) + time.perf_counter() - t0, 3)
        self._run["status"], self._run["ended"], self._run["why"] = "interrupted", _now(), why
        self.save()

    def close(self, status: str = "complete") -> None:
        self._run["status"], self._run["ended"] = status, _now()
        self.save()

    def timings(self) -> dict[str, float]:
        return {k: v.get("wall_s", 0.0) for k, v in self.manifest["stages"].items()}
