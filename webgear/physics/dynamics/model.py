"""Assembly of the 26-DOF model of the elastic-web herringbone pair (seed Eq. 2-11, 34-35).

``build_model(design, operating, options)`` returns a ``Model``: the diagonal mass matrix,
the linear stiffness K0 and damping C0 (bearings, relief grooves, rings, shafts, axial
supports), the constant forces f0, the two mesh lines (direction, mean stiffness, damping,
backlash, stiffness and transmission error as functions of the mesh phase), the spline stops,
the thrust films, the torques, the static state and the bearings' operating points. DOF order
and signs: ``webgear.physics.dynamics.dofs``.

The model is an assembly of elements (``webgear.physics.dynamics.elements``, one record per
kind): ``build_model`` computes the design's derived geometry once (``helical_geometry``), makes
the elements below, stamps the linear ones into K0 and C0 in a fixed order (grooves, rings,
shafts, axial supports; the journals last, at their static loads), and keeps the list
(``Model.elements``; ``Model.meshes``, ``.splines``, ... are its kinds). The statics, ``modal``,
``harmonic``, ``statics_batch`` and the integrator's plan read that list.

Element by element (i = 1, 2):

* mesh i: F_i = k_i(t) f(delta_i - e_i(t)) + c_m d(delta_i)/dt, f the dead zone of half the
  backlash, generalised force -F_i d(delta_i)/dq. e_i is the unloaded separation: the tooth
  contact's unloaded TE plus the design's errors (``Errors``): e_2 -= timing_error_m, and on
  both meshes the runouts a_p sin(w_in t + p_p) + a_g sin(w_out t + p_g). The statics and the
  integrator use the same e_i (its mean in statics: the runouts have none). c_m = 2 zeta_m sqrt(k_m m_eq) with
  m_eq = 1 / ((r_bp cos beta_b)^2 / I_p + (r_bg cos beta_b)^2 / I_rim): the torsional
  equivalent mass of the pinion half and its rim along the normal line of action (the seed's
  M_p1g1 / cos^2 beta_b).
* journal bearings on p1, p2, eg1, eg2 (x, y): full 2x2 K and C at each bearing's static load
  and running speed (pinion: input speed, counter-clockwise; webs: gear speed, clockwise). The
  translations of a journal are measured from its static position in the bearing, so each
  bearing also carries its static reaction as a constant force (in f0): the static state is an
  exact equilibrium of the dynamic equations and the bearing loads follow from the statics
  without iteration (``statics``).
* pinion end play (``bearing.pinion_endplay``, optional, with ``pinion_axial``): on z_p1 and z_p2 a
  stop to the ground that adds k_e (|z| - c) sign(z) beyond the clearance c (``AxialStop``).
* pinion axial: two squeeze-film thrust plates, one at the outer face of each pinion half
  (p1 at -Z, p2 at +Z), film h = h0 + z_p1 and h0 - z_p2, force W(h, dh/dt) (nonlinear, in the
  integrator); or ``bearing.pinion_axial``: a linear spring-damper on z_p1 and on z_p2.
  Webs: ``bearing.web_axial`` on z_eg1 and z_eg2 (each), c = 2 zeta sqrt(k m_web).
* relief grooves p1-p2 and eg1-eg2: torsion, lateral (x and y) and axial springs and dampers
  from ``webgear.physics.groove``.
* rings g_i-eg_i: torsion, bending (x and y) and axial from ``webgear.physics.ring``/``ring_summary``;
  in torsion a spline stop adds k_s (|w| - w_c) sign(w) beyond the wind-up w = theta_g - theta_eg
  reaches w_c = spline_engage_load_ratio * T_ring / k_ring (T_ring = half the output torque).
  ``ring.material = "rigid"`` joins rim and web into one body (no ring element, no spline).
* input shaft theta_in - theta_p1 and output shaft theta_eg2 - theta_out: torsion springs with
  c = 2 zeta sqrt(k I_red), I_red the reduced inertia of the two disks joined.
* torques: T_in = T_m1 (1 + bd1 sin(w_in t)) on theta_in (Eq. 34) and
  T_out = T_m1 (z2 / z1) (1 + bd2 sin(m b w_out t)) on theta_out. Eq. 35 prints z1/z2; the
  mean torques of a reducer balance (no net torque on the free rotation) only with z2/z1,
  which is what is used (``test_dynamics_model`` checks the balance).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from ..bearing.warm import WarmStarts
from ..bodies import Body, gear_rim, pinion_half, reduced, web_node
from ..errors import InputError, Problem
from ..groove import groove_damping, groove_stiffness
from ..fit import known_geometry
from ..mesh.geometry import helical_geometry
from ..ring import ring_damping, ring_stiffness
from ..summary import design_torques
from . import dofs
from .analytic_mesh import MeshHalf
from .components import BearingState, ThrustFilm, journal_state, mesh_halves, thrust_film
from .elements import AxialStop, ExternalLoad, Journal, MeshLine, SplineStop, Spring, ThrustPlate, of_kind
from .statics import StaticState
from .settings import ModelOptions

if TYPE_CHECKING:
    from ..design import Design, Operating

DEFAULT_SPLINE_STIFFNESS_NM_PER_RAD = 2.0e6
"""Used when ``ring.spline_stiffness_Nm_per_rad`` is not given; see ``ElasticRing``."""


@dataclass(frozen=True)
class Model:
    """The assembled model of one design at one operating point (see module docstring): a
    frozen record, made only by ``build_model``. SI units (angular speeds in rad/s); the arrays
    M (diagonal masses and inertias, kg or kg m^2), K0, C0 and f0 are in the units of the DOFs
    of ``dofs`` (N/m, N m/rad, ...), and are not to be changed in place."""

    design: Design
    operating: Operating
    options: ModelOptions
    M: np.ndarray
    K0: np.ndarray
    C0: np.ndarray
    f0: np.ndarray
    elements: tuple
    ring_k_Nm_per_rad: float
    ring_c_Nms_per_rad: float
    alias: np.ndarray
    phi: np.ndarray
    torque_in_Nm: float
    torque_out_Nm: float
    input_fluctuation: float
    output_fluctuation: float
    omega_in_rad_per_s: float
    omega_out_rad_per_s: float
    omega_out_fluct_rad_per_s: float
    omega_mesh_rad_per_s: float
    F_static_N: float
    base_radii_m: tuple[float, float]
    runout: tuple[tuple[float, float, float], ...]   # (amplitude m, w rad/s, phase rad) on both meshes
    q_static: np.ndarray
    static: StaticState | None
    bearings: dict[str, BearingState]

    @cached_property
    def meshes(self) -> tuple[MeshLine, ...]:
        """The mesh lines (``MeshLine``, one per helical half), in assembly order."""
        return of_kind(self.elements, MeshLine)

    @cached_property
    def splines(self) -> tuple[SplineStop, ...]:
        """The rings' spline stops (``SplineStop``; none for a rigid ring or with the spline option off)."""
        return of_kind(self.elements, SplineStop)

    @cached_property
    def axial_stops(self) -> tuple[AxialStop, ...]:
        """The located pinion's end-play stops (``AxialStop``; none without ``bearing.pinion_endplay``)."""
        return of_kind(self.elements, AxialStop)

    @cached_property
    def switching(self) -> tuple:
        """The piecewise-linear elements, in the order the statics iterate them: the meshes, the
        spline stops, the axial stops."""
        return self.meshes + self.splines + self.axial_stops

    @cached_property
    def springs(self) -> tuple[Spring, ...]:
        """The linear spring-dampers (``Spring``): grooves, rings, shafts, axial supports."""
        return of_kind(self.elements, Spring)

    @cached_property
    def thrust_plates(self) -> tuple[ThrustPlate, ...]:
        """The floating pinion's squeeze-film thrust plates (``ThrustPlate``; none for a located pinion)."""
        return of_kind(self.elements, ThrustPlate)

    @cached_property
    def journals(self) -> tuple[Journal, ...]:
        """The journal bearings (``Journal``) at their static operating points."""
        return of_kind(self.elements, Journal)

    @cached_property
    def loads(self) -> tuple[ExternalLoad, ...]:
        """The external torques (``ExternalLoad``) with their harmonics."""
        return of_kind(self.elements, ExternalLoad)

    @cached_property
    def thrust(self) -> ThrustFilm | None:
        """The thrust plates' film model (None: a located pinion)."""
        plates = self.thrust_plates
        return plates[0].film if plates else None

    @cached_property
    def ring_springs(self) -> tuple[Spring, ...]:
        """The rings' torsion springs g_i-eg_i (none for a rigid ring), whose torque the kernel reads."""
        return tuple(e for e in self.springs if e.name.startswith("ring.") and e.name.endswith(".theta"))

    @property
    def mesh_period_s(self) -> float:
        """The mesh period 2 pi / omega_mesh, s."""
        return 2 * math.pi / self.omega_mesh_rad_per_s

    @property
    def rigid_ring(self) -> bool:
        """Whether the rim and web are joined rigidly (the ring's material is ``rigid``)."""
        return self.design.ring_material is None

    def common_period_mesh_cycles(self, max_cycles: int = 1000) -> int | None:
        """Period of the combined forcing in mesh cycles (1 without torque fluctuation or runout),
        or None when it exceeds ``max_cycles``."""
        from .excitation import common_period
        return common_period(self, max_cycles)

    @property
    def forcing_period(self):
        """The period of the combined forcing and its parts (``excitation.ForcingPeriod``)."""
        from .excitation import model_forcing_period
        return model_forcing_period(self)


