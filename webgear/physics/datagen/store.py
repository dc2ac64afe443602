"""The dataset store: Parquet parts written atomically, a JSON manifest beside them.

Layout of a dataset folder::

    manifest.json          spec, seed, units of every column, physics settings, versions, git
                           revision, timing of every run, counts of failed points
    parts/chunk-000012.parquet   one file per finished chunk while a run is in progress
    data.parquet           all points, sorted by ``point``, once the run is complete

Every file is written to a temporary name and renamed, so a part either exists whole or not
at all: a run killed at any moment resumes by evaluating exactly the chunks without a part.
``finish`` checks that every point is present exactly once before it writes ``data.parquet``
and removes the parts.
"""

from __future__ import annotations

import json
import os
import platform
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from .. import __version__
from ..fingerprint import PHYSICS_MODEL_VERSION
from ..errors import InputError, Problem
from ..space import Continuous
from ..fileio import atomic_output, folder_manifest, git_revision, output_problem, read_parquet

FORMAT = "webgear-dataset/1"


def write_json_atomic(path: Path, data: dict[str, Any]) -> None:
    """Write ``data`` as indented JSON to ``path`` atomically (a temporary file renamed)."""
    with atomic_output(path, overwrite=True) as tmp:
        tmp.write_text(json.dumps(data, indent=2, default=str) + "\n", encoding="utf-8")


def _write_parquet_atomic(table: pa.Table, path: Path) -> None:
    with atomic_output(path, overwrite=True) as tmp:
        pq.write_table(table, tmp)


def columns_of(spec: Any, evaluator: Any) -> dict[str, dict[str, str]]:
    """Role, unit and type of every column of a dataset."""
    cols = {"point": {"role": "meta", "unit": "-", "dtype": "int64", "doc": "index of the point in the sample"},
            "stratum": {"role": "meta", "unit": "-", "dtype": "int64", "doc": "categorical stratum of the point"}}
    for v in spec.space.variables:
        cols[v.name] = {"role": "input", "unit": v.unit, "dtype": "float64" if isinstance(v, Continuous) else "string"}
    for k, unit in evaluator.outputs.items():
        cols[k] = {"role": "output", "unit": unit, "dtype": "float64"}
        if k in getattr(evaluator, "nullable", ()):
            cols[k]["doc"] = "null where the quantity does not exist, also on an ok point"
    for k, doc in getattr(evaluator, "labels", {}).items():
        cols[k] = {"role": "label", "unit": "-", "dtype": "string", "doc": doc}
    statuses = "'ok', 'not_steady', 'diverged', 'infeasible' or 'failed'" if getattr(evaluator, "labels", None) \
        else "'ok' or 'failed'"
    cols["status"] = {"role": "meta", "unit": "-", "dtype": "string", "doc": statuses}
    cols["error"] = {"role": "meta", "unit": "-", "dtype": "string",
                     "doc": "error of a failed or infeasible point (the solver's message otherwise)"}
    return cols


