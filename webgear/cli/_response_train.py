"""``webgear train response``: fit the response surrogate on a dynamics.full dataset."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from webgear.physics.errors import InputError, Problem

from .common import add_force_arg, check_outputs, emit_json, flags_named, print_table, wrote

_DESCRIPTION = """\
Fit the response surrogate (webgear.surrogates.response) on a dynamics.full dataset (webgear dataset
generate datasets/specs/web_design.toml): a deep ensemble of MLPs for DLC, LSC, imbalance,
mean-load imbalance, RMS acceleration, contact-loss and spline-engagement fractions, trained on
the points that solved ok with period-1 motion, and a classifier ensemble of the motion class
(period-1 / other motion / failed) on every buildable point. Feasibility and the ring's
stiffness, wind-up and stress margin are computed exactly, never learned. The model file keeps
the space, the base design, the dataset manifest, the physics fingerprint and the quality
record. Errors are reported on --test (a held-out dataset) or, without it, on a held-out
fraction of --data (--holdout).

With --harmonic it fits the harmonic tier instead (webgear.surrogates.response_harmonic): the linear
harmonic balance of every design (webgear dataset harmonic; computed here first when the dataset
does not carry it yet, about 30 ms a design) is given to the networks, which learn DLC, LSC and
RMS acceleration as ratios to the balance's values and the imbalance over the balance's, and
each prediction is trusted only where no spline stop reaches its clearance (trusted designs are
answered by a regression trained on the trusted designs alone, the flagged ones by one trained on
every period-1 design). It costs tens of
milliseconds a design to predict (the fast tier: microseconds); the report adds its errors on
the trusted designs and the gate's confusion against the full model."""

_FLAGS = {"members": "--members", "epochs": "--epochs", "hidden": "--hidden", "seed": "--seed",
          "patience": "--patience", "batch_size": "--batch-size", "lr": "--lr", "n_train": "--n-train",
          "val_fraction": "--val-fraction", "holdout": "--holdout", "device": "--device"}


def _widths(flag: str, text: str) -> tuple[int, ...]:
    try:
        return tuple(int(h) for h in text.split(","))
    except ValueError:
        raise InputError(Problem(flag, text, "must be comma-separated layer widths, e.g. 64,64")) from None


def _params(args: argparse.Namespace) -> dict[str, Any]:
    """Hyper-parameters checked (named by their flags) before any data is read."""
    from webgear.surrogates.train import check_hyperparameters
    params = {"members": args.members, "epochs": args.epochs, "hidden": _widths("--hidden", args.hidden),
              "seed": args.seed, "patience": args.patience, "batch_size": args.batch_size, "lr": args.lr}
    with flags_named(_FLAGS):
        check_hyperparameters(params)
    with flags_named({"hidden": "--cls-hidden"}):
        check_hyperparameters({"hidden": _widths("--cls-hidden", args.cls_hidden)})
    params["cls_hidden"] = _widths("--cls-hidden", args.cls_hidden)
    if not 0 < args.holdout < 1:
        raise InputError(Problem("--holdout", args.holdout, "must be a fraction in (0, 1)"))
    if args.n_train is not None and args.n_train < 8:
        raise InputError(Problem("--n-train", args.n_train, "must be an integer >= 8"))
    if args.device == "cuda":
        import torch
        if not torch.cuda.is_available():
            raise InputError(Problem("--device", "cuda", "is not available here (torch sees no CUDA GPU); use --device "
                                     "cpu, the default"))
    params["device"] = args.device
    return params


