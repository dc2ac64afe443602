"""``solve``: the one entry point of the dynamic solver, batched.

    solve(models, settings=None, operating=None, initial=None) -> Response

``models`` is a ``Model`` or a sequence of them (a batch: designs and/or operating points);
``settings`` (``SolverSettings``) say how they are integrated and never rebuild a model;
``operating`` rebuilds every model at that operating point (or a sequence, one per model) with
its own model options. Each item is planned (``plan.model_system``:
step from the eigen-analysis, ETDRK4 matrices, start state), packed, integrated by the compiled
kernel in parallel over the batch (``kernel.run_batch``), and summarised (``metrics``).

``initial`` optionally gives each item's start state (slot coordinates, 52 values) and start
time, e.g. the ``final_state``/``end_time_s`` of an earlier Response for continuation, or a
perturbed state for coexisting attractors.
"""

from __future__ import annotations

import hashlib
import zipfile
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Sequence

import numpy as np

from ..errors import InputError, Problem
from .metrics import build_response
from .model import Model, build_model
from .plan import model_system
from .response import Response
from .kernel import NRES, ST_FILM
from .settings import SolverSettings
from .system import pack, run_packed

if TYPE_CHECKING:
    from ..design import Operating


def _as_list(x, n: int, name: str) -> list:
    if isinstance(x, (list, tuple)):
        if len(x) != n:
            raise InputError(Problem(name, f"{len(x)} items", f"must have one item per model ({n})"))
        return list(x)
    return [x] * n


def solve(models: Model | Sequence[Model], settings: SolverSettings | None = None,
          operating: Operating | Sequence[Operating | None] | None = None,
          initial: tuple[np.ndarray, np.ndarray] | None = None, labels: Sequence[str] | None = None,
          chunk: int | None = None, progress: bool = False, checkpoint: str | Path | None = None) -> Response:
    """Integrate a batch of models to steady state and analyse one window (see module docstring).

    Parameters
    ----------
    models : Model or sequence of Model
    settings : SolverSettings or None
        How to integrate (default ``SolverSettings()``); the models are not rebuilt.
    operating : Operating, sequence of Operating, or None
        When given, the models are rebuilt at these operating points (with their own options).
    initial : (states (B, 52), times (B,) s) or None
    labels : optional names of the items (kept in the Response)
    chunk : items per kernel call (None: all at once).
    progress : a bar on stderr (tqdm) over the items, updated as each kernel call ends; the calls
        are then at most ``progress_chunk(B)`` items, so that a small batch shows progress too.
    checkpoint : folder or None
        Keep each finished chunk's raw results there (``.npz``, written atomically, named by a
        digest of the chunk's packed inputs); a rerun with the same inputs reads them back
        instead of integrating again, so an interrupted long batch resumes where it stopped.
    """
    from .. import arguments
    from ..design import Operating
    arguments.sequence_of(models, Model, "models")
    if models is None:
        raise InputError(Problem("models", None, "must be a Model or a list of them (webgear.build_model)"))
    single = isinstance(models, Model)
    ms = [models] if single else list(models)
    if not ms:
        raise InputError(Problem("models", "[]", "must contain at least one Model"))
    settings = arguments.instance(settings, SolverSettings, "settings") or SolverSettings()
    arguments.sequence_of(operating, Operating, "operating")
    if operating is not None:
        ops = _as_list(operating, len(ms), "operating")
        ms = [build_model(m.design, op if op is not None else m.operating, m.options)
              for m, op in zip(ms, ops)]
    systems = []
    for b, m in enumerate(ms):
        y0 = None if initial is None else np.asarray(initial[0][b], float)
        s = _with_section(model_system(m, settings, y0=y0, lyap_seed=b))
        if initial is not None:
            s.t0 = float(initial[1][b])
        systems.append(s)
    size = chunk or len(systems)
    if progress:
        size = min(size, progress_chunk(len(systems)))
    parts = []
    starts = list(range(0, len(systems), size))
    bar = None
    if progress and len(starts) > 1:
        from tqdm import tqdm
        bar = tqdm(total=len(systems), unit="run", desc="dynamics")
    for a in starts:
        sub = systems[a:a + size]
        npoin = max(s.n_poincare for s in sub)
        path = _chunk_path(checkpoint, settings, ms[a:a + size], sub,
                           None if initial is None else initial[0][a:a + size])
        stored = _load_chunk(path)
        parts.append(stored if stored is not None else _save_chunk(path, run_packed(pack(sub), npoin)))
        if bar is not None:
            bar.update(len(sub))
    if bar is not None:
        bar.close()
    met, poin, series, yend, res = _concat(parts)
    # a thrust film thinner than the step was checked for: once more with 4x the steps
    retry = [b for b in range(len(systems)) if int(res[b, 0]) == ST_FILM]
    if retry:
        again = []
        for b in retry:
            finer = settings.updated(steps_per_mesh=4 * systems[b].n_steps)
            s = _with_section(model_system(ms[b], finer, y0=None if initial is None else np.asarray(initial[0][b], float),
                                           lyap_seed=b))
            s.t0 = systems[b].t0
            systems[b] = s
            again.append(s)
        out = run_packed(pack(again), max(s.n_poincare for s in again))
        met, poin, series, yend, res = _replace_items((met, poin, series, yend, res), out, retry)
    return build_response(ms, systems, met, poin, series, yend, res, labels)


