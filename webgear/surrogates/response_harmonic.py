"""The harmonic tier of the response surrogate: the networks learn what the linear harmonic
balance misses, and the balance says where that holds.

``webgear.physics.dynamics.harmonic`` solves each design's model linearised at its static solution in the
frequency domain. Over the period-1 designs whose spline stops stay free it is within 0.9 % of
the full model's DLC and 0.1 % of its LSC at the 95th percentile, where the networks of the fast
tier (``ResponseSurrogate``) are 11 % and 2 % off: the resonances of the web's modes, which a
network cannot place from a few thousand points, are physics the balance solves. So this tier

* gives the networks the balance's outputs as more inputs (``HB_COLUMNS``: DLC, LSC, RMS
  acceleration, mean share, peaks, the first mesh harmonics and the spline stops' reach per
  half, and the imbalance; logs of the positive ones, standardised);
* learns the imbalance over the balance's imbalance (not the static one) and DLC, LSC and RMS
  acceleration as their ratio to the balance's (the prediction is the balance times the learned
  ratio, the std scaled alike);
* **gates** every prediction by ``stop_reach``, the balance's peak wind-up of each spline stop
  over its clearance: a stop that reaches its clearance engages within the motion, a
  piecewise-linear impact the linearisation cannot follow, and there the networks are 8 % off on
  DLC. A prediction is ``trusted`` where both reaches are at most 1 (and the balance could be
  computed); elsewhere it is given but flagged, and ``webgear predict --fallback full`` runs the
  full model. The gate is physics, not learned: on the shipped held-out set it passes 1144 of
  1383 period-1 designs, of which 4 engage a stop for at most 0.06 % of the time, and stops 239,
  all of which engage;
* answers trusted and flagged designs with **two regression ensembles**: one trained on the
  trusted training designs alone (``reg_trusted_``), one on every period-1 design (``reg_``,
  for the flagged). Trained together, the flagged designs' 10-20x larger residuals (the stops'
  impacts) cost the trusted ones a factor 3-5 (imbalance p95 0.0023 against 0.0007, LSC 0.23 %
  against 0.044 % on the shipped held-out set). Each ensemble's std is calibrated on its own
  group's validation points.

The balance needs the design's model (``build_model``, 20-40 ms with the learned bearing: the
row's own tooth contact analysis and bearing equilibria) and its own solves, a few ms a design in
``harmonic_batch`` (a chunk's designs in one call): tens of designs a second on 2 cores, against
0.1-0.3 s a design for the full model's time integration and microseconds for the fast tier. This tier is for the designs
a campaign ranks and verifies, not for search. Measured in ``docs/response.md`` ("The harmonic
tier") and ``benchmarks/results/response_harmonic.json``.

``harmonic_columns`` computes the balance for a list of space points (a process pool, a progress
bar); ``harmonic_dataset`` stores them beside a dataset (``harmonic_s96_p8.parquet``), chunk by
chunk so that an interrupted run resumes, and ``with_harmonic`` joins them to its frame.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from webgear.physics.errors import InputError, Problem
from webgear.physics.fileio import read_parquet

from .response import ResponsePrediction, ResponseSurrogate
from .response_net import ResponseTransform

# a dataset's `bearing = "surrogate"` resolves to the bundled bearing surrogate: webgear/__init__.py
# registers it, and a worker process that imports this module runs that first

HB_COLUMNS = tuple(f"hb_{k}_{i}" for i in (1, 2) for k in ("dlc", "lsc", "rms", "mean", "peak", "extra", "h1", "h2",
                                                         "h3", "reach")) + ("hb_imbalance",)
"""The balance's outputs a point carries (``_features_of``)."""
_POSITIVE = ("hb_dlc", "hb_lsc", "hb_rms", "hb_mean", "hb_peak", "hb_extra", "hb_h", "hb_reach")
RATIO = {f"{k}_{i}": f"hb_{h}_{i}" for i in (1, 2) for k, h in (("dlc", "dlc"), ("lsc", "lsc"),
                                                               ("rms_acceleration", "rms"))}