def _summary(record: dict[str, Any]) -> None:
    from webgear.surrogates.response_quality import TARGETS
    targets = {"imbalance": TARGETS["imbalance_abs_p95"], "dlc_1": TARGETS["dlc_rel_p95"],
               "dlc_2": TARGETS["dlc_rel_p95"], "lsc_1": TARGETS["lsc_rel_p95"], "lsc_2": TARGETS["lsc_rel_p95"],
               "rms_acceleration_1_m_per_s2": TARGETS["rms_acceleration_rel_p95"],
               "rms_acceleration_2_m_per_s2": TARGETS["rms_acceleration_rel_p95"]}
    rows = []
    for k, e in record["period_1"]["errors"].items():
        t = targets.get(k)
        ok = "-" if t is None or e["p95"] is None else ("yes" if e["p95"] <= t else "NO")
        rows.append([k, e["error"], e["p95"], e["max"], e["within_2std"], t if t is not None else "-", ok])
    print_table(["output", "error", "p95", "worst", "within 2 std", "target p95", "ok"], rows)
    h = record["headline"]
    print(f"imbalance in the lowest-imbalance tenth: p95 {h['imbalance_low_tenth_abs_p95']} (target "
          f"{TARGETS['imbalance_low_tenth_abs_p95']}); calibration target 90-99 % within 2 std")
    other = record["other_motion"]
    if other["n"]:
        print(f"on {other['n']} ok points of other motion (the period-1 regression outside its branch): imbalance "
              f"p95 {other['errors']['imbalance']['p95']}, DLC 1 p95 {other['errors']['dlc_1']['p95']}")
    c = record["classifier"]
    print(f"classifier ({', '.join(c['classes'])}): counts {c['counts']}, confusion (rows truth) {c['confusion']}, "
          f"balanced accuracy {c['balanced_accuracy']}")


def train_response_cmd(args: argparse.Namespace) -> int:
    """``webgear train response``: train either tier on a dataset folder, assess it on a held-out set, write the
    model file."""
    from webgear.physics.datagen.store import Store
    params = _params(args)
    check_outputs(args.force, ("--out", args.out))
    for flag, path in (("--data", args.data), ("--test", args.test)):
        if path is not None:
            with flags_named({"dataset": flag}):
                Store(Path(path).parent if str(path).endswith(".parquet") else path).manifest()
    from webgear.surrogates.response_quality import assess_response, holdout_rows, response_frame, train_response
    with flags_named({"data": "--data", "dataset": "--data"}):
        df, manifest, _, _ = response_frame(args.data)
        if args.harmonic:
            from webgear.surrogates.response_harmonic import with_harmonic
            df, manifest = with_harmonic(args.data, progress=not args.json)
            if args.test:
                with flags_named({"data": "--test", "dataset": "--test"}):
                    test_frame = with_harmonic(args.test, progress=not args.json)
    if args.test and not args.harmonic:  # the held-out set is read before any training
        with flags_named({"data": "--test", "dataset": "--test"}):
            response_frame(args.test)
    hold = None if args.test else holdout_rows(len(df), args.holdout, args.seed)
    bar = None
    # the ensembles in the order they train (the harmonic tier has one more regression, on its
    # trusted designs); each gets args.epochs of the bar, early stopping jumps to the next
    stages = ["regression", "regression (trusted)", "classifier"] if args.harmonic else ["regression", "classifier"]
    if not args.json:
        from tqdm import tqdm
        bar = tqdm(total=len(stages) * args.epochs, unit="epoch", desc="training regression")

    shown = {"stage": stages[0]}

    def on_epoch(tag: str, epoch: int, val: float) -> None:
        """Advance the progress bar by one epoch."""
        if bar is not None:
            k = stages.index(tag)
            if shown["stage"] != tag:
                shown["stage"] = tag
                bar.set_description(f"training {tag}")
            bar.update(k * args.epochs + epoch - bar.n)
            bar.set_postfix(val_loss=f"{val:.2e}")

    try:
        with flags_named(_FLAGS):
            model = train_response((df, manifest), n_train=args.n_train, exclude=hold, on_epoch=on_epoch,
                                   harmonic=args.harmonic, **params)
    finally:
        if bar is not None:
            bar.close()
    test = args.test if args.test else (df.iloc[hold].reset_index(drop=True), manifest)
    if args.harmonic and args.test:
        test = test_frame
    with flags_named({"data": "--test", "dataset": "--test"}):
        record = assess_response(model, test)
        if args.harmonic:
            from webgear.surrogates.response_quality import gate_record
            record["gate"] = gate_record(model, test)
    if not args.test:
        record["test_data"] = f"{len(hold)} points held out of {manifest.get('name')} (--holdout {args.holdout})"
    model.quality_ = record
    out = model.save(args.out, overwrite=args.force)
    wrote(out, "model")
    info = model.train_info_
    if args.json:
        emit_json({"model": str(out), "size_bytes": out.stat().st_size, "train": info, "outputs": model.outputs_,
                   "dropped": model.dropped_, "quality": {k: v for k, v in record.items() if k != "parity"}})
        return 0
    print(f"model {out} ({out.stat().st_size / 1e3:.0f} kB): {args.members} members, {info['n_regression']} ok "
          f"period-1 points for the regression, {info['n_classifier']} buildable points for the classifier, "
          f"{info['train_s']:.1f} s")
    if model.dropped_:
        print(f"left out (null on every training point): {', '.join(model.dropped_)}")
    print(f"held-out errors on {record['test_data']} ({record['period_1']['n']} ok period-1 points):")
    _summary(record)
    if "gate" in record:
        _gate_summary(record["gate"])
    return 0


