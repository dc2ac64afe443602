"""A campaign space need not vary every ring, groove and web quantity: the web mass of a
candidate takes the base design's value for each one the space leaves out."""

import numpy as np
import pytest

import webgear
from webgear.optimize.evaluation import web_mass_kg
from webgear.physics.bodies import web_node

BASE = webgear.load_design("located")
KEYS = ["ring.length_m", "ring.min_aperture_m", "ring.thickness_m", "ring.cone_angle_deg",
        "groove.gear.diameter_m", "groove.gear.bore_m", "groove.gear.length_m", "web.mass_factor"]


def _columns(design):
    cols = {}
    for key in KEYS:
        node = design
        for part in key.split("."):
            node = getattr(node, part)
        cols[key] = np.array([node])
    cols["material.density_kg_per_m3"] = np.array([design.ring_material.rho])
    return cols


@pytest.mark.parametrize("left_out", KEYS + ["material.density_kg_per_m3"])
def test_a_column_the_space_leaves_out_is_the_base_value(left_out):
    """Against the dynamics' own web node (``webgear.physics.bodies.web_node``) of the base design and of a
    design whose other columns differ from it."""
    cols = _columns(BASE)
    del cols[left_out]
    assert web_mass_kg(BASE, cols)[0] == pytest.approx(web_node(BASE).mass_kg, rel=1e-12)
    other = BASE.updated({"ring.thickness_m": 0.004, "groove.gear.length_m": 0.02})
    cols = _columns(other)
    del cols[left_out]
    if left_out not in ("ring.thickness_m", "groove.gear.length_m"):
        assert web_mass_kg(BASE, cols)[0] == pytest.approx(web_node(other).mass_kg, rel=1e-12)
