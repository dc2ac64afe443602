"""Output transforms of the response surrogate and its numpy forward pass.

Transforms, one per output, chosen from the name and the training data (``choose``):

- ``"log"``: DLC, LSC, RMS accelerations, the thrust-film ratio -- positive, judged by their
  relative error, which a network on ``log y`` makes uniform;
- ``"asinh"``: imbalance and mean-load imbalance, ``z = asinh(y / ref)`` with ``ref = 0.01``:
  linear below one percent (an absolute error, the target's measure, and a zero imbalance is a
  valid value where a log is not), logarithmic above (a relative error where imbalances reach
  100 %);
- ``"identity"``: the contact-loss and spline-engagement fractions, in [0, 1] with many exact
  zeros;
- ``"constant"``: an output with one value on every training point (no contact loss anywhere in
  the data) is predicted as that value, exactly, with zero spread.

The ensemble mean is projected onto each output's physical range (an imbalance >= 0, a fraction
in [0, 1]; ``ResponseTransform.project``) after the members are averaged, so that the spread of
members on both sides of a bound still says how unsure the model is: a projection of an output
onto the values it can take, never of an input. Every latent column is standardised on the
training rows.

Prediction runs the stacked ensemble weights in numpy, in float64 on exact copies of the
float32 weights (blocks of ``BLOCK`` rows that stay in cache): for nets of this size that is
faster than torch's per-call overhead and needs no torch at all once the weights are read.
float64, not float32, because a design's prediction must not depend on the batch it sits in:
BLAS computes a row alone, a row in the tail of a block and a row inside a block with different
kernels (another order of the sums, FMA or not), and another CPU picks other kernels again. In
float32 that moved a prediction by up to 1e-7 relative (a campaign's recorded objective was not
the design's prediction alone); in float64 another order of the sums moves a value by ~1e-15 of
its scale (another machine's kernels), and every BLAS call has one shape, so that on one machine
a row gets the same bits whatever its batch (``NumpyEnsemble.__call__``;
``tests/unit/test_response_batch_invariance.py``). The
cost, measured in ``docs/response.md``: ``predict_all`` about 20 % slower than in float32.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

ASINH_REF = 0.01
COVERAGE = 0.95
"""The share of validation errors the calibrated 2-std band holds (``response_fit.calibration_scale``)."""
BLOCK = 256
"""Rows of every BLAS call of a forward pass (``NumpyEnsemble.__call__``)."""
SMALL = 64
"""Blocks of at most this many rows run the members' later layers as stacked products."""
_ASINH = ("imbalance", "mean_load_imbalance")
_FRACTION = ("contact_loss_fraction", "spline_engagement_fraction")


def kind_of(name: str, y: np.ndarray) -> str:
    """The transform of output ``name`` given its training values ``y``: asinh, identity or log (see the module
    docstring)."""
    if name in _ASINH:
        return "asinh"
    if name.startswith(_FRACTION):
        return "identity"
    return "log" if np.all(y > 0) else "identity"


def project(outputs: list[str], Y: np.ndarray) -> np.ndarray:
    """Values (n, len(outputs)) clipped to each output's physical range (in place)."""
    b = np.array([bounds_of(c) for c in outputs], dtype=float).reshape(-1, 2)
    return np.clip(Y, b[:, 0].astype(Y.dtype), b[:, 1].astype(Y.dtype), out=Y)


def bounds_of(name: str) -> tuple[float, float]:
    """The physical range (low, high) of output ``name``."""
    if name in _ASINH:
        return (0.0, np.inf)
    if name.startswith(_FRACTION):
        return (0.0, 1.0)
    return (-np.inf, np.inf)