"""Outputs learned as their ratio to the balance's value."""
DEFAULT_SAMPLES, DEFAULT_PARAMETRIC = 96, 8
MIN_TRUSTED = 4
_OLD_FILE = Problem("model", "no trusted regression", "was made by an older webgear (one regression for trusted and "
                    "flagged designs): retrain it with 'webgear train response --harmonic'")
"""Trusted ok period-1 training points the trusted regression needs at least (as the base regression)."""
CHUNK = 64


def _features_of(h) -> dict[str, float]:
    out: dict[str, float] = {"hb_imbalance": float(h.imbalance)}
    for i in (0, 1):
        s = f"_{i + 1}"
        out["hb_dlc" + s], out["hb_lsc" + s] = float(h.dlc[i]), float(h.lsc[i])
        out["hb_rms" + s], out["hb_mean" + s] = float(h.rms_acceleration_m_per_s2[i]), float(h.mean_share[i])
        out["hb_peak" + s], out["hb_extra" + s] = float(h.mesh_periodic_peak[i]), float(h.extra_amplitude[i])
        for n in range(3):
            out[f"hb_h{n + 1}" + s] = float(h.harmonics[i, n])
        out["hb_reach" + s] = float(h.stop_reach[i]) if len(h.stop_reach) else 0.0
    return out


def _options_of(settings: Mapping[str, Any]):
    """The ``ModelOptions`` a dataset's evaluator built its models with (the learned bearing loaded)."""
    from webgear.physics.datagen.response import resolve_settings
    from webgear.physics.plugins import load_target
    resolved, base, opts, _ = resolve_settings(dict(settings))
    bearing = load_target(resolved["bearing_loader"]) if resolved["bearing"] == "surrogate" else resolved["bearing"]
    return base, opts.updated(bearing=bearing)


def _chunk(args: tuple[list[dict[str, Any]], dict[str, Any], int, int]) -> np.ndarray:
    """The balance's columns of a chunk of space points, the chunk in one ``harmonic_batch`` (each
    point's model built as the dataset's evaluator builds it; equal to ``harmonic_response`` of each
    to 1e-10). A point the model refuses (a geometry check, the bearings, a half open at rest) is a
    NaN row: not trusted."""
    from webgear.physics.dynamics.harmonic_batch import harmonic_batch
    rows, settings, samples, parametric = args
    base, opts = _options_of(settings)
    hb = harmonic_batch(rows, samples=samples, parametric=parametric, options=opts, base=base)
    out = np.full((len(rows), len(HB_COLUMNS)), np.nan)
    for r in np.flatnonzero(hb.status == "ok"):
        f = _features_of(hb.response(int(r)))
        out[r] = [f[c] for c in HB_COLUMNS]
    return out


_ONE_THREAD = False


def _one_thread() -> None:
    # the small stacked solves are far faster on one BLAS thread per worker than with
    # every worker's BLAS spreading over every core
    global _ONE_THREAD
    if _ONE_THREAD:
        return
    from threadpoolctl import threadpool_limits
    threadpool_limits(1)
    _ONE_THREAD = True


def _chunk_at(task: tuple[int, Any]) -> np.ndarray:
    """``_chunk`` of an indexed chunk, in a worker on one BLAS thread."""
    _one_thread()
    return _chunk(task[1])


def _chunks_of(settings: Mapping[str, Any], rows: list[Mapping[str, Any]], samples: int, parametric: int):
    return [([dict(r) for r in rows[s:s + CHUNK]], dict(settings), samples, parametric)
            for s in range(0, len(rows), CHUNK)]