def progress_chunk(n: int) -> int:
    """Items per kernel call when a batch of ``n`` shows its progress: about an eighth of the
    batch, never fewer than numba's threads (each call runs its items in parallel)."""
    import numba
    return max(numba.get_num_threads(), -(-n // 8))


def _with_section(s):
    """Keep every Poincare sample of a period-p motion: max(window, p_max L0) samples (one per
    mesh period, the section of ``docs/dynamics.md``)."""
    s.n_poincare = max(s.n_window, s.p_max * s.L0)
    return s


def _replace_items(full: tuple, part: tuple, items: Sequence[int]) -> tuple:
    """The batch outputs ``full`` with rows ``items`` replaced by the rows of ``part`` (a rerun of
    those items). A rerun with more steps has a longer series: the batch arrays are widened
    (series padded with 0, Poincare samples with NaN, as ``_concat`` does) so that every item
    keeps its whole run; ``build_response`` reads each item's own length."""
    out = []
    for k, (a, b) in enumerate(zip(full, part)):
        if a.ndim > 1 and b.shape[1] > a.shape[1]:
            a = np.pad(a, [(0, 0), (0, b.shape[1] - a.shape[1])] + [(0, 0)] * (a.ndim - 2),
                       constant_values=np.nan if k == 1 else 0.0)
        for j, i in enumerate(items):
            a[i] = np.nan if k == 1 else 0.0
            w = b.shape[1] if b.ndim > 1 else None
            a[i, :w] = b[j, :w]
        out.append(a)
    return tuple(out)


_PARTS = ("met", "poin", "series", "yend", "res")


def _model_key(m: Model) -> str:
    """What determines a model: design, operating point and model options (a learned bearing
    model by its class and name). Hashing these, not the assembled float arrays, keeps the key
    stable when a warm-started bearing search lands a few ulps away."""
    st = m.options
    if not isinstance(st.bearing, str):
        b = st.bearing
        st = replace(st, bearing=f"{type(b).__module__}.{type(b).__name__}:{getattr(b, 'name', '')}")
    return "\n".join((m.design.to_toml(), repr(m.operating), repr(st)))


def _chunk_path(checkpoint: str | Path | None, settings: SolverSettings, models: Sequence[Model], systems: Sequence,
                initial) -> Path | None:
    if checkpoint is None:
        return None
    h = hashlib.sha256()
    h.update(repr(settings).encode())
    for m, s in zip(models, systems):
        h.update(_model_key(m).encode())
        h.update(repr(float(s.t0)).encode())
    if initial is not None:
        h.update(np.ascontiguousarray(initial).tobytes())
    return Path(checkpoint) / f"chunk-{h.hexdigest()[:24]}.npz"


def _load_chunk(path: Path | None):
    if path is None or not path.is_file():
        return None
    try:
        with open(path, "rb") as fh, np.load(fh, allow_pickle=False) as z:   # closed also when np.load fails
            out = tuple(z[k] for k in _PARTS)
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):  # a damaged file is recomputed, not trusted
        return None
    return out if out[4].ndim == 2 and out[4].shape[1] == NRES else None   # an older kernel's record: recomputed


def _save_chunk(path: Path | None, out):
    if path is not None:
        from ..fileio import atomic_output
        with atomic_output(path, overwrite=True, suffix=".npz") as tmp:
            np.savez(tmp, **dict(zip(_PARTS, out)))
    return out


def _concat(parts):
    if len(parts) == 1:
        return parts[0]
    out = []
    for k in range(5):
        arrs = [p[k] for p in parts]
        if arrs[0].ndim >= 2:
            w = max(a.shape[1] for a in arrs)
            arrs = [np.pad(a, [(0, 0), (0, w - a.shape[1])] + [(0, 0)] * (a.ndim - 2), constant_values=np.nan
                           if k == 1 else 0.0) for a in arrs]
        out.append(np.concatenate(arrs, axis=0))
    return tuple(out)
