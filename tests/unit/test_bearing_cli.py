"""``webgear bearing`` commands."""

import json
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.cli.main import main


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_solve_and_coefficients_agree_with_a_hand_sommerfeld_number(capsys):
    """``bearing solve`` on the reference bearing (D 40 mm, L 20 mm, c 40 um, mu 0.02 Pa s, no
    grooves) at W = 2000 N, 8000 rpm. By hand: S = mu N L D (R/c)^2 / W
    = 0.02 * (400/3) * 0.020 * 0.040 * 500^2 / 2000 = 4/15 (0.266667) exactly. ``bearing
    coefficients`` at the eccentricity ``solve`` found must give back that S (the two commands
    meet only through the physics), and the SI stiffness is K c / W scaled by W / c."""
    s_hand = 4 / 15
    sol = _json(capsys, ["bearing", "solve", "--load-N", "2000", "--speed-rpm", "8000", "--json"])
    # the search runs on static solves (no sub-cell boundary refinement); the final solve has it:
    # S of the result meets the target to ~2e-7
    assert_allclose(sol["sommerfeld"], s_hand, rtol=1e-6)
    assert_allclose(sol["min_film_m"], 40e-6 * (1 - sol["eccentricity"]), rtol=1e-12)
    co = _json(capsys, ["bearing", "coefficients", "--ld", "0.5", "--eccentricity", repr(sol["eccentricity"]),
                        "--json"])
    # the same film solve at the same e (cold, deterministic): equal to round-off
    assert_allclose(co["sommerfeld"], sol["sommerfeld"], rtol=1e-12)
    assert_allclose(co["attitude_deg"], sol["attitude_deg"], atol=1e-9)
    # the SI matrices scale with the load the film carries at that e (2000 N to the same ~2e-7)
    w = sol["load_N"]
    assert_allclose(w, 2000.0, rtol=1e-6)
    assert_allclose(np.array(sol["K_load_N_per_m"]), np.array(co["K"]) * w / 40e-6, rtol=1e-12)
    omega = 8000 * 2 * math.pi / 60
    assert_allclose(np.array(sol["C_load_Ns_per_m"]), np.array(co["C"]) * w / (40e-6 * omega), rtol=1e-12)


def test_thrust_json(capsys):
    out = _json(capsys, ["bearing", "thrust", "--json"])
    assert out["damping_Ns_per_m"] > 0 and out["static_stiffness_N_per_m"] == 0.0


def test_sweep_writes_csv_and_figure(tmp_path, capsys):
    """``bearing sweep`` at e = 0.5 and at W = 2000 N over 2000, 5000, 8000 rpm. At a fixed
    eccentricity the dimensionless solution is one for every speed, so the load carried and the
    stiffness grow as N and the damping C = (W / (c omega)) C_bar stays the same (equal to
    round-off: measured spreads below 5e-16); at the fixed load the eccentricity falls with speed,
    and the 8000 rpm point is the equilibrium ``bearing solve`` finds (the sweep starts each
    equilibrium from the last: the same e to 6e-8, measured). The figure decodes at its size
    (10 x 7.5 in at 120 dpi) with both curves, the fixed-e line (tab:blue) and the fixed-load one
    (black), drawn in each of its four panels."""
    import csv as csvlib

    from matplotlib.image import imread

    from webgear.physics.bearing.sweep import COLUMNS
    csv, png = tmp_path / "s.csv", tmp_path / "s.png"
    assert main(["bearing", "sweep", "--points", "3", "--eccentricities", "0.5", "--speed-max-rpm", "8000",
                 "--csv", str(csv), "--plot", str(png)]) == 0
    with open(csv, newline="") as fh:
        reader = csvlib.DictReader(fh)
        assert tuple(reader.fieldnames) == COLUMNS
        rows = list(reader)
    assert [r["sweep"] for r in rows] == ["e=0.5"] * 3 + ["W=2000 N"] * 3
    speeds = np.array([2000.0, 5000.0, 8000.0])
    num = {k: np.array([[float(r[k]) for r in rows[i:i + 3]] for i in (0, 3)]) for k in COLUMNS[1:]}
    assert_allclose(num["speed_rpm"], [speeds, speeds], rtol=0)
    assert_allclose(num["eccentricity"][0], 0.5, rtol=0)
    for k in ("load_N", "Kxx_N_per_m", "Kxy_N_per_m", "Kyx_N_per_m", "Kyy_N_per_m"):
        assert_allclose(num[k][0] / speeds, num[k][0][0] / speeds[0], rtol=1e-14, err_msg=k)
    for k in ("Cxx_Ns_per_m", "Cxy_Ns_per_m", "Cyx_Ns_per_m", "Cyy_Ns_per_m", "attitude_deg"):
        assert_allclose(num[k][0], num[k][0][0], rtol=1e-14, err_msg=k)
    assert_allclose(num["load_N"][1], 2000.0, rtol=1e-6)
    assert np.all(np.diff(num["eccentricity"][1]) < 0)
    capsys.readouterr()   # the sweep's own table
    sol = _json(capsys, ["bearing", "solve", "--load-N", "2000", "--speed-rpm", "8000", "--json"])
    assert_allclose(num["eccentricity"][1][-1], sol["eccentricity"], rtol=1e-6)
    assert_allclose(num["attitude_deg"][1][-1], sol["attitude_deg"], rtol=1e-6)
    img = (imread(png)[..., :3] * 255).round().astype(int)
    assert img.shape[:2] == (900, 1200)
    for rgb in ((31, 119, 180), (0, 0, 0)):
        hit = np.all(np.abs(img - rgb) <= 2, axis=-1)
        panels = [hit[:450, :600], hit[:450, 600:], hit[450:, :600], hit[450:, 600:]]
        assert all(p.sum() > 200 for p in panels), (rgb, [int(p.sum()) for p in panels])
    # finished output is not replaced unless asked
    assert main(["bearing", "sweep", "--points", "3", "--csv", str(csv)]) == 2
    assert "exists already" in capsys.readouterr().err


@pytest.mark.parametrize("argv", [
    ["bearing", "coefficients", "--ld", "0.5", "--eccentricity", "1.0"],
    ["bearing", "coefficients", "--ld", "0", "--eccentricity", "0.5"],
    ["bearing", "solve", "--load-N", "1e8", "--speed-rpm", "100"],
    ["bearing", "solve", "--load-N", "2000", "--set", "bearing.journal.radial_clearance_m=-1"],
])
def test_bad_input_is_one_line_and_exit_2(capsys, argv):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("webgear: error:") and "Traceback" not in err
