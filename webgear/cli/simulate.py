"""``webgear simulate`` and ``webgear sweep``: the full 26-DOF dynamic model."""

from __future__ import annotations

import argparse
import csv
import io
from dataclasses import asdict
from typing import Any

import numpy as np

from webgear.physics.dynamics.excitation import forcing_period
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.dynamics.sweep import ALIASES, MATERIALS, SEED_TABLE3, sweep
from webgear.physics.errors import InputError, Problem
from webgear.physics.evaluate import evaluate
from webgear.physics.fileio import write_atomic

from ._progress import note_cold_kernels
from .common import (IMBALANCE, Output, Refusals, add_design_arg, add_force_arg, check_outputs, design_from_args,
                     emit_json, flags_named, imbalance_text, load_model, lyapunov_text, parse_value, print_table,
                     suggest, updated_by, wrote)

_SIM = """\
Integrate the 26-DOF nonlinear model of the elastic-web herringbone pair (seed Eq. 1-12, 34-35:
time-varying mesh stiffness and backlash of both halves, elastic rings with spline stops, relief
grooves, journal bearings, squeeze-film thrust plates, torque fluctuations) from its static
deflection to steady state, and report one window: DLC and LSC of each half, imbalance, RMS
relative acceleration along each mesh line, contact loss, motion (period-n / quasi-periodic /
chaotic, largest Lyapunov exponent) and the power balance. DLC_i = max F_i / F_static with
F_static = T_in / (2 r_bp cos beta_b), the nominal normal force of one half. The steady-state
test and the window use the forcing's whole period L0, in mesh cycles the lcm of the pinion
revolution (z1: input fluctuation, pinion runout), z2 / (m b) (blade order m b of the output
fluctuation) and the gear revolution (z2: gear runout), z1 z2 for coprime "hunting-tooth"
counts with both runouts; a run costs about 2 L0 mesh periods, and a period above
--solver max_common_period (default 20000) is refused before integrating. The JSON states the
period and its parts (forcing_period)."""

_SWEEP = """\
Run the full model over a range of one parameter in one batch (progress bars on stderr: the
models, then the runs) and write a table, CSV and figures: speed (seed Fig. 11-12: RMS
acceleration and the bifurcation diagram), power (Fig. 13-14), torque fluctuations (Fig.
15-16), groove diameters and lengths (Fig. 17-19), web mass factor (Fig. 20), ring material
incl. 'rigid' (Fig. 10, Table 3). --param takes a short name (%s) or any numeric design key in
dotted form.""" % ", ".join(sorted(ALIASES))


_SETTING_FLAGS = {"settings.steps_per_mesh": "--steps", "options.mesh": "--mesh", "options.bearing": "--bearing",
                  "options.mesh_damping": "--mesh-damping"}


def _bearing(args):
    """The bearing setting: a name the physics knows, or the trained surrogate object
    (physics takes learned models as arguments; it never imports surrogates)."""
    if args.bearing == "surrogate":
        return load_model("--bearing", "bundled")
    if args.bearing_model:
        return load_model("--bearing-model", args.bearing_model)
    return args.bearing or "reynolds"


def _options(args) -> ModelOptions:
    with flags_named(_SETTING_FLAGS):
        return ModelOptions(mesh=args.mesh, bearing=_bearing(args), mesh_damping=args.mesh_damping)


def solver_changes(items: list[str] | None) -> dict[str, Any]:
    """``--solver KEY=VALUE`` options as SolverSettings changes (VALUE a TOML value: 1200, 1e-4,
    true, "static"); a malformed item, or a key given twice, is an ``InputError`` naming it."""
    out: dict[str, Any] = {}
    for item in items or []:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key or not text.strip():
            raise InputError(Problem("--solver", item, "must be KEY=VALUE with a SolverSettings field, e.g. "
                                     "--solver max_transient_periods=6000"))
        if key in out:
            raise InputError(Problem(f"--solver {key}", text, "is given twice: give each setting once"))
        out[key] = parse_value(text.strip())
    return out


