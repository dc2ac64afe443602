"""Bad design input: each kind of mistake gets its own error naming key, value, unit, allowed."""

import copy
import tomllib

import pytest

from webgear.physics.design import Design, ElasticRing, reference_design
from webgear.physics.errors import DesignError, InputError


@pytest.fixture
def raw():
    return copy.deepcopy(tomllib.loads(reference_design().to_toml()))


def _errors(data):
    with pytest.raises(DesignError) as info:
        Design.from_dict(data)
    return info.value.problems


def _one(data, field):
    probs = _errors(data)
    assert [p.field for p in probs] == [field], probs
    return probs[0]


def test_unknown_key_suggests_nearest(raw):
    raw["ring"]["thicknes_m"] = raw["ring"].pop("thickness_m")
    probs = _errors(raw)
    fields = {p.field: p for p in probs}
    assert "did you mean 'thickness_m'" in fields["ring.thicknes_m"].hint
    assert "ring.thickness_m" in fields  # and the real key is reported missing


def test_unknown_section_suggests(raw):
    raw["bearings"] = raw.pop("bearing")
    fields = {p.field: p for p in _errors(raw)}
    assert "did you mean 'bearing'" in fields["bearings"].hint


def test_missing_key(raw):
    del raw["operating"]["speed_rpm"]
    p = _one(raw, "operating.speed_rpm")
    assert "required" in p.allowed and p.unit == "rpm"


def test_wrong_type_string_for_number(raw):
    raw["gear_pair"]["face_width_m"] = "20 mm"
    p = _one(raw, "gear_pair.face_width_m")
    assert p.allowed == "must be a number" and p.unit == "m"


def test_bool_is_not_a_number(raw):
    raw["web"]["mass_factor"] = True
    assert _one(raw, "web.mass_factor").allowed == "must be a number"


def test_float_for_integer(raw):
    raw["gear_pair"]["teeth_pinion"] = 25.0
    assert "integer" in _one(raw, "gear_pair.teeth_pinion").allowed


def test_negative_and_zero_lengths(raw):
    raw["ring"]["length_m"] = -0.015
    raw["groove"]["pinion"]["length_m"] = 0.0
    fields = {p.field: p for p in _errors(raw)}
    assert fields["ring.length_m"].allowed == "must be > 0" and fields["ring.length_m"].value == -0.015
    assert fields["groove.pinion.length_m"].allowed == "must be > 0"


def test_ring_must_fit_inside_rim(raw):
    raw["ring"]["thickness_m"] = 0.011  # outer diameter 71.6 mm > gear root circle 70.03 mm
    p = _one(raw, "ring.thickness_m")
    assert "fit inside the rim" in p.allowed and "70.030" in p.allowed


def test_groove_wider_than_root_circle(raw):
    raw["groove"]["pinion"]["diameter_m"] = 0.052  # pinion root circle 50.17 mm
    p = _one(raw, "groove.pinion.diameter_m")
    assert "root diameter 50.169" in p.allowed


def test_bore_not_below_diameter(raw):
    raw["groove"]["gear"]["bore_m"] = 0.050
    assert "must be < diameter_m" in _one(raw, "groove.gear.bore_m").allowed


def test_unknown_material_lists_choices(raw):
    raw["ring"]["material"] = "silicon_rubber"
    p = _one(raw, "ring.material")
    assert "silicone_rubber" in p.allowed and "rigid" in p.allowed


def test_out_of_range_angle_and_fraction(raw):
    raw["ring"]["cone_angle_deg"] = 45.0
    raw["operating"]["input_fluctuation"] = 1.5
    fields = {p.field: p for p in _errors(raw)}
    assert fields["ring.cone_angle_deg"].unit == "deg" and "[0, 30)" in fields["ring.cone_angle_deg"].allowed
    assert "[0, 1)" in fields["operating.input_fluctuation"].allowed


def test_thrust_radii_order(raw):
    raw["bearing"]["thrust"]["outer_radius_m"] = 0.015
    assert "must exceed inner_radius_m" in _one(raw, "bearing.thrust.outer_radius_m").allowed


def test_undercut_pinion(raw):
    raw["gear_pair"]["teeth_pinion"] = 10
    raw["groove"]["pinion"]["diameter_m"] = 0.015
    raw["bearing"]["journal"]["diameter_m"] = 0.015
    raw["bearing"]["thrust"]["inner_radius_m"] = 0.010
    fields = {p.field: p for p in _errors(raw)}
    # a 10-tooth pinion undercuts and, with the unmodified gear addendum, also interferes
    assert "undercuts the pinion (z = 10): need x >= 0.2338" in fields["gear_pair.profile_shift_pinion"].allowed
    assert "interference" in fields["gear_pair.addendum_coef"].allowed


def test_material_with_three_moduli(raw):
    raw["materials"] = {"mine": {"density_kg_per_m3": 1000.0, "youngs_modulus_Pa": 1e7, "shear_modulus_Pa": 3e6,
                                 "poisson_ratio": 0.4, "allowable_shear_stress_Pa": 1e6}}
    raw["ring"]["material"] = "mine"
    probs = _errors(raw)
    assert any("exactly two" in p.allowed for p in probs)


def test_several_errors_reported_together(raw):
    raw["ring"]["length_m"] = -1.0
    raw["web"]["mass_kg"] = 0.0
    raw["gear_pair"]["helix_angle_dg"] = 25.0
    raw["shafts"]["damping_ratio"] = "low"
    probs = _errors(raw)
    assert len(probs) >= 4
    text = str(DesignError(probs))
    assert "ring.length_m = -1.0 m: must be > 0" in text


def test_not_valid_toml(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text("[ring\nmaterial = 3")
    with pytest.raises(InputError, match="is not valid TOML"):
        Design.from_toml(f)


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="must be an existing TOML file"):
        Design.from_toml(tmp_path / "nope.toml")


def test_direct_construction_is_validated():
    with pytest.raises(DesignError, match="thickness_m = 0.0 m: must be > 0"):
        ElasticRing("silicone_rubber", 0.015, 0.048, 0.0, 3.0, 1.4)


def test_updated_unknown_section(ref):
    with pytest.raises(DesignError, match="'rings' is not a section"):
        ref.updated({"rings.material.x": 1})
