"""The range of every operating and design quantity the models support, checked with the
design: every entry point that takes a design value (a file, ``Design.updated``, ``--set``, a
sweep value, an ``Operating`` given to ``evaluate``) refuses the same value naming the key."""

import dataclasses
import math
import re
import typing
from types import SimpleNamespace

import pytest

import webgear
from webgear.cli.main import main
from webgear.physics import design as D
from webgear.physics import limits
from webgear.physics.errors import InputError

REF = webgear.load_design("reference")


def _file(key, value):
    raw = REF.to_dict()
    *parents, leaf = key.split(".")
    node = raw
    for p in parents:
        node = node.setdefault(p, {})
    node[leaf] = value
    return D.Design.from_dict(raw, source="file")


def _refusal(call):
    with pytest.raises(InputError) as ex:
        call()
    return str(ex.value)


def _cli(key, value, capsys):
    code = main(["design", "check", "--set", f"{key}={value!r}"])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err
    return err.replace("webgear: error: ", "")


ENTRY = {
    "file": lambda k, v, c: _refusal(lambda: _file(k, v)),
    "updated": lambda k, v, c: _refusal(lambda: REF.updated({k: v})),
    "--set": _cli,
    "sweep": lambda k, v, c: _refusal(lambda: webgear.sweep(REF, k, [v])),
}

ABSURD = [("operating.speed_rpm", 1e300, r"must be <= 69236\.8 for this pinion"),
          ("operating.speed_rpm", 1e9, r"must be <= 69236\.8 for this pinion"),
          ("operating.speed_rpm", 1e308, r"must be <= 69236\.8 for this pinion"),
          ("operating.speed_rpm", 5.0, r"must be >= 34\.6184 for this pinion: its pitch-line speed"),
          ("operating.power_kW", 1e4, r"must be <= 1848\.73 at 8000 rpm for these teeth"),
          ("operating.power_kW", 1e-6, r"must be >= 0\.00184873 at 8000 rpm"),
          ("gear_pair.normal_module_m", 1.0, r"must be in \[5e-05, 0\.05\]"),
          ("gear_pair.teeth_gear", 100000, r"must be an integer in \[6, 1000\]"),
          ("bearing.journal.viscosity_Pa_s", 1e6, r"must be in \[0\.0001, 10\]"),
          ("bearing.thrust.film_m", 1.0, r"must be in \[1e-07, 0\.001\]")]


@pytest.mark.parametrize("entry", sorted(ENTRY))
@pytest.mark.parametrize("key,value,allowed", ABSURD, ids=[f"{k}={v}" for k, v, _ in ABSURD])
def test_absurd_values_are_refused_naming_the_key(entry, key, value, allowed, capsys):
    text = ENTRY[entry](key, value, capsys)
    assert f"{key} = " in text and "Traceback" not in text
    assert len([line for line in text.splitlines() if " = " in line]) == 1, text  # one problem, not a cascade
    assert re.search(allowed, text), text


def test_an_operating_point_given_to_evaluate_is_checked_with_the_design():
    op = dataclasses.replace(REF.operating, speed_rpm=1e9)
    with pytest.raises(InputError, match=r"operating\.speed_rpm = 1000000000\.0 rpm: must be <= 69236\.8"):
        webgear.evaluate(REF, operating=op)


