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

The physical value of each member is projected onto its physical range (an imbalance >= 0, a
fraction in [0, 1]) before the members are averaged: a projection of an output onto the values
it can take, never of an input. Every latent column is standardised on the training rows.

Prediction runs the stacked ensemble weights in numpy (float32, blocks of ``BLOCK`` rows that
stay in cache): for nets of this size that is faster than torch's per-call overhead and needs
no torch at all once the weights are read.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

ASINH_REF = 0.01
BLOCK = 4096
_ASINH = ("imbalance", "mean_load_imbalance")
_FRACTION = ("contact_loss_fraction", "spline_engagement_fraction")


def kind_of(name: str, y: np.ndarray) -> str:
    if name in _ASINH:
        return "asinh"
    if name.startswith(_FRACTION):
        return "identity"
    return "log" if np.all(y > 0) else "identity"


def bounds_of(name: str) -> tuple[float, float]:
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
        return (self._raw(Y) - self.mean) / self.scale

    def inverse(self, Z: np.ndarray) -> np.ndarray:
        R = Z * self.scale + self.mean
        out = np.empty_like(R, dtype=float)
        for j, c in enumerate(self.outputs):
            k = self.kinds[c]
            if k == "constant":
                out[..., j] = self.mean[j]
                continue
            y = np.exp(R[..., j]) if k == "log" else np.sinh(R[..., j]) * ASINH_REF if k == "asinh" else R[..., j]
            lo, hi = bounds_of(c)
            out[..., j] = np.clip(y, lo, hi) if (lo > -np.inf or hi < np.inf) else y
        return out

    def to_dict(self) -> dict[str, Any]:
        return {"outputs": self.outputs, "kinds": self.kinds, "asinh_ref": ASINH_REF,
                "mean": self.mean.tolist(), "scale": self.scale.tolist()}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> "ResponseTransform":
        return cls(list(d["outputs"]), dict(d["kinds"]), np.asarray(d["mean"], float), np.asarray(d["scale"], float))


class NumpyEnsemble:
    """The stacked weights of an ``EnsembleMLP`` run in numpy (SiLU hidden layers)."""

    def __init__(self, weights: list[np.ndarray], biases: list[np.ndarray]):
        self.weights = [np.ascontiguousarray(w, dtype=np.float32) for w in weights]
        self.biases = [np.ascontiguousarray(b, dtype=np.float32) for b in biases]

    @classmethod
    def from_torch(cls, net: Any) -> "NumpyEnsemble":
        return cls([w.detach().cpu().numpy() for w in net.weights], [b.detach().cpu().numpy() for b in net.biases])

    @property
    def members(self) -> int:
        return self.weights[0].shape[0]

    def __call__(self, F: np.ndarray) -> np.ndarray:
        """Features (n, n_in) -> member outputs (M, n, n_out), float32."""
        F = np.ascontiguousarray(F, dtype=np.float32)
        out = np.empty((self.members, len(F), self.weights[-1].shape[2]), dtype=np.float32)
        last = len(self.weights) - 1
        with np.errstate(over="ignore"):  # exp(-x) -> inf for x << 0 is SiLU's exact limit 0
            self._blocks(F, out, last)
        return out

    def _blocks(self, F: np.ndarray, out: np.ndarray, last: int) -> None:
        for i in range(0, len(F), BLOCK):
            x = F[i:i + BLOCK]
            for j, (w, b) in enumerate(zip(self.weights, self.biases)):
                x = np.matmul(x, w)
                x += b
                if j < last:
                    x *= 1.0 / (1.0 + np.exp(-x))  # SiLU, as the torch net
            out[:, i:i + BLOCK] = x