def _settings(args) -> SolverSettings:
    kw = solver_changes(getattr(args, "solver", None))
    for flag, key, given in (("--steps", "steps_per_mesh", args.steps is not None),
                             ("--no-lyapunov", "lyapunov", args.no_lyapunov)):
        if given and key in kw:
            raise InputError(Problem(f"--solver {key}", kw[key], f"contradicts {flag}: give the setting once"))
    names = {**_SETTING_FLAGS, **{f"settings.{k}": f"--solver {k}" for k in kw}}   # what the user typed
    if args.steps is not None:  # 0 is a value to refuse, not "the default"
        kw["steps_per_mesh"] = args.steps
    if args.no_lyapunov:
        kw["lyapunov"] = False
    with flags_named(names):
        return SolverSettings().updated(**kw)


MAX_STEPS = 8192
STEPS_WHY = ("the reference takes about 2.5 s at its 34 steps per mesh period on one core, and the time grows with the "
             "steps: 8192 are about 10 min a point")
MAX_POINTS = 4096
POINTS_WHY = "a full-model point costs about 2.5 s on one core: 4096 points take about 3 h"


def _common_problems(args, r: Refusals) -> None:
    """Options shared by simulate and sweep that contradict each other or are out of range."""
    r.conflict("--bearing-model", "--bearing", args.bearing_model is not None and args.bearing is not None,
               "--bearing-model PATH already chooses a surrogate bearing")
    r.integer("--steps", args.steps, 8, MAX_STEPS, STEPS_WHY)
    r.integer("--ics", args.ics, 1, 16)
    r.needs("--seed", args.seed is not None and (args.ics or 1) == 1, "--ics > 1",
            "it seeds the perturbed starts")
    r.number("--pinion-axial", args.pinion_axial, 0, lo_open=True, unit="N/m")
    r.conflict("--pinion-axial", "--set bearing.pinion_axial...", args.pinion_axial is not None and any(
        k.split("=")[0].strip().startswith("bearing.pinion_axial") for k in args.set))


def _located(args, d):
    if args.pinion_axial is None:
        return d
    return updated_by("--pinion-axial", d, {"bearing.pinion_axial.stiffness_N_per_m": args.pinion_axial})


def _design(args):
    d = design_from_args(args)
    set_keys = {k.split("=")[0].strip() for k in args.set}
    for flag, key, value in (("--speed-rpm", "operating.speed_rpm", args.speed_rpm),
                             ("--power-kW", "operating.power_kW", args.power_kW),
                             ("--material", "ring.material", args.material)):
        if value is None:
            continue
        if key in set_keys:
            raise InputError(Problem(flag, value, f"contradicts --set {key}: give the value once"))
        d = updated_by(flag, d, {key: value})
    return _located(args, d)


def _harmonic(args: argparse.Namespace) -> int:
    """``simulate --harmonic``: the linear harmonic balance instead of the time integration."""
    from webgear.physics.dynamics.harmonic import harmonic_response
    from webgear.physics.dynamics.model import build_model
    d = _design(args)
    h = harmonic_response(build_model(d, options=_options(args)), parametric=args.parametric)
    out = {"design": d.meta.name, "method": "linear harmonic balance", "parametric_harmonics": args.parametric,
           "dlc": h.dlc.tolist(), "lsc": h.lsc.tolist(), "imbalance": h.imbalance,
           "rms_acceleration_m_per_s2": h.rms_acceleration_m_per_s2.tolist(), "mean_share": h.mean_share.tolist(),
           "mesh_periodic_peak": h.mesh_periodic_peak.tolist(), "extra_amplitude": h.extra_amplitude.tolist(),
           "harmonics": h.harmonics.tolist(), "frequencies_Hz": (h.frequencies_rad_per_s / (2 * np.pi)).tolist(),
           "stop_reach": h.stop_reach.tolist(), "window_mesh_cycles": h.window_cycles}
    if args.json:
        emit_json(out)
        return 0
    print(f"design '{d.meta.name}', ring {d.ring.material}, {d.operating.power_kW:g} kW at {d.operating.speed_rpm:g} rpm: "
          f"linear harmonic balance ({args.parametric} mesh harmonics with the parametric coupling; no tooth "
          "separation, spline stops in their static state)")
    rows = [[k] + list(v) for k, v in (("DLC", out["dlc"]), ("LSC", out["lsc"]),
                                       ("RMS rel. acceleration m/s^2", out["rms_acceleration_m_per_s2"]),
                                       ("mean force / F_static", out["mean_share"]),
                                       ("1st mesh harmonic / F_static", [x[0] for x in out["harmonics"]]),
                                       ("runout and torque parts / F_static", out["extra_amplitude"]))]
    if len(out["stop_reach"]) == 2:
        rows.append(["spline stop: peak wind-up / clearance", *out["stop_reach"]])
    print_table(["quantity", "half 1", "half 2"], rows)
    window = (f"over the forcing's period of {h.window_cycles} mesh cycles" if h.window_cycles else
              "runout and torque amplitudes added to the mesh cycle's peak")
    print(f"  imbalance {imbalance_text(out['imbalance'])} ({window})")
    if any(r > 1 for r in out["stop_reach"]):
        print("  a spline stop open at rest reaches its clearance: it engages in the motion, which this linear "
              "balance does not model; run the time integration (webgear simulate)")
    return 0