def _solved(chunks: list, workers: int | None, bar: Any = None):
    """The chunks' arrays in order, on one pool of ``workers`` processes (1: in this process)."""
    workers = len(os.sched_getaffinity(0)) if workers is None else workers
    if workers <= 1 or len(chunks) == 1:
        _one_thread()
        for c in chunks:
            yield _chunk(c)
            if bar is not None:
                bar.update(len(c[0]))
        return
    # the datasets' local pool: Ctrl-C stops it cleanly (no worker traceback, nothing left running)
    # and the parts already written stay for the rerun
    from webgear.physics.datagen.executors import LocalPoolExecutor, TaskLost
    from webgear.physics.errors import SolverError
    ready: dict[int, np.ndarray] = {}
    nxt = 0
    with LocalPoolExecutor(min(workers, len(chunks))) as pool:
        for (i, c), part in pool.map_unordered(_chunk_at, enumerate(chunks)):
            if isinstance(part, TaskLost):
                raise SolverError(f"a worker of the harmonic balance was lost ({part.error}); the parts already "
                                  "written are kept: run the command again to finish")
            ready[i] = part
            if bar is not None:
                bar.update(len(c[0]))
            while nxt in ready:  # in order, as the caller joins them
                yield ready.pop(nxt)
                nxt += 1


def _bar(total: int, progress: bool):
    if not progress:
        return None
    from tqdm import tqdm
    return tqdm(total=total, unit="design", desc="harmonic balance")


def harmonic_columns(settings: Mapping[str, Any], rows: list[Mapping[str, Any]], samples: int = DEFAULT_SAMPLES,
                     parametric: int = DEFAULT_PARAMETRIC, workers: int | None = None,
                     progress: bool = False) -> np.ndarray:
    """The balance's outputs (n, len(HB_COLUMNS)) for the space points ``rows`` (dicts of the
    space's keys) under a dataset's evaluator ``settings``; NaN rows where the model refuses the
    design. ``workers``: processes (None: one per core; 1: in this process)."""
    if not rows:
        return np.zeros((0, len(HB_COLUMNS)))
    bar = _bar(len(rows), progress)
    try:
        return np.vstack(list(_solved(_chunks_of(settings, rows, samples, parametric), workers, bar)))
    finally:
        if bar is not None:
            bar.close()


def harmonic_file(data: str | os.PathLike[str], samples: int = DEFAULT_SAMPLES,
                  parametric: int = DEFAULT_PARAMETRIC) -> Path:
    """The file of the harmonic balance's columns beside the dataset folder ``data`` (a folder or its
    data.parquet), for these balance settings."""
    folder = Path(data).parent if str(data).endswith(".parquet") else Path(data)
    return folder / f"harmonic_s{samples}_p{parametric}.parquet"


def harmonic_dataset(data: str | os.PathLike[str], samples: int = DEFAULT_SAMPLES, parametric: int = DEFAULT_PARAMETRIC,
                     workers: int | None = None, progress: bool = True) -> Path:
    """Compute the balance for every buildable point of the dataset folder ``data`` and store it
    there (``harmonic_file``: the ``point`` column and ``HB_COLUMNS``). Resumable: chunks of 512
    points go to ``harmonic_s*_p*.parts/`` as they finish and a rerun computes only the missing
    ones; the parts are joined into the file at the end. Returns the file."""
    import pandas as pd

    from .response_data import response_frame
    target = harmonic_file(data, samples, parametric)
    if target.exists():
        return target
    df, manifest, space, _ = response_frame(str(data))
    settings = manifest["evaluator"]["settings"]
    parts_dir = target.with_suffix(".parts")
    parts_dir.mkdir(exist_ok=True)
    todo = df[df["status"].to_numpy(object) != "infeasible"]
    block = 8 * CHUNK  # a part file per 512 points
    missing = [s for s in range(0, len(todo), block) if not (parts_dir / f"part_{s // block:05d}.parquet").exists()]
    sub = pd.concat([todo.iloc[s:s + block] for s in missing]) if missing else todo.iloc[:0]
    points = [{k: _plain(sub[k].iloc[i]) for k in space.names} for i in range(len(sub))]
    bar = _bar(len(points), progress)
    try:
        done: list[np.ndarray] = []
        chunks = _chunks_of(settings, points, samples, parametric)
        for part in _solved(chunks, workers, bar):
            done.append(part)
            # a block is complete when its 8 chunks are in: write it and start the next
            while missing and sum(len(d) for d in done) >= min(block, len(todo) - missing[0]):
                s0 = missing.pop(0)
                rows = todo.iloc[s0:s0 + block]
                H = np.vstack(done)
                out_part, rest = H[:len(rows)], H[len(rows):]
                done = [rest] if len(rest) else []
                tmp = parts_dir / f"part_{s0 // block:05d}.tmp"
                pd.DataFrame({"point": rows["point"].to_numpy(),
                              **{c: out_part[:, j] for j, c in enumerate(HB_COLUMNS)}}).to_parquet(tmp)
                tmp.replace(parts_dir / f"part_{s0 // block:05d}.parquet")
    finally:
        if bar is not None:
            bar.close()
    frames = [read_parquet(p, "data", f"delete {p} and run 'webgear dataset harmonic {data}' again to compute "
                           "its points again") for p in sorted(parts_dir.glob("part_*.parquet"))]
    out = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=["point", *HB_COLUMNS])
    tmp = target.with_suffix(".tmp")
    out.to_parquet(tmp)
    tmp.replace(target)
    for p in parts_dir.glob("part_*.parquet"):
        p.unlink()
    parts_dir.rmdir()
    return target


