"""What a campaign hands back: the recommended design file, the summary and the verification table.

- ``write_recommended``: the design as TOML (``Design.to_toml``) with the base design's nominal
  errors and a header saying what made it; ``webgear simulate --design FILE`` at default
  settings reproduces ``simulate_dict`` of it (tests/unit/test_optimize_verify.py runs the CLI).
- ``simulate_dict``: the full model at DEFAULT options and settings (Reynolds bearings, the
  Lyapunov estimate on) -> ``Response.item_dict(0)``, exactly the dict ``webgear simulate
  --design FILE --json`` prints for the file (less its ``design`` name).
- ``predicted_dict``: surrogate outputs under the same keys (``dlc`` [2], ``lsc`` [2],
  ``imbalance``, ``rms_acceleration_m_per_s2`` [2], ...), so predicted and verified line up.
- ``summary``: the ``summary.json`` dict; ``write_summary``, ``write_verification_csv``.

Every file is written atomically (``webgear.physics.fileio.write_atomic``).
"""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import asdict, dataclass, field, is_dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from webgear.physics.fileio import write_atomic

PAIRS = {"dlc": ("dlc_1", "dlc_2"), "lsc": ("lsc_1", "lsc_2"),
         "rms_acceleration_m_per_s2": ("rms_acceleration_1_m_per_s2", "rms_acceleration_2_m_per_s2"),
         "contact_loss_fraction": ("contact_loss_fraction_1", "contact_loss_fraction_2"),
         "spline_engagement_fraction": ("spline_engagement_fraction_1", "spline_engagement_fraction_2")}
"""simulate --json key -> the two per-half surrogate outputs it holds."""
SINGLE = ("imbalance", "thrust_film_min_ratio")
"""simulate --json keys that are one surrogate output of the same name."""
EXACT_PAIRS = {"static_mesh_share": ("static_mesh_share_1", "static_mesh_share_2")}
"""simulate --json keys filled from the prediction's exact static quantities."""


def plain_number(x: Any) -> float | None:
    """A plain float, None for NaN / missing (the JSON convention of ``Response.item_dict``)."""
    if x is None:
        return None
    v = float(x)
    return v if math.isfinite(v) else None


def write_recommended(path: str | Path, design: Any, made_by: str, base: Any = None,
                      overwrite: bool = False) -> Path:
    """Write ``design`` as a design file that ``webgear simulate --design`` reads.

    Parameters
    ----------
    path : str or Path
        The TOML file (written atomically).
    design : Design
        The recommended design.
    made_by : str
        What made it (campaign, round, trial, verified objective): the header comment, one
        ``#`` line per line of text.
    base : Design, optional
        When given, ``[gear_pair.errors]`` is set to the base design's: the recommendation is
        stated at the nominal errors of the base, never at a band point of the search.
    overwrite : bool
        Replace an existing file.
    """
    if base is not None:
        errs = base.gear_pair.errors.to_dict()
        design = design.updated({f"gear_pair.errors.{k}": v for k, v in errs.items()})
    header = "".join(f"# {line}".rstrip() + "\n" for line in made_by.splitlines())
    return write_atomic(path, header + "\n" + design.to_toml(), overwrite=overwrite)


def simulate_dict(design: Any, settings: Any = None, bearing: str = "reynolds") -> dict[str, Any]:
    """``Response.item_dict(0)`` of ``evaluate(design)`` at default options with ``bearing`` and
    ``settings`` (default ``SolverSettings()``): what ``webgear simulate --design FILE --json``
    (with ``--bearing`` and ``--solver KEY=VALUE`` for those) prints for the file of ``design``
    (the CLI adds the design's name as ``design``)."""
    from webgear.physics.dynamics.settings import ModelOptions
    from webgear.physics.evaluate import evaluate
    from webgear.physics.plugins import load_target
    from .verify_full import BEARINGS
    target = BEARINGS[bearing]
    options = ModelOptions(bearing=load_target(target) if ":" in target else target)
    return evaluate(design, options=options, settings=settings).item_dict(0)