def _simulate(args: argparse.Namespace) -> int:
    r = Refusals()
    _common_problems(args, r)
    r.needs("--series", args.series and not args.json, "--json", "the series are part of the JSON output")
    r.integer("--parametric", args.parametric, 0, 23)
    r.needs("--parametric", args.parametric != 8 and not args.harmonic, "--harmonic", value=args.parametric)
    if args.harmonic:
        for flag, given in (("--ics", args.ics != 1), ("--seed", args.seed is not None), ("--series", args.series),
                            ("--plot", args.plot is not None), ("--steps", args.steps is not None),
                            ("--no-lyapunov", args.no_lyapunov), ("--solver", bool(args.solver))):
            r.conflict(flag, "--harmonic", given, "the harmonic balance does not integrate in time")
    r.done()
    if args.harmonic:
        return _harmonic(args)
    check_outputs(args.force, ("--plot", args.plot))
    d = _design(args)
    settings = _settings(args).updated(record_series=True)
    forcing = forcing_period(d)
    note_cold_kernels(batch=args.ics > 1)
    if args.ics > 1:  # several starts of one operating point: a one-value sweep with perturbed starts
        sr = sweep(d, "operating.speed_rpm", [d.operating.speed_rpm], options=_options(args), settings=settings,
                   initial_conditions=args.ics, seed=args.seed or 0, chunk=None, progress=True)
        batch = sr.response
        r = batch[0]
    else:
        batch = None
        r = evaluate(d, options=_options(args), settings=settings)
    if args.plot:
        from webgear.reports.figures.dynamics import plot_simulation
        plot_simulation(r, args.plot, title=f"{d.meta.name}: {d.ring.material}, {d.operating.power_kW:g} kW, "
                                            f"{d.operating.speed_rpm:g} rpm", overwrite=args.force)
        wrote(args.plot, "figure")
    out = r.to_dict(series=args.series)
    starts = [batch.item_dict(i, series=args.series) for i in range(len(batch))] if batch is not None else None
    if args.json:
        emit_json({"design": d.meta.name, **out, **({"initial_conditions": starts} if starts else {}),
                   "forcing_period": forcing.to_dict(), "solver_settings": asdict(settings)})
        return 0 if r.status[0] == "ok" else 1
    print(f"design '{d.meta.name}', ring {d.ring.material}, {d.operating.power_kW:g} kW at {d.operating.speed_rpm:g} rpm: "
          f"{out['status']}, motion {out['motion']}" + (", pinion located axially" if d.bearing.pinion_axial else ""))
    if out["message"]:
        print(f"  {out['message']}")
    rows = [[k] + v for k, v in (("DLC", out["dlc"]), ("LSC", out["lsc"]), ("max mesh force N", out["max_mesh_force_N"]),
                                 ("mean mesh force N", out["mean_mesh_force_N"]),
                                 ("RMS rel. acceleration m/s^2", out["rms_acceleration_m_per_s2"]),
                                 ("DTE peak-to-peak m", out["dte_p2p_m"]),
                                 ("contact loss fraction", out["contact_loss_fraction"]),
                                 ("ring torque max N m", out["ring_torque_max_Nm"]),
                                 ("static load share", out["static_mesh_share"]),
                                 ("static pinion axial position m", out["static_pinion_axial_m"]))]
    print_table(["quantity", "half 1", "half 2"], rows)
    print(f"  forcing period {forcing.text()}")
    p = out["power_W"]
    print(f"  imbalance {imbalance_text(out['imbalance'])}; Lyapunov {lyapunov_text(out['lyapunov_per_s'])}; transient "
          f"{out['transient_periods']} + window {out['window_periods']} mesh periods at {out['steps_per_mesh']} steps")
    print(f"  power: in {p['input']:.6g} W, out {p['output']:.6g} W, dissipated {p['dissipated']:.4g} W, "
          f"mesh excitation {p['mesh_excitation']:.4g} W, balance residual {p['residual']:.2e}")
    if starts:
        print(f"{len(starts)} starts (0: the default, others perturbed along the mesh lines; the table is start 0):")
        print_table(["start", "motion", "DLC 1", "DLC 2", IMBALANCE, "status"],
                    [[i, st["motion"], st["dlc"][0], st["dlc"][1], st["imbalance"], st["status"]]
                     for i, st in enumerate(starts)])
    return 0 if r.status[0] == "ok" else 1


