"""Where the full model's motion is not period-1: a map over speed and power per ring.

The study (``run_motion_map``) solves each *case* (a shipped design, a ring material, with or
without the errors and torque fluctuations) on a grid of speeds x log-spaced powers, in passes
that each resume where an interrupted run stopped:

1. **grid**: every point once from the default start, without the Lyapunov estimate (the label
   of a settled run comes from its Poincare section, ``classify``).
2. **refine**: between two neighbours of a line of the grid (same power, or same speed) whose
   labels differ, the midpoint (linear in speed, geometric in power), ``refine`` times.
3. **exponent**: the Lyapunov exponent where a run did not settle, and at a 10 % sample of the
   others (chosen by a digest of the point, so the same points every run): a settled run's
   exponent checks its label (a period-n orbit is stable: lambda < 0). This pass (and the next)
   allows a transient of 12 forcing periods and analyses 4 (``_long``), so that a slow start-up
   settles and a second frequency (a torus) can be resolved.
4. **starts**: ``ics`` starting states, with the exponent, (the default and perturbed ones, ``sweep.perturbed_start``)
   at every point next to a change of label, so coexisting attractors show up.

Every solve goes through ``integrate.solve`` with a checkpoint folder under the output, so a rerun
with the same arguments reads back every finished chunk. The result is ``points.csv`` (one row per
solve: case, speed, power, pass, start, status, motion, exponent, ...) and ``meta.json`` (the cases,
the grid, the settings, the counts per label, the time of each pass). ``regions`` condenses it into
the table of docs/dynamics.md; ``webgear.reports.motion_map`` draws it.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from .errors import InputError, Problem, WebgearError
from .fileio import write_atomic

__all__ = ["MapCase", "DEFAULT_CASES", "DEFAULT_SPEEDS_RPM", "DEFAULT_POWERS_KW", "MotionMap", "run_motion_map",
           "load_motion_map", "regions", "STORED"]

STORED = Path(__file__).parent / "data" / "motion_map"
"""The shipped result of the default study (``make demo`` renders it)."""

DEFAULT_SPEEDS_RPM = tuple(float(v) for v in np.linspace(1000.0, 15000.0, 12))
DEFAULT_POWERS_KW = tuple(float(v) for v in np.geomspace(1.0, 200.0, 8))

_ERROR_KEYS = ("gear_pair.errors.timing_error_m", "gear_pair.errors.runout_pinion_m", "gear_pair.errors.runout_gear_m",
               "operating.input_fluctuation", "operating.output_fluctuation")

COLUMNS = ("case", "design", "ring", "errors", "speed_rpm", "power_kW", "pass", "start", "status", "motion",
           "lyapunov_per_s", "lyapunov_per_mesh_period", "motion_period_forcing_periods", "forcing_period_mesh_cycles",
           "transient_periods", "imbalance", "dlc_1", "dlc_2", "contact_loss_fraction_1", "contact_loss_fraction_2",
           "back_contact_fraction_1", "message")


@dataclass(frozen=True)
class MapCase:
    """One map: a shipped ``design`` (or a design file), its ring ``ring`` ("rigid" or a material),
    and whether the design's errors and torque fluctuations are kept (``errors``)."""

    design: str
    ring: str
    errors: bool = True

    @property
    def name(self) -> str:
        """The case's name in the tables: design/ring, with ``/no-errors`` when they are off."""
        return f"{self.design}/{self.ring}" + ("" if self.errors else "/no-errors")

    def base(self):
        """The case's design at its own operating point."""
        from .design import load_design
        d = load_design(self.design).updated({"ring.material": self.ring})
        if not self.errors:
            d = d.updated({k: 0.0 for k in _ERROR_KEYS})
        return d


_RINGS = ("rigid", "beryllium_copper", "peek", "silicone_rubber")
DEFAULT_CASES = tuple(MapCase(d, r) for d in ("located", "reference") for r in _RINGS) + (
    MapCase("located", "rigid", False), MapCase("located", "peek", False))
