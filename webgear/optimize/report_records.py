"""The records a campaign report renders, computed once from a finished run folder
(``webgear.optimize.report_data``) and stored in it: plain, frozen, JSON round-trip
(``to_dict`` / ``from_dict``), no model, no solver.

- ``ProblemTables`` (``report/problem.json``): the last search's box, the campaign's data sets by
  status, the search studies' trials and parameter importances, the points of every set in the
  unit cube of the box, and the surrogate's own records (quality, training counts);
- ``SobolRecord`` (``report/sobol.json``): the Sobol' indices of the predicted objective;
- ``DesignRecord`` (``report/design.json``): the baseline and the recommended design's ring
  quantities, full-model series (DLC histories, mesh-force spectra) and speed sweep.

Each file is written by its own manifest stage (``report-problem``, ``report-sobol``,
``report-design``), which records the file's size and SHA-256 as every stage does, and the
digest of the campaign stages it was computed from (``inputs``): a file that is missing, changed
or older than the run it describes is made again by ``webgear report campaign``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any, Mapping, Sequence

Json = dict[str, Any]


def _floats(xs: Sequence[Any]) -> tuple[float | None, ...]:
    return tuple(None if x is None else float(x) for x in xs)


@dataclass(frozen=True)
class BoundRow:
    """One searched variable: ``scale`` "categorical", "linear" or "log"; ``levels`` of a
    categorical one (comma separated), else ``low`` and ``high`` in ``unit``."""

    name: str
    scale: str
    levels: str = ""
    low: float | None = None
    high: float | None = None
    unit: str = "-"

    def to_dict(self) -> Json:
        """The record's JSON form (its file in the run folder's report/)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> BoundRow:
        """The record read back from its ``to_dict`` form."""
        return cls(**{f.name: d[f.name] for f in fields(cls) if f.name in d})


@dataclass(frozen=True)
class TrialRow:
    """One search trial: its number, state (lower case), objective values (None unless complete),
    parameters, and for a complete one the rules its prediction broke ('feasible': none)."""

    number: int
    state: str
    values: tuple[float | None, ...] | None
    params: Mapping[str, Any]
    outcome: str = ""

    def to_dict(self) -> Json:
        """The record's JSON form (its file in the run folder's report/)."""
        return {"number": self.number, "state": self.state,
                "values": None if self.values is None else list(self.values), "params": dict(self.params),
                "outcome": self.outcome}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> TrialRow:
        """The record read back from its ``to_dict`` form."""
        v = d.get("values")
        return cls(int(d["number"]), str(d["state"]), None if v is None else _floats(v), dict(d["params"]),
                   str(d.get("outcome", "")))


@dataclass(frozen=True)
class StudyTable:
    """A search study as the report shows it: its trials, and the parameter importances
    (fANOVA, seeded) of the first objective, or why optuna could not compute them."""

    name: str
    n_objectives: int
    trials: tuple[TrialRow, ...]
    importances: Mapping[str, float] | None = None
    importances_note: str = ""

    def to_dict(self) -> Json:
        """The record's JSON form (its file in the run folder's report/)."""
        return {"name": self.name, "n_objectives": self.n_objectives, "trials": [t.to_dict() for t in self.trials],
                "importances": None if self.importances is None else dict(self.importances),
                "importances_note": self.importances_note}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> StudyTable:
        """The record read back from its ``to_dict`` form."""
        imp = d.get("importances")
        return cls(str(d["name"]), int(d["n_objectives"]), tuple(TrialRow.from_dict(t) for t in d["trials"]),
                   None if imp is None else {str(k): float(v) for k, v in imp.items()},
                   str(d.get("importances_note", "")))