def sweepable(design) -> dict[str, type]:
    """Every parameter ``sweep --param`` takes, with its type: the short names and every numeric
    (or ring-material) key of the design in dotted form, optional sections included."""
    import dataclasses
    import typing

    from webgear.physics.design import Design
    out: dict[str, type] = {}

    def walk(cls, prefix):
        """Record the numeric dotted keys of the design section ``cls`` (under ``prefix``) with their types."""
        hints = typing.get_type_hints(cls)
        for f in dataclasses.fields(cls):
            tp = hints[f.name]
            args = [a for a in typing.get_args(tp) if a is not type(None)] or [tp]
            tp = args[0] if len(args) == 1 else tp
            if dataclasses.is_dataclass(tp):
                walk(tp, f"{prefix}{f.name}.")
            elif tp in (int, float):
                out[f"{prefix}{f.name}"] = tp
    walk(Design, "")
    out["ring.material"] = str
    for short, key in ALIASES.items():
        out[short] = out[key]
    return out


def _param(args, design) -> type:
    """The type of the swept parameter; an unknown name is refused with the nearest one."""
    known = sweepable(design)
    if args.param not in known:
        raise InputError(Problem("--param", args.param, "is not a sweepable parameter (a short name or a numeric "
                                 "design key in dotted form)", hint=suggest(args.param, known)))
    return known[args.param]


def _values(args, kind: type) -> list:
    r = Refusals()
    ranged = [(f, v) for f, v in (("--from", args.start), ("--to", args.stop), ("--points", args.points),
                                  ("--log", args.log or None)) if v is not None]
    if args.values is not None:
        for f, v in ranged:
            r.conflict(f, "--values", True, "--values lists the points itself", value=v)
        r.done()
        values = [parse_value(v.strip()) for v in args.values.split(",")]
        if any(v == "" for v in values):
            raise InputError(Problem("--values", args.values, "must be comma-separated values without empty items"))
        return values
    if kind is str:
        for f, v in ranged:
            r.add(f, v, f"does not apply to {args.param} (categorical): use --values NAME,NAME or nothing "
                  "for the seed's materials")
        r.done()
        return list(MATERIALS)
    if args.start is None or args.stop is None:
        raise InputError(Problem("--from/--to", None, "give --from and --to (and --points), or --values"))
    points = 21 if args.points is None else args.points
    r.number("--from", args.start)
    r.number("--to", args.stop)
    r.integer("--points", points, 1, MAX_POINTS, POINTS_WHY)
    if points == 1 and args.start != args.stop:
        r.add("--points", points, f"must be >= 2 for --from {args.start:g} --to {args.stop:g} (one point would leave "
              "--to unused); for one value give --values V, or --from V --to V")
    if args.log and not (args.start > 0 and args.stop > 0):
        r.add("--from/--to", (args.start, args.stop), "must be > 0 with --log")
    if points > 1 and args.start == args.stop:
        r.add("--points", points, f"must be 1 when --from = --to = {args.start:g} (the points would all be equal)")
    r.done()
    space = np.geomspace if args.log else np.linspace
    values = [float(v) for v in space(args.start, args.stop, points)]
    if kind is int:
        ints = [round(v) for v in values]
        if any(abs(v - i) > 1e-9 * max(1.0, abs(v)) for v, i in zip(values, ints)):
            span = args.stop - args.start
            hint = (f"--points {int(abs(span)) + 1} gives every integer" if float(span).is_integer() and not args.log
                    else "use --values")
            raise InputError(Problem("--points", points, f"puts non-integer points between --from {args.start:g} and "
                                     f"--to {args.stop:g}, but {args.param} is an integer", hint=hint))
        values = ints
    return values