"""The located and reference designs with the rigid, beryllium-copper, PEEK and silicone rings, and
the rigid and PEEK rings on located without errors and torque fluctuations."""


@dataclass
class MotionMap:
    """A study's rows (``points``: one dict per solve, ``COLUMNS``) and its record (``meta``)."""

    points: list[dict[str, Any]]
    meta: dict[str, Any] = field(default_factory=dict)

    def final(self) -> list[dict[str, Any]]:
        """One row per (case, speed, power): the exponent pass's row where there is one (its label
        uses the exponent), else the grid/refine row; the other starts are in ``starts_at``."""
        best: dict[tuple, dict[str, Any]] = {}
        rank = {"grid": 0, "refine": 0, "exponent": 1}
        for r in self.points:
            if r["pass"] == "starts":
                continue
            k = (r["case"], float(r["speed_rpm"]), float(r["power_kW"]))
            if k not in best or rank[r["pass"]] >= rank[best[k]["pass"]]:
                best[k] = r
        return list(best.values())

    def starts_at(self, case: str, speed: float, power: float) -> list[dict[str, Any]]:
        """The rows of the starts pass at one point (empty where it did not run)."""
        return [r for r in self.points if r["pass"] == "starts" and r["case"] == case
                and float(r["speed_rpm"]) == speed and float(r["power_kW"]) == power]


def _check(cases, speeds, powers, ics, refine, sample_fraction, lyapunov_periods) -> None:
    probs = []
    if not cases or not all(isinstance(c, MapCase) for c in cases):
        probs.append(Problem("cases", repr(cases)[:60], "must be a non-empty list of MapCase"))
    for name, vals, lo, hi, unit in (("speeds_rpm", speeds, 1.0, 1e6, "rpm"), ("powers_kW", powers, 1e-3, 1e5, "kW")):
        v = np.asarray(vals, float) if len(vals) else np.array([])
        if v.size < 1 or not np.all(np.isfinite(v)) or np.any(v < lo) or np.any(v > hi) or np.any(np.diff(v) <= 0):
            probs.append(Problem(name, list(vals)[:4], f"must be increasing finite values in [{lo:g}, {hi:g}]", unit))
    if not (isinstance(ics, int) and 1 <= ics <= 16):
        probs.append(Problem("ics", ics, "must be an integer in [1, 16]"))
    if not (isinstance(refine, int) and 0 <= refine <= 4):
        probs.append(Problem("refine", refine, "must be an integer in [0, 4]"))
    if not (isinstance(sample_fraction, (int, float)) and 0.0 <= sample_fraction <= 1.0):
        probs.append(Problem("sample_fraction", sample_fraction, "must be in [0, 1]"))
    if not (isinstance(lyapunov_periods, int) and 10 <= lyapunov_periods <= 1_000_000):
        probs.append(Problem("lyapunov_periods", lyapunov_periods, "must be an integer in [10, 1000000]", "periods"))
    if probs:
        raise InputError(probs, context="motion map")


def _sampled(case: MapCase, speed: float, power: float, fraction: float) -> bool:
    """Whether a point is in the exponent's sample: a digest of the point, uniform in [0, 1)."""
    h = hashlib.sha256(f"{case.name}|{speed:.6g}|{power:.6g}".encode()).digest()
    return int.from_bytes(h[:8], "big") / 2.0 ** 64 < fraction


