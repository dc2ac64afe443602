"""``webgear campaign run|status|worker``: design campaigns, the main job (webgear.optimize.campaign)."""

from __future__ import annotations

import argparse
import sys
import warnings
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator

from ._progress import note_cold_kernels
from .common import IMBALANCE, Refusals, add_force_arg, emit_json, print_table, without_series, wrote

_RUN = """\
Run a design campaign: surrogate -> search -> verification -> refinement -> recommended design.
The campaign file (webgear/optimize/campaigns/located.toml is the default and the documented example)
names a base design, a design space, an objective (default: the worst imbalance over the
timing-error tolerance band), exact and learned constraints and budgets. The search runs optuna
on the response surrogate (the shipped one when the space and the base design match it, else
one trained on the campaign's own full-model points); the best distinct candidates are verified
with the full model and the Reynolds bearings; where verification disagrees with the prediction,
the campaign retrains in a trust region and searches again. Everything goes to one run folder:
the recommended design (RUN_DIR/recommended.toml, reproduced by 'webgear simulate --design'),
summary.json, verification.csv, the optuna storage and a manifest. Ctrl-C stops it; --resume
continues with the same result as an uninterrupted run."""

_STATUS = """\
Show a campaign run: the stages done with their timings, the best verified design, and the
optuna storage URL (without its password) for optuna-dashboard."""

_WORKER = """\
Join a running campaign's search from another process or machine: evaluate trials of its current
study on its surrogate until the study has its budget of trials. Give the run folder: its
manifest names the study, the storage and the surrogate. --storage URL reaches the same study
on a database by another address (--study NAME: another study on it). The storage password
comes from the environment (PGPASSWORD, ~/.pgpass, or the whole URL in WEBGEAR_STORAGE_URL),
never from a file or the command line."""


def _quiet_optuna() -> None:
    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)   # the progress bars say what its INFO lines say


@contextmanager
def _storage_warnings() -> Iterator[None]:
    """Within the block, a ``StorageNotUsedWarning`` is one ``webgear: warning:`` line on stderr."""
    from webgear.optimize.storage import StorageNotUsedWarning
    with warnings.catch_warnings():
        shown = warnings.showwarning
        warnings.simplefilter("always", StorageNotUsedWarning)
        warnings.showwarning = lambda message, category, *a, **k: (  # one line, not a source excerpt
            print(f"webgear: warning: {message}", file=sys.stderr) if issubclass(category, StorageNotUsedWarning)
            else shown(message, category, *a, **k))
        yield


def _run(args: argparse.Namespace) -> int:
    from webgear.optimize.campaign import run_campaign
    _quiet_optuna()
    note_cold_kernels()   # the baseline and the verification run the full model
    with _storage_warnings():
        result = run_campaign(args.config, out=args.out, resume=args.resume, quick=args.quick,
                              from_scratch=args.from_scratch, progress=not args.json, storage=args.storage)
    run_dir = Path(result.run_dir)
    wrote(run_dir, "run folder")
    for name, what in _RUN_FILES:
        if (run_dir / name).is_file():
            wrote(run_dir / name, what)
    if args.json:  # the summary; the whole-array results stay in the run folder's files
        emit_json(without_series(result.to_dict()))
    else:
        print_summary(result.summary, result.run_dir)
    return 0 if result.status == "complete" else 1


_RUN_FILES = (("recommended.toml", "recommended design"), ("summary.json", "summary"),
              ("verification.csv", "verification table"))


def print_summary(summary: dict[str, Any], run_dir: Any) -> None:
    """The one-screen summary: baseline against recommended, predicted and verified."""
    obj = summary.get("objective_name", "objective")
    obj += " (fraction)" if "imbalance" in obj else ""
    rows = []
    for who in ("baseline", "best_material", "recommended"):
        s = summary.get(who)
        if not s:
            continue
        o = s.get("objective", {})
        v = s.get("verified", {}) or {}
        rows.append([who, s.get("label", ""), _pm(o.get("predicted"), o.get("predicted_std")), o.get("verified"),
                     v.get("imbalance"), _pair(v.get("dlc")), _pair(v.get("lsc")), v.get("motion")])
    print_table(["design", "ring", f"{obj} predicted", f"{obj} verified", f"{IMBALANCE}, nominal", "DLC", "LSC",
                 "motion"], rows)
    rec = summary.get("recommended")
    if rec:
        command = summary.get("simulate_command") or f"webgear simulate --design {run_dir}/recommended.toml"
        print(f"recommended design: {run_dir}/recommended.toml (reproduce its verified values: {command})")
        bad = [c for c in rec.get("constraints", []) if not c.get("satisfied")]
        print("constraints: all satisfied" if not bad else "constraints NOT satisfied: " +
              ", ".join(c["name"] for c in bad))
    else:
        print("no verified feasible design: nothing is recommended (see verification.csv)")
    t = summary.get("timings_s", {})
    if t:
        print("stages: " + ", ".join(f"{k} {v:.0f} s" for k, v in t.items()))
    _budget_line(summary.get("budget"))


