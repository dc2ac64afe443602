"""``webgear bearing``: journal-bearing coefficients, equilibrium, speed sweeps, thrust films."""

from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path

import numpy as np

from webgear.physics.bearing.grid import AxialGrooves
from webgear.physics.bearing.journal import ReynoldsBearing, check_journal_speed, journal_coefficients
from webgear.physics.bearing.sweep import COLUMNS, speed_sweep
from webgear.physics.bearing.thrust import (AMBIENT_PA, MAX_MEAN_FILM_PRESSURE_PA, hdot_range, seed_stiffness,
                                            squeeze_film_damping, squeeze_film_force, supply_force)
from webgear.physics.errors import InputError, Problem
from webgear.physics.fileio import atomic_output

from .common import (Refusals, add_design_arg, add_force_arg, check_outputs, design_from_args, emit_json, flags_named,
                     load_model, print_table, wrote)

_FRAMES = ("Frames: load frame x along the static load, y 90 deg ahead in the direction of rotation; "
           "global frame x horizontal, y vertical (up). Force on the journal F = -K q - C dq/dt.")


def _surrogate_point(args: argparse.Namespace) -> tuple[dict, dict]:
    """The point from a bearing surrogate (``--model``), and the std of each output."""
    sur = load_model("--model", args.model)
    trained = ((sur.model.manifest_.get("evaluator") or {}).get("settings") or {}).get("grooves") or {}
    if args.grooves != trained.get("count", 0):
        raise InputError(Problem("--grooves", args.grooves, f"must be {trained.get('count', 0)}: the surrogate was "
                                 "trained on that bearing; use the solver (no --model) for others"))
    d = sur.dimensionless(args.ld, args.eccentricity, args.cavitation)
    r = {"sommerfeld": float(d.sommerfeld), "attitude_rad": float(d.attitude_rad), "K": d.K, "C": d.C}
    std = {"sommerfeld": float(d.std["sommerfeld"]), "attitude_deg": math.degrees(float(d.std["attitude_rad"])),
           "K": d.std["K"].tolist(), "C": d.std["C"].tolist()}
    return r, std


_POINT_FLAGS = {"ld": "--ld", "eccentricity": "--eccentricity", "cavitation": "--cavitation", "grooves": "--grooves",
                "groove_width_deg": "--groove-width-deg", "groove_angle_deg": "--groove-angle-deg"}


def _coefficients(args: argparse.Namespace) -> int:
    rf = Refusals()
    for flag, value in (("--groove-width-deg", args.groove_width_deg), ("--groove-angle-deg", args.groove_angle_deg)):
        rf.needs(flag, args.model is not None and value is not None, "the solver (no --model)",
                 "a surrogate answers for the groove geometry it was trained on")
    rf.done()
    width = 20.0 if args.groove_width_deg is None else args.groove_width_deg
    angle = 90.0 if args.groove_angle_deg is None else args.groove_angle_deg
    std = None
    with flags_named(_POINT_FLAGS):
        if args.model:
            r, std = _surrogate_point(args)
        else:
            grooves = AxialGrooves(args.grooves, math.radians(width), math.radians(angle))
            r = ReynoldsBearing(grooves).solve_point(args.ld, args.eccentricity, args.cavitation)
    out = {"ld": args.ld, "eccentricity": args.eccentricity, "cavitation": args.cavitation,
           "grooves": args.grooves, "sommerfeld": r["sommerfeld"], "attitude_deg": math.degrees(r["attitude_rad"]),
           "K": r["K"].tolist(), "C": r["C"].tolist()}
    if std is not None:
        out |= {"model": args.model, "std": std}
    if args.json:
        emit_json(out)
        return 0
    print(f"L/D = {args.ld:g}, e = {args.eccentricity:g}, {args.cavitation} cavitation, {args.grooves} grooves")
    print(f"S = {out['sommerfeld']:.6g}   attitude = {out['attitude_deg']:.4f} deg   (load frame, K c/W, C c omega/W)")
    print_table(["", "Kx.", "Ky.", "Cx.", "Cy."],
                [["x", r["K"][0, 0], r["K"][0, 1], r["C"][0, 0], r["C"][0, 1]],
                 ["y", r["K"][1, 0], r["K"][1, 1], r["C"][1, 0], r["C"][1, 1]]])
    if std is not None:
        print(f"from surrogate {args.model}; predicted std: S {std['sommerfeld']:.3g}, attitude "
              f"{std['attitude_deg']:.3g} deg, K {np.round(std['K'], 4).tolist()}, C {np.round(std['C'], 4).tolist()}")
    return 0


