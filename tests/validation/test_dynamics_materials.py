"""The seed's material comparison (Fig. 10, Table 3), reference design at 100 kW and 8000 rpm.

Nothing is tuned. The assertions are the paper's qualitative statements that the model must
(and does) reproduce, and its own checks; the numbers are set beside the paper's in
docs/dynamics.md. Regenerate the table with:
    PYTHONPATH=. python -m webgear sweep --param ring_material [--pinion-axial 1e9]
"""

import numpy as np
import pytest

from webgear.physics.dynamics.settings import SolverSettings
from webgear.physics.dynamics.sweep import MATERIALS, material_comparison

FAST = SolverSettings(lyapunov=False, record_series=False)


@pytest.fixture(scope="module")
def tables():
    from webgear.physics.design import reference_design
    d = reference_design()
    return {"floating": material_comparison(d, settings=FAST),
            "located": material_comparison(d, settings=FAST, pinion_axial_N_per_m=1e9)}


def _imb(sr):
    return dict(zip(sr.values, sr.response.imbalance))


def test_every_material_reaches_steady_state(tables):
    for sr in tables.values():
        assert sr.values == list(MATERIALS)
        assert sr.response.status == ["ok"] * len(MATERIALS), sr.response.message
        assert np.all(np.abs(sr.response.power_W["residual"]) < 0.01)


def test_silicone_rubber_dlc_close_to_one(tables):
    """Paper: 'the DLCs of the left and right branches are very close to 1'."""
    for sr in tables.values():
        i = sr.values.index("silicone_rubber")
        assert np.all(np.abs(sr.response.dlc[i] - 1) < 0.05)


def test_floating_pinion_shares_every_material_well(tables):
    assert max(_imb(tables["floating"]).values()) < 0.03


def test_located_pinion_reproduces_the_papers_ordering(tables):
    """Paper: silicone ~0 < Ni40Cr20Co20Mo (7.64 %) < spring steel (21.55 %) ~ beryllium copper (21.68 %)."""
    imb = _imb(tables["located"])
    assert imb["silicone_rubber"] < 0.01
    assert imb["silicone_rubber"] < imb["ni40cr20co20mo"] < imb["beryllium_copper"]
    assert imb["ni40cr20co20mo"] < imb["spring_steel"]
    assert abs(imb["beryllium_copper"] - imb["spring_steel"]) < 0.03
    assert 0.10 < imb["beryllium_copper"] < 0.30