def _rows(case: MapCase, pts: Sequence[tuple[float, float]], which: str, settings, out: Path, ics: int = 1,
          progress: bool = False) -> list[dict[str, Any]]:
    """Solve ``pts`` (speed, power) of ``case`` (from ``ics`` starts) and give their rows."""
    from .bearing.warm import WarmStarts
    from .dynamics.integrate import solve
    from .dynamics.model import build_model
    from .dynamics.response import Status
    from .dynamics.sweep import perturbed_start
    base = case.base()
    models, keep, rows = [], [], []
    warm = WarmStarts()
    for s, p in pts:
        try:
            d = base.updated({"operating.speed_rpm": float(s), "operating.power_kW": float(p)})
            models.append(build_model(d, warm=warm))
            keep.append((s, p))
        except WebgearError as err:  # an impossible point (a limit, no static state) is a row, not a crash
            rows.append(_row(case, s, p, which, 0, Status.FAILED, "none", msg=str(err).splitlines()[0]))
    if not models:
        return rows
    items, starts, meta = [], [], []
    rng = np.random.default_rng(0)
    for m, (s, p) in zip(models, keep):
        for k in range(ics):
            items.append(m)
            meta.append((s, p, k))
            if ics > 1:
                starts.append(perturbed_start(m, k, rng, settings=settings))
    initial = (np.array(starts), np.zeros(len(items))) if ics > 1 else None
    ck = out / "checkpoints" / hashlib.sha256(case.name.encode()).hexdigest()[:12] / which
    r = solve(items, settings, initial=initial, chunk=8, progress=progress, checkpoint=ck)
    for i, (s, p, k) in enumerate(meta):
        rows.append(_row(case, s, p, which, k, r.status[i], r.motion[i], r=r, i=i, tm=items[i].mesh_period_s))
    return rows


def _row(case: MapCase, s: float, p: float, which: str, k: int, status, motion: str, r=None, i: int = 0,
         tm: float = float("nan"), msg: str = "") -> dict[str, Any]:
    row = {c: None for c in COLUMNS}
    row.update(case=case.name, design=case.design, ring=case.ring, errors=case.errors, speed_rpm=float(s),
               power_kW=float(p), **{"pass": which}, start=int(k), status=str(status), motion=str(motion), message=msg)
    if r is not None:
        lam = float(r.lyapunov_per_s[i])
        row.update(lyapunov_per_s=lam, lyapunov_per_mesh_period=lam * tm,
                   motion_period_forcing_periods=int(r.motion_period_forcing_periods[i]),
                   forcing_period_mesh_cycles=int(r.forcing_period_mesh_cycles[i]), transient_periods=int(r.transient_periods[i]),
                   imbalance=float(r.imbalance[i]), dlc_1=float(r.dlc[i, 0]), dlc_2=float(r.dlc[i, 1]),
                   contact_loss_fraction_1=float(r.contact_loss_fraction[i, 0]),
                   contact_loss_fraction_2=float(r.contact_loss_fraction[i, 1]),
                   back_contact_fraction_1=float(r.back_contact_fraction[i, 0]), message=r.message[i])
    return row


def _changes(rows: list[dict[str, Any]]) -> tuple[list[tuple[float, float]], set[tuple[float, float]]]:
    """Midpoints between neighbours of a grid line whose labels differ, and the points next to a change."""
    lab = {(r["speed_rpm"], r["power_kW"]): r["motion"] for r in rows}
    mids, near = [], set()
    for axis in (0, 1):
        lines: dict[float, list[tuple[float, float]]] = {}
        for pt in lab:
            lines.setdefault(pt[1 - axis], []).append(pt)
        for line in lines.values():
            line.sort(key=lambda q: q[axis])
            for a, b in zip(line, line[1:]):
                if lab[a] != lab[b]:
                    near.update((a, b))
                    m = (0.5 * (a[0] + b[0]), b[1]) if axis == 0 else (a[0], math.sqrt(a[1] * b[1]))
                    mids.append((round(m[0], 3), float(f"{m[1]:.6g}")))
    return sorted(set(mids) - set(lab)), near


def _write(out: Path, mm: MotionMap) -> None:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(COLUMNS), lineterminator="\n")
    w.writeheader()
    for r in mm.points:
        w.writerow({k: ("" if r[k] is None else r[k]) for k in COLUMNS})
    write_atomic(out / "points.csv", buf.getvalue(), overwrite=True)
    write_atomic(out / "meta.json", json.dumps(mm.meta, indent=1, sort_keys=True) + "\n", overwrite=True)


