"""Full-model points of the located campaign's space for the search model's tests: Sobol' candidates
of its search at every band point, as the campaign's own datasets hold them."""

from __future__ import annotations

from pathlib import Path
from typing import Any


def located_problem() -> tuple[Any, Any, Any]:
    """The located campaign's spec, its space as a dataset spec and its search problem."""
    from webgear.optimize.campaign import load
    from webgear.optimize.campaign_parts import space_spec_of
    from webgear.optimize.problem import SearchProblem
    from webgear.physics.design import load_design
    spec = load("located", False)
    base = load_design(spec.base_design)
    space_spec = space_spec_of(spec, base)
    return spec, space_spec, SearchProblem.from_spec(spec, space_spec.space, base)


def located_points(folder: Path, candidates: int, seed: int) -> Any:
    """``candidates`` Sobol' candidates (seed ``seed``) at the band's 3 points on the full model (the
    learned bearings, the campaign's solver settings), as a dataset frame."""
    from webgear.optimize.data import generate_points, points_of, sample_params
    from webgear.physics.datagen import LocalPoolExecutor
    _, space_spec, problem = located_problem()
    params = sample_params(problem, candidates, seed)
    spec = space_spec.with_points(points_of(problem, params), name=f"located-{seed}")
    return generate_points(spec, folder, LocalPoolExecutor(2), progress=False)
