"""The operating range the models support, from the design's own geometry (not from any one
design's numbers): checked with the design (``Design.__post_init__``, through ``fit_problems``),
so every entry point (a file, ``--set``, ``Design.updated``, a sweep value, an ``Operating``
given to ``evaluate``) refuses the same points with the same reason, before any work.

* Pitch-line speed v = omega_1 d_1 / 2 (d_1 = z_1 m_n / cos beta, the pinion's reference
  diameter) at most ``MAX_PITCH_LINE_SPEED_M_PER_S`` = 200 m/s: the fastest gears in service
  (turbo-compressor and turbine gear units, API 613 / AGMA 6011) run up to about 150-200 m/s;
  beyond it the rim's hoop stress and windage govern, which the model leaves out. An aerospace
  stage of 20,000 rpm with a 100 mm pinion runs at 105 m/s; the reference design at 8000 rpm at
  23 m/s.
* Pitch-line speed at least ``MIN_PITCH_LINE_SPEED_M_PER_S`` = 0.1 m/s: the journal bearings
  and thrust plates are hydrodynamic (seed Eq. 15-24), their film thickness grows with speed;
  at a crawl the films are thinner than the surfaces' roughness and no longer carry the load
  (mixed and boundary lubrication). The integrator's steps per mesh period also grow as 1/speed
  (the reference needs 34 at 8000 rpm, 2707 at 100 rpm).
* Nominal unit load U = F_t / (b m_n) of one half (F_t the tangential tooth force at the
  reference circle, b the half's face width) at most ``MAX_UNIT_LOAD_N_PER_MM2`` = 1000 N/mm^2:
  ISO 6336-3's nominal root stress is sigma_F0 = U Y_F Y_S Y_beta, about 3.5 U for these
  teeth, so U = 1000 N/mm^2 is 3500 MPa, above the tensile strength of any gear steel (about
  2000 MPa): the teeth would break, far outside the linear-elastic tooth model. Carburised
  aerospace gears run at U of 200-400 N/mm^2, industrial and marine ones at 20-150 N/mm^2.
  This bound is what a very low speed at full power breaks first (the torque grows as 1/n).
* Unit load at least ``MIN_UNIT_LOAD_N_PER_MM2`` = 1e-3 N/mm^2: the model is of a loaded mesh
  (its static state, mesh stiffness and bearing equilibria are found under the nominal load);
  below it the mesh force is smaller than the weight of the teeth and the static solution is
  lost in round-off.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from .errors import Problem

if TYPE_CHECKING:
    from .design import Design
    from .mesh.geometry import HelicalGeometry

MAX_PITCH_LINE_SPEED_M_PER_S = 200.0
MIN_PITCH_LINE_SPEED_M_PER_S = 0.1
MAX_UNIT_LOAD_N_PER_MM2 = 1000.0
MIN_UNIT_LOAD_N_PER_MM2 = 1e-3


def pitch_line_speed_m_per_s(d: Design, g: HelicalGeometry) -> float:
    """omega_1 d_1 / 2 at the design's input speed."""
    return d.operating.speed_rad_per_s * 0.5 * g.reference_diameter_pinion_m


def unit_load_N_per_mm2(d: Design, g: HelicalGeometry) -> float:
    """F_t / (b m_n) of one half, N/mm^2: the half's torque T_in / 2 at the reference radius."""
    ft = (d.operating.input_torque_Nm / 2.0) / (0.5 * g.reference_diameter_pinion_m)
    return ft / (d.gear_pair.face_width_m * d.gear_pair.normal_module_m) * 1e-6


def operating_problems(d: Design, g: HelicalGeometry) -> list[Problem]:
    """The operating point outside the range above: problems naming ``operating.speed_rpm``
    (the pitch-line speed) or ``operating.power_kW`` (the unit load), with the bound in that
    key's own unit."""
    op = d.operating
    out: list[Problem] = []
    v = pitch_line_speed_m_per_s(d, g)
    per_rpm = 2.0 * math.pi / 60.0 * 0.5 * g.reference_diameter_pinion_m  # m/s per rpm for this pinion
    if not math.isfinite(v) or v > MAX_PITCH_LINE_SPEED_M_PER_S:
        out.append(Problem("operating.speed_rpm", op.speed_rpm,
                           f"must be <= {MAX_PITCH_LINE_SPEED_M_PER_S / per_rpm:.6g} for this pinion: its pitch-line "
                           f"speed would be {v:.4g} m/s, above the {MAX_PITCH_LINE_SPEED_M_PER_S:g} m/s of the fastest "
                           "gears in service (docs/dynamics.md, 'Operating range')", "rpm"))
        return out  # the unit load at an impossible speed says nothing more
    if v < MIN_PITCH_LINE_SPEED_M_PER_S:
        out.append(Problem("operating.speed_rpm", op.speed_rpm,
                           f"must be >= {MIN_PITCH_LINE_SPEED_M_PER_S / per_rpm:.6g} for this pinion: its pitch-line "
                           f"speed would be {v:.4g} m/s, below the {MIN_PITCH_LINE_SPEED_M_PER_S:g} m/s at which the "
                           "hydrodynamic bearing films of the model still carry a load (docs/dynamics.md, "
                           "'Operating range')", "rpm"))
        return out
    u = unit_load_N_per_mm2(d, g)
    per_kw = u / op.power_kW
    if u > MAX_UNIT_LOAD_N_PER_MM2:
        out.append(Problem("operating.power_kW", op.power_kW,
                           f"must be <= {MAX_UNIT_LOAD_N_PER_MM2 / per_kw:.6g} at {op.speed_rpm:g} rpm for these teeth: "
                           f"their unit load F_t / (b m_n) would be {u:.4g} N/mm^2, above {MAX_UNIT_LOAD_N_PER_MM2:g} "
                           "N/mm^2 (a root stress above any gear steel's strength; docs/dynamics.md, "
                           "'Operating range')", "kW"))
    elif u < MIN_UNIT_LOAD_N_PER_MM2:
        out.append(Problem("operating.power_kW", op.power_kW,
                           f"must be >= {MIN_UNIT_LOAD_N_PER_MM2 / per_kw:.6g} at {op.speed_rpm:g} rpm for these teeth: "
                           f"their unit load F_t / (b m_n) would be {u:.4g} N/mm^2, below {MIN_UNIT_LOAD_N_PER_MM2:g} "
                           "N/mm^2 (the model is of a loaded mesh; docs/dynamics.md, 'Operating range')", "kW"))
    return out