def run_motion_map(out: str | Path, *, cases: Sequence[MapCase] = DEFAULT_CASES,
                   speeds_rpm: Sequence[float] = DEFAULT_SPEEDS_RPM, powers_kW: Sequence[float] = DEFAULT_POWERS_KW,
                   ics: int = 3, refine: int = 1, sample_fraction: float = 0.1, lyapunov_periods: int = 3000,
                   settings=None, progress: bool = False,
                   report: Callable[[str], None] | None = None) -> MotionMap:
    """Run the study into folder ``out`` (created; reruns resume from its checkpoints) and return it.

    ``settings``: the ``SolverSettings`` of every solve (default ``SolverSettings()``); the
    exponent pass uses them with ``lyapunov=True`` and ``lyapunov_periods``. ``report``: called
    with one line per finished pass."""
    from .dynamics.settings import SolverSettings
    cases = list(cases)
    _check(cases, list(speeds_rpm), list(powers_kW), ics, refine, sample_fraction, lyapunov_periods)
    settings = settings or SolverSettings()
    if not isinstance(settings, SolverSettings):
        raise InputError(Problem("settings", type(settings).__name__, "must be a SolverSettings"))
    settings = settings.updated(record_series=False)   # the map keeps no time series
    lyap = settings.updated(lyapunov=True, lyapunov_periods=lyapunov_periods)
    plain = settings.updated(lyapunov=False)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    meta = {"cases": [asdict(c) | {"name": c.name} for c in cases], "speeds_rpm": list(map(float, speeds_rpm)),
            "powers_kW": list(map(float, powers_kW)), "ics": ics, "refine": refine,
            "sample_fraction": sample_fraction, "lyapunov_periods": lyapunov_periods,
            "settings": asdict(settings), "seconds": {}}
    points: list[dict[str, Any]] = []
    say = report or (lambda line: None)
    for c in cases:
        t0 = time.perf_counter()
        grid = [(float(s), float(p)) for p in powers_kW for s in speeds_rpm]
        rows = _rows(c, grid, "grid", plain, out, progress=progress)
        for level in range(refine):
            mids, _ = _changes([r for r in rows if r["status"] != "failed"])   # a design limit is no motion
            if not mids:
                break
            rows += _rows(c, mids, "refine", plain, out, progress=progress)
        exp_pts = [(r["speed_rpm"], r["power_kW"]) for r in rows if r["status"] != "failed"
                   and (not r["motion"].startswith("period-") or _sampled(c, r["speed_rpm"], r["power_kW"], sample_fraction))]
        long = _long(lyap, c)
        rows += _rows(c, exp_pts, "exponent", long, out, progress=progress) if exp_pts else []
        fin = MotionMap(rows).final()
        _, near = _changes([r for r in fin if r["status"] != "failed"])
        if ics > 1 and near:
            rows += _rows(c, sorted(near), "starts", long, out, ics=ics, progress=progress)
        points += rows
        meta["seconds"][c.name] = round(time.perf_counter() - t0, 1)
        mm = MotionMap(points, meta)
        meta["labels"] = _label_counts(mm)
        _write(out, mm)
        say(f"{c.name}: {len(rows)} solves in {meta['seconds'][c.name]:.0f} s; labels "
            + ", ".join(f"{k} {v}" for k, v in meta["labels"].get(c.name, {}).items()))
    return MotionMap(points, meta)


LONG_TRANSIENT_FORCING_PERIODS = 12
"""The exponent and starts passes' transient cap, in forcing periods (the grid's default is 3)."""

SECTION_FORCING_PERIODS = 4
"""The exponent and starts passes' window and Poincare section, in forcing periods: the classifier
needs ``classify.MIN_FORCING_PERIODS`` of them to resolve a frequency off the forcing's harmonics
(a torus), which the default window of one forcing period cannot."""


