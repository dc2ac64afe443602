"""Design files: the shipped reference, lossless TOML round trip, overrides."""

import tomllib

import pytest

from numpy.testing import assert_allclose

from webgear.physics.design import Design, load_design, reference_design
from webgear.physics.errors import DesignError


def test_reference_values(ref):
    # exactly the values of the shipped reference.toml
    assert ref.operating.power_kW == 100.0 and ref.operating.speed_rpm == 8000.0
    assert (ref.gear_pair.teeth_pinion, ref.gear_pair.teeth_gear) == (25, 34)
    assert_allclose([ref.groove.pinion.diameter_m, ref.groove.gear.diameter_m, ref.groove.gear.bore_m],
                    [0.030, 0.050, 0.020], rtol=0)
    assert ref.ring.material == "silicone_rubber"
    assert_allclose(ref.gear_pair.backlash_m, 60e-6, rtol=0)
    assert ref.bearing.pinion_axial is None


def test_round_trip_text_and_objects(ref, tmp_path):
    text = ref.to_toml()
    again = Design.from_dict(tomllib.loads(text))
    assert again == ref
    assert again.to_toml() == text  # idempotent text
    path = tmp_path / "d.toml"
    ref.to_toml(path)
    assert Design.from_toml(path) == ref


def test_round_trip_with_options(ref):
    d = ref.updated({"ring.material": "nbr", "gear_pair.rim_mass_kg": 0.3, "gear_pair.rim_inertia_kgm2": 2e-4,
                     "bearing.pinion_axial": {"stiffness_N_per_m": 5e7},
                     "gear_pair.modifications.crowning_m": 5e-6,
                     "materials": {"nbr": {"density_kg_per_m3": 1200.0, "shear_modulus_Pa": 1e6,
                                           "poisson_ratio": 0.49, "damping_ratio": 0.1,
                                           "allowable_shear_stress_Pa": 5e5}}})
    text = d.to_toml()
    back = Design.from_dict(tomllib.loads(text))
    assert back == d
    assert back.materials["nbr"].defined_by == ("shear_modulus_Pa", "poisson_ratio")
    assert "youngs_modulus_Pa" not in text  # written as defined, not with the derived modulus
    assert_allclose(back.ring_material.E, 2 * 1e6 * 1.49, rtol=1e-12)


def test_load_design_reference_keyword():
    assert load_design("reference") == reference_design()
    with pytest.raises(DesignError, match="design = None: must be a shipped design's name"):
        load_design(None)


def test_int_written_for_float_field_reads_back_as_float(ref):
    d = ref.updated({"operating.power_kW": 120})
    assert isinstance(d.operating.power_kW, float)
    assert Design.from_dict(tomllib.loads(d.to_toml())) == d


def test_round_trip_with_a_non_ascii_material_name(ref, tmp_path):
    # a bare TOML key may only hold A-Z a-z 0-9 _ -: "gummi_ö" must be written quoted
    d = ref.updated({"ring.material": "gummi_ö",
                     "materials": {"gummi_ö": {"density_kg_per_m3": 1100.0, "shear_modulus_Pa": 1.2e6,
                                               "poisson_ratio": 0.49, "damping_ratio": 0.1,
                                               "allowable_shear_stress_Pa": 5e5}}})
    path = tmp_path / "gummi.toml"
    d.to_toml(path)
    assert '"gummi_ö"' in path.read_text(encoding="utf-8")
    back = Design.from_toml(path)
    assert back == d and back.ring.material == "gummi_ö"
    assert back.ring_material.density_kg_per_m3 == 1100.0  # floats read back bit-identically
