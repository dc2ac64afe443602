"""A campaign's full-model budget: what its parts take, what it has spent, and when its rounds stop.

``[budget] full_model_evaluations`` is the whole campaign's full-model runs, every band point of
every design counted. Its parts, in the order they are spent:

* the baseline: the base design at every band point, the best catalogue material at the base
  geometry at every band point (when it differs from the base's), and the two runs that measure
  the learned bearing's effect (``BASELINE_EXTRA``) -- at most 2 S + 2 for S band points;
* the first dataset, when the campaign makes its own (``dataset_points``, rounded up to whole
  designs at every band point; 0 derives it: ``DATASET_SHARE`` of the budget for the balance's
  correction, ``NETWORK_SHARE`` for a network trained from scratch), and a network's
  active-learning rounds (``active_rounds`` x ``active_batch``);
* round 0's verification: ``top_k`` designs at every band point;
* every later round: ``refine_points`` new full-model points in the trust region (rounded up to
  whole designs), then ``top_k`` designs verified, each cut down to what is left (the points
  first, then the candidates) when the budget cannot pay for a whole round.

A campaign file whose baseline, dataset and first verification exceed the budget is refused
before any work, naming the fields (``check``). The rounds go on while the budget pays for at
least one design at every band point, and stop early only for ``refine_rounds`` (a cap) or on
evidence of convergence: the trust region (``TrustRegion``, as TuRBO: Eriksson et al. 2019)
doubles its half-width after a round whose verified best improved by at least ``tolerance`` and
halves it after one that did not; when it has shrunk below ``trust_radius / 8`` -- three rounds in
a row without improvement -- the campaign has converged on its incumbent and stops. It stops too
when a round's search offers no feasible design farther than ``min_distance`` from every design
verified before (``campaign_rounds``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from webgear.physics.errors import InputError, Problem

if TYPE_CHECKING:
    import os

    from .specs import Budget, CampaignSpec

BASELINE_EXTRA = 2
"""The learned bearing's effect: the base design once with the bearing surrogate, once with Reynolds."""
DATASET_SHARE = 0.3
NETWORK_SHARE = 0.6
MAX_RADIUS = 0.5
SHRINK_TO = 1.0 / 8.0
"""Converged: the trust region's half-width below this fraction of ``trust_radius`` (3 halvings)."""


