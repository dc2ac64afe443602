"""Parameter sweeps of the full model, each run as one batch.

``sweep(design, param, values)`` evaluates the design with one parameter set to each value:
operating parameters (``speed_rpm``, ``power_kW``, ``input_fluctuation``, ``output_fluctuation``,
seed Fig. 11-16), groove dimensions (Fig. 17-19), the web mass factor (Fig. 20), the ring
material including "rigid" (Fig. 10), or any numeric design key in dotted form
("bearing.journal.radial_clearance_m"). With ``initial_conditions`` = k > 1 every value is run
from k starting states (the first the default start, the others perturbed at random along the
mesh lines), so coexisting attractors show up in the same batch.

``material_comparison`` is seed Table 3 / Fig. 10: the reference operating point for each ring
material, with the paper's numbers (``SEED_TABLE3``) to set beside it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from .. import arguments
from ..bearing.warm import WarmStarts
from ..errors import InputError, Problem, WebgearError
from ..materials import RIGID, SEED_RING_MATERIALS
from .integrate import solve
from .model import build_model
from .plan import linear_part, model_system
from .response import Response, Status
from .settings import ModelOptions, SolverSettings

if TYPE_CHECKING:
    from ..design import Design
    from .model import Model

ALIASES = {
    "speed_rpm": "operating.speed_rpm", "power_kW": "operating.power_kW",
    "input_fluctuation": "operating.input_fluctuation", "output_fluctuation": "operating.output_fluctuation",
    "pinion_groove_diameter_m": "groove.pinion.diameter_m", "gear_groove_diameter_m": "groove.gear.diameter_m",
    "pinion_groove_length_m": "groove.pinion.length_m", "gear_groove_length_m": "groove.gear.length_m",
    "web_mass_factor": "web.mass_factor", "ring_material": "ring.material", "material": "ring.material",
}
"""Short names of the sweepable parameters (any dotted design key works too)."""

MATERIALS = (RIGID,) + SEED_RING_MATERIALS[:2] + ("ni40cr20co20mo_physical",) + SEED_RING_MATERIALS[2:]
"""Fig. 10 order: without elastic web, then the seed's four materials (Ni alloy as printed and physical)."""

SEED_TABLE3 = {
    "rigid": {"dlc": (0.059387, 0.059439), "imbalance_percent": None},
    "beryllium_copper": {"dlc_p2g2": 1.158443, "imbalance_percent": 21.68},
    "ni40cr20co20mo": {"imbalance_percent": 7.64},
    "spring_steel": {"imbalance_percent": 21.55},
    "silicone_rubber": {"imbalance_percent": 0.0, "note": "DLCs of both branches very close to 1"},
}
"""What the seed states for Fig. 10 / Table 3 (its Table 3 itself is lost; numbers from the text)."""


def resolve(param: str) -> str:
    """The dotted design key of a sweep parameter (a short alias such as ``speed_rpm``, or the key itself)."""
    return ALIASES.get(param, param)


@dataclass
class SweepResult:
    """A sweep: the parameter, the value of each batch item, its initial-condition index, the Response."""

    param: str
    key: str
    values: list[Any]
    ic: np.ndarray
    response: Response
    failed: list[tuple[Any, str]] = field(default_factory=list)
    """Values whose model could not be built (e.g. the pinion pushed onto a thrust plate), with
    the reason; they are not in ``values``/``response`` and appear in ``rows`` as "failed"."""

    def rows(self) -> list[dict[str, Any]]:
        """One flat record per item (CSV), then one per failed value (outputs empty)."""
        r = self.response
        out = []
        for i, v in enumerate(self.values):
            out.append({
                self.param: v, "initial_condition": int(self.ic[i]), "status": r.status[i], "motion": r.motion[i],
                "dlc_1": r.dlc[i, 0], "dlc_2": r.dlc[i, 1], "lsc_1": r.lsc[i, 0], "lsc_2": r.lsc[i, 1],
                "imbalance": r.imbalance[i], "rms_acceleration_1_m_per_s2": r.rms_acceleration_m_per_s2[i, 0],
                "rms_acceleration_2_m_per_s2": r.rms_acceleration_m_per_s2[i, 1],
                "max_mesh_force_1_N": r.max_mesh_force_N[i, 0], "max_mesh_force_2_N": r.max_mesh_force_N[i, 1],
                "contact_loss_fraction_1": r.contact_loss_fraction[i, 0],
                "contact_loss_fraction_2": r.contact_loss_fraction[i, 1],
                "back_contact_fraction_1": r.back_contact_fraction[i, 0],
                "dte_p2p_1_m": r.dte_p2p_m[i, 0], "lyapunov_per_s": r.lyapunov_per_s[i],
                "distinct_poincare_points": int(r.distinct_poincare_points[i]),
                "motion_period_mesh_cycles": int(r.motion_period_mesh_cycles[i]),
                "section_samples": int(r.section_samples[i]),
                "section_peak_Hz": r.section_peaks_Hz[i, 0],
                "ring_torque_max_1_Nm": r.ring_torque_max_Nm[i, 0], "eccentricity_max_p1": r.eccentricity_max[i, 0],
                "power_residual": r.power_W["residual"][i], "transient_periods": int(r.transient_periods[i]),
                "message": r.message[i],
            })
        for v, msg in self.failed:
            row = {k: (None if k not in ("initial_condition",) else 0) for k in (out[0] if out else {})}
            row.update({self.param: v, "status": Status.FAILED, "motion": "none", "message": msg})
            out.append(row)
        return out


