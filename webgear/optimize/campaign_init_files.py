"""The files ``webgear campaign init`` writes: a campaign (the layout and comments of the shipped
``webgear/optimize/campaigns/located.toml``) and its design space next to it (``NAME_space.toml``,
a dataset spec in the layout of ``datasets/specs/web_design.toml``), each bound with its reason in
a comment (``webgear.optimize.campaign_init`` derives them)."""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

from webgear.physics.errors import InputError, Problem

from .campaign_init import Bound, InitResult, derive


def _num(v: float) -> str:
    """A bound as TOML: integers of floats keep a '.0', the rest their shortest repr."""
    text = repr(float(v))
    return text if ("e" in text or "." in text or "inf" in text or "nan" in text) else text + ".0"


def _variable(bd: Bound) -> str:
    lines = [f'[variables."{bd.name}"]']
    if bd.levels:
        lines.append("levels = [" + ", ".join(f'"{x}"' for x in bd.levels) + f"]   # {bd.why}")
        return "\n".join(lines)
    lines.append(f"low = {_num(bd.low)}")
    lines.append(f"high = {_num(bd.high)}")
    if bd.scale:
        lines.append(f'scale = "{bd.scale}"')
    lines.append(f'unit = "{bd.unit}"')
    return f"# {bd.why}\n" + "\n".join(lines)


def space_text(name: str, design_ref: str, res: InitResult) -> str:
    """The space file: a ``dynamics.full`` dataset spec of the design's space."""
    head = f"""# The design space of campaign {name} (written by `webgear campaign init`): the base design
# {design_ref} with its elastic ring, relief grooves, web mass, timing error and operating point
# varied, derived from its own rim, roots and shafts so that every sampled design can be built
# ({res.feasible} of {res.checked} Sobol' points checked). Each bound's reason is the comment above it.
#   webgear dataset generate THIS_FILE     (the campaign makes its own points from it)
[dataset]
name = "{name}_space"
description = "elastic-web space of {design_ref}"
evaluator = "dynamics.full"
n_points = 512
seed = 0
sampler = "sobol"
chunk_size = 32

[settings]
base_design = "{design_ref}"   # a campaign replaces it with its own base_design
bearing = "surrogate"          # the bundled bearing surrogate for the data; verification uses the Reynolds solver
[settings.solver]
lyapunov = false               # the data keep the window's metrics: no shadow trajectory
record_series = false
# Solver settings for the whole campaign go in the campaign file's [solver] (or here: every key but
# the two above reaches every full-model stage of a campaign on this space).
"""
    return head + "\n" + "\n".join(_variable(bd) for bd in res.bounds) + "\n"