def with_harmonic(data: str | os.PathLike[str], samples: int = DEFAULT_SAMPLES, parametric: int = DEFAULT_PARAMETRIC,
                  compute: bool = True, workers: int | None = None, progress: bool = True):
    """``(frame, manifest)`` of the dataset folder ``data`` with the balance's columns joined on
    ``point`` (NaN on infeasible points); computed and stored first (``harmonic_dataset``) when
    ``compute`` and not there yet, refused naming the command otherwise."""
    from .response_data import response_frame
    path = harmonic_file(data, samples, parametric)
    if not path.exists():
        if not compute:
            raise InputError(Problem("data", str(data), f"has no harmonic-balance columns ({path.name}); make them with "
                                     f"'webgear dataset harmonic {data}'"))
        harmonic_dataset(data, samples, parametric, workers, progress)
    df, manifest, _, _ = response_frame(str(data))
    hb = read_parquet(path, "data", f"delete {path} and make it again with 'webgear dataset harmonic {data}'")
    df = df.drop(columns=[c for c in HB_COLUMNS if c in df.columns]).merge(hb, on="point", how="left")
    df = df.sort_values("point", ignore_index=True)
    df.attrs["harmonic_settings"] = {"samples": int(samples), "parametric": int(parametric)}
    return df, manifest


