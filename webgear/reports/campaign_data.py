"""A campaign run folder read back for its report: ``load_run(run_dir) -> RunRecords``.

Everything comes from the folder's own files: the campaign's (manifest.json, campaign.json,
baseline.json, verification/rK.json and .csv, summary.json, recommended.toml,
verified_points.parquet) and the report's records that ``webgear.optimize.report_data`` computed
from them and stored beside them (report/problem.json, report/sobol.json, report/design.json;
``webgear.optimize.report_records``). Nothing here builds or solves a model, makes a search
problem or samples; nothing in the folder is written. A record that is not stored (or was
computed from another state of the run) is None, and its section says how to make it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from webgear.optimize.report_records import DesignRecord, ProblemTables, SobolRecord, stored
from webgear.optimize.specs import CampaignSpec
from webgear.optimize.stage_records import BaselineRecord, VerificationRecord
from webgear.physics.errors import InputError, Problem
from webgear.physics.fileio import read_json, read_parquet

MAKE_IT = "'webgear report campaign RUN_DIR' computes it and stores it in the run folder"
"""What a section without its stored record tells the reader."""


@dataclass(frozen=True)
class RunRecords:
    """The records of one campaign run (see the module docstring)."""

    path: Path
    manifest: dict[str, Any]
    saved: dict[str, Any]          # campaign.json: {"spec" (the CampaignSpec), "quick", "from_scratch"}
    spec: CampaignSpec
    baseline: BaselineRecord       # baseline.json
    rounds: list[VerificationRecord]   # verification/rK.json, in round order
    summary: dict[str, Any] | None
    tables: ProblemTables | None
    sobol: SobolRecord | None
    design: DesignRecord | None
    verified_points: Any = None    # DataFrame of verified_points.parquet, or None

    @property
    def status(self) -> str:
        """The run's state from its stages' files and its last run (``runfolder.run_state``)."""
        from webgear.optimize.runfolder import run_state
        return run_state(self.path, self.manifest)[0]

    @property
    def surrogate_source(self) -> str:
        """"shipped", "balance" (the campaign's own harmonic balance and correction) or the file of the
        surrogate that served the last search."""
        cur = (self.manifest.get("current_search") or {}).get("surrogate")
        if cur is None:
            cur = (self.manifest.get("stages", {}).get("surrogate", {}).get("info") or {}).get("file")
        return "shipped" if cur in (None, "shipped") else str(cur)


def _json(path: Path) -> Any:
    return read_json(path, "run_dir")


def load_run(run_dir: Any) -> RunRecords:
    """Read a campaign run folder (an ``InputError`` when it is not one, or when a done stage's
    files are missing or changed: the report of a damaged run would show what is not there)."""
    from webgear.optimize.campaign_status import read_run
    from webgear.optimize.report_records import REPORT_STAGES
    from webgear.optimize.runfolder import recover_hint, run_state
    path, manifest, saved = read_run(run_dir)
    _, damage = run_state(path, manifest)
    if damage:
        what = "; ".join(d for ds in damage.values() for d in ds)
        fix = (f"make them again: {MAKE_IT}" if set(damage) <= set(REPORT_STAGES) else recover_hint(path, manifest))
        raise InputError(Problem("run_dir", str(path), f"is damaged: {what}; {fix}"))
    if not (path / "baseline.json").is_file():
        raise InputError(Problem("run_dir", str(path), "holds a campaign that has not passed its baseline stage: "
                                 "finish it with 'webgear campaign run --resume'"))
    rounds = VerificationRecord.load_all(path)
    summary = _json(path / "summary.json") if (path / "summary.json").is_file() else None
    vp = path / "verified_points.parquet"
    return RunRecords(path=path, manifest=manifest, saved=saved, spec=saved["spec"],
                      baseline=BaselineRecord.load(path), rounds=rounds, summary=summary,
                      tables=stored(path, manifest, "report-problem"), sobol=stored(path, manifest, "report-sobol"),
                      design=stored(path, manifest, "report-design"),
                      verified_points=read_parquet(vp, "run_dir") if vp.is_file() else None)
