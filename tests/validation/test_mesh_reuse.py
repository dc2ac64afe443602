"""webgear.physics.mesh.reuse against the direct LTCA (MeshModel.sweep): the same contact problem.

The reuse path keeps the bore- and load-independent parts of the compliance matrices and adds
the gear's fillet term per bore; reference: the direct sweep of a fresh MeshModel. The sums are
taken in another order, so the agreement is to round-off: tolerance 1e-12 relative on the
stiffness and transmission error (observed ~5e-16), and the dynamics built from either agree
to 1e-9 relative in DLC and LSC and 1e-9 absolute in imbalance (observed ~1e-14), three orders
of magnitude below what the response surrogate must resolve (DLC 1 %, imbalance 0.005).
"""

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.design import shipped_design
from webgear.physics.errors import InputError
from webgear.physics.mesh.ltca import MeshModel, MeshSettings
from webgear.physics.mesh.reuse import contact_basis, reused_sweep
from webgear.physics.mesh.stiffness import body_radii_m, mesh_excitation, nominal_normal_load_N

BASE = shipped_design("located")
PAIR = dataclasses.replace(BASE.gear_pair, errors=BASE.gear_pair.errors.contact_part())
R1, R2 = body_radii_m(BASE)
F = nominal_normal_load_N(BASE)
POS = 16  # positions enough to compare the two paths, few enough to be quick


@pytest.mark.parametrize("r_gear, load", [(R2, F), (0.018, 0.4 * F), (0.0345, 2.0 * F)])
def test_reused_sweep_is_the_direct_sweep(r_gear, load):
    # the spec's bores (ring big-end outer radius 17-35 mm) and loads (0.4-2 x the design's)
    basis = contact_basis(PAIR, BASE.gear_material, R1, MeshSettings(), POS, 1)
    a = reused_sweep(basis, r_gear, load, 1)
    b = MeshModel(PAIR, BASE.gear_material, R1, r_gear).sweep(POS, load, half=1)
    assert_allclose(a.stiffness_N_per_m, b.stiffness_N_per_m, rtol=1e-12)
    assert_allclose(a.approach_m, b.approach_m, rtol=1e-12)
    assert_allclose(a.unloaded_te_m, b.unloaded_te_m, rtol=0, atol=0)
    assert_allclose(a.load_N, b.load_N, rtol=0, atol=1e-12 * load)


def test_second_half_with_its_own_lead_slope():
    pair = dataclasses.replace(PAIR, errors=dataclasses.replace(PAIR.errors, lead_slope_half2_m=4e-6))
    a = reused_sweep(contact_basis(pair, BASE.gear_material, R1, MeshSettings(), POS, 2), R2, F, 2)
    b = MeshModel(pair, BASE.gear_material, R1, R2).sweep(POS, F, half=2)
    assert_allclose(a.stiffness_N_per_m, b.stiffness_N_per_m, rtol=1e-12)


def test_bore_outside_the_root_circle_is_refused_as_the_direct_model_refuses_it():
    basis = contact_basis(PAIR, BASE.gear_material, R1, MeshSettings(), POS, 1)
    with pytest.raises(InputError, match="bore_radius_gear_m"):
        reused_sweep(basis, 0.036, F, 1)   # root radius 35.015 mm
    with pytest.raises(InputError, match="bore_radius_gear_m"):
        MeshModel(PAIR, BASE.gear_material, R1, 0.036)


def test_mesh_excitation_series_agree():
    d = BASE.updated({"ring.thickness_m": 0.003, "operating.power_kW": 60.0})
    a = mesh_excitation(d, positions=POS, reuse=True).halves
    b = mesh_excitation(d, positions=POS).halves
    for x, y in zip(a, b):
        assert_allclose(x.km_N_per_m, y.km_N_per_m, rtol=1e-12)
        assert_allclose(x.A_N_per_m, y.A_N_per_m, rtol=0, atol=1e-12 * y.km_N_per_m)
        assert_allclose(x.unloaded_te_A_m, y.unloaded_te_A_m, rtol=0, atol=1e-18)


def test_dynamic_responses_of_spec_designs_agree():
    """Three random buildable designs of datasets/specs/web_design.toml, built both ways and
    solved with the same short settings (64 window periods: a comparison, not a result)."""
    from webgear.physics.datagen import DatasetSpec, sample
    from webgear.physics.datagen.response import design_of
    from webgear.physics.tomlio import read_toml
    from webgear.physics.dynamics.integrate import solve
    from webgear.physics.dynamics.model import build_model
    from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
    data = read_toml("datasets/specs/web_design.toml")
    data["settings"]["bearing"] = "short"  # the space is what matters here, not the bearing
    spec = DatasetSpec.from_dict(data)
    pts = sample(spec.space, 16, 7)
    designs = []
    for i in range(16):
        try:
            designs.append(design_of(BASE, {k: v[i] for k, v in pts.items() if k != "stratum"}))
        except InputError:
            continue
        if len(designs) == 3:
            break
    sol = SolverSettings(lyapunov=False, record_series=False, window_periods=64, max_transient_periods=200)
    opts = ModelOptions(bearing="short", mesh_positions=POS)
    ra = solve([build_model(d, options=opts.updated(mesh_reuse=True)) for d in designs], sol)
    rb = solve([build_model(d, options=opts) for d in designs], sol)
    assert list(ra.status) == list(rb.status)
    assert_allclose(ra.dlc, rb.dlc, rtol=1e-9)
    assert_allclose(ra.lsc, rb.lsc, rtol=1e-9)
    assert_allclose(ra.imbalance, rb.imbalance, rtol=0, atol=1e-9)
    assert np.all(np.isfinite(ra.dlc))
