"""Input scaling from a design space and output transforms chosen for the data.

Inputs: the design space's own encoding (continuous variables to [0, 1] on their linear or log
scale, categoricals one-hot), shifted to [-1, 1]. The scaling is fixed by the space, not fitted,
so a model is valid exactly on the space it declares.

Outputs, chosen from the training data by ``choose_transforms``:

- ``"log"`` for a column that is positive everywhere and spans more than a decade (the
  Sommerfeld number spans five): the network learns relative error where it matters.
- ``"norm"`` for a group of columns that form one matrix (a 2x2 stiffness) whose norm spans more
  than a decade: the network learns log of the Frobenius norm and the entries divided by it.
  Entries that cross zero have no meaningful relative error, and their accuracy is judged
  against the matrix norm, which is exactly what this representation makes uniform.
- ``"identity"`` otherwise.

Every latent column is then standardised (zero mean, unit variance over the training set).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from webgear.physics.space import DesignSpace

DECADE = 10.0


class InputScaler:
    """Design-space encoding mapped to [-1, 1]."""

    def __init__(self, space: DesignSpace):
        self.space = space

    @property
    def n_features(self) -> int:
        """Number of encoded input features."""
        return len(self.space.feature_names())

    def transform(self, values: Any) -> np.ndarray:
        """Design-space values to network features in [-1, 1], (n, n_features)."""
        return 2.0 * self.space.encode(values) - 1.0


@dataclass
class OutputTransform:
    """Physical outputs <-> standardised latent columns (see the module docstring)."""

    outputs: list[str]
    kinds: dict[str, str] = field(default_factory=dict)           # column -> "log" | "identity"
    groups: dict[str, list[str]] = field(default_factory=dict)   # group -> columns, "norm" kind
    mean: np.ndarray | None = None
    scale: np.ndarray | None = None

    # latent layout: for each column not in a norm group one latent; for each norm group
    # "log|G|" then one latent per member column
    def latent_names(self) -> list[str]:
        """Names of the latent (network) outputs in order: one per ungrouped output, then per group log|G| and
        one per member column."""
        grouped = {c for cols in self.groups.values() for c in cols}
        names = [c if self.kinds.get(c) != "log" else f"log({c})" for c in self.outputs if c not in grouped]
        for g, cols in self.groups.items():
            names += [f"log|{g}|"] + [f"{c}/|{g}|" for c in cols]
        return names

    def _raw_latent(self, Y: np.ndarray) -> np.ndarray:
        idx = {c: i for i, c in enumerate(self.outputs)}
        grouped = {c for cols in self.groups.values() for c in cols}
        parts = []
        for c in self.outputs:
            if c in grouped:
                continue
            y = Y[..., idx[c]]
            parts.append(np.log(y) if self.kinds.get(c) == "log" else y)
        for cols in self.groups.values():
            block = Y[..., [idx[c] for c in cols]]
            norm = np.linalg.norm(block, axis=-1)
            parts.append(np.log(norm))
            parts += list(np.moveaxis(block / norm[..., None], -1, 0))
        return np.stack(parts, axis=-1)

    def fit(self, Y: np.ndarray) -> "OutputTransform":
        """Fit the latents' standardisation on training outputs ``Y``; returns self."""
        Z = self._raw_latent(Y)
        self.mean = Z.mean(axis=0)
        self.scale = np.where(Z.std(axis=0) > 0, Z.std(axis=0), 1.0)
        return self

    def forward(self, Y: np.ndarray) -> np.ndarray:
        """Outputs (n, k) to standardised latents."""
        return (self._raw_latent(Y) - self.mean) / self.scale

    def inverse(self, Z: np.ndarray) -> np.ndarray:
        """Latent (..., n_latent) back to physical (..., n_outputs)."""
        R = Z * self.scale + self.mean
        out = np.empty(R.shape[:-1] + (len(self.outputs),))
        idx = {c: i for i, c in enumerate(self.outputs)}
        grouped = {c for cols in self.groups.values() for c in cols}
        j = 0
        for c in self.outputs:
            if c in grouped:
                continue
            out[..., idx[c]] = np.exp(R[..., j]) if self.kinds.get(c) == "log" else R[..., j]
            j += 1
        for cols in self.groups.values():
            norm = np.exp(R[..., j])
            direction = R[..., j + 1:j + 1 + len(cols)]
            # the network's direction is not exactly unit length; renormalise so |G| is the norm
            direction = direction / np.linalg.norm(direction, axis=-1, keepdims=True)
            for k, c in enumerate(cols):
                out[..., idx[c]] = norm * direction[..., k]
            j += 1 + len(cols)
        return out

    def to_dict(self) -> dict[str, Any]:
        """The JSON form (a checkpoint's record)."""
        return {"outputs": self.outputs, "kinds": self.kinds, "groups": self.groups,
                "mean": self.mean.tolist(), "scale": self.scale.tolist()}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> "OutputTransform":
        """The transform of its ``to_dict`` form."""
        return cls(list(d["outputs"]), dict(d["kinds"]), {k: list(v) for k, v in d["groups"].items()},
                   np.asarray(d["mean"], float), np.asarray(d["scale"], float))


def choose_transforms(Y: np.ndarray, outputs: list[str], groups: dict[str, list[str]] | None = None) -> OutputTransform:
    """Pick log / norm / identity per column or group from the spread of the training data."""
    idx = {c: i for i, c in enumerate(outputs)}
    chosen_groups: dict[str, list[str]] = {}
    for g, cols in (groups or {}).items():
        if not all(c in idx for c in cols):
            continue
        norm = np.linalg.norm(Y[:, [idx[c] for c in cols]], axis=1)
        if norm.min() > 0 and norm.max() / norm.min() > DECADE:
            chosen_groups[g] = list(cols)
    grouped = {c for cols in chosen_groups.values() for c in cols}
    kinds = {}
    for c in outputs:
        if c in grouped:
            continue
        y = Y[:, idx[c]]
        kinds[c] = "log" if y.min() > 0 and y.max() / y.min() > DECADE else "identity"
    return OutputTransform(list(outputs), kinds, chosen_groups).fit(Y)
