"""webgear physics: the full model of the elastic-web herringbone gear pair.

The model itself (designs, ring, grooves, mesh, bearings, dynamics, ``webgear.physics.evaluate``) is
numerics on numpy, scipy and numba, and importing or running it loads nothing else: no pandas,
pyarrow or dask (``tests/unit/test_imports.py`` checks it). ``webgear.physics.datagen``, the data
generator, stores datasets with pandas and pyarrow and can fan out on dask; it is imported only
by whoever generates or reads datasets. Physics knows nothing of ``surrogates``, ``optimize`` or
``reports``. Everything is in SI units inside; degrees and rpm are converted once, at the edge
(the design file and the CLI).
"""

__all__ = ["__version__"]
__version__ = "0.1.0"
