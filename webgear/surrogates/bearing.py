"""The journal-bearing surrogate: an ``MLPSurrogate`` behind the physics ``BearingModel`` protocol.

``BearingSurrogate.dimensionless(ld, eccentricity, cavitation)`` answers like the Reynolds
solver (``webgear.physics.bearing.journal.ReynoldsBearing``) -- Sommerfeld number, attitude angle, K c/W
and C c omega/W in Lund's load frame -- plus ``std``, the calibrated standard deviation of every
output. Physics takes it as an argument (``journal_coefficients(..., model=surrogate)``) without
importing this package.

A query outside the range the model was trained on is an ``InputError`` by default. With
``on_out_of_range="fallback"`` those points are computed by the fallback model instead (the
Reynolds solver with the dataset's physics settings, unless another is given) and a
``SurrogateRangeWarning`` says so; the result's ``from_solver`` mask marks them (their ``std``
is 0: no surrogate uncertainty, but the solver's own discretisation error, which is not a
std). The surrogate never extrapolates silently.

``bundled()`` loads the small model shipped in ``webgear/surrogates/data/``.
"""

from __future__ import annotations

import warnings
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from webgear.physics.bearing.protocol import DimensionlessCoefficients
from webgear.physics.errors import InputError, Problem
from webgear.physics.space import Continuous

from .model import MLPSurrogate
from .response_net import NumpyEnsemble

INPUTS = ("ld", "eccentricity", "cavitation")
OUTPUTS = ["sommerfeld", "attitude_rad", "Kxx", "Kxy", "Kyx", "Kyy", "Cxx", "Cxy", "Cyx", "Cyy"]
GROUPS = {"K": ["Kxx", "Kxy", "Kyx", "Kyy"], "C": ["Cxx", "Cxy", "Cyx", "Cyy"]}
BUNDLED = "bearing_reynolds.pt"
ENGINES = ("numpy", "torch")
NUMPY_BLOCK = 32
"""Rows of every product of the NumPy forward pass (every product of one shape, the last block
padded: a point's answer does not depend on the points queried with it). Few, for the one-point
queries of a bearing search, enough for batches: measured on the shared 2-core machine, a point
in ~0.2-0.3 ms as in unpadded products, and 100,000 points at ~140,000 a second against ~46,000
in blocks of 8 and ~22,000 in the earlier broadcast products."""


class SurrogateRangeWarning(UserWarning):
    """Points outside the surrogate's trained range were computed by the fallback model."""


