"""A campaign's solver settings: one set of ``SolverSettings`` fields for every stage that runs
the full model (the dataset, the baseline, the bearing effect, the verification, the refinement,
the summary and the report's series).

They come from the space file's ``[settings.solver]`` and then the campaign file's ``[solver]``
table, key by key (the campaign's wins). The Lyapunov estimate and the time series are not
among them: each stage chooses those (off for the data and the verification, whose window
metrics they never change; the summary runs as ``webgear simulate`` does), so ``[solver]``
refuses them and a space file's values of them stay with its dataset.

``simulate_command`` is the exact ``webgear simulate`` command line that reproduces a verified
design at these settings and the verification's bearing.
"""

from __future__ import annotations

import shlex
from dataclasses import asdict, fields
from typing import Any, Mapping

from webgear.physics.errors import InputError

from .config_read import Reader


def _settings_class() -> Any:
    """``SolverSettings`` (imported on use: the dynamics package loads numba and scipy)."""
    from webgear.physics.dynamics.settings import SolverSettings
    return SolverSettings

STAGE_KEYS = ("lyapunov", "record_series")
"""Settings each stage chooses itself (never part of a campaign's settings)."""
_STAGE_WHY = ("is chosen by each stage (off for the data and the verification, whose window metrics it never "
              "changes; the summary runs as webgear simulate does): leave it out of [solver]")


def settings_fields() -> tuple[str, ...]:
    """The ``SolverSettings`` fields a campaign may set (every field but ``STAGE_KEYS``)."""
    return tuple(f.name for f in fields(_settings_class()) if f.name not in STAGE_KEYS)


def read_solver(t: Mapping[str, Any], space_solver: Mapping[str, Any], R: Reader) -> dict[str, Any]:
    """The campaign's solver settings: the space file's ``[settings.solver]`` (less ``STAGE_KEYS``)
    with the campaign file's ``[solver]`` table ``t`` over it, checked as ``SolverSettings``; every
    problem goes to ``R`` under the key the user wrote (``solver.KEY``)."""
    allowed = settings_fields()
    for k in STAGE_KEYS:
        if k in t:
            R.add(f"solver.{k}", t[k], _STAGE_WHY)
    R.keys({k: v for k, v in t.items() if k not in STAGE_KEYS}, "solver", allowed)
    from_space = {k: v for k, v in space_solver.items() if k in allowed}
    own = {k: v for k, v in t.items() if k in allowed}
    merged = {**from_space, **own}
    try:
        _settings_class()().updated(**merged)
    except InputError as err:
        for p in err.problems:
            key = p.field.split(".", 1)[-1]
            where = f"solver.{key}" if key in own else f"space settings.solver.{key}"
            R.add(where, p.value, p.allowed, p.unit)
        return {}
    return dict(sorted(merged.items()))


def data_settings(solver: Mapping[str, Any]) -> Any:
    """The settings of a dataset point and of a verified one: the campaign's ``solver`` with the
    Lyapunov estimate and the series off (``webgear.physics.datagen.response.SOLVER_DEFAULTS``)."""
    from webgear.physics.datagen.response import SOLVER_DEFAULTS
    return _settings_class()().updated(**{**SOLVER_DEFAULTS, **solver})


def simulate_settings(solver: Mapping[str, Any]) -> Any:
    """The settings of ``webgear simulate --solver KEY=VALUE ...`` with the campaign's ``solver``:
    what the summary's verified dicts are computed at."""
    return _settings_class()().updated(**solver)


def changed(solver: Mapping[str, Any]) -> dict[str, Any]:
    """The campaign's settings that differ from ``SolverSettings()``'s defaults."""
    d = asdict(_settings_class()())
    return {k: v for k, v in solver.items() if d.get(k) != v}


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    return str(v) if isinstance(v, str) else repr(v)


def simulate_command(design_file: Any, bearing: str, solver: Mapping[str, Any]) -> str:
    """The ``webgear simulate`` command line that reproduces ``design_file`` as the campaign
    verified it: the verification's ``bearing`` (``--bearing`` unless the default reynolds) and
    one ``--solver KEY=VALUE`` per setting that differs from the defaults."""
    parts = ["webgear", "simulate", "--design", str(design_file)]
    if bearing != "reynolds":
        parts += ["--bearing", bearing]
    for k, v in changed(solver).items():
        parts += ["--solver", f"{k}={_toml_value(v)}"]
    return shlex.join(parts)


def surrogate_settings_differ(model: Any, solver: Mapping[str, Any]) -> dict[str, Any]:
    """The campaign's own settings (``solver``: name -> [the surrogate's data, the campaign's]) that
    ``model``'s training data were made at other values of: empty when they agree or the model does
    not record them. A default the physics changed since the data were made is the physics
    fingerprint's business (``webgear.physics.fingerprint``), not the campaign's."""
    made = (((getattr(model, "manifest_", None) or {}).get("evaluator") or {}).get("settings") or {}).get("solver")
    if not isinstance(made, Mapping):
        return {}
    try:
        theirs = asdict(_settings_class()().updated(**{k: v for k, v in made.items() if k in settings_fields()}))
    except (InputError, TypeError):
        return {"solver": [dict(made), dict(solver)]}
    ours = asdict(simulate_settings(solver))
    return {k: [theirs.get(k), ours[k]] for k in solver if theirs.get(k) != ours.get(k)}
