"""The axial load-sharing path against the full model's static solve.

Reference: the closed forms of ``webgear.physics.axial`` (the common mode of each member is held by
its supports alone, so the pinion's mean axial position is F_net / (2 k_p) and the gear rims'
is F_net / 2 (1/k_w + 1/k_r)). The full model assembles the same springs with the meshes,
grooves, rings and bearings in its 26-DOF statics; agreement to 1e-9 relative shows the
assembly adds no other axial path. Tolerance 1e-9: the static solve's round-off level.
"""

import dataclasses
import math

import pytest
from numpy.testing import assert_allclose

from webgear.physics.axial import axial_compliance
from webgear.physics.design import AxialSupport
from webgear.physics.dynamics import dofs
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.settings import ModelOptions


def _located(design, k_pinion_N_per_m):
    bearing = dataclasses.replace(design.bearing, pinion_axial=AxialSupport(stiffness_N_per_m=k_pinion_N_per_m))
    return dataclasses.replace(design, bearing=bearing)


def _net_axial_N(model, nodes):
    """Axial force of both meshes on the given nodes, N (generalised force -F dδ/dz)."""
    return -sum(f * sum(line.h[dofs.dof(n, "z")] for n in nodes)
                for f, line in zip(model.static["mesh_forces_N"], model.meshes))


@pytest.mark.parametrize("material", ["rigid", "beryllium_copper", "spring_steel"])
def test_common_mode_axial_motion_matches_the_support_compliances(ref, material):
    d = _located(ref.updated({"ring.material": material}), 2.0e8)
    m = build_model(d, options=ModelOptions(mesh="constant"))
    q, D = m.q_static, dofs.dof
    c = axial_compliance(d)
    f_p = _net_axial_N(m, ("p1", "p2"))
    f_g = _net_axial_N(m, ("g1", "g2"))
    # a groove-torsion load difference of ~15 % gives a net axial force of ~170 N
    assert abs(f_p) > 50.0
    assert_allclose(f_g, -f_p, rtol=1e-9)  # the meshes exert equal and opposite axial forces
    assert_allclose(0.5 * (q[D("p1", "z")] + q[D("p2", "z")]), f_p * c.pinion_m_per_N, rtol=1e-9)
    assert_allclose(0.5 * (q[D("eg1", "z")] + q[D("eg2", "z")]), f_g * c.gear_support_m_per_N, rtol=1e-9)
    assert_allclose(0.5 * (q[D("g1", "z")] + q[D("g2", "z")]), f_g * c.gear_m_per_N, rtol=1e-9)


def test_gear_support_dominates_with_a_stiff_pinion_location(ref):
    """The pinion located at 1e9 N/m per half and the webs at 1e8 N/m each (rigid ring): the
    gear's support holds 1/(2e8) of the 1/(2e9) + 1/(2e8) m/N, 10/11 = 0.909 (hand value)."""
    c = axial_compliance(_located(ref.updated({"ring.material": "rigid"}), 1.0e9))
    assert_allclose(c.share("gear_support"), 10 / 11, rtol=1e-12)
    assert c.share("gear_ring") == 0.0


def test_a_floating_pinion_takes_all_of_the_compliance(ref):
    c = axial_compliance(ref)
    assert math.isinf(c.pinion_m_per_N)
    assert c.share("pinion") == 1.0 and c.share("gear_support") == 0.0
