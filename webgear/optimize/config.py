"""Reading a campaign file (``webgear/optimize/campaigns/*.toml``) into a checked ``CampaignSpec``.

Everything is checked before any work starts, and every problem is reported at once: one
``InputError`` with a line per problem, each naming the field, the value given and what is
allowed (a did-you-mean for a misspelt key or name). The file format is documented key by key
in ``webgear/optimize/campaigns/located.toml`` and docs/optimize.md ("The campaign file").

``load_campaign(path, quick=True)`` gives the ``--quick`` budget (``[budget.quick]`` over
``[budget]``, or ``config_run.QUICK``); ``quick(spec)`` shrinks a spec built in code the same way.
"""

from __future__ import annotations

import os
import re
from dataclasses import replace
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping

from webgear.physics.errors import InputError, Problem

from .config_read import Reader, near
from .config_run import QUICK, quick_budget, read_budget, read_executor, read_sampler, read_storage, \
    read_verification
from .config_space import base_problems, is_uncertain, read_base, read_materials, read_search, read_space, \
    searched_variables, space_solver
from .solver import read_solver
from .specs import OBJECTIVE_KINDS, Band, CampaignSpec, ConstraintsSpec, ExactLimits, LearnedLimit, ObjectiveSpec, \
    SearchSpec

__all__ = ["load_campaign", "campaign_from_dict", "quick", "constrained", "searched_variables", "is_uncertain",
           "LEARNED_OUTPUTS", "DERIVED_OUTPUTS", "OBJECTIVE_OUTPUTS", "DEFAULT_CAMPAIGN"]

DEFAULT_CAMPAIGN = Path(__file__).resolve().parent / "campaigns" / "located.toml"
LEARNED_OUTPUTS = ("dlc_1", "dlc_2", "lsc_1", "lsc_2", "imbalance", "mean_load_imbalance",
                   "rms_acceleration_1_m_per_s2", "rms_acceleration_2_m_per_s2",
                   "contact_loss_fraction_1", "contact_loss_fraction_2",
                   "spline_engagement_fraction_1", "spline_engagement_fraction_2", "thrust_film_min_ratio")
"""webgear.surrogates.response.REGRESSION (a test keeps them equal; importing it here would load torch)."""
DERIVED_OUTPUTS = ("dlc_max", "lsc_max", "rms_acceleration_max", "contact_loss_max", "spline_engagement_max")
"""The larger of the two halves' values (what a limit or a worst-case objective wants)."""
OBJECTIVE_OUTPUTS = LEARNED_OUTPUTS + DERIVED_OUTPUTS
EXACT_SECONDARY = ("web_mass_kg",)
PROBABILITIES = ("period1_probability",)
AT_LEAST = ("thrust_film_min_ratio",) + PROBABILITIES
"""Limits that are lower bounds (">="): a film ratio and a probability; every other is an upper bound."""
_FRACTIONS = ("contact_loss", "spline_engagement")
_TOP = ("campaign", "space", "materials", "search", "objective", "constraints", "budget", "sampler", "storage",
        "executor", "verification", "solver")
_CAMPAIGN = ("name", "description", "seed", "base_design", "space")
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]{0,99}")


def load_campaign(path: str | os.PathLike[str], *, quick: bool = False, outputs: Iterable[str] | None = None,
                  check_url: Callable[[str], None] | None = None,
                  environ: Mapping[str, str] | None = None) -> CampaignSpec:
    """Read and check a campaign file; relative paths in it are taken from its folder.

    Parameters
    ----------
    path : path of the campaign TOML file.
    quick : the ``--quick`` budget instead of ``[budget]``.
    outputs : the learned outputs of the surrogate the campaign will use (``ResponsePrediction
        .outputs``); None: ``LEARNED_OUTPUTS``. Derived ones follow from the halves.
    check_url : called with a database URL to see it can be reached (raises ``InputError``);
        None: ``webgear.optimize.storage.check_url``.
    environ : the environment (``WEBGEAR_STORAGE_URL``); None: ``os.environ``.
    """
    from webgear.physics.arguments import path as _path
    from webgear.physics.tomlio import read_toml
    p = Path(_path(path, "path", "a campaign file's path"))
    return campaign_from_dict(read_toml(p), source=str(p), base_dir=p.parent, quick=quick, outputs=outputs,
                              check_url=check_url, environ=environ)