@dataclass
class ResponseTransform:
    """Physical outputs <-> standardised latents (see the module docstring)."""

    outputs: list[str]
    kinds: dict[str, str] = field(default_factory=dict)
    mean: np.ndarray | None = None
    scale: np.ndarray | None = None

    @classmethod
    def choose(cls, Y: np.ndarray, outputs: list[str]) -> "ResponseTransform":
        """The transforms of ``outputs`` chosen from their names and training values ``Y`` (n, len(outputs)),
        standardised on them."""
        t = cls(list(outputs), {c: "constant" if np.ptp(Y[:, j]) == 0 else kind_of(c, Y[:, j])
                                for j, c in enumerate(outputs)})
        Z = t._raw(Y)
        t.mean = Z.mean(axis=0)
        sd = Z.std(axis=0)
        t.scale = np.where(sd > 0, sd, 1.0)
        return t

    def _raw(self, Y: np.ndarray) -> np.ndarray:
        Z = np.empty_like(Y, dtype=float)
        for j, c in enumerate(self.outputs):
            k = self.kinds[c]
            Z[..., j] = np.log(Y[..., j]) if k == "log" else np.arcsinh(Y[..., j] / ASINH_REF) if k == "asinh" \
                else Y[..., j]
        return Z

    def forward(self, Y: np.ndarray) -> np.ndarray:
        """Outputs (n, k) to standardised latents (n, k)."""
        return (self._raw(Y) - self.mean) / self.scale

    def inverse(self, Z: np.ndarray) -> np.ndarray:
        """Latents (..., n_outputs) -> physical values (not yet projected, see ``project``).
        Runs in the dtype of ``Z`` (float64 member outputs, see the module docstring), one ufunc
        call per kind of transform."""
        R = Z * self.scale.astype(Z.dtype) + self.mean.astype(Z.dtype)
        for kind, cols in self._by_kind().items():
            if kind == "log":
                R[..., cols] = np.exp(R[..., cols])
            elif kind == "asinh":
                R[..., cols] = np.sinh(R[..., cols]) * ASINH_REF
            elif kind == "constant":
                R[..., cols] = self.mean[cols].astype(Z.dtype)
        return R

    def project(self, Y: np.ndarray) -> np.ndarray:
        """Values clipped to each output's physical range (in place)."""
        lo, hi = self._bounds()
        return np.clip(Y, lo.astype(Y.dtype), hi.astype(Y.dtype), out=Y)

    def _by_kind(self) -> dict[str, np.ndarray]:
        kinds = [self.kinds[c] for c in self.outputs]
        return {k: np.array([j for j, x in enumerate(kinds) if x == k]) for k in set(kinds)}

    def _bounds(self) -> tuple[np.ndarray, np.ndarray]:
        b = np.array([bounds_of(c) for c in self.outputs], dtype=float).reshape(-1, 2)
        return b[:, 0], b[:, 1]

    def to_dict(self) -> dict[str, Any]:
        """The JSON form (a model file's record)."""
        return {"outputs": self.outputs, "kinds": self.kinds, "asinh_ref": ASINH_REF,
                "mean": self.mean.tolist(), "scale": self.scale.tolist()}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> "ResponseTransform":
        """The transform of its ``to_dict`` form."""
        return cls(list(d["outputs"]), dict(d["kinds"]), np.asarray(d["mean"], float), np.asarray(d["scale"], float))