def _solve(args: argparse.Namespace) -> int:
    rf = Refusals()
    rf.number("--load-N", args.load_N, 0, lo_open=True, unit="N")
    rf.number("--speed-rpm", args.speed_rpm, 0, lo_open=True, unit="rpm")
    rf.number("--load-angle-deg", args.load_angle_deg, -360, 360, unit="deg")
    rf.done()
    d = design_from_args(args)
    speed = args.speed_rpm if args.speed_rpm is not None else d.operating.speed_rpm
    with flags_named({"load_N": "--load-N", "speed_rpm": "--speed-rpm"}):
        r = journal_coefficients(d.bearing.journal, args.load_N, speed, math.radians(args.load_angle_deg),
                                 args.rotation)
    out = r.to_dict()
    if args.json:
        emit_json(out)
        return 0
    print(f"bearing of design '{d.meta.name}': W = {args.load_N:g} N at {speed:g} rpm, "
          f"load {args.load_angle_deg:g} deg from down, rotation {args.rotation:+d}")
    print(f"e = {r.eccentricity:.6f}   attitude = {math.degrees(r.attitude_rad):.4f} deg   "
          f"S = {r.sommerfeld:.6g}   h_min = {r.min_film_m * 1e6:.3f} um")
    print("global frame (x horizontal, y vertical):")
    print_table(["", "K.x N/m", "K.y N/m", "C.x N s/m", "C.y N s/m"],
                [["x", *r.K_N_per_m[0], *r.C_Ns_per_m[0]], ["y", *r.K_N_per_m[1], *r.C_Ns_per_m[1]]])
    return 0


def _write_csv(rows: list[dict], path: Path) -> None:
    with atomic_output(path, overwrite=True, field="--csv") as tmp, open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)


def _sweep(args: argparse.Namespace) -> int:
    rf = Refusals()
    rf.integer("--points", args.points, 2, 10000, "a speed costs about 70 ms on one core (a Reynolds solution per "
               "eccentricity and the equilibrium): 10000 take about 12 min")
    rf.number("--load-N", args.load_N, 0, lo_open=True, unit="N")
    rf.number("--speed-min-rpm", args.speed_min_rpm, 0, lo_open=True, unit="rpm")
    rf.number("--speed-max-rpm", args.speed_max_rpm, 0, lo_open=True, unit="rpm")
    if args.speed_max_rpm <= args.speed_min_rpm:
        rf.add("--speed-max-rpm", args.speed_max_rpm, f"must exceed --speed-min-rpm = {args.speed_min_rpm:g}", "rpm")
    for e in args.eccentricities:
        rf.number("--eccentricities", e, 0, 0.99, lo_open=True)
    if len(args.eccentricities) > 32:
        rf.add("--eccentricities", f"{len(args.eccentricities)} values", "must be at most 32 values (each is a sweep "
               "of --points speeds, about 70 ms a speed)")
    rf.number("--load-angle-deg", args.load_angle_deg, -360, 360, unit="deg")
    rf.done()
    check_outputs(args.force, ("--csv", args.csv), ("--plot", args.plot))
    d = design_from_args(args)
    with flags_named({"speed_rpm": "--speed-max-rpm"}):  # the fastest point, checked before the first
        check_journal_speed(d.bearing.journal, args.speed_max_rpm)
    speeds = np.linspace(args.speed_min_rpm, args.speed_max_rpm, args.points)
    rows = speed_sweep(d.bearing.journal, speeds, tuple(args.eccentricities), args.load_N,
                       math.radians(args.load_angle_deg), args.rotation)
    if args.csv:
        _write_csv(rows, Path(args.csv))
        wrote(args.csv, "table")
    if args.plot:
        from webgear.reports.figures.bearing import speed_sweep_figure
        speed_sweep_figure(rows, args.plot, f"journal bearing of design '{d.meta.name}' "
                           f"(D = {d.bearing.journal.diameter_m * 1e3:g} mm, L = {d.bearing.journal.length_m * 1e3:g} mm, "
                           f"c = {d.bearing.journal.radial_clearance_m * 1e6:g} um)")
        wrote(args.plot, "figure")
    if args.json:
        emit_json({"design": d.meta.name, "rows": rows})
        return 0
    print_table(["sweep", "rpm", "e", "Kxx N/m", "Kyy N/m", "Cxx N s/m", "Cyy N s/m"],
                [[r["sweep"], r["speed_rpm"], r["eccentricity"], r["Kxx_N_per_m"], r["Kyy_N_per_m"],
                  r["Cxx_Ns_per_m"], r["Cyy_Ns_per_m"]] for r in rows])
    return 0


