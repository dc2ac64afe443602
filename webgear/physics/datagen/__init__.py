"""Data generation: sample a design space, fan evaluations out, store a dataset.

``load_spec(path)`` reads and checks a dataset spec (``webgear.physics.datagen.spec``);
``generate(spec, out, executor)`` evaluates it into a dataset folder (``webgear.physics.datagen.run``)
with one of the executors of ``webgear.physics.datagen.executors``; ``load_dataset(path)`` reads it back
(``webgear.physics.datagen.store``). Samplers live in ``webgear.physics.datagen.sampling``, the physics that can
be sampled in ``webgear.physics.datagen.evaluators``. See ``docs/datagen.md``.
"""

from .evaluators import REGISTRY, Evaluator, get_evaluator
from .executors import DaskExecutor, InProcessExecutor, LocalPoolExecutor, TaskLost
from .run import GenerateResult, generate, make_chunks
from .sampling import sample, strata
from .spec import DatasetSpec, load_spec, space_problems
from .store import Store, load_dataset

__all__ = ["REGISTRY", "Evaluator", "get_evaluator", "DaskExecutor", "InProcessExecutor", "LocalPoolExecutor",
           "TaskLost", "GenerateResult", "generate", "make_chunks", "sample", "strata", "DatasetSpec", "load_spec",
           "space_problems", "Store", "load_dataset"]
