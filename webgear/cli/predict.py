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
built. The JSON keys are those of 'webgear simulate --json' for the outputs it predicts, and
the same whichever source answers: "source" names it ("surrogate" or "full model"), and a
key a source has no value for is null (the full model has no std; its whole simulate --json
summary is under "full_model"). The imbalances are fractions.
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


ANSWER_KEYS = ("design", "source", "source_reason", "tier", "feasible", "infeasible_reason", *PAIRS, *SINGLE, "std",
               "motion", "motion_probabilities", "exact", "not_predicted", "trusted", "untrusted_reason",
               "stop_reach", "harmonic_balance", "full_model", "surrogate")
"""The keys of every ``webgear predict --json`` answer, whichever source answered (null where a
source has no value: the full model has no std, the fast tier no trust gate)."""


def _answer(**given: Any) -> dict[str, Any]:
    unknown = set(given) - set(ANSWER_KEYS)
    assert not unknown, unknown  # a programming error: every source fills the same keys
    return {k: given.get(k) for k in ANSWER_KEYS}


def prediction_dict(model: Any, design: Any) -> dict[str, Any]:
    """The surrogate's answer for one design (the JSON of ``webgear predict``)."""
    from webgear.surrogates.response import CLASSES
    p = model.predict_all(design)
    feasible = bool(p.feasible[0])
    proba = {c: float(p.proba[0, i]) for i, c in enumerate(CLASSES)}
    out = dict(design=design.meta.name, source="surrogate", tier=getattr(model, "tier", "fast"),
               feasible=feasible, infeasible_reason=None if feasible else str(p.reason[0]),
               **keyed(p.outputs, p.mean[0]), std=keyed(p.outputs, p.std[0]),
               motion=max(proba, key=proba.get) if feasible else None, motion_probabilities=proba,
               exact={k: float(v[0]) for k, v in p.exact.items()}, not_predicted=list(model.dropped_))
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
    return _answer(**out)


def _fallback(design: Any, why: str, surrogate: dict[str, Any] | None = None) -> dict[str, Any]:
    """The full model's answer under the surrogate's keys: its values where the surrogate has a
    prediction, no std (null), the motion it found (probability 1 for its class), and the whole
    ``simulate --json`` summary under ``full_model``."""
    from webgear.physics.evaluate import evaluate
    from webgear.surrogates.response import CLASSES
    r = evaluate(design).item_dict(0)
    mean = r["mean_mesh_force_N"]
    mli = (abs(mean[0] - mean[1]) / (0.5 * (mean[0] + mean[1]))
           if mean and None not in mean and mean[0] + mean[1] > 0 else None)
    cls = "failed" if r["status"] != "ok" else ("period-1" if r["motion"] == "period-1" else "other motion")
    values = {**{k: r.get(k) for k in PAIRS}, "imbalance": r["imbalance"], "mean_load_imbalance": mli,
              "thrust_film_min_ratio": r["thrust_film_min_ratio"]}
    return _answer(design=design.meta.name, source="full model", source_reason=why, feasible=True, **values,
                   std={k: ([None, None] if k in PAIRS else None) for k in values}, motion=r["motion"],
                   motion_probabilities={c: float(c == cls) for c in CLASSES}, not_predicted=[],
                   full_model=r, surrogate=surrogate)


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
            out = _fallback(d, f"the harmonic tier does not trust its prediction: {out['untrusted_reason']}", out)
    if args.json:
        emit_json(out)
        return 0 if out["feasible"] else 1
    source = out["source"] + (f" ({out['source_reason']})" if out["source_reason"] else "")
    print(f"design '{d.meta.name}': {source}" + ("" if out["feasible"] else
                                                f"; cannot be built: {out['infeasible_reason']}"))
    rows = []
    for key in PAIRS:
        if isinstance(out[key], list):
            s = (out["std"] or {}).get(key) or [None, None]
            rows.append([key, *out[key], *s])
    print_table(["quantity", "half 1", "half 2", "std 1", "std 2"], rows)
    for key in SINGLE:
        if out.get(key) is not None:
            std = (out["std"] or {}).get(key)
            unit = " (fraction)" if key.endswith("imbalance") else ""
            print(f"  {key} {out[key]:.5g}{unit}" + (f" +- {std:.2g} (1 std)" if std is not None else ""))
    if out["trusted"] is not None:
        reach = ", ".join(f"{r:.3f}" for r in out["stop_reach"])
        print(f"  harmonic tier: {'trusted' if out['trusted'] else 'NOT trusted'} (spline stops' peak wind-up over "
              f"clearance {reach})" + ("" if out["trusted"] or not out["feasible"] else
                                       f": {out['untrusted_reason']}; use --fallback full or webgear simulate"))
    if out["source"] == "surrogate":
        print("  motion: " + ", ".join(f"{c} {p:.3f}" for c, p in out["motion_probabilities"].items()))
        ex = out["exact"]
        print(f"  ring (exact): torsional stiffness {ex['ring_torsional_stiffness_Nm_per_rad']:.4g} N m/rad, "
              f"static wind-up {np.degrees(ex['ring_static_windup_rad']):.4g} deg, shear stress margin "
              f"{ex['ring_shear_stress_margin']:.4g}")
    else:
        print(f"  motion: {out['motion']}, status {out['full_model']['status']}")
    return 0 if out["feasible"] else 1


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``webgear predict`` to the command parser."""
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
