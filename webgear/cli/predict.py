"""``webgear predict``: the response surrogate's answer for one design, in milliseconds."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from webgear.physics.errors import InputError

from .common import add_design_arg, design_from_args, emit_json, flags_named, print_table, warn

_DESCRIPTION = """\
Predict a design's dynamic responses with a trained response surrogate (webgear train response)
instead of integrating the full model: DLC, LSC, RMS acceleration, contact-loss and spline-
engagement fractions of each half, imbalance and mean-load imbalance, each with its calibrated
standard deviation (std), the probabilities of the motion classes (period-1, other motion,
failed), the ring's exact stiffness, wind-up and stress margin, and whether the design can be
built. The JSON keys are those of 'webgear simulate --json' for the outputs it predicts.
A design outside the model's trained space (a variable or a ring-material property outside
its range, or a base design that differs outside the space) is refused with exit code 2 and
one line naming it; with --fallback full it is answered by the full model instead
(webgear.physics.evaluate with default settings), and the output says so.

--model bundled is the fast tier (microseconds a design); --model bundled-harmonic the harmonic
tier (webgear.surrogates.response_harmonic: the design's linear harmonic balance plus the networks, tens
of milliseconds, within the accuracy targets where it is trusted). The harmonic tier adds
"trusted" (false where a spline stop reaches its clearance in the motion, which the linear
balance cannot follow), "stop_reach" and "harmonic_balance"; with --fallback full an untrusted
design is answered by the full model too."""

PAIRS = {"dlc": ("dlc_1", "dlc_2"), "lsc": ("lsc_1", "lsc_2"),
         "rms_acceleration_m_per_s2": ("rms_acceleration_1_m_per_s2", "rms_acceleration_2_m_per_s2"),
         "contact_loss_fraction": ("contact_loss_fraction_1", "contact_loss_fraction_2"),
         "spline_engagement_fraction": ("spline_engagement_fraction_1", "spline_engagement_fraction_2")}
SINGLE = ("imbalance", "mean_load_imbalance", "thrust_film_min_ratio")


def _load(path: str, on_mismatch: str) -> Any:
    """The model of ``--model``; a physics mismatch (with --allow-mismatch) and missed training
    targets are one ``webgear: warning:`` line each."""
    import warnings

    from webgear.surrogates.response_io import bundled_response, load_response, missed_targets_line
    with flags_named({"model": "--model"}), warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        try:
            if path == "bundled":
                model = bundled_response(on_mismatch)
            elif path == "bundled-harmonic":
                model = bundled_response(on_mismatch, tier="harmonic")
            else:
                model = load_response(path, on_mismatch)
        except InputError as err:
            if "was made by other physics" not in err.context:
                raise
            raise InputError(err.problems, f"model {path} was made by other physics (--allow-mismatch loads it "
                                           "anyway, with a warning)") from None
    for w in seen:
        warn(str(w.message))
    line = missed_targets_line(model, path)
    if line:
        warn(line)
    return model


def keyed(outputs: list[str], row: np.ndarray) -> dict[str, Any]:
    """One row of outputs under simulate's keys (a pair per half as a list)."""
    idx = {c: j for j, c in enumerate(outputs)}
    out: dict[str, Any] = {}
    for key, (a, b) in PAIRS.items():
        if a in idx:
            out[key] = [float(row[idx[a]]), float(row[idx[b]])]
    for key in SINGLE:
        if key in idx:
            out[key] = float(row[idx[key]])
    return out


def prediction_dict(model: Any, design: Any) -> dict[str, Any]:
    """The surrogate's answer for one design (the JSON of ``webgear predict``)."""
    from webgear.surrogates.response import CLASSES
    p = model.predict_all(design)
    feasible = bool(p.feasible[0])
    out = {"design": design.meta.name, "source": "surrogate", "tier": getattr(model, "tier", "fast"),
           "feasible": feasible, "infeasible_reason": None if feasible else str(p.reason[0]),
           **keyed(p.outputs, p.mean[0]), "std": keyed(p.outputs, p.std[0]),
           "motion_probabilities": {c: float(p.proba[0, i]) for i, c in enumerate(CLASSES)},
           "exact": {k: float(v[0]) for k, v in p.exact.items()},
           "not_predicted": list(model.dropped_)}
    if p.trusted is not None:
        out["trusted"] = bool(p.trusted[0])
        out["stop_reach"] = [float(p.harmonic["hb_reach_1"][0]), float(p.harmonic["hb_reach_2"][0])]
        out["harmonic_balance"] = {k[3:]: float(v[0]) for k, v in p.harmonic.items()}
        if not out["trusted"] and feasible:
            solved = all(np.isfinite(v[0]) for v in p.harmonic.values())
            out["untrusted_reason"] = (
                f"a spline stop reaches its clearance in the motion (reach {max(out['stop_reach']):.3f} > 1), which "
                "the linear harmonic balance cannot follow" if solved else
                "the harmonic balance could not be solved for this design (a half separated at rest): no prediction")
    return out


