"""webgear simulate --bearing surrogate: the shipped surrogate drives the full model."""

import json
import os
import stat

from numpy.testing import assert_allclose

from webgear.physics.design import reference_design
from webgear.cli.main import main


def test_simulate_with_bundled_surrogate_matches_reynolds(capsys):
    out = {}
    for bearing in ("surrogate", "reynolds"):
        assert main(["simulate", "--bearing", bearing, "--no-lyapunov", "--json"]) == 0
        out[bearing] = json.loads(capsys.readouterr().out)
    s, r = out["surrogate"], out["reynolds"]
    assert s["status"] == r["status"] == "ok"
    # DLC and LSC within 0.5 % between the two bearing models
    assert_allclose(s["dlc"], r["dlc"], rtol=5e-3)
    assert_allclose(s["lsc"], r["lsc"], rtol=5e-3)


def test_design_files_are_written_readable(tmp_path):
    path = tmp_path / "d.toml"
    reference_design().to_toml(path)
    mode = stat.S_IMODE(os.stat(path).st_mode)
    mask = os.umask(0)
    os.umask(mask)
    assert mode == 0o666 & ~mask
