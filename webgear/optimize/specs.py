"""The plain records a campaign is made of: what ``webgear.optimize.config`` reads from a campaign file
and what the search (``webgear.optimize.problem``), the verification and the campaign runner consume.

Every record is a frozen dataclass in SI units (unit in the field name where it has one);
``to_dict`` gives plain JSON types for manifests and summaries. Validation with user-facing
messages lives in ``webgear.optimize.config``; these records only hold checked values.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

OBJECTIVE_KINDS = ("robust", "nominal", "mean", "envelope")
"""robust: the worst value over the uncertain-input bands at the design point (the default);
nominal: the value at the base design's own uncertain inputs; mean: the mean over the bands;
envelope: the worst over the operating envelope (speed x power) and the bands."""

SAMPLERS = ("tpe", "gp", "nsga2", "cmaes", "random")
STORAGE_KINDS = ("journal", "rdb")
SEARCH_MODELS = ("balance", "network")
FLAGGED = ("correction", "full")
EXECUTOR_KINDS = ("serial", "process", "dask")


@dataclass(frozen=True)
class Band:
    """An uncertain input varied over ``[low, high]`` (SI, in ``variable``'s unit) at ``points``
    evenly spaced values, both ends included (``points`` >= 2; the ends are where a monotone
    response is worst)."""

    variable: str
    low: float
    high: float
    points: int = 3

    def values(self) -> np.ndarray:
        """The band's ``points`` values from ``low`` to ``high``, evenly spaced."""
        return np.linspace(self.low, self.high, self.points)


@dataclass(frozen=True)
class ObjectiveSpec:
    """What a trial minimises. ``output`` is a learned output of the response surrogate
    (``imbalance``, ``dlc_max``, ``rms_acceleration_max``, ...) reduced over the scenarios by
    ``kind``; ``secondary`` (optional) makes the search multi-objective (a Pareto front):
    another output (``dlc_max``, ``rms_acceleration_max``) or an exact quantity
    (``web_mass_kg``), reduced the same way."""

    kind: str = "robust"
    output: str = "imbalance"
    bands: tuple[Band, ...] = ()
    envelope: tuple[Band, ...] = ()
    secondary: str | None = None

    @property
    def multi(self) -> bool:
        """Whether the search has two objectives (a secondary one)."""
        return self.secondary is not None


@dataclass(frozen=True)
class ExactLimits:
    """Constraints computed exactly from the design (never learned). ``None`` switches one off."""

    shear_safety_factor: float | None = 1.5      # ring max shear stress <= allowable / factor
    max_windup_deg: float | None = 0.5           # |static ring wind-up| at design torque, deg
    ring_fits: bool = True                       # the ring fits inside the rim (geometric feasibility)
    spline_free: bool = True                     # the spline stop does not engage at design torque


@dataclass(frozen=True)
class LearnedLimit:
    """A constraint on a learned output, taken pessimistically: mean + k std <= limit (``sense``
    "<=") or mean - k std >= limit (">="), worst over the scenarios."""

    name: str            # e.g. "dlc_max", "contact_loss_max", "thrust_film_min_ratio", "period1_probability"
    limit: float
    sense: str = "<="


@dataclass(frozen=True)
class ConstraintsSpec:
    """The limits a candidate must meet: exact ones (ring stress and wind-up, fit, free spline) at the
    design torque, learned ones on the surrogate's outputs worst over the bands, and ``k_std`` standard
    deviations of margin on the learned ones."""
    exact: ExactLimits = field(default_factory=ExactLimits)
    learned: tuple[LearnedLimit, ...] = ()
    k_std: float = 2.0


@dataclass(frozen=True)
class SearchSpec:
    """The searched variables: a subset of the design space's non-uncertain variables (empty:
    all of them), optional narrower bounds (SI), variables held fixed, and the material choice
    (names from the search catalogue: the library's physical materials plus the campaign's own;
    empty: the whole catalogue)."""

    variables: tuple[str, ...] = ()
    bounds: dict[str, tuple[float, float]] = field(default_factory=dict)
    fixed: dict[str, Any] = field(default_factory=dict)
    materials: tuple[str, ...] = ()
    include_unphysical: bool = False


@dataclass(frozen=True)
class Budget:
    """How much a campaign spends: ``full_model_evaluations`` in all (every band point of every
    full-model run counted: the baseline, the dataset, the trust-region points and the verified
    candidates), what its parts take of it, the surrogate trials per round, and when the rounds stop
    (``webgear.optimize.campaign_budget``)."""
    full_model_evaluations: int = 300  # the whole campaign's full-model runs (each design at each band point)
    search_model: str = "balance"    # without a shipped surrogate: "balance" (the harmonic balance + a learned
                                     # correction) or "network" (a response surrogate trained on the campaign's data)
    flagged: str = "correction"      # balance: designs a spline stop reaches, predicted by the "correction" (its
                                     # larger std) or left to the "full" model (no prediction in the search)
    dataset_points: int = 0          # from-scratch dataset size (full-model points); 0: derived from the budget
    active_rounds: int = 0
    active_batch: int = 64
    trials: int = 1000               # surrogate trials per search round (a network: shipped or trained)
    balance_trials: int = 256        # search trials per round on the balance (a few ms of balance per band point)
    batch_size: int = 64             # trials asked and evaluated together
    top_k: int = 5                   # candidates verified per round
    prescreen: int = 0               # balance: round 0's search starts from the shipped fast tier's N best distinct
                                     # designs (0: off; needs the shipped surrogate's space and base design)
    rank_pool: int = 0               # 0: off; N > top_k: the N best distinct candidates re-ranked on the
                                     # harmonic tier (the shipped one, or the campaign's own balance), its top_k verified
    min_distance: float = 0.05       # distinct candidates: this far apart in the unit cube (Euclidean)
    refine_rounds: int = 100         # at most this many rounds after the first: a cap only (the budget, or on the
                                     # balance the trust region's convergence, ends them first)
    refine_points: int = 24          # new full-model points per round after the first, in the trust region
    trust_radius: float = 0.15       # half-width of the first trust region, unit-cube coordinates
    tolerance: float = 5e-4          # a round succeeds when the verified best improves by this much (objective units)


@dataclass(frozen=True)
class SamplerSpec:
    """The optuna sampler (``tpe``, ``gp``, ``nsga2``, ``random``, ``cmaes``) and its options."""
    name: str = "tpe"
    options: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class StorageSpec:
    """``journal``: optuna's JournalStorage in ``RUN_DIR/optuna.journal`` (``path`` overrides);
    ``rdb``: ``url`` without its password (the password comes from the environment)."""

    kind: str = "journal"
    url: str | None = None
    path: str | None = None


@dataclass(frozen=True)
class ExecutorSpec:
    """Where the full-model points run: in process, a local pool or Dask."""
    kind: str = "process"
    workers: int | None = None
    address: str | None = None       # a Dask scheduler


@dataclass(frozen=True)
class VerificationSpec:
    """How the candidates are verified on the full model: the bearing model and the z of the predicted-
    against-verified check."""
    bearing: str = "reynolds"        # the full model's bearings for verification
    z: float = 2.0                   # disagreement: |verified - predicted| > z std + bearing effect


@dataclass(frozen=True)
class CampaignSpec:
    """A checked campaign file: the base design, the design space, the objective, constraints and budgets,
    the sampler, storage, executor and verification (``load_campaign`` makes one; ``to_dict`` is
    RUN_DIR/campaign.json)."""
    name: str
    base_design: str                 # a shipped design name or a path (resolved against the file)
    space: str                       # a spec name in datasets/specs/ or a path; or "inline"
    space_table: dict[str, Any]      # the DesignSpace table ([variables.*]) actually used
    objective: ObjectiveSpec
    constraints: ConstraintsSpec
    search: SearchSpec
    budget: Budget
    sampler: SamplerSpec
    storage: StorageSpec
    executor: ExecutorSpec
    verification: VerificationSpec
    seed: int = 0
    description: str = ""
    materials: dict[str, Any] = field(default_factory=dict)   # the campaign's own [materials.NAME] tables
    source: str | None = None        # the campaign file's path
    solver: dict[str, Any] = field(default_factory=dict)      # SolverSettings fields every full-model stage
                                                              # takes (the space's [settings.solver], then [solver])

    def to_dict(self) -> dict[str, Any]:
        """The spec as plain data (RUN_DIR/campaign.json; ``campaign_status.spec_from_saved`` reads it
        back)."""
        return asdict(self)