def _masses(design, g) -> tuple[Body, Body, Body]:
    return pinion_half(design, g), gear_rim(design, g), web_node(design)


def _check_operating(op) -> None:
    from ..design import Operating
    if not isinstance(op, Operating):
        raise InputError(Problem("operating", type(op).__name__, "must be a webgear.physics.design.Operating"))


def build_model(design: Design, operating: Operating | None = None, options: ModelOptions | None = None,
                warm: WarmStarts | None = None, mesh: tuple[MeshHalf, MeshHalf] | None = None) -> Model:
    """Assemble the model of ``design`` at ``operating`` (default: the design's own operating point)
    with the model choices ``options`` (default ``ModelOptions()``; solver settings go to ``solve``).
    ``warm``: a ``webgear.physics.bearing.warm.WarmStarts`` the caller owns (e.g. one per sweep) for the
    Reynolds bearings; None: a fresh one for this build alone, so the model depends on its inputs
    alone. ``mesh``: both halves' mesh (``analytic_mesh.MeshHalf``) when the caller has them, e.g. from a
    ``webgear.physics.mesh.harmonics_table.MeshHarmonicsTable``; None: as ``options.mesh`` asks (the LTCA)."""
    from .. import arguments
    from ..design import Operating
    arguments.design(design)
    arguments.instance(operating, Operating, "operating")
    options = arguments.instance(options, ModelOptions, "options") or ModelOptions()
    arguments.instance(warm, WarmStarts, "warm")
    if mesh is not None and not (isinstance(mesh, tuple) and len(mesh) == 2
                                 and all(isinstance(h, MeshHalf) for h in mesh)):
        raise InputError(Problem("mesh", type(mesh).__name__, "must be two MeshHalf records (one per helical half)"))
    op = design.operating if operating is None else operating
    _check_operating(op)
    g = helical_geometry(design.gear_pair)
    if op is not design.operating:
        with known_geometry(design.gear_pair, g):   # the new design's check takes the same gear pair's g
            design = design.updated({f"operating.{k}": v for k, v in op.to_dict().items()})
    statics = static_model(design, options, g, mesh)
    # without the caller's WarmStarts the four journals share a fresh one: each starts from the
    # equilibria of those solved before it in this build (a third faster for the reference),
    # and the model still depends on its inputs alone
    warm = WarmStarts() if warm is None else warm
    return with_journals(statics, journals_of(statics, warm))


