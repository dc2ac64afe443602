"""The batched build (``harmonic_build.build_models``), the lockstep bearing equilibria
(``bearing.batch``) and the mesh harmonics table (``mesh.harmonics_table``) against their references.

* Without a table every model equals ``build_model``'s bit for bit (K0, C0, f0, M, the static
  state, the journals), with the dataset's bearing surrogate and with the short bearing, on Sobol'
  points of the located space (``datasets/specs/web_design.toml``); the lockstep equilibria equal
  ``journal_coefficients`` bit for bit, and leave to it the loads they do not take (too light, too
  heavy, a point the model refuses: the other points of that step are asked again one by one).
* The table (24 x 6 nodes over the space's bounds) against each point's own LTCA: the stiffness at
  the balance's 96 phases within 5e-7 of k_m and k_m within 5e-7 relative (measured 1.2e-8 and
  1.2e-8 on these points, 8.7e-8 and 8.3e-8 on the benchmark's 176), the unloaded TE exact (the
  same bits); the balance on the tabled models against the balance on ``build_model``'s within
  1e-6 relative (measured here DLC 9e-10, LSC 3e-10, RMS 2.4e-8, stop reach 5e-10; on the
  benchmark's 176 designs DLC 8e-9, RMS 8e-8).
* A point alone and in a batch of 1000 gives the same bits (table, bearings, balance).
* A point the table does not apply to (outside its grid, another gear pair) runs its own LTCA.
"""

from __future__ import annotations

import numpy as np
import pytest

import webgear  # noqa: F401
from webgear.physics.datagen.response import design_of
from webgear.physics.datagen.sampling import sample
from webgear.physics.datagen.spec import load_spec
from webgear.physics.dynamics.harmonic_batch import harmonic_batch
from webgear.physics.dynamics.harmonic_build import build_models
from webgear.physics.dynamics.model import build_model
from webgear.physics.errors import InputError, WebgearError
from webgear.physics.mesh.harmonics_table import MeshHarmonicsTable, harmonics_table, space_harmonics_table

SPEC = "datasets/specs/web_design.toml"
PHI = np.arange(96) * (2 * np.pi / 96)
BALANCE = ("dlc", "lsc", "rms_acceleration_m_per_s2", "stop_reach", "mean_share", "mesh_periodic_peak")


@pytest.fixture(scope="module")
def space():
    from webgear.surrogates.response_harmonic import _options_of
    spec = load_spec(SPEC)
    base, opts = _options_of(spec.settings)  # the dataset's options: the bundled bearing surrogate, mesh reuse
    X = {k: v for k, v in sample(spec.space, 1000, seed=7).items() if k != "stratum"}
    points = [{k: (v[i].item() if hasattr(v[i], "item") else v[i]) for k, v in X.items()} for i in range(1000)]
    return spec, base, opts, points


@pytest.fixture(scope="module")
def table(space):
    spec, base, opts, _ = space
    low = {v.name: v.low for v in spec.space.continuous}
    high = {v.name: v.high for v in spec.space.continuous}
    return space_harmonics_table(base, opts, low, high)


def _own(base, opts, points):
    out = []
    for p in points:
        try:
            out.append(build_model(design_of(base, p), options=opts))
        except WebgearError:
            out.append(None)
    return out


def _same_model(a, b):
    for f in ("M", "K0", "C0", "f0", "q_static"):
        assert np.array_equal(getattr(a, f), getattr(b, f)), f
    assert list(a.static.keys()) == list(b.static.keys())
    for k in a.static.keys():
        assert _same(a.static[k], b.static[k]), k
    for node in a.bearings:
        x, y = a.bearings[node], b.bearings[node]
        assert np.array_equal(x.K, y.K) and np.array_equal(x.C, y.C) and x.eccentricity == y.eccentricity


def _same(x, y) -> bool:
    """Equal bits, through dicts and sequences."""
    if isinstance(x, dict):
        return x.keys() == y.keys() and all(_same(x[k], y[k]) for k in x)
    if x is None or y is None:
        return x is y
    return np.array_equal(np.asarray(x), np.asarray(y))


@pytest.mark.parametrize("bearing", ["surrogate", "short"])
def test_without_a_table_the_models_are_build_models_bit_for_bit(space, bearing):
    _, base, opts, points = space
    if bearing == "short":
        opts = opts.updated(bearing="short")
    pts = points[:24]
    own = _own(base, opts, pts)
    built, messages = build_models(pts, opts, base)
    assert sum(m is not None for m in own) >= 12
    for a, b, msg in zip(own, built, messages):
        assert (a is None) == (b is None)
        if a is None:
            assert msg
            continue
        assert msg == ""
        _same_model(a, b)


def test_lockstep_equilibria_equal_the_single_searches(space):
    from webgear.physics.bearing.batch import journal_coefficients_many
    from webgear.physics.bearing.journal import journal_coefficients
    _, base, opts, _ = space
    jb = base.bearing.journal
    loads = [1.0, 50.0, 400.0, 1500.0, 3000.0, 8000.0, 2.0e6, 0.0]
    queries = [(jb, w, rpm, 0.3, rot) for w in loads for rpm, rot in ((8000.0, 1), (3000.0, -1))]
    many = journal_coefficients_many(queries, opts.bearing)
    assert sum(bc is not None for bc in many) >= 8
    for q, bc in zip(queries, many):
        if bc is None:  # left to the single path: a zero, too light or too heavy load
            assert q[1] in (0.0, 1.0, 50.0, 2.0e6)
            continue
        one = journal_coefficients(*q, model=opts.bearing)
        assert one.eccentricity == bc.eccentricity and one.attitude_rad == bc.attitude_rad
        assert np.array_equal(one.K_N_per_m, bc.K_N_per_m) and np.array_equal(one.C_Ns_per_m, bc.C_Ns_per_m)
    assert journal_coefficients_many(queries[:2], "short") == [None, None]