def _designs(design, key: str, values: Sequence[Any]) -> list:
    out = []
    for v in values:
        try:
            out.append(design.updated({key: v}))
        except InputError as err:
            raise InputError(err.problems, context=f"sweep {key} = {v!r}") from None
    return out


def perturbed_start(model: Model, k: int, rng: np.random.Generator, amplitude: float = 1.5,
                    settings: SolverSettings | None = None) -> np.ndarray:
    """Start state k (k = 0: the default of ``settings``) of ``model``: the default start plus random
    mesh-line displacements and velocities of up to ``amplitude`` static mesh deflections (and the
    same times the mesh frequency), applied as forces through the mesh directions."""
    s = model_system(model, settings)
    if k == 0:
        return s.y0
    lp = linear_part(model)
    n = 26
    y = s.y0.copy()
    d_ref = model.F_static_N / model.meshes[0].km_N_per_m
    for ml in model.meshes:
        hs = lp["T"].T @ ml.h
        dirn = (lp["Pa"] @ hs)
        dirn /= hs @ dirn  # unit change of delta along this mesh line
        y[:n] += dirn * d_ref * amplitude * rng.uniform(-1, 1)
        y[n:] += dirn * d_ref * amplitude * model.omega_mesh_rad_per_s * rng.uniform(-1, 1)
    return y


def sweep(design: Design, param: str, values: Sequence[Any], *, options: ModelOptions | None = None,
          settings: SolverSettings | None = None, initial_conditions: int = 1, seed: int = 0,
          chunk: int | None = 16, progress: bool = False, shared_mesh: bool = False,
          checkpoint: str | Path | None = None) -> SweepResult:
    """Evaluate ``design`` with ``param`` at each of ``values`` (one batch; see module docstring).

    ``options`` (``ModelOptions``) build each point's model, ``settings`` (``SolverSettings``)
    integrate the batch.

    ``progress``: bars on stderr (tqdm) while the models are built (the tooth contact analysis
    and the bearings' equilibria of each point) and while the batch is integrated.
    ``shared_mesh``: run the tooth contact analysis once, at the base design's nominal load, for
    every point (else each point's own load: the mesh stiffness grows slightly with load).
    ``checkpoint``: a folder where finished chunks are kept, so that an interrupted sweep rerun
    with the same arguments resumes where it stopped (see ``solve``). The sweep owns one
    ``WarmStarts`` for its bearings (each point starts from the equilibria of those before it),
    so the same arguments give bit for bit the same result."""
    arguments.design(design)
    if not isinstance(param, str):
        raise InputError(Problem("param", arguments.shown(param), "must be a parameter name (a string), e.g. "
                                 "'speed_rpm' or a dotted design key"))
    values = arguments.values(values)
    arguments.instance(options, ModelOptions, "options")
    arguments.instance(settings, SolverSettings, "settings")
    if not values:
        raise InputError(Problem("values", "[]", "must contain at least one value"))
    if not (isinstance(initial_conditions, int) and 1 <= initial_conditions <= 16):
        raise InputError(Problem("initial_conditions", initial_conditions, "must be an integer in [1, 16]"))
    options = options or ModelOptions()
    if shared_mesh and options.mesh_load_N is None:
        from ..mesh.stiffness import nominal_normal_load_N
        options = options.updated(mesh_load_N=nominal_normal_load_N(design))
    key = resolve(param)
    designs = _designs(design, key, values)
    models, kept, failed = [], [], []
    warm = WarmStarts()
    bar = None
    if progress and len(values) > 1:
        from tqdm import tqdm
        bar = tqdm(total=len(values), unit="model", desc="models")
    for v, d in zip(values, designs):
        try:
            models.append(build_model(d, options=options, warm=warm))
            kept.append(v)
        except WebgearError as err:  # one impossible point (no static state, ...) must not sink the sweep
            failed.append((v, str(err).splitlines()[0]))
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()
    if not models:
        raise InputError([Problem(f"{param}", v, msg) for v, msg in failed], context="sweep: no value could be run")
    values = kept
    rng = np.random.default_rng(seed)
    items, vals, ics, starts = [], [], [], []
    for v, m in zip(values, models):
        for k in range(initial_conditions):
            items.append(m)
            vals.append(v)
            ics.append(k)
            starts.append(perturbed_start(m, k, rng, settings=settings) if initial_conditions > 1 else None)
    initial = None
    if initial_conditions > 1:
        initial = (np.array(starts), np.zeros(len(items)))
    labels = [f"{param}={v}" + (f" ic={k}" if initial_conditions > 1 else "") for v, k in zip(vals, ics)]
    r = solve(items, settings, initial=initial, labels=labels, chunk=chunk, progress=progress, checkpoint=checkpoint)
    return SweepResult(param, key, vals, np.array(ics), r, failed)


def material_comparison(design: Design, materials: Sequence[str] = MATERIALS, *, options: ModelOptions | None = None,
                        settings: SolverSettings | None = None, pinion_axial_N_per_m: float | None = None,
                        progress: bool = False) -> SweepResult:
    """Seed Fig. 10 / Table 3: every ring material at the design's operating point. With
    ``pinion_axial_N_per_m`` the pinion is located axially with that stiffness (on each half)
    instead of floating on its thrust films."""
    arguments.design(design)
    materials = arguments.values(materials, "materials")
    d = design
    if pinion_axial_N_per_m is not None:
        d = design.updated({"bearing.pinion_axial": {"stiffness_N_per_m": float(pinion_axial_N_per_m)}})
    return sweep(d, "ring_material", list(materials), options=options, settings=settings, progress=progress)