def static_model(design: Design, options: ModelOptions, g, mesh: tuple[MeshHalf, MeshHalf] | None = None) -> Model:
    """``build_model``'s model before the journals: every other element, the linear part and the
    static state (``statics.solve_statics``), for a checked ``design`` at its own operating point
    with its geometry ``g`` (``helical_geometry``, computed once per build) and the ``mesh`` halves
    (None: as ``options.mesh`` asks). ``with_journals`` finishes it."""
    from .statics import solve_statics
    op = design.operating
    gp = design.gear_pair
    pin, rim, web = _masses(design, g)
    sh = design.shafts
    rigid = design.ring_material is None
    D = dofs.dof
    n = dofs.NDOF

    M = np.zeros(n)
    M[dofs.IN], M[dofs.OUT] = sh.input_inertia_kgm2, sh.output_inertia_kgm2
    for node, body in (("p1", pin), ("p2", pin), ("g1", rim), ("g2", rim), ("eg1", web), ("eg2", web)):
        for a in ("x", "y", "z"):
            M[D(node, a)] = body.mass_kg
        M[D(node, "theta")] = body.inertia_kgm2

    thrust = None if design.bearing.pinion_axial is not None else thrust_film(design)
    springs, splines, ring_k, ring_c = _springs(design, options, pin, rim, web)
    plates = () if thrust is None else (ThrustPlate(D("p1", "z"), 1.0, thrust), ThrustPlate(D("p2", "z"), -1.0, thrust))
    meshes = _mesh_lines(design, options, g, pin, rim, mesh)
    rbp, rbg = g.base_radius_pinion_m, g.base_radius_gear_m
    w_in = op.speed_rad_per_s
    ratio = gp.gear_ratio
    t_in = op.input_torque_Nm
    fl = options.fluctuations
    loads = (ExternalLoad(dofs.IN, t_in, t_in * op.input_fluctuation if fl else 0.0, w_in),
             ExternalLoad(dofs.OUT, t_in * ratio, t_in * ratio * op.output_fluctuation if fl else 0.0,
                          op.blade_harmonic * op.blades * w_in / ratio))
    ep = design.bearing.pinion_endplay
    stops = () if ep is None else tuple(AxialStop(D(node, "z"), ep.stiffness_N_per_m, ep.clearance_m)
                                        for node in ("p1", "p2"))
    elements = (*springs, *splines, *stops, *plates, *meshes, *loads)

    # the linear part, element by element in the assembly's order
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    for e in springs:
        e.stamp(K, C)
    f0 = np.zeros(n)
    for e in plates:
        f0[e.dof] += e.force(f0)[e.dof]

    alias = np.arange(n)
    if rigid:  # rim and web move as one body: every DOF of g_i is the DOF of eg_i
        for gi, ei in (("g1", "eg1"), ("g2", "eg2")):
            for ax in dofs.AXES:
                alias[D(gi, ax)] = D(ei, ax)
    phi = np.zeros(n)
    for node in dofs.PINION_SIDE:
        phi[D(node, "theta")] = 1.0
    for node in ("g1", "g2", "eg1", "eg2", "out"):
        phi[D(node, "theta")] = -rbp / rbg

    # statics and bearings need the assembled linear part: a draft record first, the final one
    # (with the static state and the journals' K, C and static reactions) once, at the end
    draft = Model(
        design=design, operating=op, options=options, M=M, K0=K, C0=C, f0=f0,
        elements=elements, ring_k_Nm_per_rad=ring_k, ring_c_Nms_per_rad=ring_c,
        alias=alias, phi=phi, torque_in_Nm=t_in, torque_out_Nm=t_in * ratio,
        input_fluctuation=op.input_fluctuation if fl else 0.0, output_fluctuation=op.output_fluctuation if fl else 0.0,
        omega_in_rad_per_s=w_in, omega_out_rad_per_s=w_in / ratio, omega_out_fluct_rad_per_s=op.blade_harmonic * op.blades * w_in / ratio,
        omega_mesh_rad_per_s=w_in * gp.teeth_pinion,
        F_static_N=0.5 * t_in / (rbp * math.cos(g.base_helix_angle_rad)),
        base_radii_m=(rbp, rbg), runout=runout_terms(gp.errors, w_in, w_in / ratio),
        q_static=np.zeros(n), static=None, bearings={})
    q, static = solve_statics(draft)
    return replace(draft, q_static=q, static=static)


