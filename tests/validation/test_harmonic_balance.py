"""webgear.physics.dynamics.harmonic (linear harmonic balance) against the time integration of the full model.

Independent methods: the frequency-domain solve of the model linearised at its static solution,
and ETDRK4 over the 850-mesh-period window. With the stiffness variation switched off and every
tooth in contact the model is linear, so the two must agree up to the integrator's error and the
peak's sampling: the balance's signals sampled over the integrator's window of L0 mesh cycles give
the same peak, load share and RMS (measured 1.0-1.2e-6 on DLC, 1.3e-7 on LSC, 8e-7 on the
imbalance, 7e-9 relative on the RMS acceleration); tolerances 1e-5 and 1e-6 relative. With
the stiffness variation on, the harmonic balance at the mean stiffness (``parametric=0``) leaves
out the parametric term (k(t) - k_m) delta' and is low by 0.6-1.6 % on DLC and 13-15 % on the
RMS acceleration (measured); Hill's method over the first 8 mesh harmonics (the default) brings
the located design to 0.7 % low on DLC and 1 % on the RMS acceleration (measured; checked as
0-1.2 % and 3 %).
"""

from __future__ import annotations

import numpy as np
import pytest

import webgear  # noqa: F401
from webgear.physics.design import shipped_design
from webgear.physics.dynamics.harmonic import harmonic_response
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.settings import ModelOptions
from webgear.physics.evaluate import evaluate

VARIANTS = ({}, {"ring.thickness_m": 0.004}, {"operating.speed_rpm": 6500.0})


@pytest.mark.parametrize("changes", VARIANTS, ids=["located", "thick_ring", "6500rpm"])
def test_linear_model_agrees_with_the_integrator(changes):
    d = shipped_design("located")
    d = d.updated(changes) if changes else d
    opts = ModelOptions(mesh_reuse=True, bearing="short", stiffness_variation=False)
    full = evaluate(d, options=opts)
    assert full.status[0] == "ok" and full.motion[0] == "period-1"
    assert np.all(full.contact_loss_fraction[0] == 0)  # linear: no tooth separates
    hb = harmonic_response(build_model(d, options=opts))
    assert hb.window_cycles == 850  # the runouts' common period: one gear revolution, 34 x 25 cycles
    np.testing.assert_allclose(hb.dlc, full.dlc[0], rtol=0, atol=1e-5)
    np.testing.assert_allclose(hb.lsc, full.lsc[0], rtol=0, atol=1e-5)
    assert abs(hb.imbalance - full.imbalance[0]) < 1e-5
    np.testing.assert_allclose(hb.rms_acceleration_m_per_s2, full.rms_acceleration_m_per_s2[0], rtol=1e-6)


@pytest.mark.parametrize("ratio, variation", [(1.15, False), (1.2, True), (1.3, True), (1.3, False)])
def test_stop_reach_tells_which_spline_stop_engages(ratio, variation):
    """A spline stop open at rest engages in the motion when its ring's wind-up reaches the
    clearance: ``stop_reach`` (the balance's peak |wind-up| over the clearance) > 1 must mean a stop
    the integrator finds engaged part of the time, < 1 one it never finds engaged. Measured on the
    located design with the stop's engage ratio lowered from 1.4: reach 1.018 / 1.035 on half 2
    at 1.15 (linear) / 1.2 (stiffness variation on), engaged 8 % / 1.3 % of the time; 0.90 / 0.96
    at 1.3, never engaged."""
    d = shipped_design("located").updated({"ring.spline_engage_load_ratio": ratio})
    opts = ModelOptions(mesh_reuse=True, bearing="short", stiffness_variation=variation)
    full = evaluate(d, options=opts)
    assert full.status[0] == "ok" and full.motion[0] == "period-1"
    hb = harmonic_response(build_model(d, options=opts))
    engaged = full.spline_engagement_fraction[0] > 0
    np.testing.assert_array_equal(hb.stop_reach > 1, engaged, err_msg=f"reach {hb.stop_reach}, "
                                  f"engaged {full.spline_engagement_fraction[0]}")
    assert engaged.any() == (ratio < 1.25)


def test_stiffness_variation_parametric_coupling():
    d = shipped_design("located")
    opts = ModelOptions(mesh_reuse=True, bearing="short")
    full = evaluate(d, options=opts)
    model = build_model(d, options=opts)
    mean_k = harmonic_response(model, parametric=0)
    hill = harmonic_response(model)
    rel0, rel = mean_k.dlc / full.dlc[0] - 1, hill.dlc / full.dlc[0] - 1
    assert np.all((rel0 < -0.012) & (rel0 > -0.03)), rel0   # the mean stiffness misses the coupling
    assert np.all((rel < 0) & (rel > -0.012)), rel          # Hill's method recovers most of it
    acc0 = mean_k.rms_acceleration_m_per_s2 / full.rms_acceleration_m_per_s2[0] - 1
    acc = hill.rms_acceleration_m_per_s2 / full.rms_acceleration_m_per_s2[0] - 1
    assert np.all(acc0 < -0.10), acc0
    np.testing.assert_allclose(acc, 0, atol=0.03)
    # the static part is exact: the mean shares are the static split (mean of k(t) x over the cycle)
    np.testing.assert_allclose(hill.mean_share.sum(), 2.0, rtol=0.02)