def _fallback(design: Any, why: str) -> dict[str, Any]:
    from webgear.physics.evaluate import evaluate
    r = evaluate(design)
    out = r.to_dict()
    return {"design": design.meta.name, "source": f"full model (webgear.physics.evaluate, default settings): {why}",
            "feasible": True, "infeasible_reason": None, **out}


def _predict(args: argparse.Namespace) -> int:
    model = _load(args.model, "warn" if args.allow_mismatch else "error")
    d = design_from_args(args)
    try:
        out = prediction_dict(model, d)
    except InputError as err:
        if args.fallback != "full":
            raise
        out = _fallback(d, f"the surrogate refused the design: {str(err).splitlines()[0]}")
    else:
        if args.fallback == "full" and out.get("trusted") is False and out["feasible"]:
            out = {**_fallback(d, f"the harmonic tier does not trust its prediction: {out['untrusted_reason']}"),
                   "surrogate": out}
    if args.json:
        emit_json(out)
        return 0 if out["feasible"] else 1
    print(f"design '{d.meta.name}': {out['source']}" + ("" if out["feasible"] else
                                                       f"; cannot be built: {out['infeasible_reason']}"))
    rows = []
    for key in PAIRS:
        if key in out and isinstance(out[key], list):
            s = out.get("std", {}).get(key, [None, None])
            rows.append([key, *out[key], *s])
    print_table(["quantity", "half 1", "half 2", "std 1", "std 2"], rows)
    for key in SINGLE:
        if out.get(key) is not None:
            print(f"  {key} {out[key]:.5g}" + (f" +- {out['std'][key]:.2g} (1 std)" if "std" in out else ""))
    if "trusted" in out:
        reach = ", ".join(f"{r:.3f}" for r in out["stop_reach"])
        print(f"  harmonic tier: {'trusted' if out['trusted'] else 'NOT trusted'} (spline stops' peak wind-up over "
              f"clearance {reach})" + ("" if out["trusted"] or not out["feasible"] else
                                       f": {out['untrusted_reason']}; use --fallback full or webgear simulate"))
    if "motion_probabilities" in out:
        print("  motion: " + ", ".join(f"{c} {p:.3f}" for c, p in out["motion_probabilities"].items()))
        ex = out["exact"]
        print(f"  ring (exact): torsional stiffness {ex['ring_torsional_stiffness_Nm_per_rad']:.4g} N m/rad, "
              f"static wind-up {np.degrees(ex['ring_static_windup_rad']):.4g} deg, shear stress margin "
              f"{ex['ring_shear_stress_margin']:.4g}")
    else:
        print(f"  motion: {out.get('motion')}, status {out.get('status')}")
    return 0 if out["feasible"] else 1


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("predict", help="predict a design's responses with the response surrogate",
                       description=_DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--model", required=True, metavar="MODEL|bundled|bundled-harmonic",
                   help="response model file (webgear train response --out), 'bundled' for the shipped fast tier or "
                        "'bundled-harmonic' for the shipped harmonic tier")
    add_design_arg(p)
    p.add_argument("--fallback", choices=["full"], help="answer a design the surrogate refuses (or the harmonic tier "
                   "does not trust) with the full model")
    p.add_argument("--allow-mismatch", action="store_true",
                   help="load a model made by other physics (its data's physics fingerprint, or its base design as "
                        "shipped then, differs from the installed one) with a warning instead of refusing it; a "
                        "design outside the model's space is refused either way (--fallback full answers it)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=_predict)