def with_journals(model: Model, journals: tuple[Journal, ...]) -> Model:
    """``static_model``'s model with its journals (at the static loads it found) stamped into K0, C0
    and f0 and added to its elements: ``build_model``'s record."""
    n = dofs.NDOF
    K_b, C_b, f_b = np.zeros((n, n)), np.zeros((n, n)), np.zeros(n)
    for e in journals:
        e.stamp(K_b, C_b)
        e.stamp_force(f_b)
    return replace(model, K0=model.K0 + K_b, C0=model.C0 + C_b, f0=model.f0 + f_b,
                   elements=model.elements + journals, bearings={e.node: e.bearing for e in journals})


def _springs(design, options, pin: Body, rim: Body, web: Body
             ) -> tuple[list[Spring], list[SplineStop], float, float]:
    """The linear spring-dampers (relief grooves, rings, shafts, axial supports, in the order they
    are stamped), the spline stops, and the ring's torsional stiffness and damping."""
    D = dofs.dof
    sh = design.shafts
    out: list[Spring] = []
    # relief grooves (gear material)
    mat = design.gear_material
    for name, a, b, body in (("pinion", "p1", "p2", pin), ("gear", "eg1", "eg2", web)):
        k = groove_stiffness(getattr(design.groove, name), mat)
        c = groove_damping(k, mat.damping_ratio, reduced(body.mass_kg, body.mass_kg),
                           reduced(body.inertia_kgm2, body.inertia_kgm2))
        for ax, kk, cc in (("x", k.lateral_N_per_m, c.lateral_Ns_per_m), ("y", k.lateral_N_per_m, c.lateral_Ns_per_m),
                           ("z", k.axial_N_per_m, c.axial_Ns_per_m),
                           ("theta", k.torsional_Nm_per_rad, c.torsional_Nms_per_rad)):
            out.append(Spring(f"groove.{name}.{ax}", D(a, ax), D(b, ax), kk, cc))
    # rings
    ring_k = ring_c = 0.0
    splines: list[SplineStop] = []
    if design.ring_material is not None:
        rmat = design.ring_material
        rk = ring_stiffness(design.ring, rmat)
        rc = ring_damping(rk, rmat.damping_ratio, reduced(rim.mass_kg, web.mass_kg),
                          reduced(rim.inertia_kgm2, web.inertia_kgm2))
        ring_k, ring_c = rk.torsional_Nm_per_rad, rc.torsional_Nms_per_rad
        t_ring = design_torques(design)["ring_torque_Nm"]
        k_spline = spline_stiffness(design)
        for half, (gi, ei) in enumerate((("g1", "eg1"), ("g2", "eg2")), start=1):
            for ax, kk, cc in (("x", rk.bending_N_per_m, rc.bending_Ns_per_m), ("y", rk.bending_N_per_m, rc.bending_Ns_per_m),
                               ("z", rk.axial_N_per_m, rc.axial_Ns_per_m), ("theta", ring_k, ring_c)):
                out.append(Spring(f"ring.{half}.{ax}", D(gi, ax), D(ei, ax), kk, cc))
            if options.spline:
                clearance = design.ring.spline_engage_load_ratio * t_ring / ring_k
                splines.append(SplineStop(D(gi, "theta"), D(ei, "theta"), k_spline, clearance))
    # shafts
    for name, i, j, k, I_red in (("input", dofs.IN, D("p1", "theta"), sh.input_stiffness_Nm_per_rad,
                                  reduced(sh.input_inertia_kgm2, pin.inertia_kgm2)),
                                 ("output", D("eg2", "theta"), dofs.OUT, sh.output_stiffness_Nm_per_rad,
                                  reduced(web.inertia_kgm2, sh.output_inertia_kgm2))):
        out.append(Spring(f"shaft.{name}", i, j, k, 2 * sh.damping_ratio * math.sqrt(k * I_red)))
    # axial supports
    wa = design.bearing.web_axial
    for node in ("eg1", "eg2"):
        out.append(Spring(f"support.{node}.z", D(node, "z"), None, wa.stiffness_N_per_m,
                          2 * wa.damping_ratio * math.sqrt(wa.stiffness_N_per_m * web.mass_kg)))
    pa = design.bearing.pinion_axial
    if pa is not None:
        for node in ("p1", "p2"):
            out.append(Spring(f"support.{node}.z", D(node, "z"), None, pa.stiffness_N_per_m,
                              2 * pa.damping_ratio * math.sqrt(pa.stiffness_N_per_m * pin.mass_kg)))
    return out, splines, ring_k, ring_c