@dataclass(frozen=True)
class ProblemTables:
    """The search problem's tables (see the module docstring). ``coverage``: set name -> points
    (one row per point, one column per ``variables`` entry, 0..1; None where a point has no
    value); ``surrogate``: its ``quality``, ``train_info``, ``data_name``, ``outputs``."""

    bounds: tuple[BoundRow, ...]
    variables: tuple[str, ...]
    coverage: Mapping[str, tuple[tuple[float | None, ...], ...]]
    datasets: Mapping[str, Mapping[str, int]]
    studies: tuple[StudyTable, ...]
    surrogate: Mapping[str, Any] = field(default_factory=dict)
    storage_error: str | None = None

    def to_dict(self) -> Json:
        """The record's JSON form (its file in the run folder's report/)."""
        return {"bounds": [b.to_dict() for b in self.bounds], "variables": list(self.variables),
                "coverage": {k: [list(p) for p in v] for k, v in self.coverage.items()},
                "datasets": {k: dict(v) for k, v in self.datasets.items()},
                "studies": [s.to_dict() for s in self.studies], "surrogate": dict(self.surrogate),
                "storage_error": self.storage_error}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> ProblemTables:
        """The record read back from its ``to_dict`` form."""
        return cls(tuple(BoundRow.from_dict(b) for b in d["bounds"]), tuple(d["variables"]),
                   {k: tuple(_floats(p) for p in v) for k, v in d["coverage"].items()},
                   {k: {s: int(n) for s, n in v.items()} for k, v in d["datasets"].items()},
                   tuple(StudyTable.from_dict(s) for s in d["studies"]), dict(d.get("surrogate") or {}),
                   d.get("storage_error"))


@dataclass(frozen=True)
class SobolRecord:
    """First-order and total Sobol' indices (95 % confidence half-widths) of the predicted
    objective over the last search's box, with the sample's size and buildable share
    (``webgear.optimize.sensitivity.sobol_indices``)."""

    names: tuple[str, ...]
    S1: tuple[float | None, ...]
    S1_conf: tuple[float | None, ...]
    ST: tuple[float | None, ...]
    ST_conf: tuple[float | None, ...]
    n_candidates: int
    n_scenarios: int
    buildable_fraction: float
    feasible_fraction: float
    non_finite: int
    mean: float
    std: float

    def to_dict(self) -> Json:
        """The record's JSON form (its file in the run folder's report/)."""
        return {f.name: (list(getattr(self, f.name)) if isinstance(getattr(self, f.name), tuple)
                         else getattr(self, f.name)) for f in fields(self)}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> SobolRecord:
        """The record read back from its ``to_dict`` form."""
        arrays = ("S1", "S1_conf", "ST", "ST_conf")
        return cls(names=tuple(d["names"]), **{k: _floats(d[k]) for k in arrays},
                   **{k: d[k] for k in ("n_candidates", "n_scenarios", "buildable_fraction", "feasible_fraction",
                                        "non_finite", "mean", "std")})


@dataclass(frozen=True)
class DesignSeries:
    """One design's full-model run with recorded series: DLC and the motion label, the first
    periods of the window (time in ms from its start, mesh force over the static mesh force per
    half) and the mesh-force amplitude spectrum per half (kHz, N)."""

    name: str
    motion: str
    dlc: tuple[float | None, ...]
    time_ms: tuple[float | None, ...]
    force_ratio: tuple[tuple[float | None, ...], ...]
    frequency_kHz: tuple[float | None, ...]
    amplitude_N: tuple[tuple[float | None, ...], ...]

    def to_dict(self) -> Json:
        """The record's JSON form (its file in the run folder's report/)."""
        return {"name": self.name, "motion": self.motion, "dlc": list(self.dlc), "time_ms": list(self.time_ms),
                "force_ratio": [list(x) for x in self.force_ratio], "frequency_kHz": list(self.frequency_kHz),
                "amplitude_N": [list(x) for x in self.amplitude_N]}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> DesignSeries:
        """The record read back from its ``to_dict`` form."""
        return cls(str(d["name"]), str(d["motion"]), _floats(d["dlc"]), _floats(d["time_ms"]),
                   tuple(_floats(x) for x in d["force_ratio"]), _floats(d["frequency_kHz"]),
                   tuple(_floats(x) for x in d["amplitude_N"]))


