"""The 26-DOF nonlinear dynamics of the elastic-web herringbone pair (seed Eq. 1-12, 34-35).

``build_model(design, operating, options) -> Model``, ``solve(models, settings, ...) -> Response``,
``sweep(...)``; model choices (``ModelOptions``) and solver settings (``SolverSettings``) are kept
apart; DOF order and sign conventions in ``dofs``; see ``docs/dynamics.md``.
"""

from .integrate import solve
from .model import Model, build_model
from .response import Response, Status
from .settings import ModelOptions, SolverSettings

__all__ = ["Model", "ModelOptions", "Response", "SolverSettings", "Status", "build_model", "solve"]