def _budget_line(b: Any) -> None:
    """One line: the full-model evaluations spent of the budget, and why the rounds stopped."""
    if b:
        stopped = f"; stopped: {b['stopped']}" if b.get("stopped") else ""
        print(f"budget: {b['spent']} of {b['full_model_evaluations']} full-model evaluations spent, {b['left']} left"
              f"{stopped}")


def _pm(m: Any, s: Any) -> str:
    if m is None:
        return "-"
    return f"{m:.4g} +/- {s:.2g}" if s is not None else f"{m:.4g}"


def _pair(v: Any) -> str:
    if not v:
        return "-"
    return "/".join(f"{x:.3f}" for x in v)


_INIT = """\
Write a campaign and its design space for your own gearbox: --out my_campaign.toml and
my_campaign_space.toml next to it. The ring, groove and bore bounds come from the design's rim,
root circles and shafts, so that every sampled design can be built (a Sobol' sample of the space
is checked before writing); the operating envelope is +-25 % in speed and power around the design
point, inside the models' operating range; the timing-error band is the ISO 1328-1 single-pitch
tolerance of --iso-class at the pinion's size. Each bound's reason is a comment beside it.
Check it with 'webgear campaign check', run it with 'webgear campaign run FILE --from-scratch'."""

_CHECK = """\
Read and check a campaign file as 'campaign run' does before any work (every problem at once, one
line each, exit 2), without running anything: its base design and space (paths relative to the
file), objective, constraints, budget, sampler, storage, executor, verification and solver settings."""


def _init(args: argparse.Namespace) -> int:
    from webgear.optimize.campaign_init_files import init_campaign
    from .common import check_outputs
    space = Path(args.out).with_name(f"{Path(args.out).stem}_space.toml")
    check_outputs(args.force, ("--out", args.out), ("--out (its space)", space))
    out = init_campaign(args.design, args.out, force=args.force, iso_class=args.iso_class)
    wrote(out["space"], "design space")
    wrote(out["campaign"], "campaign")
    if args.json:
        emit_json(out)
        return 0
    print(f"campaign {out['name']} for {out['base_design']}: timing-error band +-{out['band_m'] * 1e6:.2f} um "
          f"(ISO 1328-1 class {out['iso_class']}); {out['buildable']} of {out['checked']} sampled designs can be built")
    rows = [[k, b.get("low", "/".join(b.get("levels", []))), b.get("high", ""), b.get("unit", ""), b["why"]]
            for k, b in out["bounds"].items() if not k.startswith("material.")]
    print_table(["variable", "low", "high", "unit", "why"], rows)
    for note in out["notes"]:
        print(f"note: {note}")
    print(f"next: webgear campaign check {out['campaign']}")
    return 0


def _check(args: argparse.Namespace) -> int:
    from dataclasses import asdict

    from webgear.optimize.campaign import load
    from webgear.optimize.campaign_budget import check_spec
    spec = load(args.config)
    plan = check_spec(spec)   # a budget its parts exceed is refused here as by a run
    out = {"config": str(args.config), "name": spec.name, "base_design": spec.base_design, "space": spec.space,
           "objective": asdict(spec.objective), "solver": spec.solver, "budget": plan, "ok": True}
    if args.json:
        emit_json(out)
    else:
        print(f"campaign {spec.name} ({args.config}): ok -- base design {spec.base_design}, space {spec.space}"
              + (", solver " + ", ".join(f"{k} = {v}" for k, v in spec.solver.items()) if spec.solver else ""))
        print(f"budget: {plan}")
    return 0


