"""What a data generator evaluates: the ``Evaluator`` record (a batched physics function with its
declared inputs, outputs and settings) and the check of an evaluator's settings. The registry of
named evaluators is ``evaluators``; the evaluators themselves live beside their physics
(``evaluators`` for the bearings, ``response_run`` for the full dynamic model).
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

import numpy as np

from ..errors import InputError, Problem
from ..space import DesignSpace


@dataclass(frozen=True)
class Evaluator:
    """A batched physics function with declared inputs, outputs and settings."""

    name: str
    inputs: DesignSpace            # the domain the physics accepts
    outputs: dict[str, str]        # name -> unit
    settings: dict[str, Any]       # physics settings, defaults filled in
    function: Callable[[dict[str, np.ndarray]], dict[str, np.ndarray]]
    groups: dict[str, list[str]] = field(default_factory=dict)
    doc: str = ""
    # inputs a spec must declare (None: every input of the domain; () : any subset)
    required: tuple[str, ...] | None = None
    # further checks of a spec's space (e.g. inputs that go together)
    check_space: Callable[[DesignSpace], list[Problem]] | None = None
    # string outputs (name -> what they hold), returned beside the numbers
    labels: dict[str, str] = field(default_factory=dict)
    # outputs that may be null on a point whose status is "ok" (the quantity does not exist there)
    nullable: frozenset[str] = frozenset()
    # settings a worker rebuilds this evaluator from (None: the spec's settings)
    task_settings: dict[str, Any] | None = None

    def __call__(self, values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return self.function(values)


def checked_settings(name: str, given: Mapping[str, Any], defaults: Mapping[str, Any]) -> dict[str, Any]:
    """An evaluator's settings ``given`` merged over its ``defaults``; a key it does not know is an
    ``InputError`` naming it (with the closest known key)."""
    problems = []
    for k in given:
        if k not in defaults:
            close = difflib.get_close_matches(k, list(defaults), n=1, cutoff=0.5)
            problems.append(Problem(f"evaluator.settings.{k}", given[k], f"is not a setting of '{name}'",
                                    hint=f"did you mean '{close[0]}'?" if close else
                                    "settings: " + (", ".join(defaults) or "none")))
    if problems:
        raise InputError(problems, "dataset spec")
    return {**defaults, **given}