def _thrust(args: argparse.Namespace) -> int:
    rf = Refusals()
    rf.number("--film-m", args.film_m, 1e-7, 1e-3, unit="m")  # bearing.thrust.film_m's range
    rf.number("--hdot-m-per-s", args.hdot_m_per_s, unit="m/s")
    rf.done()
    d = design_from_args(args)
    plate, mu = d.bearing.thrust, d.bearing.journal.viscosity_Pa_s
    h = args.film_m if args.film_m is not None else plate.film_m
    lo, hi = hdot_range(plate, mu, h)
    if not lo <= args.hdot_m_per_s <= hi:
        raise InputError(Problem("--hdot-m-per-s", args.hdot_m_per_s, f"must be in [{lo:.4g}, {hi:.4g}] at h = {h:g} m: "
                                 f"the squeeze-film model holds for a mean film pressure from -{AMBIENT_PA:g} Pa (a "
                                 f"separating film cavitates) to {MAX_MEAN_FILM_PRESSURE_PA:g} Pa (above it the oil's "
                                 "viscosity grows with pressure)", "m/s"))
    b = squeeze_film_damping(plate, mu, h)
    out = {"film_m": h, "hdot_m_per_s": args.hdot_m_per_s, "viscosity_Pa_s": mu,
           "damping_Ns_per_m": b, "pair_damping_Ns_per_m": 2.0 * b,
           "supply_force_N": supply_force(plate), "force_N": squeeze_film_force(plate, mu, h, args.hdot_m_per_s),
           "seed_stiffness_N_per_m": seed_stiffness(plate, mu, h, args.hdot_m_per_s), "static_stiffness_N_per_m": 0.0,
           "note": "W(h, hdot) = W_s - B(h) hdot; the seed's K = dW/dh = 3 B hdot / h vanishes at rest: "
                   "no static axial stiffness at fixed supply pressure"}
    if args.json:
        emit_json(out)
        return 0
    print(f"thrust plate of design '{d.meta.name}' (R1 = {plate.inner_radius_m:g} m, R2 = {plate.outer_radius_m:g} m, "
          f"mu = {mu:g} Pa s)")
    print_table(["quantity", "value", "unit"], [
        ["film h", h, "m"], ["dh/dt", args.hdot_m_per_s, "m/s"], ["damping B(h)", b, "N s/m"],
        ["two plates", 2.0 * b, "N s/m"], ["supply force W_s", out["supply_force_N"], "N"],
        ["force W(h, dh/dt)", out["force_N"], "N"], ["seed 'stiffness' dW/dh", out["seed_stiffness_N_per_m"], "N/m"]])
    print(out["note"])
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``webgear bearing`` and its subcommands to the command parser."""
    p = sub.add_parser("bearing", help="journal-bearing coefficients and equilibrium; squeeze-film thrust plates")
    s = p.add_subparsers(dest="action", metavar="ACTION", required=True)

    c = s.add_parser("coefficients", help="dimensionless load-frame solution at (L/D, e)",
                     description="Finite-difference Reynolds solution of a journal bearing at a given L/D and "
                                 "eccentricity ratio: Sommerfeld number S = mu N L D (R/c)^2 / W (N in rev/s), "
                                 "attitude angle, and the 8 coefficients K c/W and C c omega/W in Lund's load frame "
                                 "(rows x then y). " + _FRAMES)
    c.add_argument("--ld", type=float, required=True, help="length-to-diameter ratio L/D")
    c.add_argument("--eccentricity", type=float, required=True, help="eccentricity ratio e/c in (0, 0.99]")
    c.add_argument("--cavitation", choices=("reynolds", "gumbel"), default="reynolds",
                   help="reynolds: Swift-Stieber (default); gumbel: half-Sommerfeld (full film, negative part dropped)")
    c.add_argument("--grooves", type=int, default=0, help="number of equally spaced axial grooves (default 0)")
    c.add_argument("--groove-width-deg", type=float, help="groove width (default 20; solver only)")
    c.add_argument("--groove-angle-deg", type=float,
                   help="centre of the first groove from the load line, in the direction of rotation (default 90; "
                        "solver only)")
    c.add_argument("--model", metavar="MODEL",
                   help="answer from a bearing surrogate instead of the solver: a model file (webgear train "
                        "bearing) or 'bundled' for the shipped one; adds 'std' for each output; a point outside "
                        "its trained range is an error")
    c.add_argument("--json", action="store_true", help="machine-readable output")
    c.set_defaults(func=_coefficients)

    v = s.add_parser("solve", help="static equilibrium and coefficients of the design's bearing (SI, global frame)",
                     description="Finds the eccentricity and attitude of the design's journal bearing under a static "
                                 "load and speed, and its 8 stiffness and damping coefficients in the global frame. "
                                 + _FRAMES)
    add_design_arg(v)
    v.add_argument("--load-N", type=float, required=True, help="static load on the journal, N")
    v.add_argument("--speed-rpm", type=float, help="journal speed, rpm (default: the design's input speed)")
    v.add_argument("--load-angle-deg", type=float, default=0.0,
                   help="load direction from straight down, counter-clockwise seen from +z (default 0)")
    v.add_argument("--rotation", type=int, choices=(1, -1), default=1,
                   help="+1: journal turns counter-clockwise seen from +z (default); -1: clockwise")
    v.add_argument("--json", action="store_true", help="machine-readable output")
    v.set_defaults(func=_solve)

    w = s.add_parser("sweep", help="stiffness and damping against speed (seed Fig. 8), figure and CSV",
                     description="Global-frame stiffness and damping of the design's bearing against speed at fixed "
                                 "eccentricities (the load then grows with speed: K ~ N, C constant) and at a fixed "
                                 "load (equilibrium: e, K and C fall with speed).")
    add_design_arg(w)
    w.add_argument("--load-N", type=float, default=2000.0, help="load of the equilibrium sweep, N (default 2000)")
    w.add_argument("--eccentricities", type=float, nargs="+", default=[0.3, 0.5, 0.7],
                   help="fixed eccentricities (default 0.3 0.5 0.7)")
    w.add_argument("--speed-min-rpm", type=float, default=2000.0, help="lowest speed (default 2000)")
    w.add_argument("--speed-max-rpm", type=float, default=16000.0, help="highest speed (default 16000)")
    w.add_argument("--points", type=int, default=15, help="speeds in the sweep (default 15)")
    w.add_argument("--load-angle-deg", type=float, default=0.0, help="load direction from straight down (default 0)")
    w.add_argument("--rotation", type=int, choices=(1, -1), default=1, help="sense of rotation (default +1)")
    w.add_argument("--csv", help="write the rows to this CSV file")
    w.add_argument("--plot", help="write the figure to this PNG file")
    add_force_arg(w, "existing --csv/--plot files")
    w.add_argument("--json", action="store_true", help="machine-readable output")
    w.set_defaults(func=_sweep)

    t = s.add_parser("thrust", help="squeeze-film thrust plate: damping and force at the design film",
                     description="Seed Eq. 20-24 for the design's annular thrust plate: damping B(h) = -dW/d(dh/dt), "
                                 "the supply-pressure force and the film force W(h, dh/dt). W > 0 pushes plate and "
                                 "collar apart; dh/dt > 0 is a thickening film.")
    add_design_arg(t)
    t.add_argument("--film-m", type=float, help="film thickness h, m (default: the design's film_m)")
    t.add_argument("--hdot-m-per-s", type=float, default=0.0, help="dh/dt, m/s (default 0)")
    t.add_argument("--json", action="store_true", help="machine-readable output")
    t.set_defaults(func=_thrust)