def campaign_from_dict(table: Mapping[str, Any], source: str | None = None, *, base_dir: str | Path | None = None,
                       quick: bool = False, outputs: Iterable[str] | None = None,
                       check_url: Callable[[str], None] | None = None,
                       environ: Mapping[str, str] | None = None) -> CampaignSpec:
    """A checked ``CampaignSpec`` from a parsed campaign table (see ``load_campaign``); every
    problem in one ``InputError``. ``base_dir``: where relative paths start (default: the
    folder of ``source``, else the working folder)."""
    R = Reader()
    root = Path(base_dir) if base_dir is not None else Path(source).parent if source else Path(".")
    if not isinstance(table, Mapping):
        raise InputError(Problem("campaign", type(table).__name__, "must be a table of [campaign], [objective], ..."),
                         source or "campaign")
    R.keys(table, "", _TOP)
    c = R.table(table, "campaign", "campaign")
    R.keys(c, "campaign", _CAMPAIGN)
    name = _name(c.get("name", "<missing>"), R)
    description = R.string(c.get("description", ""), "campaign.description", empty=True) or ""
    seed = R.integer(c.get("seed", 0), "campaign.seed", 0) or 0
    base_label = c.get("base_design", "located")
    base = read_base(base_label, root, R)
    space_label, space_table, space = read_space(_space_value(c, table, R), root, R)
    mat_tables = R.table(table, "materials", "materials")
    own = read_materials(mat_tables, R)
    search, objective, cons = SearchSpec(), ObjectiveSpec(), ConstraintsSpec()
    if space is not None and base is not None:
        library = _library(base, own, R)
        base_problems(space, base, library, R)
        search = read_search(R.table(table, "search", "search"), space, library, R)
    if space is not None:
        known = _outputs(outputs)
        objective = read_objective(R.table(table, "objective", "objective"), space, known, R)
        cons = read_constraints(R.table(table, "constraints", "constraints"), known, R)
    bt = R.table(table, "budget", "budget")
    budget = read_budget(bt, R)
    qbudget = quick_budget(bt, budget, R)
    sampler = read_sampler(R.table(table, "sampler", "sampler"), R, multi=objective.multi,
                           constrained=constrained(cons))
    storage = read_storage(R.table(table, "storage", "storage"), R, check_url, environ)
    executor = read_executor(R.table(table, "executor", "executor"), R)
    verification = read_verification(R.table(table, "verification", "verification"), R)
    solver = read_solver(R.table(table, "solver", "solver"), space_solver(space_label, R), R)
    if R.problems:
        raise InputError(R.problems, f"campaign {source}" if source else "campaign")
    return CampaignSpec(name=name, base_design=_resolved_base(base_label, root), space=space_label,
                        space_table=space_table,
                        objective=objective, constraints=cons, search=search,
                        budget=qbudget if quick else budget, sampler=sampler, storage=storage, executor=executor,
                        verification=verification, seed=seed, description=description,
                        materials={k: dict(v) for k, v in mat_tables.items()}, source=source, solver=solver)


def quick(spec: CampaignSpec) -> CampaignSpec:
    """``spec`` with the ``--quick`` budget of ``config_run.QUICK`` (for a spec built in code;
    a file's own ``[budget.quick]`` is read by ``load_campaign(path, quick=True)``)."""
    return replace(spec, budget=replace(spec.budget, **QUICK))


def constrained(c: ConstraintsSpec) -> bool:
    """Whether a campaign has any constraint (exact or learned) for the sampler to respect."""
    e = c.exact
    return bool(c.learned) or e.shear_safety_factor is not None or e.max_windup_deg is not None \
        or e.ring_fits or e.spline_free


def _name(v: Any, R: Reader) -> str:
    if isinstance(v, str) and _NAME.fullmatch(v):
        return v
    R.add("campaign.name", v, "must be a plain folder name (letters, digits, '.', '_', '-'; at most 100 "
          "characters): it names the run folder runs/NAME")
    return str(v)


