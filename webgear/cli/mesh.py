"""``webgear mesh``: time-varying mesh stiffness and transmission error of both halves."""

from __future__ import annotations

import argparse
import math
from typing import Any

from webgear.physics.errors import InputError, Problem
from webgear.physics.mesh.geometry import rigid_fluctuation
from webgear.physics.mesh.ltca import SOLVERS, MeshSettings
from webgear.physics.mesh.stiffness import mesh_excitation

from .common import (add_design_arg, add_force_arg, check_outputs, design_from_args, emit_json, flags_named, print_table,
                     wrote)

_DESCRIPTION = """\
Loaded tooth contact analysis of each helical half over one mesh period at the design's
nominal normal mesh force per half (potential-energy tooth with fillet foundation, Hertz and
face coupling; Conry-Seireg contact problem), the seed's Eq. 13 stiffness and the loaded
transmission error as Fourier series of the mesh frequency (Eq. 14), and ISO 6336-1 method B
for comparison. Stiffness values are along the normal line of action unless a key says
'transverse'; ISO's c_gamma_alpha b is defined in the transverse plane."""


def _half(h) -> dict[str, Any]:
    return {"half": h.half, "phase": h.phase, "mean_stiffness_N_per_m": h.km_N_per_m,
            "peak_to_peak_ratio": h.peak_to_peak_ratio, "normal_load_N": h.load_N,
            "fourier": {"n_harmonics": h.n_harmonics, "km": h.km_N_per_m, "A": h.A_N_per_m, "B": h.B_N_per_m,
                        "rms_error": h.fourier_rms_error},
            "te_fourier": {"mean_m": h.te_mean_m, "A_m": h.te_A_m, "B_m": h.te_B_m,
                           "rms_error": h.te_fourier_rms_error},
            "unloaded_te_fourier": {"mean_m": h.unloaded_te_mean_m, "A_m": h.unloaded_te_A_m,
                                    "B_m": h.unloaded_te_B_m},
            "curve": {"position": h.position, "stiffness_N_per_m": h.stiffness_N_per_m, "te_m": h.te_m,
                      "unloaded_te_m": h.unloaded_te_m, "contact_length_m": h.contact_length_m}}


def mesh_report(mesh) -> dict[str, Any]:
    """The JSON document of ``webgear mesh --json``; top-level values are those of half 1."""
    g, iso = mesh.geometry, mesh.iso6336
    h1 = mesh.halves[0]
    cb2 = math.cos(g.base_helix_angle_rad) ** 2
    return {
        "contact_ratio_transverse": g.contact_ratio_transverse, "contact_ratio_overlap": g.contact_ratio_overlap,
        "contact_ratio_total": g.contact_ratio_total, "base_helix_angle_deg": math.degrees(g.base_helix_angle_rad),
        "normal_load_N": h1.load_N,
        "mean_stiffness_N_per_m": h1.km_N_per_m, "mean_stiffness_transverse_N_per_m": h1.km_N_per_m * cb2,
        "iso6336_mesh_stiffness_N_per_m": iso.mesh_transverse_N_per_m,
        "iso6336_mesh_stiffness_normal_N_per_m": iso.mesh_normal_N_per_m,
        "ltca_to_iso6336_ratio": h1.km_N_per_m / iso.mesh_normal_N_per_m,
        "iso6336": iso.as_dict(),
        "peak_to_peak_ratio": h1.peak_to_peak_ratio,
        "rigid_limit_peak_to_peak_ratio": rigid_fluctuation(g.contact_ratio_transverse, g.contact_ratio_overlap),
        "mesh_frequency_rad_per_s": mesh.mesh_frequency_rad_per_s,
        "planes": {"mean_stiffness_N_per_m": "normal line of action (the dynamics' mesh spring)",
                   "iso6336_mesh_stiffness_N_per_m": "transverse plane, c_gamma_alpha b as ISO 6336-1 defines it",
                   "conversion": "k_normal = k_transverse / cos^2(beta_b)"},
        "fourier": _half(h1)["fourier"], "te_fourier": _half(h1)["te_fourier"], "curve": _half(h1)["curve"],
        "halves": [_half(h) for h in mesh.halves],
        "settings": {"slices": mesh.settings.slices, "face_coupling": mesh.settings.face_coupling,
                     "solver": mesh.settings.solver, "positions": h1.position.size},
    }


_FLAGS = {"n_harmonics": "--harmonics", "positions": "--positions", "slices": "--slices", "load_N": "--load-N",
          "solver": "--solver"}


def _run(args: argparse.Namespace) -> int:
    if args.load_N is not None and not (math.isfinite(args.load_N) and args.load_N > 0):
        raise InputError(Problem("--load-N", args.load_N, "must be a normal load per half > 0", "N"))
    check_outputs(args.force, ("--plot", args.plot))
    d = design_from_args(args)
    with flags_named(_FLAGS):
        settings = MeshSettings(slices=args.slices, solver=args.solver, face_coupling=not args.no_coupling)
        mesh = mesh_excitation(d, n_harmonics=args.harmonics, positions=args.positions, load_N=args.load_N,
                               settings=settings)
    if args.plot:
        from webgear.reports.figures.mesh import plot_mesh
        plot_mesh(mesh, args.plot, overwrite=args.force)
        wrote(args.plot, "figure")
    report = mesh_report(mesh)
    if args.json:
        emit_json({"design": d.meta.name, **report})
        return 0
    print(f"mesh of design '{d.meta.name}': eps_alpha {report['contact_ratio_transverse']:.5f}, "
          f"eps_beta {report['contact_ratio_overlap']:.5f}, F_n {report['normal_load_N']:.1f} N per half")
    rows = [[f"half {h['half']}", h["phase"], h["mean_stiffness_N_per_m"], h["peak_to_peak_ratio"],
             h["fourier"]["rms_error"], h["te_fourier"]["mean_m"] * 1e6] for h in report["halves"]]
    print_table(["", "phase", "k_m N/m (normal)", "peak-to-peak/mean", "Fourier RMS err", "TE mean um"], rows)
    print(f"ISO 6336-1 c_gamma_alpha b = {report['iso6336_mesh_stiffness_N_per_m']:.4g} N/m (transverse), "
          f"{report['iso6336_mesh_stiffness_normal_N_per_m']:.4g} N/m (normal); "
          f"LTCA/ISO = {report['ltca_to_iso6336_ratio']:.3f}")
    print(f"rigid-tooth limit peak-to-peak/mean = {report['rigid_limit_peak_to_peak_ratio']:.4f}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``webgear mesh`` to the command parser."""
    p = sub.add_parser("mesh", help="time-varying mesh stiffness and transmission error (LTCA, ISO 6336)",
                       description=_DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_design_arg(p)
    p.add_argument("--plot", metavar="PNG", help="draw stiffness and TE over two mesh periods for both halves")
    add_force_arg(p, "an existing --plot file")
    p.add_argument("--harmonics", type=int, default=50, help="n_k, harmonics of each Fourier series (default 50)")
    p.add_argument("--positions", type=int, default=64, help="mesh positions per period (default 64)")
    p.add_argument("--slices", type=int, default=MeshSettings().slices, help="slices across the face of a half")
    p.add_argument("--load-N", type=float, default=None, dest="load_N",
                   help="normal mesh force per half, N (default: the design's nominal load)")
    p.add_argument("--solver", choices=SOLVERS, default="active-set", help="contact solver (default active-set)")
    p.add_argument("--no-coupling", action="store_true", help="independent slices (no face coupling)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=_run)
