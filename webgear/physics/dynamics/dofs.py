"""The 26 degrees of freedom of the model, their order and every sign convention, in one place.

Order (index: name, unit)::

    0            theta_in                       input disk, rad
    1..4         x_p1, y_p1, z_p1, theta_p1     pinion half 1 (input end), m, m, m, rad
    5..8         x_p2, y_p2, z_p2, theta_p2     pinion half 2
    9..12        x_g1, y_g1, z_g1, theta_g1     gear rim of half 1
    13..16       x_g2, y_g2, z_g2, theta_g2     gear rim of half 2
    17..20       x_eg1 ... theta_eg1            elastic web node of half 1 (web + plate + ring)
    21..24       x_eg2 ... theta_eg2            elastic web node of half 2 (output side)
    25           theta_out                      output disk, rad

Frame and signs (seed Fig. 3-5, with the choices the seed leaves open made explicit):

* Global frame: X along the centre line from the pinion axis to the gear axis (the seed's
  gamma = 0; without gravity every choice of gamma gives the same dynamics, rotated), Y
  perpendicular to it in the transverse plane, Z along the axes from half 1 (input end) to
  half 2. x, y, z are translations of a node's centre from its static journal position (journal
  nodes) or from its undeformed position (all other nodes).
* Every theta is a rotation about +Z (right hand). The pinion runs at +Omega (counter-
  clockwise seen from +Z), the gear at -Omega z1/z2; the input torque T_in > 0 acts on
  theta_in, the load torque T_out > 0 on theta_out (it opposes the gear's negative rotation).
* Mesh i (i = 1, 2) compresses along its normal line of action by (seed Eq. 11)
      delta_i = cos(beta_b,i) [sin(psi) (x_pi - x_gi) + cos(psi) (y_pi - y_gi)
                                + r_bp theta_pi + r_bg theta_gi] - sin(beta_b,i) (z_pi - z_gi)
  with psi = alpha_wt (the seed's Eq. 1 for a counter-clockwise driving torque and gamma = 0),
  r_b the base radii and beta_b the base helix angle: the normal line of action lies in the
  plane of action at beta_b, so the projections use beta_b and the torque arms the base radii
  (the seed writes beta and r). beta_b,2 = -beta_b,1 (opposite hands). The generalised force
  of mesh i on the nodes is -F_i * d(delta_i)/dq (seed Eq. 2-5 have exactly this form).
* The rigid-body mode (free rotation of the whole train) is
      theta_in = theta_p1 = theta_p2 = 1,  theta_g* = theta_eg* = theta_out = -r_bp / r_bg,
  all translations 0; it is removed exactly (see ``model``).
"""

from __future__ import annotations

NDOF = 26

NODES = ("p1", "p2", "g1", "g2", "eg1", "eg2")
"""Nodes with four DOFs (x, y, z, theta), in order."""

AXES = ("x", "y", "z", "theta")

IN = 0
OUT = 25


def dof(node: str, axis: str) -> int:
    """Index of ``axis`` ('x', 'y', 'z' or 'theta') of ``node`` ('p1' ... 'eg2', or 'in'/'out')."""
    if node == "in":
        return IN
    if node == "out":
        return OUT
    return 1 + 4 * NODES.index(node) + AXES.index(axis)


def names() -> list[str]:
    """The 26 DOF names in order, e.g. ``'z_p1'``, ``'theta_out'``."""
    out = ["theta_in"]
    for n in NODES:
        out += [f"{a}_{n}" for a in AXES]
    return out + ["theta_out"]


def is_rotation(i: int) -> bool:
    """Whether DOF ``i`` is a rotation (theta of a node, or the input or output shaft)."""
    return i in (IN, OUT) or (i - 1) % 4 == 3


PINION_SIDE = ("in", "p1", "p2")
"""Nodes that turn with the pinion (rigid-body factor 1); the rest turn with the gear."""

JOURNALS = ("p1", "p2", "eg1", "eg2")
"""Nodes carried by a journal bearing in x and y."""