class _Refusing:
    """A bearing model that refuses any step asking for an eccentricity above ``limit`` (as a
    surrogate refuses a point outside its range), else the bundled surrogate's answer."""

    name = "refusing"

    def __init__(self, inner, limit):
        self.inner, self.limit = inner, limit
        self.eccentricity_range = inner.eccentricity_range

    def dimensionless(self, ld, eccentricity, cavitation="reynolds"):
        from webgear.physics.errors import Problem
        if np.any(np.asarray(eccentricity) > self.limit):
            raise InputError(Problem("eccentricity", float(np.max(eccentricity)), f"must be <= {self.limit}"))
        return self.inner.dimensionless(ld, eccentricity, cavitation)


def test_a_step_the_model_refuses_leaves_its_searches_to_the_single_path(space):
    from webgear.physics.bearing.batch import journal_coefficients_many
    from webgear.physics.bearing.journal import journal_coefficients
    _, base, opts, _ = space
    model = _Refusing(opts.bearing, 0.45)
    jb = base.bearing.journal
    queries = [(jb, w, 8000.0, 0.3, 1) for w in (400.0, 1500.0, 3000.0, 6000.0, 12000.0)]
    many = journal_coefficients_many(queries, model)
    assert any(bc is None for bc in many) and any(bc is not None for bc in many)
    for q, bc in zip(queries, many):
        if bc is not None:
            one = journal_coefficients(*q, model=model)
            assert np.array_equal(one.K_N_per_m, bc.K_N_per_m) and one.eccentricity == bc.eccentricity


def test_the_table_against_each_points_own_ltca(space, table):
    _, base, opts, points = space
    pts = points[:40]
    own = _own(base, opts, pts)
    built, _ = build_models(pts, opts, base, table)
    n, ek, ekm = 0, 0.0, 0.0
    for a, b in zip(own, built):
        assert (a is None) == (b is None)
        if a is None:
            continue
        n += 1
        for ma, mb in zip(a.meshes, b.meshes):
            assert mb.half.source == "table"
            ek = max(ek, float(np.max(np.abs(ma.stiffness(PHI) - mb.stiffness(PHI)))) / ma.km_N_per_m)
            ekm = max(ekm, abs(mb.km_N_per_m / ma.km_N_per_m - 1))
            assert np.array_equal(ma.te(PHI), mb.te(PHI))  # the unloaded TE: the same bits
    assert n >= 20
    assert 0 < ek < 5e-7 and 0 < ekm < 5e-7
    idx = [i for i, m in enumerate(own) if m is not None]
    exact = harmonic_batch([own[i] for i in idx])
    tabled = harmonic_batch(pts, options=opts, base=base, table=table)
    assert all(tabled.status[i] == "refused" for i, m in enumerate(own) if m is None)
    assert list(tabled.status[idx]) == list(exact.status)
    ok = exact.status == "ok"
    for f in BALANCE:
        x, y = getattr(exact, f)[ok], getattr(tabled, f)[idx][ok]
        fin = np.isfinite(x)
        assert np.array_equal(fin, np.isfinite(y)), f
        assert np.max(np.abs(y[fin] / x[fin] - 1)) < 1e-6, f


def test_a_point_gives_the_same_bits_alone_and_in_a_batch_of_1000(space, table):
    _, base, opts, points = space
    big = harmonic_batch(points, options=opts, base=base, table=table)
    assert (big.status == "ok").sum() > 500
    for i in (0, 3, 777):
        alone = harmonic_batch([points[i]], options=opts, base=base, table=table)
        assert alone.status[0] == big.status[i]
        for f in BALANCE + ("imbalance", "harmonics"):
            assert np.array_equal(getattr(alone, f)[0], getattr(big, f)[i], equal_nan=True), f


def test_a_point_the_table_does_not_apply_to_runs_its_own_ltca(space):
    _, base, opts, points = space
    r = 0.5 * base.ring.outer_diameter_m
    narrow = harmonics_table(base, opts, (r * 0.999, r * 1.001), (2000.0, 2600.0), n_radius=4, n_load=4)
    other = base.updated({"gear_pair.face_width_m": base.gear_pair.face_width_m * 0.95})
    items = [base, other, design_of(base, points[0])]
    own = [build_model(d, options=opts) for d in items]
    built, _ = build_models(items, opts, None, narrow)
    assert built[0].meshes[0].half.source == "table"
    for a, b in zip(own[1:], built[1:]):  # another gear pair; a clamp radius outside the grid
        assert b.meshes[0].half.source == "ltca"
        _same_model(a, b)


def test_bad_input_is_refused_by_name(space):
    _, base, opts, points = space
    with pytest.raises(InputError, match="table = 'str'"):
        harmonic_batch(points[:1], options=opts, base=base, table="located")
    with pytest.raises(InputError, match="mesh = 'str'"):
        build_model(base, mesh="table")
    with pytest.raises(InputError, match=r"items\[0\] = 'int'"):
        build_models([3], opts, base)
    with pytest.raises(InputError, match="base = 'NoneType'"):
        build_models(points[:1], opts)
    with pytest.raises(InputError, match="options.mesh"):
        harmonics_table(base, opts.updated(mesh="contact_line"), (0.02, 0.03), (1000.0, 2000.0))
    with pytest.raises(InputError, match="table"):
        MeshHarmonicsTable(np.arange(3.0), np.arange(4.0), np.zeros((2, 3, 4, 3)), np.zeros((2, 3)), (0.0, 0.0), ())
