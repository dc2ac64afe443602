"""``import webgear``: the public API in one place, loaded lazily; ``evaluate`` is the one way in."""

import importlib
import subprocess
import sys

import pytest

import webgear
from webgear.physics.dynamics.components import LinearBearing
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.errors import InputError

HEAVY = ("dask", "pandas", "pyarrow", "optuna", "torch")


def test_import_webgear_loads_no_heavy_library():
    code = ("import sys, webgear; heavy = %r; print(','.join(m for m in heavy if m in sys.modules))" % (HEAVY,))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", f"import webgear imported {out.stdout.strip()}"


def test_every_public_name_is_the_object_of_its_module():
    for name in webgear.__all__:
        obj = getattr(webgear, name)
        module = webgear._EXPORTS.get(name)
        if module is not None:
            assert obj is getattr(importlib.import_module(module), name), name
    assert set(webgear._EXPORTS) <= set(dir(webgear))
    with pytest.raises(AttributeError, match="no attribute 'evaluate_many'"):
        webgear.evaluate_many  # noqa: B018  merged into evaluate


def test_load_design_and_update_through_the_front_door():
    d = webgear.load_design("reference")
    assert d == webgear.reference_design()
    steel = d.updated({"ring.material": "spring_steel"})
    assert steel.ring.material == "spring_steel" and d.ring.material != "spring_steel"
    with pytest.raises(webgear.InputError, match="ring.thickness_m"):
        d.updated({"ring.thickness_m": -1.0})


# a cheap model: constant mesh, linear bearings, no torque fluctuation (steady in a few periods)
CHEAP = ModelOptions(mesh="constant", bearing=LinearBearing(((3e8, 0.0), (0.0, 3e8)), ((2e4, 0.0), (0.0, 2e4))),
                     fluctuations=False)
QUICK = SolverSettings(lyapunov=False, record_series=False, min_window_periods=8, poincare_samples=8)


def test_short_operating_list_is_an_error_naming_the_lengths(ref):
    ops = [ref.operating, ref.operating]
    with pytest.raises(InputError, match=r"2 operating points.*3 designs"):
        webgear.evaluate([ref, ref, ref], ops, options=CHEAP, settings=QUICK)
    with pytest.raises(InputError, match="at least one Design"):
        webgear.evaluate([], options=CHEAP, settings=QUICK)


def test_a_list_is_a_batch_and_its_items_are_the_single_evaluations(ref):
    """Independent check: each item of a batch equals the design evaluated alone (the batch
    items do not interact), and one design at two operating points equals the two designs
    that carry those points."""
    slow = ref.updated({"operating.speed_rpm": 6000.0})
    one = webgear.evaluate(ref, options=CHEAP, settings=QUICK)
    two = webgear.evaluate([ref, slow], options=CHEAP, settings=QUICK)
    ops = webgear.evaluate(ref, [ref.operating, slow.operating], options=CHEAP, settings=QUICK)
    assert len(one) == 1 and len(two) == 2 and len(ops) == 2
    assert two.status == ["ok", "ok"]
    # bit for bit: the same model and the same plan, integrated in one kernel call or two
    assert two.dlc[0].tolist() == one.dlc[0].tolist()
    assert ops.dlc.tolist() == two.dlc.tolist()
    assert [two.item_dict(i)["speed_rpm"] for i in range(2)] == pytest.approx([8000.0, 6000.0], rel=1e-12)