def _gate_summary(g: dict[str, Any]) -> None:
    from webgear.surrogates.response_quality import TARGETS
    (ff, fl), (ef, el) = g["gate_confusion"]["counts"]
    print(f"harmonic tier: {g['n_trusted']} of {g['n_period_1']} ok period-1 test designs trusted (no spline stop "
          f"reaches its clearance); gate against the full model: stops free {ff} trusted / {fl} flagged, a stop "
          f"engages {ef} trusted / {el} flagged (balanced accuracy {g['gate_balanced_accuracy']})")
    rows = []
    for key, target in TARGETS.items():
        if key in g["trusted"]["headline"]:
            v = g["trusted"]["headline"][key]
            rows.append([key, v, g["flagged"]["headline"][key], target,
                         "-" if v is None else ("yes" if v <= target else "NO")])
    print_table(["measure", "trusted", "flagged", "target", "ok (trusted)"], rows)


def add_parser(s: argparse._SubParsersAction) -> None:
    """Add ``train response`` and its options to the ``train`` subcommands."""
    r = s.add_parser("response", help="the response surrogate (DLC, LSC, imbalance, motion over a design space)",
                     description=_DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("--data", required=True, help="training dataset folder (evaluator dynamics.full)")
    r.add_argument("--out", required=True, help="model file to write")
    r.add_argument("--test", help="held-out dataset folder for the error report (default: --holdout of --data)")
    r.add_argument("--holdout", type=float, default=0.2, help="fraction of --data held out when --test is absent "
                   "(default 0.2)")
    r.add_argument("--n-train", type=int, help="use the first N points of the data (default all)")
    r.add_argument("--members", type=int, default=5, help="ensemble members (default 5)")
    r.add_argument("--epochs", type=int, default=600, help="maximum epochs of each ensemble (default 600)")
    r.add_argument("--patience", type=int, default=100, help="early-stopping patience in epochs (default 100)")
    r.add_argument("--hidden", default="64,64", help="hidden widths of the regression (default 64,64)")
    r.add_argument("--cls-hidden", default="32,32", help="hidden widths of the classifier (default 32,32)")
    r.add_argument("--batch-size", type=int, default=128, help="mini-batch size (default 128)")
    r.add_argument("--lr", type=float, default=3e-3, help="Adam learning rate (default 3e-3)")
    r.add_argument("--device", choices=["cpu", "cuda"], default="cpu", help="where to train (default cpu, what the "
                   "targets are measured on); prediction always runs on the CPU")
    r.add_argument("--harmonic", action="store_true", help="fit the harmonic tier (the harmonic balance of each "
                   "design as the networks' input; see above)")
    r.add_argument("--seed", type=int, default=0, help="seed of initialisation, shuffling and splits (default 0)")
    add_force_arg(r, "an existing --out file")
    r.add_argument("--json", action="store_true", help="machine-readable output (no progress bar)")
    r.set_defaults(func=train_response_cmd)