def designs(points: int, scenarios: int) -> int:
    """Whole designs for ``points`` full-model points at ``scenarios`` band points each (rounded up)."""
    return -(-int(points) // max(1, int(scenarios)))


def baseline_cost(scenarios: int, materials: bool) -> int:
    """The most the baseline spends: the base (and the best material, ``materials``) at every band point and
    the bearing effect."""
    return scenarios * (2 if materials else 1) + BASELINE_EXTRA


def dataset_designs(budget: Budget, scenarios: int, model: str) -> int:
    """The first dataset's designs (each at every band point): ``dataset_points``, or derived (module
    docstring) when it is 0."""
    if budget.dataset_points:
        return designs(budget.dataset_points, scenarios)
    share = DATASET_SHARE if model == "balance" else NETWORK_SHARE
    return max(1, designs(round(share * budget.full_model_evaluations), scenarios))


def check(budget: Budget, scenarios: int, materials: bool, own_data: bool, model: str) -> None:
    """Refuse a budget whose baseline, first dataset (``own_data``; a network's with its active-learning
    points) and first verification exceed ``full_model_evaluations``, naming the fields."""
    base = baseline_cost(scenarios, materials)
    data = dataset_designs(budget, scenarios, model) * scenarios if own_data else 0
    if own_data and model == "network":   # its active-learning rounds: whole designs at every band point
        data += budget.active_rounds * designs(budget.active_batch, scenarios) * scenarios
    first = budget.top_k * scenarios
    need = base + data + first
    if need > budget.full_model_evaluations:
        what = "budget.dataset_points" + (" and active_rounds" if model == "network" and budget.active_rounds else "")
        parts = [f"the baseline {base}"] + ([f"{what} {data}"] if own_data else []) \
            + [f"budget.top_k x {scenarios} band points {first}"]
        raise InputError(Problem("budget.full_model_evaluations", budget.full_model_evaluations,
                                 f"must cover {' + '.join(parts)} = {need} full-model evaluations",
                                 hint="raise it, or lower " + ("budget.dataset_points or " if own_data else "")
                                      + "budget.top_k"))


def check_spec(spec: CampaignSpec) -> str:
    """``check`` of a campaign spec as a run from scratch spends it (the larger need: its own dataset),
    and the plan in one line (``webgear campaign check``)."""
    import optuna.distributions as od

    from webgear.physics.design import load_design

    from .campaign_parts import space_spec_of
    from .problem import SearchProblem
    base = load_design(spec.base_design)
    problem = SearchProblem.from_spec(spec, space_spec_of(spec, base).space, base)
    d = problem.distributions().get("ring.material")
    materials = isinstance(d, od.CategoricalDistribution) and len(d.choices) > 1
    b, S = spec.budget, len(problem.scenarios)
    check(b, S, materials, True, b.search_model)
    data = dataset_designs(b, S, b.search_model) * S
    return (f"{b.full_model_evaluations} full-model evaluations: the baseline <= {baseline_cost(S, materials)}, "
            f"from scratch a dataset of {data}, then rounds of {designs(b.refine_points, S) * S} trust-region points "
            f"and {b.top_k} x {S} band points verified")


def spent(path: str | os.PathLike[str], baseline_done: bool) -> int:
    """The full-model evaluations recorded in the run folder ``path``: every dataset's points (``data/*``),
    every verified row (``verified_points.parquet``: the baseline's and each round's) and, once the
    baseline is done, the bearing effect."""
    import json
    from pathlib import Path

    import pyarrow.parquet as pq
    n = 0
    root = Path(path) / "data"
    for d in sorted(root.iterdir()) if root.exists() else []:
        m = d / "manifest.json"
        if m.exists():
            n += int(json.loads(m.read_text(encoding="utf-8"))["counts"]["points"])
    ver = Path(path) / "verified_points.parquet"
    if ver.exists():
        n += pq.ParquetFile(ver).metadata.num_rows
    if baseline_done:
        n += BASELINE_EXTRA
    return n


def round_plan(budget: Budget, left: int, scenarios: int) -> tuple[int, int]:
    """(trust-region designs, candidates) a later round can pay for out of ``left`` evaluations: the
    whole round when it fits, else at least one candidate verified and the points cut first;
    (0, 0) when not even one candidate fits."""
    k = min(budget.top_k, left // scenarios)
    if k < 1:
        return 0, 0
    pts = min(designs(budget.refine_points, scenarios), (left - k * scenarios) // scenarios)
    return max(0, pts), k


@dataclass
class TrustRegion:
    """The trust region's half-width (unit-cube coordinates) and its rounds without improvement."""

    radius: float
    initial: float
    failures: int = 0

    def update(self, improved: bool) -> None:
        """Double the half-width after a success (at most ``MAX_RADIUS``), halve it after a failure."""
        if improved:
            self.radius, self.failures = min(MAX_RADIUS, 2.0 * self.radius), 0
        else:
            self.radius, self.failures = 0.5 * self.radius, self.failures + 1

    @property
    def converged(self) -> bool:
        """Shrunk below ``SHRINK_TO`` of the first half-width."""
        return self.radius < SHRINK_TO * self.initial * (1.0 + 1e-9)


def stop_reason(budget: Budget, r: int, left: int, scenarios: int, region: TrustRegion) -> str | None:
    """Why the campaign stops after round ``r`` (None: it goes on)."""
    if left < scenarios:
        return f"budget spent ({left} evaluations left, one design costs {scenarios})"
    if region.converged:
        return (f"converged: the trust region shrank to {region.radius:.3g} after {region.failures} rounds in a row "
                f"without an improvement of {budget.tolerance:g}")
    if r >= budget.refine_rounds:
        return f"rounds used (budget.refine_rounds = {budget.refine_rounds})"
    return None