def _long(lyap, case: MapCase):
    """The settings of the passes that decide a label: the exponent on, a transient cap of
    ``LONG_TRANSIENT_FORCING_PERIODS`` forcing periods (a slow start-up settles instead of being
    called non-periodic) and a window of ``SECTION_FORCING_PERIODS``."""
    from .dynamics.excitation import forcing_period
    L0 = forcing_period(case.base()).mesh_cycles
    return lyap.updated(max_transient_periods=max(3000, LONG_TRANSIENT_FORCING_PERIODS * L0),
                        min_window_periods=SECTION_FORCING_PERIODS * L0, poincare_samples=SECTION_FORCING_PERIODS * L0)


def _label_counts(mm: MotionMap) -> dict[str, dict[str, int]]:
    out: dict[str, dict[str, int]] = {}
    for r in mm.final():
        d = out.setdefault(r["case"], {})
        d[r["motion"]] = d.get(r["motion"], 0) + 1
    return out


def load_motion_map(folder: str | Path = STORED) -> MotionMap:
    """Read a study's ``points.csv`` and ``meta.json`` from ``folder`` (default: the shipped one)."""
    folder = Path(folder)
    pts, meta = folder / "points.csv", folder / "meta.json"
    for f in (pts, meta):
        if not f.is_file():
            raise InputError(Problem("data", str(f), "must be the points.csv and meta.json of a motion map "
                                     "(webgear motion-map run --out FOLDER)"))
    num = {"speed_rpm", "power_kW", "lyapunov_per_s", "lyapunov_per_mesh_period", "imbalance", "dlc_1", "dlc_2",
           "contact_loss_fraction_1", "contact_loss_fraction_2", "back_contact_fraction_1"}
    ints = {"start", "motion_period_forcing_periods", "forcing_period_mesh_cycles", "transient_periods"}
    rows = []
    with open(pts, newline="") as fh:
        for r in csv.DictReader(fh):
            for k in num:
                r[k] = float(r[k]) if r[k] not in ("", None) else None
            for k in ints:
                r[k] = int(r[k]) if r[k] not in ("", None) else None
            r["errors"] = r["errors"] == "True"
            rows.append(r)
    return MotionMap(rows, json.loads(meta.read_text()))


def regions(mm: MotionMap) -> list[dict[str, Any]]:
    """Per case and label: the points' count and their speed and power ranges, and the points where
    different starts end in different motions (coexisting attractors: labels, or a DLC that differs
    by more than 1 %)."""
    out = []
    fin = mm.final()
    for name in dict.fromkeys(r["case"] for r in fin):
        rows = [r for r in fin if r["case"] == name]
        for lab in sorted({r["motion"] for r in rows}):
            sel = [r for r in rows if r["motion"] == lab]
            lam = [r["lyapunov_per_s"] for r in sel if r["lyapunov_per_s"] is not None and np.isfinite(r["lyapunov_per_s"])]
            out.append({"case": name, "motion": lab, "points": len(sel),
                        "speed_rpm": [min(r["speed_rpm"] for r in sel), max(r["speed_rpm"] for r in sel)],
                        "power_kW": [min(r["power_kW"] for r in sel), max(r["power_kW"] for r in sel)],
                        "lyapunov_per_s_max": max(lam) if lam else None,
                        "coexisting": _coexisting(mm, name, sel)})
    return out


def _coexisting(mm: MotionMap, name: str, sel: list[dict[str, Any]]) -> list[dict[str, Any]]:
    found = []
    for r in sel:
        st = mm.starts_at(name, r["speed_rpm"], r["power_kW"])
        ok = [x for x in st if x["status"] != "failed"]
        labels = sorted({x["motion"] for x in ok})
        dl = [max(x["dlc_1"], x["dlc_2"]) for x in ok if x["dlc_1"] is not None]
        if len(labels) > 1 or (len(dl) > 1 and (max(dl) - min(dl)) > 0.01 * max(dl)):
            found.append({"speed_rpm": r["speed_rpm"], "power_kW": r["power_kW"], "motions": [x["motion"] for x in ok],
                          "dlc_max": dl})
    return found