def _sweep(args: argparse.Namespace) -> int:
    r = Refusals()
    _common_problems(args, r)
    r.needs("--shared-mesh", args.shared_mesh and args.mesh != "ltca", "--mesh ltca",
            "only the tooth contact analysis depends on the load")
    r.needs("--series", args.series and not args.json, "--json", "the samples are part of the JSON output")
    r.done()
    check_outputs(args.force, ("--csv", args.csv), ("--plot", args.plot),
                  Output("--checkpoint", args.checkpoint, folder=True, reuse=True))
    d = _located(args, design_from_args(args))
    kind = _param(args, d)
    values = _values(args, kind)
    settings = _settings(args)
    categorical = any(isinstance(v, str) for v in values)
    settings = settings.updated(record_series=categorical)
    note_cold_kernels(batch=len(values) * args.ics > 1)
    sr = sweep(d, args.param, values, options=_options(args), settings=settings, initial_conditions=args.ics,
               seed=args.seed or 0, progress=True, shared_mesh=args.shared_mesh, checkpoint=args.checkpoint)
    rows = sr.rows()
    if args.csv:
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
        write_atomic(args.csv, buf.getvalue(), overwrite=args.force)
        wrote(args.csv, "table")
    if args.plot:
        from webgear.reports.figures.dynamics import plot_sweep
        plot_sweep(sr, args.plot, overwrite=args.force)
        wrote(args.plot, "figure")
    if args.checkpoint:
        wrote(args.checkpoint, "checkpoint folder")
    if args.json:
        emit_json({"design": d.meta.name, "param": args.param, "key": sr.key, "rows": rows,
                   **({"poincare_delta_1_m": [sr.response.poincare[i, :, 0] for i in range(len(sr.values))]}
                      if args.series else {}),
                   "failed": [{"value": v, "message": m} for v, m in sr.failed],
                   "seed_table3": SEED_TABLE3 if categorical else None, "solver_settings": asdict(settings)})
        return 0
    cols = ["dlc_1", "dlc_2", "lsc_1", "lsc_2", "imbalance", "rms_acceleration_1_m_per_s2", "motion", "status"]
    print(f"sweep of {sr.key} for design '{d.meta.name}' ({len(rows)} runs)")
    print_table([args.param, "ic"] + [IMBALANCE if c == "imbalance" else c for c in cols],
                [[r[args.param], r["initial_condition"]] + [r[c] for c in cols] for r in rows])
    for v, msg in sr.failed:
        print(f"  {args.param} = {v}: not run: {msg}")
    return 0