def test_design_show_of_an_absurd_speed_is_one_line(capsys):
    assert main(["design", "show", "--set", "operating.speed_rpm=1e308"]) == 2
    err = capsys.readouterr().err
    assert "ZeroDivisionError" not in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_cli_names_the_flag_the_user_wrote(capsys):
    assert main(["simulate", "--speed-rpm", "5"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("webgear: error: --speed-rpm: operating.speed_rpm = 5.0 rpm: must be >= 34.6184")


def _float_keys(cls, prefix=""):
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        tp = hints[f.name]
        args = [a for a in typing.get_args(tp) if a is not type(None)] or [tp]
        if dataclasses.is_dataclass(args[0]):
            yield from _float_keys(args[0], f"{prefix}{f.name}.")
        elif args[0] is float:
            yield f"{prefix}{f.name}"


FLOAT_KEYS = sorted(_float_keys(D.Design))


@pytest.mark.parametrize("key", FLOAT_KEYS)
def test_every_quantity_has_an_upper_bound(key):
    """1e300 of any quantity (a mass, a stiffness, a length, an error) is refused naming its key."""
    # an optional section's required keys (the end-play stop also needs the located pinion)
    required = {"bearing.pinion_axial.": {"bearing.pinion_axial.stiffness_N_per_m": 1e8},
                "bearing.pinion_endplay.": {"bearing.pinion_axial.stiffness_N_per_m": 1e8,
                                            "bearing.pinion_endplay.clearance_m": 1e-5,
                                            "bearing.pinion_endplay.stiffness_N_per_m": 1e9}}
    changes = {}
    for prefix, keys in required.items():
        if key.startswith(prefix):
            changes.update(keys)
    changes[key] = 1e300
    with pytest.raises(InputError) as ex:
        REF.updated(changes)
    assert any(p.field == key for p in ex.value.problems), str(ex.value)


def _stage(power_kW, speed_rpm, module_m, teeth, helix_deg, face_m):
    g = SimpleNamespace(reference_diameter_pinion_m=teeth * module_m / math.cos(math.radians(helix_deg)))
    op = D.Operating(power_kW=power_kW, speed_rpm=speed_rpm, input_fluctuation=0.0, output_fluctuation=0.0,
                     blades=4, blade_harmonic=1)
    d = SimpleNamespace(operating=op, gear_pair=SimpleNamespace(face_width_m=face_m, normal_module_m=module_m))
    return d, g


@pytest.mark.parametrize("stage", [
    (800.0, 1200.0, 0.010, 31, 30.0, 0.25),   # marine reduction stage, several hundred kW
    (2500.0, 22000.0, 0.003, 33, 20.0, 0.04),  # aerospace input stage above 10,000 rpm
    (30000.0, 6000.0, 0.008, 45, 30.0, 0.30),  # turbine gear unit, 150 m/s class
    (0.5, 3000.0, 0.0005, 20, 10.0, 0.005),    # instrument drive
], ids=["marine", "aerospace", "turbine", "instrument"])
def test_real_gearboxes_are_inside_the_range(stage):
    d, g = _stage(*stage)
    assert limits.operating_problems(d, g) == []
    v, u = limits.pitch_line_speed_m_per_s(d, g), limits.unit_load_N_per_mm2(d, g)
    assert 0.1 <= v <= 200 and 1e-3 <= u <= 1000


def test_unit_load_by_hand():
    """Reference: T = 100 kW / (8000 rpm) = 119.37 N m, half 59.68 N m on d_1 = 25 x 2 mm / cos 25 deg
    = 55.17 mm: F_t = 2163.6 N on b m_n = 20 mm x 2 mm: U = 54.09 N/mm^2; v = 837.76 rad/s x 27.58 mm."""
    from webgear.physics.mesh.geometry import helical_geometry
    g = helical_geometry(REF.gear_pair)
    assert limits.unit_load_N_per_mm2(REF, g) == pytest.approx(54.09, rel=1e-3)
    assert limits.pitch_line_speed_m_per_s(REF, g) == pytest.approx(23.11, rel=1e-3)


def test_an_unstable_operating_point_is_named_with_its_mode():
    """Inside the range, at 69,000 rpm and 1 kW the journals are so lightly loaded that the linear
    part has a growing mode at half the running speed (oil whirl): the refusal says so."""
    from webgear.physics.dynamics.plan import choose_step, linear_part
    from webgear.physics.errors import SolverError
    m = webgear.build_model(REF.updated({"operating.speed_rpm": 69000.0, "operating.power_kW": 1.0}))
    with pytest.raises(SolverError, match=r"unstable at operating\.speed_rpm = 69000, operating\.power_kW = 1: .*"
                                          r"growing mode at 574\.\d Hz .*0\.50 x the pinion's running speed"):
        choose_step(m, linear_part(m), 16)


def test_a_slow_speed_names_the_bearing_that_cannot_carry_it():
    with pytest.raises(InputError, match=r"^operating\.speed_rpm = 750\.0 rpm: is too slow for the journal bearings "
                                         r"at 100 kW: the static load of [\d.e+]+ N on bearing eg1"):
        webgear.build_model(REF.updated({"operating.speed_rpm": 750.0}))


def test_journal_speed_limit_by_hand(ref):
    """At the limit the film's Reynolds number rho omega R c / mu is Taylor's 41.3 sqrt(R / c):
    R = 20 mm, c = 40 um, mu = 0.02 Pa s, rho = 870 kg/m^3 give 924 and U = 531 m/s."""
    from webgear.physics.bearing.journal import journal_coefficients, max_laminar_speed_rpm
    jb = ref.bearing.journal
    n = max_laminar_speed_rpm(jb)
    u = n * 2 * math.pi / 60 * 0.02
    assert 870.0 * u * 40e-6 / 0.02 == pytest.approx(41.3 * math.sqrt(0.02 / 40e-6), rel=1e-12)
    assert u == pytest.approx(531.0, rel=1e-3)
    with pytest.raises(InputError, match=r"^speed_rpm = .*must be <= 253412 for this bearing"):
        journal_coefficients(jb, 2000.0, 1.01 * n)


def test_field_docs_carry_each_range_and_its_reason():
    from webgear.physics.schema import field_docs
    docs = {name: doc for name, _, doc in field_docs(D.GearPair)}
    assert docs["normal_module_m"].startswith("normal module m_n; range [5e-05, 0.05]: 0.05 to 50 mm")
    docs = {name: doc for name, _, doc in field_docs(D.Operating)}
    assert "pitch-line speed in [0.1, 200] m/s" in docs["speed_rpm"]
    assert "[1e-3, 1000] N/mm^2" in docs["power_kW"]


@pytest.mark.parametrize("key,value,allowed", [
    ("youngs_modulus_Pa", 1e300, "must be <= 1.2e12"), ("density_kg_per_m3", 1e300, "must be <= 25000"),
    ("allowable_shear_stress_Pa", 1e300, "must be <= the shear modulus")])
@pytest.mark.parametrize("entry", ["updated", "file"])
def test_a_user_material_has_the_range_of_real_solids(key, value, allowed, entry):
    table = {"youngs_modulus_Pa": 1e9, "poisson_ratio": 0.3, "density_kg_per_m3": 1200.0, "damping_ratio": 0.05,
             "allowable_shear_stress_Pa": 1e7, key: value}
    changes = {"materials": {"mine": table}, "ring.material": "mine"}
    if entry == "updated":
        call = lambda: REF.updated(changes)  # noqa: E731
    else:
        raw = {**REF.to_dict(), "materials": {"mine": table}}
        raw["ring"] = {**raw["ring"], "material": "mine"}
        call = lambda: D.Design.from_dict(raw)  # noqa: E731
    with pytest.raises(InputError, match=rf"materials\.mine\.{key} = 1e\+300 .*{allowed}"):
        call()
