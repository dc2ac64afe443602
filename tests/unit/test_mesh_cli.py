"""``webgear mesh``: JSON values (hand numbers and the library), the figure, errors as one line
with exit code 2."""

import json
import math

import numpy as np
from numpy.testing import assert_allclose

from webgear.physics.mesh.stiffness import mesh_excitation
from webgear.cli.main import main


def _run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_json_values_against_hand_numbers_and_the_library(capsys, ref):
    """``webgear mesh --json`` on the reference half (m_n 2 mm, z 25/34, alpha_n 20 deg, beta 25 deg,
    b 20 mm, x = 0; 100 kW at 8000 rpm). By hand:

    * alpha_t = atan(tan 20 / cos 25) = 21.8802 deg; tan beta_b = tan 25 cos alpha_t: beta_b = 23.3990 deg;
    * eps_beta = b sin(beta) / (pi m_n) = 20 sin 25 / (2 pi) = 1.345236; eps_alpha = 1.44059 (stated,
      also the textbook sum of the two tip-circle path lengths minus a sin(alpha_t), over p_bt);
    * T_half = P / (2 w) = 1e5 / (2 * 837.758) = 59.6831 N m; at the reference circle r_1 = m_n z_1 /
      (2 cos beta) = 27.5844 mm: F_t = 2163.65 N and F_n = F_t / (cos alpha_n cos beta) = 2540.537 N
      (the code takes the base-circle route T / (r_b1 cos beta_b): the same force by another identity);
    * ISO 6336-1 line load F_t / b = 108.183 N/mm; c_gamma_alpha b = 3.256e8 N/m (stated) and on the
      normal line / cos^2(beta_b) = 3.256e8 / 0.842287;
    * w_m = 2 pi 8000 * 25 / 60 = 20943.95 rad/s; the rigid-tooth limit of the stiffness fluctuation is
      the reference's 17.8 %.

    The LTCA numbers are those of ``mesh_excitation`` called directly (its validation is
    tests/validation/test_mesh_ltca.py), and the Fourier coefficients must rebuild the samples.
    Tolerances: hand numbers 1e-5 (six digits carried); the reference's 3.256e8 and 17.8 % to their
    digits; library values and JSON 1e-15 (a float's JSON round trip is exact)."""
    code, out, _ = _run(capsys, "mesh", "--design", "reference", "--json")
    assert code == 0
    d = json.loads(out)
    at = math.atan(math.tan(math.radians(20)) / math.cos(math.radians(25)))
    beta_b = math.atan(math.tan(math.radians(25)) * math.cos(at))
    assert_allclose([math.degrees(at), math.degrees(beta_b)], [21.8802, 23.3990], atol=1e-4)
    assert_allclose(d["base_helix_angle_deg"], 23.3990, atol=1e-4)
    assert_allclose(d["contact_ratio_overlap"], 1.345236, rtol=1e-6)
    assert_allclose(d["contact_ratio_transverse"], 1.44059, rtol=1e-5)
    assert_allclose(d["contact_ratio_total"], 1.44059 + 1.345236, rtol=1e-5)
    assert_allclose(d["normal_load_N"], 2540.537, rtol=1e-6)
    assert_allclose(d["iso6336"]["line_load_N_per_mm"], 108.183, rtol=1e-5)
    assert_allclose(d["iso6336_mesh_stiffness_N_per_m"], 3.256e8, rtol=1e-4)
    assert_allclose(d["iso6336_mesh_stiffness_normal_N_per_m"], 3.256e8 / math.cos(beta_b) ** 2, rtol=1e-4)
    assert_allclose(d["mesh_frequency_rad_per_s"], 20943.95, rtol=1e-6)
    assert_allclose(d["rigid_limit_peak_to_peak_ratio"], 0.178, atol=5e-4)

    mesh = mesh_excitation(ref)
    h1 = mesh.halves[0]
    assert_allclose(d["mean_stiffness_N_per_m"], h1.km_N_per_m, rtol=1e-15)
    assert_allclose(d["mean_stiffness_transverse_N_per_m"], h1.km_N_per_m * math.cos(beta_b) ** 2, rtol=1e-12)
    assert_allclose(d["ltca_to_iso6336_ratio"], h1.km_N_per_m / mesh.iso6336.mesh_normal_N_per_m, rtol=1e-15)
    assert 0.75 < d["ltca_to_iso6336_ratio"] < 1.25
    assert_allclose(d["curve"]["stiffness_N_per_m"], h1.stiffness_N_per_m, rtol=1e-15)
    assert [h["half"] for h in d["halves"]] == [1, 2] and d["halves"][0]["curve"] == d["curve"]

    # the curve itself: 64 positions over one period, its mean is k_m, its peak-to-peak the ratio;
    # the elastic teeth share load, so here the fluctuation (0.119) is below the rigid-tooth limit
    tau, k = np.array(d["curve"]["position"]), np.array(d["curve"]["stiffness_N_per_m"])
    assert_allclose(tau, np.arange(64) / 64, atol=1e-15)
    assert_allclose(k.mean(), d["mean_stiffness_N_per_m"], rtol=1e-14)
    assert_allclose(np.ptp(k) / k.mean(), d["peak_to_peak_ratio"], rtol=1e-14)
    assert d["peak_to_peak_ratio"] < d["rigid_limit_peak_to_peak_ratio"]
    # Eq. 14: k_m + sum_j A_j cos(j phi) + B_j sin(j phi), summed here with numpy, rebuilds the
    # samples to the reported RMS error (< 1 %; the series is that of the interpolating spline)
    f = d["fourier"]
    assert len(f["A"]) == len(f["B"]) == 50 and f["km"] == d["mean_stiffness_N_per_m"]
    j = np.arange(1, 51)
    series = f["km"] + np.cos(2 * np.pi * np.outer(tau, j)) @ f["A"] + np.sin(2 * np.pi * np.outer(tau, j)) @ f["B"]
    rms = math.sqrt(np.mean((series - k) ** 2)) / k.mean()
    assert_allclose(rms, f["rms_error"], rtol=1e-9)
    assert rms < 0.01


def test_table_and_plot(capsys, tmp_path):
    png = tmp_path / "mesh.png"
    code, out, _ = _run(capsys, "mesh", "--plot", str(png), "--positions", "32", "--set", "gear_pair.stagger_deg=3.6")
    assert code == 0 and "ISO 6336-1" in out
    # the PNG decodes at the figure's size (8 x 6 in at 130 dpi), and both halves' curves (tab:blue,
    # tab:red) are drawn in both panels: stiffness above, TE below
    from matplotlib.image import imread
    img = (imread(png)[..., :3] * 255).round().astype(int)
    assert img.shape[:2] == (780, 1040)
    for rgb in ((31, 119, 180), (214, 39, 40)):
        hit = np.all(np.abs(img - rgb) <= 2, axis=-1)
        rows = np.flatnonzero(hit.any(axis=1))
        assert hit.sum() > 500 and rows.min() < 390 < rows.max(), rgb
    code, _, err = _run(capsys, "mesh", "--plot", str(png), "--positions", "32")
    assert code == 2 and "exists" in err and len(err.strip().splitlines()) == 1


def test_bad_input_exit_code(capsys):
    code, _, err = _run(capsys, "mesh", "--slices", "0")
    assert code == 2 and "slices" in err
    code, _, err = _run(capsys, "mesh", "--set", "gear_pair.modifications.crowning_m=0.01")
    assert code == 2 and "larger than the tooth" in err