def _resolved_base(label: Any, root: Path) -> str:
    """A shipped design's name as it is; a design file's path resolved against the campaign file's
    folder (``root``), so that the run, the verification and the summary load the same file from
    any working folder."""
    from webgear.physics.design import shipped_designs
    return str(label) if label in shipped_designs() else str((root / str(label)).resolve())


def _space_value(c: Mapping[str, Any], table: Mapping[str, Any], R: Reader) -> Any:
    """``[campaign] space = "NAME"`` (or a path), or a top-level inline ``[space.variables.*]``."""
    if "space" in table and "space" in c:
        R.add("campaign.space", c["space"], "and an inline [space] table are both given: keep one")
    if "space" in table:
        if not isinstance(table["space"], Mapping):
            R.add("space", table["space"], "at the top level must be an inline [space.variables.NAME] table "
                  "(a spec name goes in [campaign] space = ...)")
            return {}
        return table["space"]
    return c.get("space", "web_design")


def _library(base: Any, own: Mapping[str, Any], R: Reader) -> dict[str, Any]:
    from webgear.physics.materials import library
    extra = dict(base.materials)
    for n in own:
        if n in extra:
            R.add(f"materials.{n}", n, "is already a material of the base design; choose another name")
    try:
        return library({**extra, **own})
    except InputError as err:
        R.extend(err.problems)
        return library(extra)


def _outputs(outputs: Iterable[str] | None) -> tuple[str, ...]:
    learned = tuple(outputs) if outputs is not None else LEARNED_OUTPUTS
    derived = tuple(d for d in DERIVED_OUTPUTS if _halves(d) <= set(learned))
    return learned + derived


def _halves(derived: str) -> set[str]:
    stem = derived[: -len("_max")]
    if stem == "rms_acceleration":
        return {"rms_acceleration_1_m_per_s2", "rms_acceleration_2_m_per_s2"}
    if stem in _FRACTIONS:
        return {f"{stem}_fraction_1", f"{stem}_fraction_2"}
    return {f"{stem}_1", f"{stem}_2"}


# --- [objective] ---------------------------------------------------------------------------
def read_objective(t: Mapping[str, Any], space: Any, known: tuple[str, ...], R: Reader) -> ObjectiveSpec:
    """The checked ``[objective]`` table: its kind (default robust), output (default imbalance), secondary,
    bands and envelope; every problem goes to ``R``."""
    R.keys(t, "objective", ("kind", "output", "secondary", "bands", "envelope"))
    kind = R.choice(t.get("kind", "robust"), "objective.kind", OBJECTIVE_KINDS) or "robust"
    output = t.get("output", "imbalance")
    if output not in known:
        R.add("objective.output", output, "is not an output of the surrogate", hint=near(str(output), known))
    secondary = t.get("secondary")
    if secondary is not None:
        if secondary not in known + EXACT_SECONDARY:
            R.add("objective.secondary", secondary, "is not an output of the surrogate nor an exact quantity",
                  hint=near(str(secondary), known + EXACT_SECONDARY))
        elif secondary == output:
            R.add("objective.secondary", secondary, "must differ from objective.output")
    bands = _bands(R.table(t, "bands", "objective.bands"), "objective.bands", space, R)
    envelope = _bands(R.table(t, "envelope", "objective.envelope"), "objective.envelope", space, R)
    if kind in ("robust", "mean") and not bands and "bands" not in t:
        R.add("objective.bands", "<missing>", f"kind = '{kind}' needs at least one [objective.bands.VARIABLE]")
    if kind == "nominal" and t.get("bands"):
        R.add("objective.bands", list(t["bands"]), "are not used by kind = 'nominal' (the base design's own "
              "uncertain inputs): remove them or choose kind = 'robust'")
    if kind == "envelope" and not t.get("envelope"):
        R.add("objective.envelope", "<missing>", "kind = 'envelope' needs at least one [objective.envelope.VARIABLE]")
    if kind != "envelope" and t.get("envelope"):
        R.add("objective.envelope", list(t["envelope"]), "is used only by kind = 'envelope'")
    for n in sorted({b.variable for b in bands} & {b.variable for b in envelope}):
        R.add("objective.envelope", n, "is also a band: vary each uncertain input in one place")
    return ObjectiveSpec(kind, str(output), tuple(bands), tuple(envelope),
                         secondary if isinstance(secondary, str) else None)


