"""CampaignSpec records built directly from webgear.optimize.specs (the TOML reader is webgear.optimize.config)."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from webgear.optimize.specs import (Band, Budget, CampaignSpec, ConstraintsSpec, ExactLimits, ExecutorSpec, LearnedLimit,
                            ObjectiveSpec, SamplerSpec, SearchSpec, StorageSpec, VerificationSpec)

TIMING = "gear_pair.errors.timing_error_m"
BAND = Band(TIMING, -5e-6, 5e-6, 3)


def make_spec(*, objective: ObjectiveSpec | None = None, constraints: ConstraintsSpec | None = None,
              search: SearchSpec | None = None, sampler: SamplerSpec | None = None,
              materials: dict[str, Any] | None = None, **budget: Any) -> CampaignSpec:
    """The default campaign: robust imbalance over the +-5 um timing band."""
    return CampaignSpec(
        name="test", base_design="located", space="web_design", space_table={},
        objective=objective or ObjectiveSpec(bands=(BAND,)),
        constraints=constraints or ConstraintsSpec(),
        search=search or SearchSpec(), budget=replace(Budget(), **budget),
        sampler=sampler or SamplerSpec(), storage=StorageSpec(), executor=ExecutorSpec(),
        verification=VerificationSpec(), materials=materials or {})


__all__ = ["BAND", "TIMING", "make_spec", "Band", "ConstraintsSpec", "ExactLimits", "LearnedLimit",
           "ObjectiveSpec", "SamplerSpec", "SearchSpec"]
