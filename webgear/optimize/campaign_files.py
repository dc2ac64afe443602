"""A campaign's identity and its answer: the shipped campaigns, a campaign file (a path or a
shipped name) resolved and read, the digest a resumed run must match, and ``CampaignResult``,
what ``run_campaign`` returns (all re-exported by ``webgear.optimize.campaign``)."""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from webgear.physics.errors import InputError, Problem

from .specs import CampaignSpec
from .stage_records import Json

SHIPPED = {name: f"webgear/optimize/campaigns/{name}.toml" for name in ("located", "marine", "aero")}


@dataclass
class CampaignResult:
    """What ``run_campaign`` returns: the run folder, the summary (summary.json), the status
    ("complete", or "no feasible design" when nothing verified feasible) and stage timings."""

    run_dir: Path
    summary: Json
    status: str
    timings_s: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> Json:
        """The result's JSON form: the run folder, status, stage timings (s) and summary."""
        return {"run_dir": str(self.run_dir), "status": self.status, "timings_s": self.timings_s,
                "summary": self.summary}


def resolve_config(config: str | os.PathLike[str]) -> Path:
    """A campaign file path, or a shipped campaign's name."""
    from importlib import resources
    text = str(config)
    if text in SHIPPED and not Path(text).exists():
        with resources.as_file(resources.files("webgear.optimize") / "campaigns" / f"{text}.toml") as p:
            return Path(p)
    p = Path(text)
    if not p.is_file():
        raise InputError(Problem("config", text, "is neither a campaign file nor a shipped campaign (" +
                                 ", ".join(SHIPPED) + ")"))
    return p


def campaign_digest(spec: CampaignSpec, quick: bool, from_scratch: bool) -> str:
    """A 16-hex-digit digest of what the campaign is: its spec (without its source and storage), ``quick`` and
    ``from_scratch``; a resumed run must match the folder's."""
    d = spec.to_dict()
    d.pop("source", None)
    d.pop("storage", None)   # where the trials live is not what the campaign is
    if not d.get("solver"):
        d.pop("solver", None)    # default settings: the digest of a run saved before [solver] existed
    text = json.dumps({"spec": d, "quick": quick, "from_scratch": from_scratch}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def load(config: str | os.PathLike[str], quick: bool = False) -> CampaignSpec:
    """The checked campaign of ``config`` (a path or a shipped name), shrunk by ``--quick``."""
    from .config import load_campaign
    return load_campaign(resolve_config(config), quick=quick)
