"""``webgear train bearing``: fit the bearing surrogate on a dataset, report held-out errors."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from webgear.physics.errors import InputError, Problem
from webgear.physics.fileio import write_atomic

from .common import add_force_arg, check_outputs, emit_json, flags_named, print_table, wrote

# surrogates (and torch) are imported inside the commands: every webgear command imports this
# module to build its parser, and torch takes seconds to import


_FLAGS = {"members": "--members", "epochs": "--epochs", "hidden": "--hidden", "seed": "--seed",
          "patience": "--patience", "batch_size": "--batch-size", "lr": "--lr", "n_train": "--n-train"}


def _params(args: argparse.Namespace) -> dict[str, Any]:
    """The hyper-parameters, checked (with the flags' names) before any data is read."""
    from webgear.surrogates.train import check_hyperparameters
    try:
        hidden = tuple(int(h) for h in args.hidden.split(","))
    except ValueError:
        raise InputError(Problem("--hidden", args.hidden, "must be comma-separated layer widths, e.g. 64,64,64"))
    params = {"members": args.members, "epochs": args.epochs, "hidden": hidden, "seed": args.seed,
              "patience": args.patience, "batch_size": args.batch_size, "lr": args.lr}
    with flags_named(_FLAGS):
        check_hyperparameters(params, args.n_train)
    return params


def _datasets(args: argparse.Namespace) -> None:
    """``--data`` and ``--test`` are bearing datasets (each read and checked, named by its flag,
    before training starts)."""
    from webgear.physics.datagen.store import Store
    from webgear.surrogates.train import bearing_frame
    for flag, path in (("--data", args.data), ("--test", args.test)):
        if path is not None:
            with flags_named({"dataset": flag, "data": flag}):
                Store(Path(path).parent if str(path).endswith(".parquet") else path).manifest()
                bearing_frame(path)


def _table(report: dict[str, Any]) -> None:
    from webgear.surrogates.metrics import TARGETS
    rows = []
    for k, e in report["errors"].items():
        unit = "deg" if k == "attitude_deg" else ("rel." if k == "sommerfeld" else "of |matrix|")
        target = f"max {TARGETS['attitude_deg']}" if k == "attitude_deg" else f"{TARGETS['p99']} / {TARGETS['max']}"
        rows.append([k, e["p99"], e["max"], e["mean"], unit, target, "yes" if e["meets_target"] else "NO"])
    print_table(["output", "p99", "worst", "mean", "error", "target p99/worst", "ok"], rows)
    c = report["coverage"]
    print(f"calibration: {c['all'] * 100:.1f} % of errors inside 2 predicted std (target 90-99 %); "
          f"all targets met: {'yes' if report['meets_targets'] else 'NO'}")


def _bearing(args: argparse.Namespace) -> int:
    from webgear.surrogates.train import assess_bearing, bearing_frame, train_bearing
    if args.learning_curve and args.n_train is not None:
        raise InputError(Problem("--n-train", args.n_train, "contradicts --learning-curve: the curve's sizes are the "
                                 "training-set sizes; give one"))
    params = _params(args)
    if args.learning_curve:
        return _curve(args, params)
    if not args.out:
        raise InputError(Problem("--out", None, "is required: the model file to write"))
    out = Path(args.out)
    check_outputs(args.force, ("--out", args.out))
    _datasets(args)
    bar = None
    if not args.json:
        from tqdm import tqdm
        bar = tqdm(total=args.epochs, unit="epoch", desc="training")

    def on_epoch(epoch: int, val: float) -> None:
        """Advance the progress bar by one epoch and show the validation loss."""
        if bar is not None:
            bar.update(1)
            bar.set_postfix(val_loss=f"{val:.2e}")

    try:
        with flags_named({**_FLAGS, "data": "--data"}):
            sur = train_bearing(args.data, n_train=args.n_train, on_epoch=on_epoch, **params)
    finally:
        if bar is not None:
            bar.close()
    if args.test:
        report = assess_bearing(sur, args.test)
    else:  # no held-out set given: the validation split is the best we have, and we say so
        df, manifest, _ = bearing_frame(args.data)
        df = df.iloc[: args.n_train] if args.n_train else df
        report = assess_bearing(sur, (df.iloc[sur.model.val_rows_].reset_index(drop=True), manifest))
        report["test_data"] = "validation split (pass --test for a held-out set)"
    # the model keeps which targets it missed, so every later use of it can say so
    missed = [k for k, e in report["errors"].items() if not e["meets_target"]]
    sur.model.train_info_["missed_targets"] = missed or ([] if report["meets_targets"] else ["calibration"])
    sur.model.save(out, overwrite=args.force)
    wrote(out, "model")
    report["model"] = str(out)
    report["size_bytes"] = out.stat().st_size
    report["train"] = sur.model.train_info_
    if args.json:
        emit_json(report)
        return 0
    info = sur.model.train_info_
    print(f"model {out} ({report['size_bytes'] / 1e3:.0f} kB): {args.members} members, {info['n_train']} training "
          f"points, {info['epochs_run']} epochs, {info['train_s']:.1f} s")
    print(f"errors on {report['test_data']} ({report['n_test']} points):")
    _table(report)
    return 0


def _curve(args: argparse.Namespace, params: dict[str, Any]) -> int:
    from webgear.surrogates.train import learning_curve
    if not args.test:
        raise InputError(Problem("--test", None, "is required with --learning-curve (a held-out dataset)"))
    try:
        sizes = [int(s) for s in args.learning_curve.split(",")]
    except ValueError:
        raise InputError(Problem("--learning-curve", args.learning_curve, "must be comma-separated sizes"))
    if any(n < 2 for n in sizes):
        raise InputError(Problem("--learning-curve", args.learning_curve, "sizes must be integers >= 2"))
    check_outputs(args.force, ("--out", args.out))
    _datasets(args)
    with flags_named({**_FLAGS, "n_train": "--learning-curve"}):
        rows = learning_curve(args.data, args.test, sizes, progress=None if args.json else
                              (lambda n: print(f"  trained on {n} points", flush=True)), **params)
    if args.out:
        write_atomic(args.out, json.dumps(rows, indent=2, default=str) + "\n", overwrite=args.force)
        wrote(args.out, "learning curve")
    if args.json:
        emit_json(rows)
        return 0
    print_table(["n_train", "S p99", "S worst", "coef p99", "coef worst", "att worst deg", "calib", "targets", "train s"],
                [[r["n_train"], r["errors"]["sommerfeld"]["p99"], r["errors"]["sommerfeld"]["max"],
                  r["coefficients_p99"], r["coefficients_max"], r["errors"]["attitude_deg"]["max"],
                  r["coverage"]["all"], "met" if r["meets_targets"] else "not met", r["train_s"]] for r in rows])
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``webgear train`` (bearing, response) to the command parser."""
    p = sub.add_parser("train", help="train surrogates on generated datasets")
    s = p.add_subparsers(dest="what", metavar="WHAT", required=True)
    b = s.add_parser("bearing", help="the journal-bearing surrogate (deep ensemble of torch MLPs)",
                     description="Fit a deep ensemble of MLPs to a bearing dataset (webgear dataset generate), with "
                                 "early stopping on a validation split and calibrated uncertainty, and report the "
                                 "errors on a held-out dataset (--test): Sommerfeld number relative, attitude in "
                                 "degrees, each coefficient relative to the norm of its 2x2 matrix. With "
                                 "--learning-curve, train on several training-set sizes and tabulate the errors.")
    b.add_argument("--data", required=True, help="training dataset folder")
    b.add_argument("--out", help="model file to write (with --learning-curve: a JSON table)")
    b.add_argument("--test", help="held-out dataset folder for the error report")
    b.add_argument("--n-train", type=int, help="use the first N points of the data (default all; not with "
                   "--learning-curve)")
    b.add_argument("--members", type=int, default=5, help="ensemble members (default 5)")
    b.add_argument("--epochs", type=int, default=600, help="maximum epochs (default 600)")
    b.add_argument("--patience", type=int, default=100, help="early-stopping patience in epochs (default 100)")
    b.add_argument("--hidden", default="64,64,64", help="hidden layer widths (default 64,64,64)")
    b.add_argument("--batch-size", type=int, default=128, help="mini-batch size (default 128)")
    b.add_argument("--lr", type=float, default=3e-3, help="Adam learning rate (default 3e-3)")
    b.add_argument("--seed", type=int, default=0, help="seed of initialisation, shuffling and split (default 0)")
    b.add_argument("--learning-curve", metavar="SIZES", help="comma-separated training-set sizes")
    add_force_arg(b, "an existing --out file")
    b.add_argument("--json", action="store_true", help="machine-readable output (no progress bar)")
    b.set_defaults(func=_bearing)
    from ._response_train import add_parser
    add_parser(s)