def _common(p: argparse.ArgumentParser) -> None:
    add_design_arg(p)
    p.add_argument("--mesh", default="ltca", choices=["ltca", "contact_line", "constant"],
                   help="mesh stiffness model (default: loaded tooth contact analysis)")
    p.add_argument("--bearing", choices=["reynolds", "short", "surrogate"],
                   help="journal-bearing model: finite-difference Reynolds (default), the short-bearing closed "
                        "forms, or the shipped torch surrogate of the Reynolds solver")
    p.add_argument("--bearing-model", metavar="PATH",
                   help="use this trained bearing surrogate (webgear train bearing --out PATH) for the bearings "
                        "(instead of --bearing)")
    p.add_argument("--mesh-damping", default="always", choices=["always", "contact"],
                   help="where the mesh damping acts: always (default, also while the teeth are separated) or only "
                        "in contact")
    p.add_argument("--steps", type=int, help="least steps per mesh period, >= 8 (default 48)")
    p.add_argument("--no-lyapunov", action="store_true", help="skip the Lyapunov-exponent estimate (faster)")
    p.add_argument("--solver", action="append", metavar="KEY=VALUE",
                   help="a solver setting (a SolverSettings field, repeatable), e.g. --solver max_transient_periods=6000 "
                        "--solver steady_tol=1e-4; the value is a TOML value. What a command needs wins: --plot and "
                        "--series record the series")
    p.add_argument("--pinion-axial", type=float, metavar="N_PER_M",
                   help="locate the pinion axially with this stiffness instead of floating (same as --set "
                        "bearing.pinion_axial.stiffness_N_per_m=N_PER_M)")
    p.add_argument("--ics", type=int, default=1, help="starts per point, 1-16: the default start and perturbed "
                   "ones (coexisting attractors; default 1)")
    p.add_argument("--seed", type=int, help="random seed of the perturbed starts (with --ics > 1; default 0)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    add_force_arg(p)


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``webgear simulate`` and ``webgear sweep`` to the command parser."""
    p = sub.add_parser("simulate", help="run the full dynamic model at one operating point",
                       description=_SIM, formatter_class=argparse.RawDescriptionHelpFormatter)
    _common(p)
    p.add_argument("--speed-rpm", type=float, help="input speed, rpm (default: the design's)")
    p.add_argument("--power-kW", type=float, help="input power, kW (default: the design's)")
    p.add_argument("--material", help="ring material (library key or 'rigid'; default: the design's)")
    p.add_argument("--plot", help="write mesh-force and DLC histories and the spectrum to this PNG")
    p.add_argument("--series", action="store_true",
                   help="add the large arrays to --json: the window's time series, the mesh-force spectrum and the "
                        "Poincare samples (about 1 MB; without it --json is a summary of a few kB; needs --json)")
    p.add_argument("--harmonic", action="store_true",
                   help="instead of integrating, solve the model linearised at its static solution in the frequency "
                        "domain (webgear.physics.dynamics.harmonic: no tooth separation, spline stops kept in their static "
                        "state; within 1-2 %% of the integrated DLC where that holds; milliseconds)")
    p.add_argument("--parametric", type=int, default=8, metavar="N",
                   help="with --harmonic: mesh harmonics solved with the stiffness variation's parametric coupling "
                        "(Hill's method; 0-23, default 8; 0: every harmonic at the mean stiffness)")
    p.set_defaults(func=_simulate)

    s = sub.add_parser("sweep", help="run the full model over a range of one parameter",
                       description=_SWEEP, formatter_class=argparse.RawDescriptionHelpFormatter)
    _common(s)
    s.add_argument("--param", required=True, help="parameter to sweep (short name or dotted design key)")
    s.add_argument("--from", dest="start", type=float, help="first value")
    s.add_argument("--to", dest="stop", type=float, help="last value")
    s.add_argument("--points", type=int, help="number of values from --from to --to (default 21); an integer "
                   "parameter needs integer points")
    s.add_argument("--log", action="store_true", help="logarithmic spacing (e.g. web_mass_factor 0.01-10)")
    s.add_argument("--values", help="comma-separated values instead of --from/--to/--points (materials: names; "
                   "ring_material without --values: rigid, the seed's four materials and the real Ni alloy, Fig. 10)")
    s.add_argument("--checkpoint", metavar="DIR",
                   help="keep finished chunks in DIR; rerunning the same sweep resumes where it stopped")
    s.add_argument("--shared-mesh", action="store_true",
                   help="one tooth contact analysis at the design's load for every point (faster; --mesh ltca)")
    s.add_argument("--csv", help="write one row per run to this CSV")
    s.add_argument("--plot", help="write the sweep's figure to this PNG")
    s.add_argument("--series", action="store_true",
                   help="add each run's Poincare samples to --json (large; without it --json is the rows; "
                        "needs --json)")
    s.set_defaults(func=_sweep)
