"""A deep ensemble of MLPs trained together as one batched network.

The M members share nothing but the data: each has its own initialisation and its own
shuffling, drawn from one seeded ``torch.Generator``. Their weights are stacked so a forward
pass is one batched matrix product per layer for all members -- on a CPU that is several
times faster than M separate small networks, in training and in prediction. Each member keeps
the weights of its best validation loss (early stopping per member with ``patience``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np
import torch
from torch import nn


class EnsembleMLP(nn.Module):
    """M stacked MLPs ``n_in -> hidden... -> n_out`` with SiLU activations."""

    def __init__(self, members: int, n_in: int, hidden: tuple[int, ...], n_out: int,
                 generator: torch.Generator | None = None):
        super().__init__()
        sizes = [n_in, *hidden, n_out]
        self.weights = nn.ParameterList()
        self.biases = nn.ParameterList()
        for a, b in zip(sizes[:-1], sizes[1:]):
            bound = 1.0 / math.sqrt(a)  # torch.nn.Linear's default initialisation
            w = (torch.rand(members, a, b, generator=generator, dtype=torch.float64) * 2 - 1) * bound
            c = (torch.rand(members, 1, b, generator=generator, dtype=torch.float64) * 2 - 1) * bound
            self.weights.append(nn.Parameter(w.float()))
            self.biases.append(nn.Parameter(c.float()))
        self.members = members

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """``x``: (n, n_in) shared by all members or (M, n, n_in); returns (M, n, n_out)."""
        if x.dim() == 2:
            x = x.unsqueeze(0).expand(self.members, -1, -1)
        last = len(self.weights) - 1
        for i, (w, b) in enumerate(zip(self.weights, self.biases)):
            x = torch.baddbmm(b, x, w)
            if i < last:
                x = nn.functional.silu(x)
        return x


@dataclass
class TrainLog:
    """What training an ensemble did: epochs run, each member's best epoch and validation loss, and the wall time
    in s."""
    epochs: int
    best_epoch: list[int]
    best_val_loss: list[float]
    seconds: float


def train_ensemble(model: EnsembleMLP, X: np.ndarray, Z: np.ndarray, X_val: np.ndarray, Z_val: np.ndarray, *,
                   epochs: int, batch_size: int, lr: float, patience: int, weights: np.ndarray,
                   generator: torch.Generator, on_epoch: Callable[[int, float], None] | None = None,
                   loss: Callable[[torch.Tensor, torch.Tensor], torch.Tensor] | None = None,
                   device: str = "cpu") -> TrainLog:
    """Adam with a cosine-decayed learning rate on the weighted mean squared error of the
    standardised latents (or on ``loss(pred, target)``, one value per member, e.g. a
    cross-entropy for a classifier); per-member early stopping on the validation loss. On
    ``device="cuda"`` the model and data move to the GPU (the shuffles are still drawn on the
    CPU generator, so the batches are the same); the model is back on the CPU on return."""
    import time
    t0 = time.perf_counter()
    M = model.members
    model.to(device)
    Xt, Zt = (torch.as_tensor(a, dtype=torch.float32).to(device) for a in (X, Z))
    Xv, Zv = (torch.as_tensor(a, dtype=torch.float32).to(device) for a in (X_val, Z_val))
    w = torch.as_tensor(weights, dtype=torch.float32).to(device)
    if loss is None:
        def loss(pred: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
            """Weighted mean squared error per member, (members,)."""
            return (((pred - target) ** 2) * w).mean(dim=(1, 2))
    n = Xt.shape[0]
    bs = min(batch_size, n)
    steps = max(1, n // bs)
    opt = torch.optim.Adam(model.parameters(), lr=lr)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, T_max=epochs * steps, eta_min=lr * 1e-3)
    best = [math.inf] * M
    best_epoch = [0] * M
    best_state = [p.detach().clone() for p in model.parameters()]
    epoch = 0
    for epoch in range(1, epochs + 1):
        model.train()
        perm = torch.stack([torch.randperm(n, generator=generator) for _ in range(M)]).to(device)  # own shuffle per member
        for s in range(steps):
            idx = perm[:, s * bs:(s + 1) * bs]
            pred = model(Xt[idx])
            total = loss(pred, Zt[idx]).sum()
            opt.zero_grad(set_to_none=True)
            total.backward()
            opt.step()
            sched.step()
        with torch.no_grad():
            val = loss(model(Xv), Zv.unsqueeze(0).expand(M, -1, -1))
        for m in range(M):
            if val[m] < best[m]:
                best[m], best_epoch[m] = float(val[m]), epoch
                for bp, p in zip(best_state, model.parameters()):
                    bp[m] = p.detach()[m]
        if on_epoch is not None:
            on_epoch(epoch, float(val.mean()))
        if all(epoch - be > patience for be in best_epoch):
            break
    with torch.no_grad():
        for bp, p in zip(best_state, model.parameters()):
            p.copy_(bp)
    model.to("cpu")
    return TrainLog(epoch, best_epoch, best, time.perf_counter() - t0)
