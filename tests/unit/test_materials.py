"""Materials: E/G/nu consistency, exactly-two-moduli rule, user materials."""

import pytest
from numpy.testing import assert_allclose

from webgear.physics.errors import DesignError
from webgear.physics.materials import Material, builtin_materials, library, load_materials


@pytest.mark.parametrize("name", sorted(builtin_materials()))
def test_builtin_moduli_consistent(name):
    m = builtin_materials()[name]
    # isotropic identity G = E / (2 (1 + nu)); exact up to rounding (rtol 1e-12)
    assert_allclose(m.G, m.E / (2 * (1 + m.nu)), rtol=1e-12)
    assert -1 < m.nu < 0.5
    assert m.source


def test_seed_values_as_printed():
    lib = builtin_materials()
    assert_allclose(lib["beryllium_copper"].E, 130e9, rtol=0)
    assert_allclose(lib["ni40cr20co20mo"].E, 1950e6, rtol=0)  # as printed, a strength-level figure
    assert_allclose(lib["ni40cr20co20mo_physical"].E, 210e9, rtol=0)
    assert_allclose(lib["silicone_rubber"].E, 6e6, rtol=0)
    # spring steel is given by E and G: nu = E / (2 G) - 1 = 200 / 148.2 - 1
    assert_allclose(lib["spring_steel"].nu, 200 / (2 * 74.1) - 1, rtol=1e-12)
    assert lib["spring_steel"].defined_by == ("youngs_modulus_Pa", "shear_modulus_Pa")


@pytest.mark.parametrize("kwargs", [
    {},                                                                             # none
    {"youngs_modulus_Pa": 1e9},                                                     # one
    {"youngs_modulus_Pa": 1e9, "shear_modulus_Pa": 4e8, "poisson_ratio": 0.25},     # three
])
def test_exactly_two_moduli(kwargs):
    with pytest.raises(DesignError, match="exactly two"):
        Material("x", 1000.0, damping_ratio=0.1, allowable_shear_stress_Pa=1e6, **kwargs)


def test_poisson_out_of_range_named():
    with pytest.raises(DesignError, match="poisson_ratio"):
        Material("x", 1000.0, youngs_modulus_Pa=1e9, poisson_ratio=0.5, allowable_shear_stress_Pa=1e6)
    # E and G that imply nu > 0.5 are caught too
    with pytest.raises(DesignError, match=r"poisson_ratio = 0\.6"):
        Material("x", 1000.0, youngs_modulus_Pa=3.2e9, shear_modulus_Pa=1e9, allowable_shear_stress_Pa=1e6)


def test_user_materials_file(tmp_path):
    f = tmp_path / "m.toml"
    f.write_text('[materials.nbr]\ndensity_kg_per_m3 = 1200\nshear_modulus_Pa = 1.0e6\npoisson_ratio = 0.49\n'
                 'damping_ratio = 0.1\nallowable_shear_stress_Pa = 5e5\nsource = "test"\n')
    mats = load_materials(str(f))
    assert_allclose(mats["nbr"].E, 2 * 1e6 * 1.49, rtol=1e-12)
    assert "nbr" in library(mats)
    with pytest.raises(DesignError, match="shadows a built-in"):
        library({"gear_steel": mats["nbr"]})


def test_user_material_typo_suggests(tmp_path):
    f = tmp_path / "m.toml"
    f.write_text('[materials.x]\ndensity_kg_per_m3 = 1200\nyoungs_modulus = 1e6\npoisson_ratio = 0.4\n'
                 'allowable_shear_stress_Pa = 1e5\n')
    with pytest.raises(DesignError, match="did you mean 'youngs_modulus_Pa'"):
        load_materials(str(f))
