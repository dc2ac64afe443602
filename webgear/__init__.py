"""webgear: dynamics, surrogates and design search for elastic-web herringbone gears.

The front door: ``import webgear`` gives the public API in one place.

    import webgear
    d = webgear.load_design("reference")                  # or a path to your TOML file
    steel = d.updated({"ring.material": "spring_steel"})  # validated like a file
    r = webgear.evaluate(d)                               # full 26-DOF model: r.dlc, r.lsc, r.motion, r.status
    rs = webgear.evaluate([d, steel])                     # a list is one batch: one item per design
    fast = webgear.SolverSettings(lyapunov=False)         # how to integrate; never rebuilds a model
    opts = webgear.ModelOptions(bearing=webgear.bundled_bearing())  # what the model is made of
    r2 = webgear.evaluate(d, options=opts, settings=fast)
    sr = webgear.sweep(d, "speed_rpm", [6000.0, 8000.0], settings=fast)  # one batch over a parameter
    sr.rows()                                             # flat records (CSV), failed points included

Designs: ``load_design``, ``reference_design``, ``Design`` (``Design.updated``, ``to_toml``),
``Operating``, ``design_summary``; ``search_catalogue`` (the materials a design search chooses from:
the library's physical ones plus a design's own).
Full model: ``evaluate``, ``build_model``, ``solve``, ``ModelOptions``, ``SolverSettings``,
``Response``, ``Status``, ``Model``; ``harmonic_response(build_model(d))``, the model linearised at
its static solution and solved in the frequency domain (``webgear.physics.dynamics.harmonic``), and
``harmonic_batch(models or designs)``, the same for many designs in one call (``HarmonicBatch``).
Sweeps: ``sweep``, ``material_comparison``, ``SweepResult``.
Surrogates: ``bundled_bearing()``, the shipped torch surrogate of the journal bearing (a
``BearingModel`` to pass as ``ModelOptions(bearing=...)``); ``bundled_response()``, the shipped
response surrogate of the located design (DLC, LSC, imbalance, motion class over the design
space, ``webgear.surrogates.response``), and ``load_response(path)`` for one you trained
(``webgear train response``).
Campaigns: ``campaign(config, out)`` runs one (search on the response surrogate, verification on
the full model; the recommended design in ``RUN_DIR/recommended.toml``), ``load_campaign(path)``
reads and checks a campaign file, ``campaign_status(run_dir)`` reads a run back.
Errors: ``WebgearError``, ``InputError``, ``DesignError``, ``SolverError``, ``Problem``.

Everything is also importable from its own module (``physics.*``, ``surrogates.*``); the names
here are loaded on first use, so ``import webgear`` stays light (no numba, torch, pandas or
dask until a name that needs them is touched). The command-line interface is ``webgear.cli``.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from webgear.physics import __version__
from webgear.physics.plugins import register_bearing_model

# the one registration of the bundled bearing surrogate: a spec's, campaign's or verification's
# `bearing = "surrogate"` resolves to it. This module runs before any module of the package (a worker
# process's too), so every part sees it; the target is a string, so physics never imports surrogates
register_bearing_model("surrogate", "webgear.surrogates.bearing:bundled")

if TYPE_CHECKING:
    from webgear.physics.bearing.protocol import BearingModel

_EXPORTS = {
    "Design": "webgear.physics.design", "Operating": "webgear.physics.design", "load_design": "webgear.physics.design",
    "reference_design": "webgear.physics.design", "design_summary": "webgear.physics.summary",
    "evaluate": "webgear.physics.evaluate", "build_model": "webgear.physics.dynamics.model", "Model": "webgear.physics.dynamics.model",
    "solve": "webgear.physics.dynamics.integrate", "ModelOptions": "webgear.physics.dynamics.settings",
    "SolverSettings": "webgear.physics.dynamics.settings", "Response": "webgear.physics.dynamics.response",
    "harmonic_response": "webgear.physics.dynamics.harmonic", "HarmonicResponse": "webgear.physics.dynamics.harmonic",
    "harmonic_batch": "webgear.physics.dynamics.harmonic_batch", "HarmonicBatch": "webgear.physics.dynamics.harmonic_batch",
    "Status": "webgear.physics.dynamics.response", "sweep": "webgear.physics.dynamics.sweep",
    "material_comparison": "webgear.physics.dynamics.sweep", "SweepResult": "webgear.physics.dynamics.sweep",
    "WebgearError": "webgear.physics.errors", "InputError": "webgear.physics.errors", "DesignError": "webgear.physics.errors",
    "SolverError": "webgear.physics.errors", "Problem": "webgear.physics.errors", "search_catalogue": "webgear.physics.materials",
    "load_campaign": "webgear.optimize.config", "campaign_status": "webgear.optimize.campaign", "CampaignResult": "webgear.optimize.campaign",
}
"""Public name -> the module that defines it (loaded on first attribute access)."""

__all__ = ["__version__", "bundled_bearing", "bundled_response", "campaign", "load_response", *sorted(_EXPORTS)]


def bundled_bearing() -> BearingModel:
    """The journal-bearing surrogate shipped with webgear (``webgear.surrogates.bundled``): a trained
    ensemble behind the ``BearingModel`` protocol, with its uncertainty; imports torch."""
    from webgear.surrogates import bundled
    return bundled()


def bundled_response(on_mismatch: str = "error", tier: str = "fast") -> Any:
    """A response surrogate shipped with webgear for the located design: ``tier="fast"``
    (``webgear/surrogates/data/response_located.pt``, a ``ResponseSurrogate``: microseconds a design, for
    search) or ``"harmonic"`` (``response_located_harmonic.pt``, a ``HarmonicResponseSurrogate``:
    the linear harmonic balance of each design plus the networks, tens of milliseconds a design,
    trusted where no spline stop engages); a clear ``InputError`` naming ``webgear train
    response`` while the file is missing. ``on_mismatch="warn"`` loads a model made by other
    physics with a warning instead of refusing it."""
    from webgear.surrogates.response_io import bundled_response as _bundled
    return _bundled(on_mismatch=on_mismatch, tier=tier)


def load_response(path: Any, on_mismatch: str = "error") -> Any:
    """A response surrogate from a model file (``webgear train response --out PATH``)."""
    from webgear.surrogates.response_io import load_response as _load
    return _load(path, on_mismatch=on_mismatch)


def campaign(config: Any = "located", out: Any = None, *, resume: bool = False, quick: bool = False,
             from_scratch: bool = False, progress: bool = True) -> Any:
    """Run a design campaign (``webgear campaign run``): ``config`` is a campaign file, a shipped
    campaign's name ("located") or a ``CampaignSpec`` (``load_campaign``); the run folder is
    ``out`` (default ``runs/NAME``). Returns a ``CampaignResult`` (``run_dir``, ``summary`` as in
    summary.json, ``status``, ``timings_s``); the recommended design is
    ``result.run_dir / "recommended.toml"``."""
    from webgear.optimize.campaign import run_campaign
    return run_campaign(config, out, resume=resume, quick=quick, from_scratch=from_scratch, progress=progress)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'webgear' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # later look-ups skip __getattr__
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
