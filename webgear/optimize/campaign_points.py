"""The campaign's verified full-model rows, kept as data: ``verified_points.parquet`` (dataset
rows the next surrogate trains on) and ``verification.csv`` (every verified row of the run)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Sequence

if TYPE_CHECKING:
    from optuna import Study
    from optuna.storages import BaseStorage

    from .problem import SearchProblem
    from .runfolder import RunFolder
    from .stage_records import VerificationRecord
    from .verify import VerificationResult


def add_verified_points(path: Path, tag: str, res: VerificationResult, problem: SearchProblem) -> None:
    """The verified (candidate, scenario) rows of ``res`` (a verification) as dataset rows (the
    space's columns and the full model's outputs, as ``dynamics.full`` stores them), marked with
    the bearing model that made them, appended to ``path`` (RUN_DIR/verified_points.parquet: the
    campaign's data); the rows of an earlier try of the same ``tag`` are replaced."""
    import numpy as np
    import pandas as pd
    from webgear.physics.fileio import atomic_output, read_parquet
    cols = problem.columns(res.candidates)
    n, sc = res.run.status.shape
    df = pd.DataFrame({k: np.asarray(v) for k, v in cols.items()})
    for k, v in res.run.columns.items():
        df[k] = np.asarray(v, dtype=float).reshape(n * sc)
    for k in ("status", "motion", "error"):
        df[k] = np.asarray(getattr(res.run, k), dtype=object).reshape(n * sc)
    df["motion"] = df["motion"].where(df["motion"].notna(), "")
    df["error"] = df["error"].where(df["error"].notna(), "")
    df = df.assign(bearing=res.run.bearing, source=f"verification {tag}")
    if path.exists():
        old = read_parquet(path, "--out", "delete it and run the campaign again with --resume")
        df = pd.concat([old[old["source"] != f"verification {tag}"], df], ignore_index=True)
    with atomic_output(path, overwrite=True) as tmp:
        df.to_parquet(tmp)


def write_verification_csv(folder: RunFolder, tags: Sequence[str]) -> None:
    """RUN_DIR/verification.csv: every verified (candidate, scenario) row of the campaign, the
    baseline's and each round's (``verification/TAG.csv`` for each of ``tags``), with the stage
    that made it."""
    import pandas as pd
    from webgear.physics.fileio import atomic_output, read_csv
    parts = []
    for tag in tags:
        f = folder.file(f"verification/{tag}.csv")
        if f.exists():
            table = read_csv(f, "--out", "delete it and run the campaign again with --resume")
            parts.append(table.assign(stage=tag))
    if parts:
        with atomic_output(folder.file("verification.csv"), overwrite=True) as tmp:
            pd.concat(parts, ignore_index=True).to_csv(tmp, index=False)


def write_back(storage: BaseStorage, name: str, bearing: str, study: Study, table: VerificationRecord) -> None:
    """Verified values into the search study (a study user attribute per trial) and into the
    campaign ``name``'s second study ``NAME-verified`` on ``storage`` (one trial per verified
    candidate, marked with the verification's ``bearing``)."""
    import optuna
    verified = dict(study.user_attrs.get("verified", {}))
    for c in table.candidates:
        if c.trial is not None:
            verified[str(c.trial)] = {"objective_verified": c.objective_verified,
                                      "verified_feasible": c.verified_feasible, "disagrees": c.disagrees}
    study.set_user_attr("verified", verified)
    vs = optuna.create_study(study_name=f"{name}-verified", storage=storage,
                             load_if_exists=True, direction="minimize")
    seen = {(t.user_attrs.get("round"), t.user_attrs.get("trial")) for t in vs.get_trials(deepcopy=False)}
    dists = study.trials[0].distributions if study.trials else {}
    for c in table.candidates:
        if (table.round, c.trial) in seen or c.objective_verified is None:
            continue
        params = {k: v for k, v in c.params.items() if k in dists}
        vs.add_trial(optuna.trial.create_trial(
            params=params, distributions={k: dists[k] for k in params}, value=c.objective_verified,
            user_attrs={"round": table.round, "trial": c.trial, "verified_feasible": c.verified_feasible,
                        "objective_predicted": c.objective_predicted, "objective_std": c.objective_std,
                        "bearing": bearing}))
