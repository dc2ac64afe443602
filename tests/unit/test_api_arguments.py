"""The public API refuses an argument of the wrong type with an ``InputError`` naming that
argument, before any work: one test per kind of argument (a design, settings, options,
operating points, changes, values), run over every public name of ``webgear`` that takes it."""

import numpy as np
import pytest

import webgear
from webgear.physics.errors import InputError

D = webgear.load_design("reference")
WRONG = ["nonsense", None, 42, 3.5, {"a": 1}]


def _takers_of_design():
    """Every public callable whose first argument is a design (or a list of designs)."""
    return {
        "evaluate": lambda x: webgear.evaluate(x),
        "build_model": lambda x: webgear.build_model(x),
        "sweep": lambda x: webgear.sweep(x, "speed_rpm", [8000.0]),
        "material_comparison": lambda x: webgear.material_comparison(x, ["rigid"]),
        "design_summary": lambda x: webgear.design_summary(x),
    }


@pytest.mark.parametrize("value", WRONG + [[D, "x"]], ids=repr)
@pytest.mark.parametrize("name", sorted(_takers_of_design()))
def test_design_argument(name, value):
    with pytest.raises(InputError, match=r"^design(\[1\])? = .*must be a webgear Design"):
        _takers_of_design()[name](value)


def test_every_public_taker_of_a_design_is_covered():
    """Each public function with a parameter named design/d is in the table above."""
    import inspect
    takers = set()
    for name in webgear.__all__:
        obj = getattr(webgear, name)
        if inspect.isfunction(obj):
            params = list(inspect.signature(obj).parameters)
            if params and params[0] in ("design", "d"):
                takers.add(name)
    assert takers == set(_takers_of_design())


SETTINGS_TAKERS = {
    "evaluate": lambda **kw: webgear.evaluate(D, **kw),
    "sweep": lambda **kw: webgear.sweep(D, "speed_rpm", [8000.0], **kw),
    "material_comparison": lambda **kw: webgear.material_comparison(D, ["rigid"], **kw),
}


@pytest.mark.parametrize("value", ["fast", 3, {"lyapunov": False}], ids=repr)
@pytest.mark.parametrize("name", sorted(SETTINGS_TAKERS))
def test_settings_argument(name, value):
    with pytest.raises(InputError, match="^settings = .*must be a SolverSettings"):
        SETTINGS_TAKERS[name](settings=value)


@pytest.mark.parametrize("value", ["fast", 3, webgear.SolverSettings()], ids=repr)
@pytest.mark.parametrize("name", sorted(SETTINGS_TAKERS) + ["build_model"])
def test_options_argument(name, value):
    call = (lambda **kw: webgear.build_model(D, **kw)) if name == "build_model" else SETTINGS_TAKERS[name]
    with pytest.raises(InputError, match="^options = .*must be a ModelOptions"):
        call(options=value)


def test_solve_refuses_what_is_not_a_model_or_settings():
    with pytest.raises(InputError, match="^models = 'x': must be a Model"):
        webgear.solve("x")
    with pytest.raises(InputError, match="^models = None: must be a Model"):
        webgear.solve(None)
    with pytest.raises(InputError, match="^model = 'x': must be a Model"):
        webgear.harmonic_response("x")


@pytest.mark.parametrize("value", ["x", 3, D], ids=repr)
@pytest.mark.parametrize("name", ["evaluate", "build_model"])
def test_operating_argument(name, value):
    call = webgear.evaluate if name == "evaluate" else webgear.build_model
    with pytest.raises(InputError, match="^operating = .*must be a Operating"):
        call(D, operating=value)


@pytest.mark.parametrize("value", ["ring.material=peek", 3, None, ["ring.material"]], ids=repr)
def test_changes_must_be_a_mapping(value):
    with pytest.raises(InputError, match="^changes = .*must be a dict of dotted keys"):
        D.updated(value)


@pytest.mark.parametrize("value", [{3: 4}, {"": 1}, {None: 1}], ids=repr)
def test_change_keys_must_be_dotted_strings(value):
    with pytest.raises(InputError, match="^changes key = .*must be a dotted key string"):
        D.updated(value)


@pytest.mark.parametrize("value", ["1000", 1000.0, {"a": 1}, np.zeros((2, 2))], ids=repr)
@pytest.mark.parametrize("name", ["sweep", "material_comparison"])
def test_values_must_be_a_sequence(name, value):
    if name == "sweep":
        call, field = (lambda v: webgear.sweep(D, "speed_rpm", v)), "values"
    else:
        call, field = (lambda v: webgear.material_comparison(D, v)), "materials"
    with pytest.raises(InputError, match=f"^{field} = .*must be a (list|1-D sequence)"):
        call(value)


def test_values_accept_lists_tuples_and_arrays(monkeypatch):
    """A sequence or 1-D array of numbers is a list of values (numpy scalars as Python floats)."""
    from webgear.physics import arguments
    for v in ([1000.0, 2000.0], (1000.0, 2000.0), np.array([1000.0, 2000.0])):
        out = arguments.values(v)
        assert out == [1000.0, 2000.0] and all(type(x) is float for x in out)


@pytest.mark.parametrize("value", [None, 42, 3.5, ["reference"]], ids=repr)
def test_load_design_refuses_what_is_not_a_name_or_path(value):
    with pytest.raises(InputError, match="^design = .*must be a shipped design's name"):
        webgear.load_design(value)


PATH_TAKERS = {
    "load_campaign": (lambda v: webgear.load_campaign(v), "path"),
    "campaign_status": (lambda v: webgear.campaign_status(v), "run_dir"),
    "load_response": (lambda v: webgear.load_response(v), "path"),
    "campaign": (lambda v: webgear.campaign(v, out="never-written"), "config"),
    "Design.to_toml": (lambda v: D.to_toml(v), "path"),
}


@pytest.mark.parametrize("value", [None, 42, 3.5, ["a.toml"]], ids=repr)
@pytest.mark.parametrize("name", sorted(PATH_TAKERS))
def test_path_arguments(name, value, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    call, field = PATH_TAKERS[name]
    if name == "Design.to_toml" and value is None:
        assert D.to_toml(None).startswith("[meta]")  # None: the text only, no file
        return
    with pytest.raises(InputError, match=rf"^{field} = .*must be .*\(a string or pathlib\.Path\)"):
        call(value)
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize("value", ["x", 3, {"mine": 3}], ids=repr)
def test_search_catalogue_takes_materials(value):
    with pytest.raises(InputError, match="^extra = .*must be a dict of Material|^extra = .*must map names"):
        webgear.search_catalogue(value)