@dataclass(frozen=True)
class SpeedSweep:
    """One design's speed sweep: DLC per half and imbalance at each speed, the motion labels, and
    the speeds whose model was not built (with why)."""

    name: str
    speeds_rpm: tuple[float, ...]
    dlc: tuple[tuple[float | None, ...], ...]
    imbalance: tuple[float | None, ...]
    motion: tuple[str, ...]
    failed: tuple[tuple[float, str], ...] = ()

    def to_dict(self) -> Json:
        """The record's JSON form (its file in the run folder's report/)."""
        return {"name": self.name, "speeds_rpm": list(self.speeds_rpm), "dlc": [list(x) for x in self.dlc],
                "imbalance": list(self.imbalance), "motion": list(self.motion),
                "failed": [[v, why] for v, why in self.failed]}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> SpeedSweep:
        """The record read back from its ``to_dict`` form."""
        return cls(str(d["name"]), _floats(d["speeds_rpm"]), tuple(_floats(x) for x in d["dlc"]),
                   _floats(d["imbalance"]), tuple(str(m) for m in d["motion"]),
                   tuple((float(v), str(why)) for v, why in d.get("failed", [])))


@dataclass(frozen=True)
class DesignRecord:
    """The baseline and the recommended design from the full model: ``ring_rows`` (quantity,
    unit, value per design), the series of each and the speed sweep of each around the
    ``operating_rpm``. ``series`` and ``sweeps`` are empty when the report was asked without the
    full model."""

    names: tuple[str, ...]
    ring_rows: tuple[tuple[Any, ...], ...]
    operating_rpm: float
    series: tuple[DesignSeries, ...] = ()
    sweeps: tuple[SpeedSweep, ...] = ()

    def to_dict(self) -> Json:
        """The record's JSON form (its file in the run folder's report/)."""
        return {"names": list(self.names), "ring_rows": [list(r) for r in self.ring_rows],
                "operating_rpm": self.operating_rpm, "series": [s.to_dict() for s in self.series],
                "sweeps": [s.to_dict() for s in self.sweeps]}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> DesignRecord:
        """The record read back from its ``to_dict`` form."""
        return cls(tuple(d["names"]), tuple(tuple(r) for r in d["ring_rows"]), float(d["operating_rpm"]),
                   tuple(DesignSeries.from_dict(s) for s in d.get("series", [])),
                   tuple(SpeedSweep.from_dict(s) for s in d.get("sweeps", [])))


REPORT_STAGES: dict[str, tuple[str, type]] = {
    "report-problem": ("report/problem.json", ProblemTables),
    "report-sobol": ("report/sobol.json", SobolRecord),
    "report-design": ("report/design.json", DesignRecord),
}
"""The report's stages: stage name -> (its file in the run folder, its record)."""


def inputs_digest(manifest: Mapping[str, Any]) -> str:
    """The digest of a run's campaign stages (their status and the stamps of their files): what
    the report's records were computed from. A resumed campaign that changed anything changes it."""
    import hashlib
    import json
    stages = {k: [v.get("status"), v.get("files")] for k, v in (manifest.get("stages") or {}).items()
              if k not in REPORT_STAGES}
    return hashlib.sha256(json.dumps(stages, sort_keys=True, default=str).encode()).hexdigest()[:16]


def stored(run_dir: Any, manifest: Mapping[str, Any], stage: str) -> Any:
    """The record of a report stage read from the run folder, or None when it is not there, not
    done, changed since it was written, or computed from another state of the run
    (``inputs_digest``)."""
    from pathlib import Path

    from webgear.physics.fileio import read_json

    from .runfolder import stage_damage
    st = (manifest.get("stages") or {}).get(stage) or {}
    if st.get("status") != "done" or (st.get("info") or {}).get("inputs") != inputs_digest(manifest):
        return None
    if stage_damage(Path(run_dir), stage, st):
        return None
    name, record = REPORT_STAGES[stage]
    f = Path(run_dir) / name
    if not f.is_file():
        return None
    return record.from_dict(read_json(f, "run_dir", "run 'webgear report campaign' again to make it"))
