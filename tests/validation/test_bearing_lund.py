"""Two-axial-groove bearing against Lund & Thomsen (1978).

Lund, J. W. & Thomsen, K. K. (1978), A calculation method and data for the dynamic
coefficients of oil-lubricated journal bearings, in Topics in Fluid Film Bearing and
Rotor Bearing System Design and Optimization, ASME, pp. 1-28: isoviscous finite-length
solutions with Swift-Stieber cavitation; two 20-degree grooves at the horizontal split,
load vertical between them (grooves at +-90 deg from the load line). The L/D = 0.5 rows
are the reference's; the others are the rows the ROSS project tests against.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.bearing.grid import AxialGrooves
from webgear.physics.bearing.journal import ReynoldsBearing

# (S, e, phi deg, Kxx, Kxy, Kyx, Kyy, Bxx, Bxy, Byx, Byy)
ROWS = {
    0.5: [
        (0.917, 0.372, 57.45, 2.12, 4.01, -1.30, 1.85, 7.70, 2.06, 2.06, 3.23),
        (0.378, 0.570, 45.43, 3.33, 3.64, -0.43, 1.68, 6.76, 1.87, 1.87, 1.89),
        (0.151, 0.734, 35.20, 5.48, 3.98, 0.15, 1.61, 7.26, 1.79, 1.79, 1.27),
        (1.656, 0.244, 65.85, 1.69, 5.06, -2.20, 1.95, 9.93, 2.15, 2.15, 4.80),
        (0.244, 0.655, 40.25, 4.21, 3.74, -0.13, 1.64, 6.87, 1.82, 1.82, 1.54),
    ],
    1.0: [
        (0.635, 0.224, 63.54, 1.62, 5.33, -1.57, 1.56, 10.80, 1.70, 1.70, 3.41),
        (0.235, 0.460, 49.27, 2.19, 3.57, -0.80, 1.55, 7.36, 1.89, 1.89, 2.19),
        (0.108, 0.650, 39.72, 3.45, 3.34, -0.23, 1.44, 6.89, 1.72, 1.72, 1.43),
    ],
}
CASES = [(ld, row) for ld, rows in ROWS.items() for row in rows]


@pytest.fixture(scope="module")
def bearing():
    return ReynoldsBearing(AxialGrooves(2, math.radians(20.0), math.radians(90.0)))


@pytest.mark.parametrize("ld,row", CASES, ids=[f"LD={ld}-S={row[0]}" for ld, row in CASES])
def test_lund_thomsen_two_axial_groove(bearing, ld, row):
    # Tolerances (as ROSS tests its own solver against the same table): e within
    # 0.01, attitude within 1 deg, each coefficient within 6 % (or 0.06 absolute for the
    # entries near zero, the table's printing resolution being 0.01).
    somm, e, phi = row[:3]
    dc = bearing.equilibrium(ld, somm, "reynolds")
    assert_allclose(float(dc.eccentricity), e, atol=0.01)
    assert_allclose(math.degrees(float(dc.attitude_rad)), phi, atol=1.0)
    within_6_percent_or_0_06(dc.K.ravel(), row[3:7])
    within_6_percent_or_0_06(dc.C.ravel(), row[7:11])


def within_6_percent_or_0_06(got, table) -> None:
    """|got - table| <= max(6 % of |table|, 0.06): the larger of the two, not their sum
    (assert_allclose adds rtol and atol, which would allow 12 % on an entry of 1)."""
    got, table = np.asarray(got, float), np.asarray(table, float)
    allowed = np.maximum(0.06 * np.abs(table), 0.06)
    err = np.abs(got - table)
    assert np.all(err <= allowed), f"got {got.round(3)}, table {table}, error / allowed {(err / allowed).round(2)}"
