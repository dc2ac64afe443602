"""Adapters between the dynamics and the component models it is built from.

The model asks three things of the outside world, each through one function here, so the
component behind it can be swapped (``ModelOptions.mesh`` / ``.bearing``):

* ``mesh_halves(design, options)`` -> two ``MeshHalf`` records (stiffness and transmission
  error along the normal line of action as functions of the mesh phase): the loaded tooth
  contact analysis of ``webgear.physics.mesh.stiffness`` ("ltca"), or the closed forms of
  ``analytic_mesh`` ("contact_line", "constant"). With the time-varying spring the mesh force
  is k(t) f(delta - e(t)) with e the *unloaded* transmission error delta_0(t) (zero for perfect
  involutes): at the static solution delta = delta_LTE(t) it carries the nominal load; the
  loaded TE would count the tooth deflection twice (``docs/mesh.md``).
* ``journal_state(...)`` -> ``BearingState``: eccentricity, attitude and the 2x2 stiffness and
  damping of a journal bearing at its static load and speed in the global frame: the Reynolds
  solver of ``webgear.physics.bearing.journal`` ("reynolds", optionally with any ``BearingModel``, e.g. a
  surrogate, passed as the setting), the closed-form short bearing ("short"), or fixed matrices
  (``LinearBearing``).
* ``thrust_film(design)`` -> ``ThrustFilm``: the squeeze-film thrust plate of seed Eq. 23 in the
  form W(h, dh/dt) = D0 (h0 / h)^3 dh/dt + W_p, which the integrator evaluates at every step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from ..bearing.analytic import ShortBearing
from ..bearing.protocol import BearingModel
from ..errors import InputError, Problem
from .analytic_mesh import MeshHalf, analytic_mesh

if TYPE_CHECKING:
    from ..bearing.warm import WarmStarts
    from ..mesh.geometry import HelicalGeometry
    from ..design import Design
    from .settings import ModelOptions


# --- mesh -----------------------------------------------------------------------------------

def mesh_halves(design: Design, options: ModelOptions, geometry: HelicalGeometry | None = None
                ) -> tuple[MeshHalf, MeshHalf]:
    """The mesh of both halves as the model options ask (see module docstring); ``geometry``: the
    pair's ``helical_geometry`` when the caller has it (the closed forms reuse it)."""
    choice = options.mesh
    if isinstance(choice, str) and choice in ("constant", "contact_line"):
        return analytic_mesh(design, choice, options.mesh_km_N_per_m, geometry)
    if choice != "ltca":
        raise InputError(Problem("options.mesh", choice, "must be 'ltca', 'contact_line' or 'constant'"))
    from ..mesh.stiffness import mesh_excitation
    hm = mesh_excitation(design, n_harmonics=options.n_harmonics, positions=options.mesh_positions,
                         load_N=options.mesh_load_N, reuse=options.mesh_reuse, geometry=geometry)
    return tuple(MeshHalf(float(h.km_N_per_m), h.stiffness, h.unloaded_te, float(h.unloaded_te_mean_m), "ltca")
                 for h in hm.halves)


# --- journal bearings -----------------------------------------------------------------------

@dataclass(frozen=True)
class LinearBearing:
    """Fixed journal-bearing matrices (global frame, x horizontal, y vertical), used for all four
    journals: force on the journal F = -K q - C dq/dt. N/m and N s/m."""

    K_N_per_m: tuple[tuple[float, float], tuple[float, float]]
    C_Ns_per_m: tuple[tuple[float, float], tuple[float, float]]


@dataclass(frozen=True)
class BearingState:
    """A journal bearing at its static operating point, global frame.

    ``load_N``/``load_angle_rad``: the static load the journal puts on the film, its angle from
    +X toward +Y (the model's frame; ``webgear.physics.bearing.frames`` measures it from straight down).
    ``offset_m``: journal centre from the bearing centre (eccentricity vector).
    ``K``/``C``: 2x2, N/m and N s/m, force on the journal F = -K q - C dq/dt.
    """

    load_N: float
    load_angle_rad: float
    eccentricity: float
    attitude_rad: float
    offset_m: np.ndarray
    K: np.ndarray
    C: np.ndarray
    clearance_m: float
    source: str