def _bands(t: Mapping[str, Any], path: str, space: Any, R: Reader) -> list[Band]:
    out = []
    for n, b in t.items():
        p = f"{path}.{n}"
        if n not in space.names:
            R.add(p, "<table>", "is not a variable of the space", hint=near(n, [v for v in space.names
                                                                                 if is_uncertain(v)]))
            continue
        if not is_uncertain(n):
            R.add(p, "<table>", "is a design variable, not an uncertain input (manufacturing errors "
                  "gear_pair.errors.*, operating point operating.*): search it with [search]")
            continue
        if not isinstance(b, Mapping):
            R.add(p, b, "must be a table with low, high and points")
            continue
        R.keys(b, p, ("low", "high", "points"))
        var = space[n]
        lo = R.number(b.get("low", "<missing>"), f"{p}.low", var.unit)
        hi = R.number(b.get("high", "<missing>"), f"{p}.high", var.unit)
        pts = R.integer(b.get("points", 3), f"{p}.points", 2)
        if lo is None or hi is None or pts is None:
            continue
        if lo >= hi:
            R.add(f"{p}.low", lo, f"must be < high = {hi} (band reversed or empty)", var.unit)
        elif lo < var.low or hi > var.high:
            R.add(p, [lo, hi], f"must lie inside the space's [{var.low}, {var.high}] (the surrogate's trained "
                  "range)", var.unit)
        else:
            out.append(Band(n, lo, hi, pts))
    return out


# --- [constraints] ---------------------------------------------------------------------------
_EXACT = ("shear_safety_factor", "max_windup_deg", "ring_fits", "spline_free")


def read_constraints(t: Mapping[str, Any], known: tuple[str, ...], R: Reader) -> ConstraintsSpec:
    """The checked ``[constraints]`` table: the exact limits (each ``false`` to switch it off), the learned
    limits on surrogate outputs and ``k_std`` (default 2); every problem goes to ``R``."""
    R.keys(t, "constraints", _EXACT + ("k_std", "learned"))
    d = ExactLimits()
    sf = _limit(t, "shear_safety_factor", d.shear_safety_factor, "-", R, ge=1.0,
                hint="the allowable shear stress is divided by it: >= 1, or false to switch it off")
    wu = _limit(t, "max_windup_deg", d.max_windup_deg, "deg", R, gt=0.0)
    fits = R.boolean(t.get("ring_fits", d.ring_fits), "constraints.ring_fits")
    free = R.boolean(t.get("spline_free", d.spline_free), "constraints.spline_free")
    k = R.number(t.get("k_std", 2.0), "constraints.k_std", "-", ge=0.0)
    learned = []
    lt = R.table(t, "learned", "constraints.learned")
    allowed = known + PROBABILITIES
    for n, v in lt.items():
        p = f"constraints.learned.{n}"
        if n not in allowed:
            R.add(p, v, "is not an output of the surrogate", hint=near(n, allowed))
            continue
        frac = n in PROBABILITIES or n.startswith(_FRACTIONS)
        x = R.number(v, p, "-", gt=0.0, le=1.0 if frac else None,
                     hint="a probability or a fraction of the window" if frac else "")
        if x is not None:
            learned.append(LearnedLimit(n, x, ">=" if n in AT_LEAST else "<="))
    return ConstraintsSpec(ExactLimits(sf, wu, d.ring_fits if fits is None else fits,
                                       d.spline_free if free is None else free),
                           tuple(learned), 2.0 if k is None else k)


def _limit(t: Mapping[str, Any], key: str, default: float | None, unit: str, R: Reader, **lim: Any) -> float | None:
    """A limit, or ``false`` to switch it off (TOML has no null)."""
    if key not in t:
        return default
    if t[key] is False:
        return None
    return R.number(t[key], f"constraints.{key}", unit, **lim)