def spline_stiffness(design) -> float:
    """The spline stops' stiffness of ``design``, N m/rad (``ring.spline_stiffness_Nm_per_rad`` or the default)."""
    return getattr(design.ring, "spline_stiffness_Nm_per_rad", None) or DEFAULT_SPLINE_STIFFNESS_NM_PER_RAD


def _journal(model: Model, node: str, W: np.ndarray, w: float, rot: int, warm: WarmStarts) -> BearingState:
    """One journal's state; a static load its film cannot carry (the eccentricity ratio would
    pass 0.99) is a problem of the operating point, named by the key the user sets."""
    load = float(np.hypot(*W))
    try:
        return journal_state(model.design, model.options, load, float(math.atan2(W[1], W[0])), w, rot, warm)
    except InputError as err:
        op = model.operating
        fast = [p for p in err.problems if p.field == "speed_rpm"]
        if fast:
            raise InputError(Problem(
                "operating.speed_rpm", op.speed_rpm, f"is too fast for the journal bearings: bearing {node} at "
                f"{w * 60 / (2 * math.pi):.6g} rpm {fast[0].allowed.split(': ', 1)[-1]}", "rpm")) from None
        if not any(p.field == "load_N" for p in err.problems):
            raise
        raise InputError(Problem(
            "operating.speed_rpm", op.speed_rpm,
            f"is too slow for the journal bearings at {op.power_kW:g} kW: the static load of {load:.4g} N on "
            f"bearing {node} is more than its film carries at this speed (eccentricity ratio 0.99); raise the speed, "
            "lower operating.power_kW, or give a larger or more viscous bearing (bearing.journal)", "rpm",
            hint=err.problems[0].allowed)) from None