def _status(args: argparse.Namespace) -> int:
    from webgear.optimize.campaign import campaign_status
    st = campaign_status(args.run_dir)
    if args.json:
        emit_json(st)
        return 0
    print(f"campaign {st['name']} in {st['run_dir']}: {st['state']}")
    for problem in st["problems"]:
        print(f"  {problem}")
    if st["recover"]:
        print(f"  {st['recover']}")
    print_table(["stage", "status", "wall s"], [[k, v["status"], v.get("wall_s")] for k, v in st["stages"].items()])
    best = st.get("best_verified")
    if best:
        obj = st.get("objective") or {}
        what = f"{obj.get('kind', '')} {obj.get('output', '')}".strip() or "objective"
        unit = " (fraction)" if "imbalance" in str(obj.get("output", "")) else ""
        print(f"best verified: {what}{unit} {best['objective']:.5g} ({best['label']}), {best['file'] or ''}")
    _budget_line(st.get("budget"))
    print(f"optuna storage: {st['storage']}  (optuna-dashboard {st['storage']})")
    return 0


def _worker(args: argparse.Namespace) -> int:
    from webgear.optimize.campaign import join_worker
    _quiet_optuna()
    r = Refusals()
    r.needs("--study", bool(args.study) and not args.storage, "--storage",
            "without it the study is the run folder's own current study")
    r.done()
    with _storage_warnings():
        out = join_worker(args.run_dir, storage=args.storage, study=args.study, progress=not args.json)
    if args.json:
        emit_json(out)
    else:
        print(f"worker done: {out['evaluated']} trials evaluated in study {out['study']}; the study has "
              f"{out['complete']} complete trials of {out['budget']}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``webgear campaign`` (run, init, check, status, worker) to the command parser."""
    p = sub.add_parser("campaign", help="design campaigns: search on the surrogate, verify on the full model")
    s = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    r = s.add_parser("run", help="run (or resume) a campaign", description=_RUN,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("config", help="campaign TOML file (e.g. webgear/optimize/campaigns/located.toml) or a shipped "
                   "campaign's name (located)")
    r.add_argument("--out", help="run folder (default runs/NAME, NAME from the campaign file)")
    r.add_argument("--resume", action="store_true", help="continue an interrupted run in --out")
    r.add_argument("--quick", action="store_true", help="small budgets (a smoke run of about a minute on 2 cores; the "
                   "first run after installing adds a minute or two to compile the dynamics kernels)")
    r.add_argument("--from-scratch", action="store_true", help="generate full-model data and train a surrogate "
                   "instead of starting from the shipped one")
    r.add_argument("--storage", metavar="URL", help="run the search on this database (RDBStorage with heartbeats), "
                   "e.g. postgresql+psycopg://user@host:5432/db, instead of the file's [storage]; the password "
                   "comes from PGPASSWORD, ~/.pgpass or WEBGEAR_STORAGE_URL, never from the command line")
    r.add_argument("--json", action="store_true", help="machine-readable summary, about 20 kB (no progress bars; the "
                   "full-model series stay in the run folder's files)")
    r.set_defaults(func=_run)
    i = s.add_parser("init", help="write a campaign and its design space for your own gearbox", description=_INIT,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    i.add_argument("--design", required=True, help="your design file (or a shipped design's name)")
    i.add_argument("--out", required=True, help="the campaign file to write, e.g. my_campaign.toml (its space goes "
                   "next to it as my_campaign_space.toml)")
    i.add_argument("--iso-class", type=int, default=5, help="the gears' ISO 1328-1:2013 flank tolerance class, 1-11, "
                   "which sets the timing-error band (default 5, the located design's)")
    add_force_arg(i)
    i.add_argument("--json", action="store_true", help="machine-readable output: the files, bounds and reasons")
    i.set_defaults(func=_init)
    c = s.add_parser("check", help="check a campaign file without running it", description=_CHECK,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    c.add_argument("config", help="campaign TOML file or a shipped campaign's name")
    c.add_argument("--json", action="store_true", help="machine-readable output")
    c.set_defaults(func=_check)
    t = s.add_parser("status", help="stages done, best verified design, storage URL", description=_STATUS,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    t.add_argument("run_dir", help="campaign run folder")
    t.add_argument("--json", action="store_true", help="machine-readable output")
    t.set_defaults(func=_status)
    w = s.add_parser("worker", help="join a running campaign's search", description=_WORKER,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    w.add_argument("run_dir", help="campaign run folder (its manifest names storage, study and surrogate)")
    w.add_argument("--storage", help="the run's storage by another URL, without password, e.g. "
                   "postgresql+psycopg://user@host/db (default: the one the manifest names)")
    w.add_argument("--study", help="another study on --storage (default: the run's current study)")
    w.add_argument("--json", action="store_true", help="machine-readable output")
    w.set_defaults(func=_worker)