class Store:
    """A dataset folder (see the module docstring)."""

    def __init__(self, path: str | os.PathLike[str]):
        self.path = Path(path)
        self.parts = self.path / "parts"
        self.manifest_path = self.path / "manifest.json"
        self.data_path = self.path / "data.parquet"

    # --- state --------------------------------------------------------------------------
    def exists(self) -> bool:
        """Whether the folder holds a dataset manifest."""
        return self.manifest_path.is_file()

    def manifest(self) -> dict[str, Any]:
        """The manifest; a missing folder, another kind of folder or a damaged manifest is an
        ``InputError`` naming ``dataset`` that says which."""
        return folder_manifest(self.path, "dataset", FORMAT, "make the dataset again with 'webgear dataset "
                               "generate SPEC --force'")

    def damage(self, manifest: dict[str, Any]) -> str | None:
        """What is missing from a dataset its manifest calls complete (its data.parquet), or None."""
        if manifest.get("status") == "complete" and not self.complete():
            return ("is damaged: its manifest says complete but data.parquet is missing; 'webgear dataset "
                    "generate SPEC --resume' computes the missing points again")
        return None

    def read_part(self, path: Path) -> pd.DataFrame:
        """One stored chunk; a damaged part is an ``InputError`` saying how to recompute it."""
        return read_parquet(path, "dataset", f"delete {path.name} and run 'webgear dataset generate SPEC --resume' "
                            "to compute its chunk again")

    def _part_table(self, path: Path) -> pa.Table:
        try:
            return pq.read_table(path)
        except Exception:  # truncated or foreign: read_part says so and how to recover
            self.read_part(path)
            raise

    def read_data(self) -> pd.DataFrame:
        """The joined data.parquet; a damaged file is an ``InputError`` saying how to recompute it."""
        return read_parquet(self.data_path, "dataset", "delete data.parquet and run 'webgear dataset generate SPEC "
                            "--resume' to compute it again")

    def save_manifest(self, manifest: dict[str, Any]) -> None:
        """Write the manifest atomically."""
        write_json_atomic(self.manifest_path, manifest)

    def done_chunks(self) -> set[int]:
        """The chunk numbers with a stored part."""
        if not self.parts.is_dir():
            return set()
        return {int(p.stem.split("-")[1]) for p in self.parts.glob("chunk-*.parquet")}

    def complete(self) -> bool:
        """Whether the joined data.parquet has been written (every point stored)."""
        return self.data_path.is_file()

    # --- creation -----------------------------------------------------------------------
    def check_new(self, overwrite: bool) -> None:
        """Refuse a new dataset in a folder that is a file or cannot be written (the one check of an
        output folder, ``fileio.output_problem``), or holds something, without ``overwrite``."""
        problem = output_problem(self.path, folder=True, force=True)
        if problem:
            raise InputError(Problem("output", str(self.path), problem))
        if self.path.exists() and any(self.path.iterdir()) and not overwrite:
            raise InputError(Problem("output", str(self.path), "exists already; pass resume (--resume) to "
                                     "continue it or overwrite (--force) to replace it"))

    def create(self, spec: Any, evaluator: Any, n_chunks: int, overwrite: bool = False) -> dict[str, Any]:
        """A new dataset's manifest; an existing folder is replaced only with ``overwrite`` (the
        caller has checked, before this, that the new work can start)."""
        self.check_new(overwrite)
        if self.path.exists() and any(self.path.iterdir()):
            shutil.rmtree(self.path)
        self.parts.mkdir(parents=True, exist_ok=True)
        manifest = {
            "format": FORMAT, "name": spec.name, "status": "running",
            "spec": spec.to_dict(), "spec_digest": spec.digest(), "seed": spec.seed, "sampler": spec.sampler,
            "n_points": spec.n_points, "chunk_size": spec.chunk_size, "n_chunks": n_chunks,
            "evaluator": {"name": evaluator.name, "doc": evaluator.doc, "settings": evaluator.settings,
                          "groups": evaluator.groups},
            "columns": columns_of(spec, evaluator),
            "webgear_version": __version__, "git_revision": git_revision(),
            # which physics made the values (webgear.physics.fingerprint: bumped when a change moves outputs)
            "physics_model_version": PHYSICS_MODEL_VERSION,
            "environment": {"python": platform.python_version(), "numpy": np.__version__,
                            "platform": platform.platform()},
            "runs": [], "counts": {}, "failures": [],
            # the process that made it: a reader tells a live run from a killed one even before its
            # first run is recorded (an interrupt in between)
            "created_by": {"pid": os.getpid(), "host": platform.node()},
        }
        self.save_manifest(manifest)
        return manifest

    # --- writing ------------------------------------------------------------------------
    def write_chunk(self, result: dict[str, Any], stratum: np.ndarray, columns: dict[str, dict]) -> bool:
        """Store one evaluated chunk; ``False`` (and nothing written) if it is stored already."""
        path = self.parts / f"chunk-{int(result['chunk_id']):06d}.parquet"
        if path.exists():
            return False
        data: dict[str, Any] = {"point": np.asarray(result["point"], dtype=np.int64),
                                "stratum": np.asarray(stratum, dtype=np.int64)}
        for name, meta in columns.items():
            if meta["role"] == "input":
                v = result["values"][name]
                data[name] = pa.array(list(v), pa.string()) if meta["dtype"] == "string" else np.asarray(v, float)
            elif meta["role"] == "output":
                v = np.asarray(result["outputs"][name], dtype=float)
                data[name] = pa.array(v, pa.float64(), mask=~np.isfinite(v))  # failures are null, never NaN
            elif meta["role"] == "label":
                data[name] = pa.array([None if x is None else str(x) for x in result["labels"][name]], pa.string())
        data["status"] = pa.array(list(result["status"]), pa.string())
        data["error"] = pa.array(list(result["error"]), pa.string())
        _write_parquet_atomic(pa.table(data), path)
        return True

    def finish(self, n_points: int) -> pd.DataFrame:
        """Join the parts into ``data.parquet`` after checking every point is there exactly once."""
        files = sorted(self.parts.glob("chunk-*.parquet"))
        table = pa.concat_tables([self._part_table(f) for f in files]) if files else None
        points = np.sort(table.column("point").to_numpy()) if table is not None else np.array([], int)
        if len(points) != n_points or not np.array_equal(points, np.arange(n_points)):
            # the stored data is wrong, not the physics: a data error (exit 2), not a solver failure
            dup = int(np.sum(np.diff(points) == 0)) if len(points) else 0
            missing = n_points - len(np.intersect1d(points, np.arange(n_points)))
            extra = int(np.sum((points < 0) | (points >= n_points)))
            raise InputError(Problem("dataset", str(self.path), f"is damaged: its parts hold {len(points)} rows for "
                                     f"{n_points} points ({missing} missing, {dup} duplicated, {extra} out of range); "
                                     "delete the damaged parts/chunk-*.parquet and run again with --resume"))
        table = table.sort_by("point")
        _write_parquet_atomic(table, self.data_path)
        shutil.rmtree(self.parts)
        return table.to_pandas()


def load_dataset(path: str | os.PathLike[str], complete: bool = True) -> tuple[pd.DataFrame, dict[str, Any]]:
    """The points and the manifest of a dataset folder (or of its ``data.parquet``).

    With ``complete=False`` an unfinished dataset is read from its parts.
    """
    p = Path(path)
    if p.is_file() and p.suffix == ".parquet":
        p = p.parent
    store = Store(p)
    manifest = store.manifest()
    if store.complete():
        df = store.read_data()
        if len(df) != manifest.get("n_points"):
            raise InputError(Problem("dataset", str(store.data_path), f"is damaged: it holds {len(df)} rows, the "
                                     f"manifest {manifest.get('n_points')} points; delete data.parquet and run "
                                     "'webgear dataset generate SPEC --resume' to compute it again"))
        return df, manifest
    damage = store.damage(manifest)
    if damage and complete:
        raise InputError(Problem("dataset", str(p), damage))
    if complete:
        raise InputError(Problem("dataset", str(p), f"is not complete (status '{manifest.get('status')}'); "
                                 "finish it with 'webgear dataset generate SPEC --resume'"))
    files = sorted(store.parts.glob("chunk-*.parquet")) if store.parts.is_dir() else []
    if not files:
        return pd.DataFrame(columns=list(manifest["columns"])), manifest
    df = pd.concat([store.read_part(f) for f in files], ignore_index=True)
    return df.sort_values("point", ignore_index=True), manifest
