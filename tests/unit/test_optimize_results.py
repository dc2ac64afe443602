"""webgear.optimize.results: the recommended design file reproduces through ``webgear simulate``, and the
summary speaks simulate's JSON keys."""

import json
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.optimize.results import (DesignReport, predicted_dict, simulate_dict, summary, write_recommended,
                              write_summary)
from webgear.physics.design import Design, shipped_design
from webgear.physics.dynamics.settings import SolverSettings
from webgear.physics.errors import InputError


def _same(a, b, path="", rtol=1e-6):
    """Every number of two simulate --json dicts equal to rtol (None where the other is None)."""
    if isinstance(a, dict):
        assert set(a) == set(b), path
        for k in a:
            _same(a[k], b[k], f"{path}.{k}", rtol)
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            _same(x, y, f"{path}[{i}]", rtol)
    elif isinstance(a, float) or isinstance(b, float):
        assert a is not None and b is not None, path
        assert_allclose(a, b, rtol=rtol, atol=1e-12 * max(1.0, abs(b)), err_msg=path)
    else:
        assert a == b, path


def _candidate():
    """A design a campaign could recommend: another ring, found at a band point (timing error
    -5 um), which the file must state at the base's nominal +5 um."""
    return shipped_design("located").updated({"ring.thickness_m": 0.004, "ring.length_m": 0.012,
                                              "gear_pair.errors.timing_error_m": -5e-6})


def test_recommended_file_round_trips_at_the_base_errors(tmp_path):
    base, cand = shipped_design("located"), _candidate()
    path = write_recommended(tmp_path / "recommended.toml", cand, "made by test\nround 1, trial 7", base=base)
    text = path.read_text()
    assert text.startswith("# made by test\n# round 1, trial 7\n")
    back = Design.from_toml(path)
    assert_allclose(back.gear_pair.errors.timing_error_m, 5e-6, rtol=0)   # base nominal, not the band point
    expected = cand.updated({"gear_pair.errors.timing_error_m": 5e-6})
    assert back.to_dict() == expected.to_dict()
    with pytest.raises(InputError):
        write_recommended(path, cand, "again")


@pytest.mark.slow   # the campaign's own recommended file is reproduced in the default suite (test_campaign_run)
def test_recommended_file_reproduces_through_the_cli(tmp_path, capsys):
    """'webgear simulate --design' at default settings reproduces the file to 1e-6
    (reference: simulate_dict of the design in memory; the CLI re-reads the file)."""
    from webgear.cli.main import main
    design = _candidate().updated({"gear_pair.errors.timing_error_m": 5e-6})
    path = write_recommended(tmp_path / "recommended.toml", design, "test", base=shipped_design("located"))
    verified = simulate_dict(design)
    capsys.readouterr()
    assert main(["simulate", "--design", str(path), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed.pop("design") == design.meta.name
    from dataclasses import asdict

    from webgear.physics.dynamics.settings import SolverSettings
    # the settings the command used: the defaults, with the series it records for itself
    assert printed.pop("solver_settings") == asdict(SolverSettings(record_series=True))
    assert printed.pop("forcing_period")["mesh_cycles"] == 850   # 25/34 teeth, both runouts
    _same(printed, json.loads(json.dumps(verified)), rtol=1e-6)
    assert verified["status"] == "ok" and verified["lyapunov_per_s"] is not None  # the default: Lyapunov on


def test_predicted_dict_uses_simulate_keys():
    outputs = {"dlc_1": 1.1, "dlc_2": 1.2, "lsc_1": 0.9, "lsc_2": 1.0, "imbalance": 0.05,
               "rms_acceleration_1_m_per_s2": 30.0, "rms_acceleration_2_m_per_s2": 31.0,
               "contact_loss_fraction_1": 0.0, "contact_loss_fraction_2": float("nan"),
               "mean_load_imbalance": 0.04}
    d = predicted_dict(outputs, {"static_mesh_share_1": 0.48, "static_mesh_share_2": 0.52})
    assert d == {"dlc": [1.1, 1.2], "lsc": [0.9, 1.0], "imbalance": 0.05, "rms_acceleration_m_per_s2": [30.0, 31.0],
                 "contact_loss_fraction": [0.0, None], "static_mesh_share": [0.48, 0.52]}
    # a dropped output (thrust film on a located design) is left out, never a zero
    assert "thrust_film_min_ratio" not in d and "spline_engagement_fraction" not in d


def test_summary_keys_and_strict_json(tmp_path):
    pred = {"dlc_1": 1.1, "dlc_2": 1.2, "imbalance": np.float64(0.05)}
    rep = lambda name, obj: DesignReport(  # noqa: E731
        name, pred, {"status": "ok", "imbalance": 0.051, "dlc": [1.1, 1.21]},
        {"predicted": obj, "predicted_std": 0.002, "verified": math.nan},
        [{"name": "shear_stress", "value": np.float64(0.3), "limit": 1.0, "satisfied": np.bool_(True)}],
        predicted_std={"imbalance": 0.002})
    s = summary(rep("located", 0.13), rep("recommended", 0.01), SolverSettings(lyapunov=False), {"campaign": "x"})
    assert set(s) == {"baseline", "recommended", "settings", "campaign"}
    for key in ("baseline", "recommended"):
        assert {"predicted", "verified", "objective", "constraints"} <= set(s[key])
        assert s[key]["predicted"]["dlc"] == [1.1, 1.2]
        assert s[key]["objective"]["verified"] is None            # NaN -> null
        assert s[key]["constraints"][0] == {"name": "shear_stress", "value": 0.3, "limit": 1.0, "satisfied": True}
    assert s["settings"]["lyapunov"] is False and s["settings"]["steps_per_mesh"] == 48
    path = write_summary(tmp_path / "summary.json", s)
    assert json.loads(path.read_text()) == s