def _mesh_lines(design, options, g, pin: Body, rim: Body, mesh=None) -> tuple[MeshLine, MeshLine]:
    D = dofs.dof
    psi = g.working_pressure_angle_rad
    bb = g.base_helix_angle_rad
    rbp, rbg = g.base_radius_pinion_m, g.base_radius_gear_m
    halves = mesh_halves(design, options, g) if mesh is None else mesh
    gp = design.gear_pair
    out = []
    for i, (hand, half) in enumerate(zip((1.0, -1.0), halves), start=1):
        cb, sb = math.cos(bb), hand * math.sin(bb)
        h = np.zeros(dofs.NDOF)
        p, r = f"p{i}", f"g{i}"
        h[D(p, "x")], h[D(p, "y")], h[D(p, "z")], h[D(p, "theta")] = cb * math.sin(psi), cb * math.cos(psi), -sb, cb * rbp
        h[D(r, "x")], h[D(r, "y")], h[D(r, "z")], h[D(r, "theta")] = -cb * math.sin(psi), -cb * math.cos(psi), sb, cb * rbg
        m_eq = 1.0 / ((rbp * cb) ** 2 / pin.inertia_kgm2 + (rbg * cb) ** 2 / rim.inertia_kgm2)
        km = half.km_N_per_m
        out.append(MeshLine(h, km, 2 * gp.mesh_damping_ratio * math.sqrt(km * m_eq), 0.5 * gp.backlash_m, m_eq,
                            half, options.stiffness_variation, options.transmission_error,
                            error_m=-gp.errors.timing_error_m if i == 2 else 0.0))
    return out[0], out[1]


def runout_terms(errors, w_pinion: float, w_gear: float) -> tuple[tuple[float, float, float], ...]:
    """The runouts as separations a sin(w t + p) of both meshes: (a m, w rad/s, p rad) for each
    member with a runout (pinion at w_pinion, gear at w_gear, rad/s)."""
    out = []
    if errors.runout_pinion_m > 0:
        out.append((errors.runout_pinion_m, w_pinion, errors.runout_pinion_phase_rad))
    if errors.runout_gear_m > 0:
        out.append((errors.runout_gear_m, w_gear, errors.runout_gear_phase_rad))
    return tuple(out)


def journal_loads(model: Model) -> list[tuple[str, np.ndarray, float, int, tuple]]:
    """Each journal's static load on its film at the static state ``static_model`` found: (node, the
    bearing's reaction R on the journal N (2,), speed rad/s, rotation +-1, the key of its load; the
    halves of a floating pinion load their bearings alike and share one solution)."""
    speeds = {"p1": (model.omega_in_rad_per_s, 1), "p2": (model.omega_in_rad_per_s, 1),
              "eg1": (model.omega_out_rad_per_s, -1), "eg2": (model.omega_out_rad_per_s, -1)}
    out = []
    for node in dofs.JOURNALS:
        R = model.static["journal_reactions_N"][node]  # bearing force on the journal
        W = -R
        w, rot = speeds[node]
        out.append((node, R, w, rot, (round(float(np.hypot(*W)), 9), round(float(math.atan2(W[1], W[0])), 12), w, rot)))
    return out


def journals_of(model: Model, warm: WarmStarts | None = None, solved: dict | None = None) -> tuple[Journal, ...]:
    """The journal elements at the static loads found by ``solve_statics``: each bearing's
    coefficients and its static reaction (a constant force). ``solved``: the states of some load
    keys (``journal_loads``) the caller has already (a batched equilibrium)."""
    done: dict = dict(solved or {})
    out = []
    for node, R, w, rot, key in journal_loads(model):
        if key not in done:
            done[key] = _journal(model, node, -R, w, rot, warm)
        out.append(Journal(node, done[key], R))
    return tuple(out)
