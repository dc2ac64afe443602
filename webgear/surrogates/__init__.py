"""webgear surrogates: fast learned stand-ins for the physics, with their uncertainty.

- ``MLPSurrogate`` (``webgear.surrogates.model``): deep ensemble of torch MLPs with the scikit-learn
  contract (``fit``, ``predict``, ``predict_std``, ``save``, ``load``) on a ``DesignSpace``.
- ``BearingSurrogate`` (``webgear.surrogates.bearing``): a trained ensemble behind the physics
  ``BearingModel`` protocol; ``bundled()`` is the model shipped in ``webgear/surrogates/data/``.
- ``train_bearing``, ``assess_bearing``, ``learning_curve`` (``webgear.surrogates.train``).
- ``ResponseSurrogate`` (``webgear.surrogates.response``): the full dynamic model's responses over a
  design space (regression and motion/failure classifier ensembles, exact ring quantities and
  feasibility); ``bundled_response()``, ``load_response(path)``; training and quality record in
  ``webgear.surrogates.response_quality``. ``HarmonicResponseSurrogate`` (``webgear.surrogates.response_harmonic``):
  its harmonic tier, the design's linear harmonic balance plus networks that learn what it
  misses, gated where a spline stop engages; ``bundled_response(tier="harmonic")``. These load on
  first use (``import surrogates`` stays light).

Imports ``physics`` (design spaces, datasets, the bearing protocol), never ``optimize`` or
``reports``. See ``docs/surrogates.md``.
"""

from .bearing import BearingSurrogate, SurrogateRangeWarning, bundled
from .model import MLPSurrogate
from .train import assess_bearing, learning_curve, train_bearing

__all__ = ["BearingSurrogate", "SurrogateRangeWarning", "bundled", "MLPSurrogate", "assess_bearing",
           "learning_curve", "train_bearing", "ResponseSurrogate", "HarmonicResponseSurrogate", "bundled_response", "load_response"]


def __getattr__(name: str):
    if name == "ResponseSurrogate":
        from .response import ResponseSurrogate
        return ResponseSurrogate
    if name == "HarmonicResponseSurrogate":
        from .response_harmonic import HarmonicResponseSurrogate
        return HarmonicResponseSurrogate
    if name in ("bundled_response", "load_response"):
        from . import response_io
        return getattr(response_io, name)
    raise AttributeError(f"module 'webgear.surrogates' has no attribute {name!r}")