@pytest.mark.parametrize("name, changes", [("located", {"ring.material": "rigid"}), ("reference", {}),
                                           ("reference", {"ring.material": "rigid"})],
                         ids=["located_rigid_ring", "reference_floating", "reference_rigid_ring"])
def test_rigid_ring_and_floating_pinion(name, changes):
    """A rigid ring (rim and web one body: the model's slots) and a floating pinion on its thrust
    films (a free axial motion at rest): measured 0.3-0.6 % low on DLC, imbalance within 1e-3,
    RMS acceleration 0.6-1.3 % low; checked as 0-1.2 %, 2e-3 and 3 %."""
    d = shipped_design(name)
    d = d.updated(changes) if changes else d
    opts = ModelOptions(mesh_reuse=True, bearing="short")
    full = evaluate(d, options=opts)
    assert full.status[0] == "ok" and np.all(full.contact_loss_fraction[0] == 0)
    hb = harmonic_response(build_model(d, options=opts))
    rel = hb.dlc / full.dlc[0] - 1
    assert np.all((rel < 0) & (rel > -0.012)), rel
    assert abs(hb.imbalance - full.imbalance[0]) < 2e-3
    np.testing.assert_allclose(hb.rms_acceleration_m_per_s2, full.rms_acceleration_m_per_s2[0], rtol=0.03)


def test_samples_must_be_even_and_enough():
    m = build_model(shipped_design("located"), options=ModelOptions(mesh_reuse=True, bearing="short"))
    with pytest.raises(ValueError, match="samples = 7"):
        harmonic_response(m, samples=7)
    with pytest.raises(ValueError, match="parametric = 24"):
        harmonic_response(m, samples=96, parametric=24)


def test_cli_simulate_harmonic(capsys):
    """``webgear simulate --harmonic --json`` is ``harmonic_response`` of the same model; flags that
    only the time integration uses are refused, naming the flag."""
    import json

    from webgear.cli.main import main
    code = main(["simulate", "--design", "located", "--harmonic", "--bearing", "short", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["method"] == "linear harmonic balance"
    want = harmonic_response(build_model(shipped_design("located"), options=ModelOptions(bearing="short")))
    np.testing.assert_allclose(out["dlc"], want.dlc, rtol=1e-12)
    assert abs(out["imbalance"] - want.imbalance) < 1e-12
    assert main(["simulate", "--design", "located", "--harmonic", "--steps", "32"]) == 2
    assert "--steps" in capsys.readouterr().err
    assert main(["simulate", "--design", "located", "--parametric", "4"]) == 2
    assert "--parametric" in capsys.readouterr().err


def test_open_mesh_is_refused():
    """A half separated at rest is outside the linearisation: a SolverError, not a number."""
    from webgear.physics.errors import SolverError
    d = shipped_design("located").updated({"gear_pair.errors.timing_error_m": 10e-6, "operating.power_kW": 1.0})
    m = build_model(d, options=ModelOptions(mesh_reuse=True, bearing="short"))
    if np.all(np.atleast_1d(m.static["mesh_contact"]) == 1):
        pytest.fail(f"the constructed design should open a half at rest: {m.static['mesh_contact']}")
    with pytest.raises(SolverError, match="drive contact"):
        harmonic_response(m)


def _parametric_dense(H, K, M, C, G: np.ndarray, dk: np.ndarray, w_m: float, P: int) -> tuple[np.ndarray, np.ndarray]:
    """``harmonic._parametric`` by the dense 52P x 52P solve: the reference."""
    n_dof = len(K)
    ns = np.array([n for n in range(-P, P + 1) if n != 0])
    HH = np.einsum("ij,ik->ijk", H, H)
    D = dk[:, (ns[:, None] - ns[None, :]) % dk.shape[1]]
    A = np.einsum("iac,ijk->ajck", D, HH).reshape(len(ns) * n_dof, len(ns) * n_dof)
    b = np.zeros(len(ns) * n_dof, complex)
    for a, n in enumerate(ns):
        w = n * w_m
        r = slice(a * n_dof, (a + 1) * n_dof)
        A[r, r] += K - w * w * M + 1j * w * C
        b[r] = -(H[0] * G[0, n] + H[1] * G[1, n])
    return ns, np.linalg.solve(A, b).reshape(len(ns), n_dof)


@pytest.mark.parametrize("name", ["located", "reference"])
def test_woodbury_hill_solve_equals_the_dense_one(name, monkeypatch):
    """Hill's system solved by the Woodbury identity (the 2P diagonal blocks and a 4P x 4P system)
    is the dense 52P x 52P solve: every output equal to 1e-12."""
    from webgear.physics.dynamics import harmonic as hm
    model = build_model(shipped_design(name), options=ModelOptions(mesh_reuse=True, bearing="short"))
    fast = hm.harmonic_response(model)
    monkeypatch.setattr(hm, "_parametric", _parametric_dense)
    dense = hm.harmonic_response(model)
    for field in ("dlc", "lsc", "rms_acceleration_m_per_s2", "mean_share", "harmonics", "stop_reach"):
        np.testing.assert_allclose(getattr(fast, field), getattr(dense, field), rtol=1e-12, atol=1e-14)