class BearingSurrogate:
    """A trained bearing ensemble as a ``webgear.physics.bearing.protocol.BearingModel``.

    Parameters
    ----------
    model : MLPSurrogate
        Trained on inputs ``ld``, ``eccentricity``, ``cavitation`` and the 10 bearing outputs.
    on_out_of_range : {"error", "fallback"}
        What a query outside the trained range does.
    fallback : BearingModel, optional
        Model for out-of-range points (default: the Reynolds solver with the dataset's settings).
    engine : {"numpy", "torch"}
        The forward pass of ``dimensionless`` (see ``predict_mean_std``): the same numbers to
        rounding; NumPy is ~10x faster for the one-point queries of a bearing search.
    """

    name = "surrogate"

    def __init__(self, model: MLPSurrogate, on_out_of_range: str = "error", fallback: Any = None,
                 engine: str = "numpy"):
        if on_out_of_range not in ("error", "fallback"):
            raise InputError(Problem("on_out_of_range", on_out_of_range, "must be 'error' or 'fallback'"))
        if engine not in ENGINES:
            raise InputError(Problem("engine", engine, "must be one of " + ", ".join(ENGINES)))
        self.engine = engine
        names = model.space.names
        if sorted(names) != sorted(INPUTS) or list(getattr(model, "outputs_", [])) != OUTPUTS:
            raise InputError(Problem("model", f"inputs {names}", "must be a bearing surrogate with inputs "
                                     f"{', '.join(INPUTS)} and outputs {', '.join(OUTPUTS)}"))
        self.model, self.on_out_of_range, self._fallback = model, on_out_of_range, fallback
        self.ld_range = self._range("ld")
        self.eccentricity_range = self._range("eccentricity")
        self.cavitation_levels = tuple(model.space["cavitation"].levels)

    def _range(self, name: str) -> tuple[float, float]:
        v = self.model.space[name]
        if not isinstance(v, Continuous):
            raise InputError(Problem("model", name, "must be a continuous input of the bearing surrogate"))
        return (v.low, v.high)

    # --- construction -------------------------------------------------------------------
    @classmethod
    def load(cls, path: str | Path, **kwargs: Any) -> "BearingSurrogate":
        """A model file, or ``"bundled"`` for the shipped one."""
        if str(path) == "bundled":
            return bundled(**kwargs)
        return cls(MLPSurrogate.load(path), **kwargs)

    @property
    def fallback(self) -> Any:
        """The Reynolds solver the training data came from (its settings), made on first use: it answers the
        points outside the trained range (``on_out_of_range="fallback"``)."""
        if self._fallback is None:  # the solver the training data came from, same settings
            from webgear.physics.datagen.evaluators import reynolds_from_settings
            settings = (self.model.manifest_.get("evaluator") or {}).get("settings") or {}
            self._fallback = reynolds_from_settings(settings)[0]
        return self._fallback

    # --- the protocol -------------------------------------------------------------------
    def _outside(self, ld: np.ndarray, e: np.ndarray) -> np.ndarray:
        (l0, l1), (e0, e1) = self.ld_range, self.eccentricity_range
        return ~((ld >= l0) & (ld <= l1) & (e >= e0) & (e <= e1))

    def dimensionless(self, ld: ArrayLike, eccentricity: ArrayLike,
                      cavitation: str = "reynolds") -> DimensionlessCoefficients:
        """Batched coefficients with ``std``; ``ld`` and ``eccentricity`` broadcast (both -)."""
        ld, e = np.broadcast_arrays(np.asarray(ld, dtype=float), np.asarray(eccentricity, dtype=float))
        shape = ld.shape
        ldf, ef = ld.reshape(-1), e.reshape(-1)
        outside = self._outside(ldf, ef)
        if cavitation not in self.cavitation_levels:
            outside[:] = True
        if outside.any() and self.on_out_of_range == "error":
            self._raise(ldf[outside], ef[outside], cavitation)
        mean = np.full((ldf.size, len(OUTPUTS)), np.nan)
        std = np.zeros_like(mean)
        inside = ~outside
        if inside.any():
            m, s = self.predict_mean_std({"ld": ldf[inside], "eccentricity": ef[inside], "cavitation": cavitation},
                                         self.engine)
            mean[inside], std[inside] = m, s
        if outside.any():
            warnings.warn(f"{int(outside.sum())} bearing point(s) outside the surrogate's range "
                          f"(L/D {self.ld_range}, e {self.eccentricity_range}, cavitation "
                          f"{self.cavitation_levels}) computed by {getattr(self.fallback, 'name', 'the fallback')}",
                          SurrogateRangeWarning, stacklevel=2)
            r = self.fallback.dimensionless(ldf[outside], ef[outside], cavitation)
            mean[outside] = np.column_stack([r.sommerfeld.reshape(-1), r.attitude_rad.reshape(-1),
                                             r.K.reshape(-1, 4), r.C.reshape(-1, 4)])
        return _record(ld, e, mean, std, shape, cavitation, outside.reshape(shape))

    def predict_mean_std(self, X: dict[str, Any], engine: str | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Ensemble mean and calibrated std of the outputs at the points ``X`` (n, 10 each).

        ``engine="numpy"``: the same float64 forward pass as the torch model's
        (``MLPSurrogate.predict_mean_std``) in NumPy on a copy of its weights kept here. A bearing
        search asks for one point at a time, ~20 times per model, where torch's per-call cost
        (~6 ms per batched product on 2 cores) is the whole cost; NumPy answers in ~0.2 ms and
        equals torch to rounding (``test_surrogate_bearing_numpy``). Both paths give a point the
        same answer whatever the points queried with it (``test_response_batch_invariance``).
        ``engine="torch"``: the model's own path. None: this surrogate's ``engine``.
        """
        engine = self.engine if engine is None else engine
        if engine == "torch":
            return self.model.predict_mean_std(X)
        if engine != "numpy":
            raise InputError(Problem("engine", engine, "must be 'numpy' or 'torch'"))
        m = self.model
        x = m.scaler_.transform({k: X[k] for k in m.space.names})
        if x.shape[0] == 0:
            return np.empty((0, len(OUTPUTS))), np.empty((0, len(OUTPUTS)))
        Ym = m.transform_.inverse(self._numpy_net()(x))
        std = Ym.std(axis=0, ddof=1) if Ym.shape[0] > 1 else np.zeros(Ym.shape[1:])
        return Ym.mean(axis=0), std * m.std_scale_

    def _numpy_net(self) -> NumpyEnsemble:
        # float64 copies of the float32 weights (exact), as the model's own float64 prediction,
        # in blocks of NUMPY_BLOCK rows (every BLAS call of one shape: a point's answer does not
        # depend on the points queried with it; NumpyEnsemble.__call__)
        if getattr(self, "_net", None) is None:
            self._net = NumpyEnsemble.from_torch(self.model.net_, block=NUMPY_BLOCK)
        return self._net

    def _raise(self, ld: np.ndarray, e: np.ndarray, cavitation: str) -> None:
        problems = []
        if cavitation not in self.cavitation_levels:
            problems.append(Problem("cavitation", cavitation, "is not a level the surrogate was trained on: "
                                    + ", ".join(self.cavitation_levels)))
        (l0, l1), (e0, e1) = self.ld_range, self.eccentricity_range
        bad_ld = ld[~((ld >= l0) & (ld <= l1))]
        bad_e = e[~((e >= e0) & (e <= e1))]
        if bad_ld.size:
            problems.append(Problem("ld", float(bad_ld[0]), f"must be in [{l0}, {l1}], the surrogate's trained range"))
        if bad_e.size:
            problems.append(Problem("eccentricity", float(bad_e[0]),
                                    f"must be in [{e0}, {e1}], the surrogate's trained range"))
        raise InputError(problems, "bearing surrogate (use the Reynolds solver, or on_out_of_range='fallback')")


def _record(ld: np.ndarray, e: np.ndarray, mean: np.ndarray, std: np.ndarray, shape: tuple,
            cavitation: str, from_solver: np.ndarray) -> DimensionlessCoefficients:
    def split(a: np.ndarray) -> tuple[np.ndarray, ...]:
        """Columns (S, phi, K 2x2, C 2x2) of a (n, 10) table, in the caller's shape."""
        return (a[:, 0].reshape(shape), a[:, 1].reshape(shape), a[:, 2:6].reshape(shape + (2, 2)),
                a[:, 6:10].reshape(shape + (2, 2)))
    S, phi, K, C = split(mean)
    sS, sphi, sK, sC = split(std)
    return DimensionlessCoefficients(ld, e, S, phi, K, C, cavitation,
                                     std={"sommerfeld": sS, "attitude_rad": sphi, "K": sK, "C": sC},
                                     from_solver=from_solver)


def bundled(**kwargs: Any) -> BearingSurrogate:
    """The bearing surrogate shipped with webgear (trained on the Reynolds solver)."""
    ref = resources.files("webgear.surrogates") / "data" / BUNDLED
    if not ref.is_file():
        raise InputError(Problem("model", "bundled", f"is not installed (webgear/surrogates/data/{BUNDLED} is missing)"))
    with resources.as_file(ref) as p:
        return BearingSurrogate(MLPSurrogate.load(p), **kwargs)


def bundled_torch() -> BearingSurrogate:
    """The bundled surrogate answering through torch (the reference of the NumPy forward pass;
    ``benchmarks/datagen_response.py`` measures the old path with it)."""
    return bundled(engine="torch")
