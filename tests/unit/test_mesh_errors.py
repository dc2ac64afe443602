"""Bad mesh input gets a clear error naming the field, the value and what is allowed."""

import pytest

from webgear.physics.errors import DesignError, InputError
from webgear.physics.mesh.ltca import MeshModel, MeshSettings
from webgear.physics.mesh.stiffness import body_radii_m, mesh_excitation, mesh_stiffness


@pytest.mark.parametrize("changes, field, words", [
    ({"gear_pair.teeth_pinion": 12}, "profile_shift_pinion", "undercuts"),
    ({"gear_pair.addendum_coef": 0.5, "gear_pair.dedendum_coef": 0.8, "gear_pair.normal_pressure_angle_deg": 35.0},
     "addendum_coef", "contact ratio"),
    ({"gear_pair.profile_shift_pinion": 1.0, "gear_pair.addendum_coef": 1.4, "gear_pair.dedendum_coef": 1.8},
     "profile_shift_pinion", "pointed"),
    ({"gear_pair.modifications.tip_relief_m": 1e-3, "gear_pair.modifications.tip_relief_length_m": 1e-3},
     "modifications.tip_relief_m", "larger than the tooth"),
    ({"gear_pair.modifications.crowning_m": 2e-3}, "modifications.crowning_m", "larger than the tooth"),
    ({"gear_pair.errors.lead_slope_half2_m": -2e-3}, "errors.lead_slope_half2_m", "larger than"),
    ({"gear_pair.modifications.tip_relief_m": 1e-5}, "tip_relief_length_m", "both an amount and a length"),
    ({"gear_pair.modifications.tip_relief_m": 1e-5, "gear_pair.modifications.tip_relief_length_m": 0.05},
     "tip_relief_length_m", "longer than the path of contact"),
])
def test_bad_geometry_and_modifications(ref, changes, field, words):
    with pytest.raises(DesignError) as err:
        ref.updated(changes)
    text = str(err.value)
    assert field in text and words in text


def test_interference_is_reported(ref):
    with pytest.raises(DesignError, match="interference"):
        ref.updated({"gear_pair.teeth_pinion": 8, "gear_pair.profile_shift_pinion": 0.6,
                     "gear_pair.addendum_coef": 1.5, "gear_pair.dedendum_coef": 1.8})


@pytest.mark.parametrize("kwargs, field", [({"slices": 0}, "slices"), ({"tooth_model": "fem"}, "tooth_model"),
                                           ({"solver": "gurobi"}, "solver")])
def test_bad_settings(kwargs, field):
    with pytest.raises(InputError, match=field):
        MeshSettings(**kwargs)


def test_bad_load_positions_and_radii(ref):
    pair, mat = ref.gear_pair, ref.gear_material
    for kw, field in (({"load_N": -5.0}, "load_N"), ({"load_N": float("nan")}, "load_N"),
                      ({"positions": 3}, "positions"), ({"n_harmonics": 0}, "n_harmonics")):
        args = {"load_N": 1000.0, "positions": 16, "n_harmonics": 10, **kw}
        with pytest.raises(InputError, match=field):
            mesh_stiffness(pair, mat, args["load_N"], body_radii_m(ref), args["n_harmonics"], args["positions"])
    with pytest.raises(InputError, match="bore_radius_gear_m"):
        MeshModel(pair, mat, 0.01, 0.2)
    with pytest.raises(InputError, match="load_N"):
        mesh_excitation(ref, load_N=0.0)


def test_positions_are_periodic_and_half_is_checked(ref):
    m = MeshModel(ref.gear_pair, ref.gear_material, *body_radii_m(ref), MeshSettings(slices=12))
    a = m.sweep([0.25, 0.6], 2000.0)
    b = m.sweep([1.25, -0.4], 2000.0)
    assert abs(b.stiffness_N_per_m / a.stiffness_N_per_m - 1).max() < 1e-12
    with pytest.raises(InputError, match="half"):
        m.sweep(8, 2000.0, half=3)
    with pytest.raises(InputError, match="positions"):
        m.sweep([0.1, float("nan")], 2000.0)


def test_journal_wider_than_pinion_root(ref):
    d = ref.updated({"bearing.journal.diameter_m": 0.052})
    with pytest.raises(InputError, match="bearing.journal.diameter_m.*pinion root"):
        mesh_excitation(d)