class HarmonicResponseSurrogate(ResponseSurrogate):
    """The response surrogate's harmonic tier (see the module docstring). Parameters as
    ``ResponseSurrogate``, and ``samples``/``parametric`` of ``harmonic_response`` and the
    ``workers`` that compute it for a batch."""

    tier = "harmonic"

    def __init__(self, space, base, *, samples: int = DEFAULT_SAMPLES, parametric: int = DEFAULT_PARAMETRIC,
                 workers: int | None = None, **params: Any):
        super().__init__(space, base, **params)
        self.samples, self.parametric, self.workers = int(samples), int(parametric), workers

    def get_params(self) -> dict[str, Any]:
        """The hyperparameters, the balance's ``samples`` and ``parametric`` harmonics included."""
        return {**super().get_params(), "samples": self.samples, "parametric": self.parametric}

    # --- the balance's columns of a batch -----------------------------------------------
    def harmonic(self, X: Any, feasible: np.ndarray | None = None, progress: bool = False,
                 cols: Mapping[str, np.ndarray] | None = None) -> np.ndarray:
        """The balance's columns (n, len(HB_COLUMNS)) of ``X``: taken from ``X`` when it is a table
        that carries them (``with_harmonic``), computed for its buildable rows (``feasible``; None:
        all) otherwise; ``cols``: ``X``'s space columns when the caller has read them already."""
        if not hasattr(X, "ring") and not isinstance(X, (list, tuple)) and all(c in X for c in HB_COLUMNS):
            made = (getattr(X, "attrs", None) or {}).get("harmonic_settings")
            mine = {"samples": self.samples, "parametric": self.parametric}
            if made is not None and dict(made) != mine:
                raise InputError(Problem("harmonic columns", made, f"were made with other harmonic-balance settings "
                                         f"than this model's {mine}: join the dataset with with_harmonic(folder, "
                                         f"samples={self.samples}, parametric={self.parametric})"))
            return np.column_stack([np.asarray(X[c], float) for c in HB_COLUMNS])
        cols = self.values(X) if cols is None else cols
        n = len(next(iter(cols.values())))
        out = np.full((n, len(HB_COLUMNS)), np.nan)
        rows = np.arange(n) if feasible is None else np.flatnonzero(feasible)
        settings = (self.manifest_.get("evaluator") or {}).get("settings")
        if settings is None:
            raise InputError(Problem("surrogate", "no dataset settings", "the harmonic tier needs the dataset's "
                                     "evaluator settings (fit with its manifest) to build each design's model"))
        points = [{k: _plain(cols[k][i]) for k in self.space.names} for i in rows]
        out[rows] = harmonic_columns(settings, points, self.samples, self.parametric, self.workers, progress)
        return out

    def _hb_features(self, H: np.ndarray) -> np.ndarray:
        Z = H.copy()
        with np.errstate(divide="ignore", invalid="ignore"):
            for j, c in enumerate(HB_COLUMNS):
                Z[:, j] = np.log(np.maximum(Z[:, j], 1e-12)) if c.startswith(_POSITIVE) else np.arcsinh(Z[:, j] / 0.01)
        return Z

    # --- training -----------------------------------------------------------------------
    def fit(self, X: Any, Y: Any | None = None, manifest: dict | None = None, on_epoch=None,
            progress: bool = False) -> "HarmonicResponseSurrogate":
        """Fit the regressions and the classifier on ``X`` (the dataset's frame) against ``Y`` (default ``X``),
        the balance's columns computed first; returns the fitted model."""
        self.manifest_ = manifest or {}
        Y = X if Y is None else Y
        self._hb_now = self.harmonic(X, progress=progress)
        Z = self._hb_features(self._hb_now)
        self.hb_mean_ = np.nanmean(Z, axis=0)
        sd = np.nanstd(Z, axis=0)
        self.hb_scale_ = np.where(sd > 0, sd, 1.0)
        Y = {c: np.asarray(Y[c]) for c in (Y.columns if hasattr(Y, "columns") else Y)}
        for out, hb in RATIO.items():
            key = out + "_m_per_s2" if out.startswith("rms_") else out
            if key in Y:
                Y[key] = np.asarray(Y[key], float) / self._hb_now[:, HB_COLUMNS.index(hb)]
        try:
            super().fit(X, Y, manifest, on_epoch)
        finally:
            del self._hb_now
        groups = self.train_info_["regression"]["std_scale_groups"]
        self.std_scale_groups_ = np.array([groups.get(k, list(self.std_scale_)) for k in (0, 1)], float)
        self.train_info_["regression_trusted"] = self.__dict__.pop("_trusted_info")
        self.train_info_["n_regression_trusted"] = self.train_info_["regression_trusted"]["n_train"] + \
            self.train_info_["regression_trusted"]["n_val"]
        return self

    def _fit_more(self, F: np.ndarray, Y: np.ndarray, groups: np.ndarray | None, on_epoch=None) -> None:
        # the trusted designs' own ensemble: trained with the flagged ones, whose learned ratios
        # are 10-20x larger (the stops' impacts), the shared networks were 3-5x less accurate on
        # the trusted ones (imbalance p95 0.0023 against 0.0007 on the shipped held-out set)
        from .response_fit import fit_regression
        t = np.asarray(groups) == 0
        if t.sum() < MIN_TRUSTED:
            raise InputError(Problem("data", f"{int(t.sum())} trusted ok period-1 points", f"must hold at least "
                                     f"{MIN_TRUSTED} ok period-1 points whose spline stops stay free in the harmonic "
                                     "balance to train the harmonic tier's trusted regression",
                                     hint=f"{int(t.size - t.sum())} ok period-1 points are flagged (a spline stop "
                                     "reaches its clearance)"))
        self.reg_trusted_, self.transform_trusted_, self.std_scale_trusted_, self._trusted_info = fit_regression(
            self, F[t], Y[t], on_epoch, tag="regression (trusted)")

    def _calibration_groups(self) -> np.ndarray:
        # the std is calibrated apart on the trusted rows (0) and the flagged ones (1): the
        # errors differ by 10-20x between them, one factor would make both wrong
        return (~self._trusted(self._hb_now)).astype(int)

    @staticmethod
    def _trusted(H: np.ndarray) -> np.ndarray:
        reach = np.fmax(H[:, HB_COLUMNS.index("hb_reach_1")], H[:, HB_COLUMNS.index("hb_reach_2")])
        return np.isfinite(H).all(axis=1) & (reach <= 1.0)

    # --- prediction ---------------------------------------------------------------------
    def predict_all(self, X: Any, progress: bool = False) -> ResponsePrediction:
        """As ``ResponseSurrogate.predict_all``, with the balance of every buildable row computed
        (or read from ``X``), the learned ratios applied, and ``trusted`` (both spline stops'
        reach at most 1) and the balance's own values (``harmonic``) in the prediction."""
        self._progress = progress
        try:
            p = super().predict_all(X)  # calls _prepare once the rows' feasibility is known
            H = self._hb_now
        finally:
            self.__dict__.pop("_hb_now", None)
            self.__dict__.pop("_trusted_rows", None)
            del self._progress
        for j, c in enumerate(self.outputs_):
            hb = RATIO.get(c.replace("_m_per_s2", ""))
            if hb is not None:
                v = H[:, HB_COLUMNS.index(hb)]
                p.mean[:, j] *= v
                p.std[:, j] *= v
        p.trusted = p.feasible & self._trusted(H)
        p.harmonic = {c: H[:, j] for j, c in enumerate(HB_COLUMNS)}
        bad = p.feasible & ~np.isfinite(H).all(axis=1)  # the balance refused a buildable design
        p.mean[bad] = np.nan
        p.std[bad] = np.nan
        return p

    def _prepare(self, X: Any, cols: Mapping[str, np.ndarray], feasible: np.ndarray) -> None:
        self._hb_now = self.harmonic(X, feasible, getattr(self, "_progress", False), cols=cols)
        self._trusted_rows = self._trusted(self._hb_now)[np.asarray(feasible, bool)]  # _mean_std's rows

    def _mean_std(self, F: np.ndarray, offsets: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        # trusted rows: the ensemble trained on trusted designs, with its own calibration; flagged
        # rows: the one trained on every period-1 design, calibrated on the flagged validation rows
        t = getattr(self, "_trusted_rows", None)
        t = np.zeros(len(F), bool) if t is None else t
        mean, std = (np.full((len(F), len(self.outputs_)), np.nan) for _ in range(2))
        for rows, net, tr, scale in ((t, self.reg_trusted_, self.transform_trusted_, self.std_scale_trusted_),
                                     (~t, self.reg_, self.transform_, self.std_scale_groups_[1])):
            if rows.any():
                mean[rows], std[rows] = self._ensemble(net, tr, scale, F[rows],
                                                       None if offsets is None else offsets[rows])
        return mean, std

    def predict_all_features(self, F: np.ndarray, offsets: np.ndarray | None = None,
                             trusted: np.ndarray | None = None) -> np.ndarray:
        """As ``ResponseSurrogate.predict_all_features`` (the networks' means: DLC, LSC and RMS as
        their ratios to the balance, not yet multiplied by it), with ``trusted`` (a bool per row;
        None: none) choosing which ensemble answers each row."""
        self._trusted_rows = np.zeros(len(F), bool) if trusted is None else np.asarray(trusted, bool)
        try:
            return super().predict_all_features(F, offsets)
        finally:
            del self._trusted_rows

    def features(self, cols: Mapping[str, np.ndarray], exact: Mapping[str, np.ndarray],
                 statics: Mapping[str, np.ndarray], checked: bool = False) -> np.ndarray:
        """As ``ResponseSurrogate.features``, with the standardised harmonic-balance features of the
        same rows (the balance last solved for them) appended."""
        F = super().features(cols, exact, statics, checked)
        Z = (self._hb_features(self._hb_now) - self.hb_mean_) / self.hb_scale_
        return np.hstack([F, np.nan_to_num(Z, nan=0.0, posinf=0.0, neginf=0.0)])

    def offsets(self, st: Mapping[str, np.ndarray]) -> np.ndarray:
        """As ``ResponseSurrogate.offsets``, with the imbalance's offset the balance's own imbalance."""
        out = super().offsets(st)
        j = self.outputs_.index("imbalance")
        out[:, j] = np.nan_to_num(self._hb_now[:, HB_COLUMNS.index("hb_imbalance")])
        return out

    # --- persistence --------------------------------------------------------------------
    def harmonic_meta(self) -> dict[str, Any]:
        """The balance's settings, feature scaling and trusted-tier calibration as a model file
        stores them (``response_file``)."""
        return {"samples": self.samples, "parametric": self.parametric, "mean": self.hb_mean_.tolist(),
                "scale": self.hb_scale_.tolist(), "columns": list(HB_COLUMNS),
                "std_scale_groups": self.std_scale_groups_.tolist(),
                "trusted": {"transform": self.transform_trusted_.to_dict(),
                            "std_scale": np.asarray(self.std_scale_trusted_, float).tolist()}}

    def extra_nets(self) -> dict[str, Any]:
        """The ensembles a model file stores beside ``reg`` and ``cls``."""
        return {"reg_trusted": self.reg_trusted_}

    def set_extra_nets(self, nets: Mapping[str, Any]) -> None:
        """Restore the ensembles ``extra_nets`` names from a model file; a file without them is
        refused (made before the trusted tier)."""
        if "reg_trusted" not in nets:
            raise InputError(_OLD_FILE)
        self.reg_trusted_ = nets["reg_trusted"]

    def set_harmonic(self, meta: Mapping[str, Any]) -> None:
        """Restore ``harmonic_meta``'s settings from a model file; refused when its balance columns
        are not the installed ones or it predates the trusted tier."""
        if list(meta["columns"]) != list(HB_COLUMNS):
            raise InputError(Problem("model", "harmonic columns", f"are {meta['columns']}, not the installed "
                                     f"{list(HB_COLUMNS)}: retrain the harmonic tier"))
        self.samples, self.parametric = int(meta["samples"]), int(meta["parametric"])
        self.hb_mean_, self.hb_scale_ = np.asarray(meta["mean"], float), np.asarray(meta["scale"], float)
        self.std_scale_groups_ = np.asarray(meta["std_scale_groups"], float)
        if "trusted" not in meta:
            raise InputError(_OLD_FILE)
        self.transform_trusted_ = ResponseTransform.from_dict(meta["trusted"]["transform"])
        self.std_scale_trusted_ = np.asarray(meta["trusted"]["std_scale"], float)


def _plain(v: Any) -> Any:
    if isinstance(v, np.generic):
        return v.item()
    return v


__all__ = ["HB_COLUMNS", "HarmonicResponseSurrogate", "harmonic_columns", "harmonic_dataset",
           "harmonic_file", "with_harmonic"]