def campaign_text(name: str, design_ref: str, space_ref: str, res: InitResult) -> str:
    """The campaign file (the shipped located campaign's layout, this design's band)."""
    band = res.band_m
    notes = "".join(f"# note: {n}\n" for n in res.notes)
    return f"""# Campaign {name} (written by `webgear campaign init`): make {design_ref} share its load between
# the two helices whatever the sign of its timing error. The layout and the meaning of every key
# are those of the shipped webgear/optimize/campaigns/located.toml (docs/optimize.md).
#   webgear campaign check THIS_FILE
#   webgear campaign run THIS_FILE --quick --from-scratch     # a first look
#   webgear campaign run THIS_FILE --from-scratch
{notes}
[campaign]
name = "{name}"
description = "robust load sharing of {design_ref} over its ISO 1328-1 class {res.iso_class} timing-error band"
seed = 0
base_design = "{design_ref}"   # relative to this file
space = "{space_ref}"          # next to this file: its bounds and their reasons

[search]
include_unphysical = false

[search.fixed]

[objective]
kind = "robust"                # the worst imbalance over the band at the design point
output = "imbalance"

# The timing error between the halves: the ISO 1328-1:2013 class {res.iso_class} single-pitch tolerance of the
# pinion, f_pT = (0.001 d + 0.4 m_n + 5) sqrt(2)^(A - 5) um, along the normal line of action
# (x cos(alpha_t) cos(beta_b)): {band * 1e6:.2f} um. Its sign is unknown in production: the band is +-{band * 1e6:.2f} um.
[objective.bands."gear_pair.errors.timing_error_m"]
low = {_num(-band)}
high = {_num(band)}
points = 3

[constraints]
shear_safety_factor = 1.5      # ring peak shear stress <= allowable / factor
max_windup_deg = 0.5           # |static ring wind-up| at design torque, deg
ring_fits = true
spline_free = true
k_std = 2.0

[constraints.learned]
period1_probability = 0.9      # the predicted probability of period-1 motion, >=
# dlc_max = 1.6                # a peak DLC limit: set it once the baseline's verified DLC is known

[budget]
full_model_evaluations = 300   # every full-model run counted (each design at each band point)
search_model = "balance"       # the harmonic balance of this design + a correction learned from the runs
flagged = "correction"
dataset_points = 0             # 0: 30 % of the budget
active_rounds = 0
active_batch = 64
trials = 1000
balance_trials = 256
batch_size = 64
top_k = 4
rank_pool = 0                  # the search already ranks on this campaign's own balance
min_distance = 0.05
refine_rounds = 100            # a cap only: the budget or convergence ends the rounds first
refine_points = 24
trust_radius = 0.15
tolerance = 5e-4

[budget.quick]
full_model_evaluations = 72
dataset_points = 48
trials = 256
balance_trials = 96
batch_size = 32
top_k = 2
refine_rounds = 0
refine_points = 12

[sampler]
name = "tpe"

[storage]
kind = "journal"

[executor]
kind = "process"

[verification]
bearing = "reynolds"
z = 2.0

# One set of solver settings for every full-model stage (dataset, baseline, verification,
# refinement, summary, report); the run writes the `webgear simulate --solver` command that
# reproduces its verified values. The campaign's pre-flight solves the base design first at
# these settings and names the status and the solver's message when it does not settle.
[solver]
# max_transient_periods = 6000
# steps_per_mesh = 64
"""


def init_campaign(design: str | os.PathLike[str], out: str | os.PathLike[str], *, force: bool = False,
                  iso_class: int = 5) -> dict[str, Any]:
    """Write the campaign ``out`` and its space ``OUT_STEM_space.toml`` next to it for ``design`` (a
    shipped design's name or a design file); refused when either exists unless ``force``. Returns what
    was written: the paths, the bounds with their reasons, the band and the buildable fraction."""
    from webgear.physics.design import load_design, shipped_designs
    from webgear.physics.fileio import output_problem, write_atomic
    if isinstance(iso_class, bool) or not isinstance(iso_class, int) or not 1 <= iso_class <= 11:
        raise InputError(Problem("--iso-class", iso_class, "must be an ISO 1328-1:2013 flank tolerance class, 1 to 11"))
    out = Path(out)
    if out.suffix != ".toml":
        raise InputError(Problem("--out", str(out), "must be a .toml file (the campaign; its space goes next to it)"))
    stem = out.stem
    name = re.sub(r"[^A-Za-z0-9._-]", "_", stem).lstrip("._-") or "campaign"
    space = out.with_name(f"{stem}_space.toml")
    problems = [Problem(flag, str(p), why) for flag, p in (("--out", out), ("--out (its space)", space))
                if (why := output_problem(p, force=force)) is not None]
    if problems:
        raise InputError(problems)   # refused before anything is written
    base = load_design(design)
    shipped = isinstance(design, str) and design in shipped_designs()
    ref = str(design) if shipped else os.path.relpath(Path(design).resolve(), out.parent.resolve())
    res = derive(base, iso_class)
    write_atomic(space, space_text(name, str(design) if shipped else str(Path(design).resolve()), res), overwrite=force)
    write_atomic(out, campaign_text(name, ref, space.name, res), overwrite=force)
    return {"campaign": str(out), "space": str(space), "name": name, "base_design": ref, "iso_class": iso_class,
            "band_m": res.band_m, "checked": res.checked, "buildable": res.feasible, "notes": list(res.notes),
            "bounds": {bd.name: bd.to_dict() for bd in res.bounds}}