class NumpyEnsemble:
    """The stacked weights of an ``EnsembleMLP`` run in numpy (SiLU hidden layers).

    ``weights``/``biases`` are the trained float32 arrays (what a model file stores); the forward
    pass runs on exact float64 copies of them. The first layer of every member is one matrix
    product (the members share the input), the later ones a BLAS product per member;
    activations are computed in place. Measured on this project's 2-core machine this is about
    twice as fast as ``np.matmul`` broadcast over the stacked weights (which numpy does not hand
    to BLAS as one call). ``block``: the rows of every BLAS call (see ``__call__``)."""

    def __init__(self, weights: list[np.ndarray], biases: list[np.ndarray], block: int = BLOCK):
        self.weights = [np.ascontiguousarray(w, dtype=np.float32) for w in weights]
        self.biases = [np.ascontiguousarray(b, dtype=np.float32) for b in biases]
        self.block = int(block)
        # float64, with signs that let every hidden layer carry u = -z (the negated pre-activation):
        # SiLU is then u <- u / (1 + exp(u)) = -silu(z), one pass fewer than negating z first,
        # and the next layer's weights and biases absorb the signs. Negation is exact, so this
        # gives the bits of the plain x @ W + b, z / (1 + exp(-z)).
        w = [w.astype(np.float64) for w in self.weights]
        b = [b.astype(np.float64) for b in self.biases]
        last = len(w) - 1
        sign_in = [1.0] + [-1.0] * last            # the sign of each layer's input (-silu after a hidden layer)
        sign_out = [-1.0] * last + [1.0]           # the sign of each layer's output (u, or the output itself)
        self._w = [w[j] * (sign_in[j] * sign_out[j]) for j in range(last + 1)]
        self._b = [b[j] * sign_out[j] for j in range(last + 1)]
        M, d, h = self.weights[0].shape
        self._w0 = np.ascontiguousarray(self._w[0].transpose(1, 0, 2).reshape(d, M * h))
        self._b0 = np.ascontiguousarray(self._b[0].transpose(1, 0, 2).reshape(1, M * h))

    @classmethod
    def from_torch(cls, net: Any, block: int = BLOCK) -> "NumpyEnsemble":
        """The numpy ensemble of a trained torch ``EnsembleMLP`` (its stacked weights, copied)."""
        return cls([w.detach().cpu().numpy() for w in net.weights], [b.detach().cpu().numpy() for b in net.biases],
                   block)

    @property
    def members(self) -> int:
        """Members of the ensemble."""
        return self.weights[0].shape[0]

    def __call__(self, F: np.ndarray) -> np.ndarray:
        """Features (n, n_in) -> member outputs (M, n, n_out), float64.

        Every row is computed with the same arithmetic whatever its batch: the rows go through
        the network in blocks of exactly ``block`` rows, the last one padded with zero rows, each
        copied into a buffer of its own, so that every BLAS call has the same shape and strides
        (a BLAS picks its kernels, and a row's order of sums, from the shape: a row alone, in a
        block's tail or inside a block would otherwise be rounded differently), and every
        element-wise function sees a row at the same place in an array of the same size.

        Blocks run on a pool of one thread per available core, each block's BLAS on one thread:
        OpenBLAS's own threads cost more than they give on products this small (measured 5-10x
        slower on the 2-core machine), while numpy releases the GIL in BLAS and ufuncs, so
        blocks in parallel threads use every core; each block is computed alone, so the result
        does not depend on the thread count either."""
        F = np.asarray(F, dtype=np.float64)
        n, G = len(F), self.block
        out = np.empty((self.members, n, self.weights[-1].shape[2]), dtype=np.float64)
        starts = range(0, n, G)
        threads = min(len(starts), _cores())

        def run(i: int) -> None:
            """Block ``i``: its rows, padded to the block's fixed shape, through every member."""
            r = min(G, n - i)
            x = np.zeros((G, F.shape[1]))
            x[:r] = F[i:i + r]
            with np.errstate(over="ignore"):  # exp(u) -> inf for u = -z >> 0 is SiLU's exact limit 0
                out[:, i:i + r] = self._block(x)[:, :r]

        with _one_blas_thread():
            if threads <= 1:
                for i in starts:
                    run(i)
            else:
                from concurrent.futures import ThreadPoolExecutor
                with ThreadPoolExecutor(threads) as pool:
                    list(pool.map(run, starts))
        return out

    def _block(self, x: np.ndarray) -> np.ndarray:
        M, h, last = self.members, self.weights[0].shape[2], len(self.weights) - 1
        z0 = x @ self._w0
        z0 += self._b0
        if last == 0:
            return np.ascontiguousarray(z0.reshape(len(x), M, -1).transpose(1, 0, 2))
        _silu(z0)
        if len(x) <= SMALL:
            # a small block: the members' later layers as stacked products, a few numpy calls in
            # all (per member, the calls' own cost would be most of the time)
            z = z0.reshape(len(x), M, h).transpose(1, 0, 2)
            for j in range(1, last + 1):
                z = np.matmul(z, self._w[j])
                z += self._b[j]
                if j < last:
                    _silu(z)
            return z
        out = np.empty((M, len(x), self.weights[-1].shape[2]))
        for m in range(M):
            z = z0[:, m * h:(m + 1) * h]
            for j in range(1, last + 1):
                z = z @ self._w[j][m]
                z += self._b[j][m]
                if j < last:
                    _silu(z)
            out[m] = z
        return out


_CONTROLLER: Any = None


def _one_blas_thread() -> Any:
    """A context in which BLAS runs on one thread (threadpoolctl's controller, made once: making
    one inspects every loaded library, ~0.7 ms a call, measured)."""
    global _CONTROLLER
    if _CONTROLLER is None:
        from threadpoolctl import ThreadpoolController
        _CONTROLLER = ThreadpoolController()
    return _CONTROLLER.limit(limits=1, user_api="blas")


def _cores() -> int:
    import os
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def _silu(u: np.ndarray) -> None:
    """u <- u / (1 + exp(u)), in place: for u = -z, -silu(z) = -z sigmoid(z) (see
    ``NumpyEnsemble.__init__``; one division: numpy's float64 reciprocal is slower than a
    divide, measured)."""
    t = np.exp(u)
    t += 1.0
    np.divide(u, t, out=u)