def predicted_dict(outputs: Mapping[str, Any], exact: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Surrogate outputs (name -> value; a mean or a std) under the ``simulate --json`` keys.

    Only the keys the surrogate has are filled (a dropped output is left out, never a zero)."""
    out: dict[str, Any] = {}
    for key, (a, b) in PAIRS.items():
        if a in outputs and b in outputs:
            out[key] = [plain_number(outputs[a]), plain_number(outputs[b])]
    for key in SINGLE:
        if key in outputs:
            out[key] = plain_number(outputs[key])
    for key, (a, b) in EXACT_PAIRS.items():
        if exact is not None and a in exact and b in exact:
            out[key] = [plain_number(exact[a]), plain_number(exact[b])]
    return out


@dataclass
class DesignReport:
    """One design of the summary (baseline or recommended).

    ``predicted``/``predicted_std``: surrogate outputs at the design file's nominal point (output
    name -> value, as ``ResponsePrediction`` names them); ``verified``: ``simulate_dict`` of the
    design as written; ``objective``: {"predicted", "predicted_std", "verified"} (the campaign's
    reduced objective, e.g. the robust imbalance over the band); ``constraints``: list of
    {"name", "value", "limit", "satisfied"} from the verification."""

    name: str
    predicted: Mapping[str, Any]
    verified: Mapping[str, Any]
    objective: Mapping[str, Any]
    constraints: Sequence[Mapping[str, Any]] = ()
    predicted_std: Mapping[str, Any] | None = None
    exact: Mapping[str, Any] | None = None
    path: str | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """The report's JSON form (``summary.json``): name, path, predicted (+ std), verified, objective and
        constraints, plus ``extra``'s keys."""
        d = {"name": self.name, "path": self.path,
             "predicted": predicted_dict(self.predicted, self.exact),
             "predicted_std": predicted_dict(self.predicted_std) if self.predicted_std is not None else None,
             "verified": dict(self.verified),
             "objective": {k: plain_number(self.objective.get(k)) for k in ("predicted", "predicted_std", "verified")},
             "constraints": [{"name": str(c["name"]), "value": plain_number(c["value"]), "limit": plain_number(c["limit"]),
                              "satisfied": bool(c["satisfied"])} for c in self.constraints]}
        return {**d, **self.extra}


def summary(baseline: DesignReport, recommended: DesignReport, settings: Any,
            extra: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The ``summary.json`` dict: ``baseline`` and ``recommended`` (``DesignReport.to_dict``),
    ``settings`` (the solver settings and bearing of the verification: a dataclass or a dict)
    and anything in ``extra`` (campaign name, seed, round)."""
    s = asdict(settings) if is_dataclass(settings) else dict(settings)
    return {"baseline": baseline.to_dict(), "recommended": recommended.to_dict(), "settings": plain(s),
            **plain(dict(extra or {}))}


def plain(obj: Any) -> Any:
    """JSON types: NumPy scalars and arrays to Python, NaN to None."""
    if isinstance(obj, Mapping):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple, np.ndarray)):
        return [plain(v) for v in obj]
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return plain_number(obj)
    return obj


def write_summary(path: str | Path, data: Mapping[str, Any], overwrite: bool = False) -> Path:
    """``summary.json`` (strict JSON: NaN is written as null)."""
    return write_atomic(path, json.dumps(plain(data), indent=2, allow_nan=False) + "\n", overwrite=overwrite)


def write_verification_csv(path: str | Path, result: Any, overwrite: bool = False) -> Path:
    """One row per (candidate, scenario) of a ``VerificationResult`` (``result.rows()``)."""
    rows = result.rows()
    names: list[str] = []
    for r in rows:
        names += [k for k in r if k not in names]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=names, restval="", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if v is None or (isinstance(v, float) and not math.isfinite(v)) else v)
                    for k, v in plain(r).items()})
    return write_atomic(path, buf.getvalue(), overwrite=overwrite)