def journal_state(design: Design, options: ModelOptions, load_N: float, load_angle_rad: float, speed_rad_s: float,
                  rotation: int, warm: WarmStarts | None = None) -> BearingState:
    """The bearing of ``design`` under a static load (N, direction rad from +X toward +Y) at a
    speed (rad/s), rotating counter-clockwise (+1) or clockwise (-1) seen from +Z. ``warm``: the
    caller's ``webgear.physics.bearing.warm.WarmStarts`` for the Reynolds solver (None: a cold solve)."""
    jb = design.bearing.journal
    choice = options.bearing
    c = jb.radial_clearance_m
    if isinstance(choice, LinearBearing):
        return BearingState(load_N, load_angle_rad, float("nan"), float("nan"), np.zeros(2),
                            np.array(choice.K_N_per_m, float), np.array(choice.C_Ns_per_m, float), c, "linear")
    if choice == "reynolds":
        model = None
    elif choice == "short":
        model = ShortBearing()
    elif isinstance(choice, str):
        raise InputError(Problem("options.bearing", choice, "must be 'reynolds', 'short', a BearingModel object "
                                 "(e.g. a trained surrogate, passed itself: physics does not import surrogates) "
                                 "or a LinearBearing"))
    elif isinstance(choice, BearingModel):
        model = choice
    else:
        raise InputError(Problem("options.bearing", type(choice).__name__, "must follow the BearingModel "
                                 "protocol (name, dimensionless(ld, eccentricity, cavitation))"))
    from ..bearing.journal import journal_coefficients
    bc = journal_coefficients(*journal_query(design, load_N, load_angle_rad, speed_rad_s, rotation), model=model,
                              warm=warm if model is None else None)
    return bearing_state(design, load_N, load_angle_rad, bc)


def journal_query(design: Design, load_N: float, load_angle_rad: float, speed_rad_s: float, rotation: int) -> tuple:
    """``journal_coefficients``' arguments (bearing, load N, speed rpm, load direction, rotation) for
    ``journal_state``'s: ``webgear.physics.bearing.frames`` measures the load direction from straight
    down (a = angle + pi/2)."""
    return (design.bearing.journal, load_N, speed_rad_s * 60 / (2 * math.pi), load_angle_rad + 0.5 * math.pi,
            rotation)


def bearing_state(design: Design, load_N: float, load_angle_rad: float, bc) -> BearingState:
    """The ``BearingState`` of ``journal_coefficients``' answer ``bc`` for ``journal_state``'s load."""
    return BearingState(load_N, load_angle_rad, float(bc.eccentricity), float(bc.attitude_rad),
                        np.asarray(bc.journal_position_m, float), np.asarray(bc.K_N_per_m, float),
                        np.asarray(bc.C_Ns_per_m, float), design.bearing.journal.radial_clearance_m, bc.model)


# --- thrust plates --------------------------------------------------------------------------

@dataclass(frozen=True)
class ThrustFilm:
    """Squeeze film of one thrust plate: W(h, dh/dt) = D0 (h0/h)^3 dh/dt + W_p, W > 0 pushing the
    plate and the pinion apart. h0 m, D0 = -B(h0) N s/m (an opening film pulls), W_p N."""

    h0_m: float
    D0_Ns_per_m: float
    supply_force_N: float


def thrust_film(design: Design) -> ThrustFilm:
    """The pinion thrust plate of ``design`` at its nominal film (``webgear.physics.bearing.thrust``).

    Seed Eq. 23 is W = W_s - B(h) dh/dt with B proportional to h^-3, so the two numbers at h0
    give W at every film; ``test_dynamics_components`` checks the kernel's form against
    ``squeeze_film_force``."""
    from ..bearing.thrust import squeeze_film_damping, supply_force
    plate, mu = design.bearing.thrust, design.bearing.journal.viscosity_Pa_s
    return ThrustFilm(plate.film_m, -float(squeeze_film_damping(plate, mu, plate.film_m)), float(supply_force(plate)))
