"""dynamics.full: points of the located design space -> Designs -> full model -> stored rows.

Cheap settings (contact-line mesh, short bearing, 60 transient periods at most): these tests
check the mapping, the statuses and the machinery, not the physics values. No point settles in 60
periods (test_datagen_response's spec says why), so the datasets that must be whole are generated
with ``check_first_chunk=False``; the default stops after the first chunk (tested).
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.datagen import InProcessExecutor, generate, load_dataset
from webgear.physics.datagen.response import design_of
from webgear.physics.datagen.response_run import make_full
from webgear.physics.datagen.spec import DatasetSpec
from webgear.physics.design import shipped_design
from webgear.physics.errors import DesignError, InputError
from webgear.physics.tomlio import read_toml

SPEC = "datasets/specs/web_design_test.toml"


def _spec(n=12, chunk=6, **settings):
    data = read_toml(SPEC)
    data["dataset"].update(n_points=n, chunk_size=chunk)
    data["settings"]["bearing"] = "short"  # no torch in the unit tests
    data["settings"].update(settings)
    return DatasetSpec.from_dict(data)


def _point(**over):
    p = {"material.youngs_modulus_Pa": 5e9, "material.poisson_ratio": 0.4, "material.density_kg_per_m3": 1500.0,
         "material.damping_ratio": 0.1, "material.allowable_shear_strain": 0.05, "ring.load_path": "radial",
         "ring.min_aperture_m": 0.045, "ring.length_m": 0.015, "ring.thickness_m": 0.005}
    return p | over


def test_point_to_design_with_virtual_material_and_radial_path():
    base = shipped_design("located")
    d = design_of(base, {k: (np.float64(v) if isinstance(v, float) else v) for k, v in _point().items()})
    assert d.ring.material == "virtual" and d.ring.load_path == "radial"
    m = d.ring_material
    assert_allclose(m.E, 5e9, rtol=1e-15)
    assert_allclose(m.rho, 1500.0, rtol=1e-15)
    assert_allclose(m.damping_ratio, 0.1, rtol=1e-15)
    # allowable = strain x G, G = E / (2 (1 + nu)) = 1.7857e9 Pa
    assert_allclose(m.allowable_shear_stress_Pa, 0.05 * 5e9 / 2.8, rtol=1e-12)
    # the same validation as a file: the round trip through TOML gives the same design
    from webgear.physics.design import Design
    assert Design.from_dict(read_toml_text(d.to_toml())) == d


def read_toml_text(text):
    import tomllib
    return tomllib.loads(text)


def test_unbuildable_point_raises_design_error():
    with pytest.raises(DesignError, match="must fit inside the rim"):
        design_of(shipped_design("located"), _point(**{"ring.load_path": "axial", "ring.thickness_m": 0.012}))


def test_infeasible_point_is_kept_with_its_reason():
    ev = make_full({"bearing": "short", "options": {"mesh": "contact_line"},
                    "solver": {"max_transient_periods": 20, "min_transient_periods": 5, "window_periods": 8}})
    pts = [_point(), _point(**{"ring.load_path": "axial", "ring.thickness_m": 0.012})]
    values = {k: np.array([p[k] for p in pts], dtype=object if isinstance(pts[0][k], str) else float)
              for k in pts[0]}
    res = ev(values)
    assert res["status"][1] == "infeasible"
    assert "must fit inside the rim" in res["error"][1]
    assert np.isnan(res["dlc_1"][1]) and np.isnan(res["ring_torsional_stiffness_Nm_per_rad"][1])
    assert res["status"][0] in ("ok", "not_steady")
    assert np.isfinite(res["dlc_1"][0]) and res["motion"][0]
    assert res["ring_torsional_stiffness_Nm_per_rad"][0] > 0


def test_spec_checks_material_groups_and_settings():
    data = read_toml(SPEC)
    del data["variables"]["material.damping_ratio"]
    data["settings"]["bearing"] = "magnetic"
    data["settings"]["solver"]["steady_toll"] = 1e-3
    with pytest.raises(InputError) as err:
        DatasetSpec.from_dict(data)
    text = str(err.value)
    assert "settings.bearing" in text and "settings.solver.steady_toll" in text


def test_tiny_generate_end_to_end(tmp_path):
    spec = _spec()
    res = generate(spec, tmp_path / "ds", InProcessExecutor(), progress=False, check_first_chunk=False)
    df, manifest = load_dataset(tmp_path / "ds")
    assert len(df) == 12 and list(df["point"]) == list(range(12))
    assert set(df["status"]) <= {"ok", "not_steady", "diverged", "infeasible", "failed"}
    assert sum(manifest["status_counts"].values()) == 12
    bad = df[df["status"] == "infeasible"]
    assert bad["error"].notna().all() and bad["dlc_1"].isna().all()
    solved = df[df["status"].isin(["ok", "not_steady"])]
    assert len(solved) and solved["dlc_1"].notna().all() and solved["motion"].notna().all()
    assert manifest["columns"]["motion"]["role"] == "label"
    assert manifest["evaluator"]["settings"]["base_design"] == "located"
    assert res.failed_points == int((df["status"] != "ok").sum())


def test_resume_after_interruption_gives_the_same_dataset(tmp_path):
    spec = _spec()
    seen = []

    def stop(chunk):
        seen.append(chunk["chunk_id"])
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        generate(spec, tmp_path / "a", InProcessExecutor(), progress=False, check_first_chunk=False, on_chunk=stop)
    r = generate(spec, tmp_path / "a", InProcessExecutor(), resume=True, progress=False, check_first_chunk=False)
    assert r.skipped_chunks == 1 and r.computed_chunks == 1
    ref = generate(spec, tmp_path / "b", InProcessExecutor(), progress=False, check_first_chunk=False).data
    a = load_dataset(tmp_path / "a")[0]
    assert list(a["status"]) == list(ref["status"])
    num = [c for c in a.columns if a[c].dtype.kind == "f"]
    assert_allclose(a[num].to_numpy(float), ref[num].to_numpy(float), rtol=0, atol=0, equal_nan=True)


def test_a_first_chunk_without_an_ok_point_stops_the_dataset(tmp_path):
    """Every buildable point of the first chunk not_steady (solver failures, not geometry): the
    dataset stops there, naming the chunk's status counts and the first failure's message, with
    the chunk kept and the run recorded as stopped; the second chunk is never evaluated."""
    spec = _spec()
    with pytest.raises(InputError) as e:
        generate(spec, tmp_path / "ds", InProcessExecutor(), progress=False)
    import json
    m = json.loads((tmp_path / "ds" / "manifest.json").read_text())
    assert m["status"] == "stopped" and m["runs"][-1]["chunks_computed"] == 1
    from webgear.physics.datagen.store import Store
    assert Store(tmp_path / "ds").done_chunks() == {0}
    text = str(e.value)
    p = e.value.problems[0]
    assert p.field == "dataset web_design_test" and "has no ok point" in text and "first: not_steady:" in text
    import re
    counts = dict((k, int(v)) for v, k in re.findall(r"(\d+) (infeasible|not_steady|diverged|failed)", p.value))
    assert sum(counts.values()) == 6 and counts.get("not_steady", 0) >= 1
    assert "[settings.solver]" in text


def test_base_design_may_be_a_file(tmp_path):
    """A campaign's own base design (a file) serves dynamics.full like a shipped one: the file's
    design is the base, recorded by its digest; a missing file is refused naming the setting."""
    from webgear.physics.datagen.response import design_digest, resolve_settings
    from webgear.physics.design import shipped_design
    d = shipped_design("located").updated({"web.mass_factor": 2.0})
    f = tmp_path / "base.toml"
    f.write_text(d.to_toml(), encoding="utf-8")
    resolved, base, _, _ = resolve_settings({"base_design": str(f), "bearing": "short"})
    assert base.web.mass_factor == 2.0
    assert resolved["base_design_digest"] == design_digest(d)
    with pytest.raises(InputError) as e:
        resolve_settings({"base_design": str(tmp_path / "missing.toml"), "bearing": "short"})
    assert e.value.problems[0].field == "settings.base_design"
