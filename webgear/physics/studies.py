"""The seed paper's studies as ``make demo`` runs them: one sweep per CSV (``DEMO_SWEEPS``: which
design, which parameter, which ``webgear`` command makes it) and the same sweep from Python
(``make_csv``; ``make_missing`` for every CSV a folder lacks).

The paper report (``webgear.reports.paper``) only reads these CSVs and renders them; this module
is where they are computed. ``DEMO_SWEEPS`` mirrors the Makefile's demo target (a test checks
every command is there), so that the report, the demo and ``webgear report paper --run-missing``
compute the same thing.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from webgear.physics.fileio import write_atomic


@dataclass(frozen=True)
class DemoSweep:
    """One CSV of the demo: its ``name`` (demo/NAME.csv), the ``design``, the swept ``param`` and
    the ``webgear`` arguments that make it (``args``)."""

    name: str
    design: str
    param: str
    args: str
    start: float | None = None
    stop: float | None = None
    points: int | None = None
    log: bool = False
    pinion_axial_N_per_m: float | None = None
    shared_mesh: bool = False

    @property
    def command(self) -> str:
        """The shell command that writes this CSV (``webgear ARGS --csv demo/NAME.csv --force``)."""
        return f"webgear {self.args} --csv demo/{self.name}.csv --force"

    def values(self) -> list[Any]:
        """The swept values, as the CLI spaces them."""
        if self.param == "ring_material":
            from webgear.physics.dynamics.sweep import MATERIALS
            return list(MATERIALS)
        space = np.geomspace if self.log else np.linspace
        return [float(v) for v in space(self.start, self.stop, self.points)]


def _dyn(name: str, design: str, param: str, start=None, stop=None, points=None, log=False, axial=None,
         shared=False) -> DemoSweep:
    a = "sweep" + ("" if design == "reference" else f" --design {design}") + f" --param {param}"
    if start is not None:
        a += f" --from {start:g} --to {stop:g} --points {points}" + (" --log" if log else "")
    if shared:
        a += " --shared-mesh"
    if axial is not None:
        a += " --pinion-axial " + f"{axial:.0e}".replace("e+0", "e").replace("e+", "e")
    return DemoSweep(name, design, param, a, start, stop, points, log, axial, shared)


BEARING_SWEEP = DemoSweep("bearing_sweep", "reference", "speed_rpm",
                          "bearing sweep --design reference --load-N 2000")
"""Seed Fig. 8: the CLI's defaults (2000-16000 rpm, 15 speeds, e = 0.3, 0.5, 0.7 and 2000 N)."""

DEMO_SWEEPS: dict[str, DemoSweep] = {s.name: s for s in (
    BEARING_SWEEP,
    _dyn("fig10_materials", "reference", "ring_material"),
    _dyn("fig10_materials_located", "reference", "ring_material", axial=1e9),
    _dyn("fig11_12_speed", "reference", "speed_rpm", 1000, 15000, 60, shared=True),
    _dyn("fig13_14_power", "reference", "power_kW", 20, 1000, 12, log=True, shared=True),
    _dyn("fig15_input_fluctuation", "reference", "input_fluctuation", 0, 0.3, 7),
    _dyn("fig16_output_fluctuation", "reference", "output_fluctuation", 0, 0.3, 7),
    _dyn("fig17_pinion_groove", "reference", "pinion_groove_diameter_m", 0.02, 0.045, 6, axial=1e9),
    _dyn("fig18_gear_groove", "reference", "gear_groove_diameter_m", 0.03, 0.065, 6, axial=1e9),
    _dyn("fig19_groove_length", "reference", "pinion_groove_length_m", 0.005, 0.05, 6, axial=1e9),
    _dyn("fig20_web_mass", "reference", "web_mass_factor", 0.01, 10, 7, log=True),
    _dyn("located_materials", "located", "ring_material"),
    _dyn("located_speed", "located", "speed_rpm", 1000, 15000, 29, shared=True),
    _dyn("located_power", "located", "power_kW", 1, 1500, 12, log=True),
)}


def make_csv(sweep_def: DemoSweep, demo_dir: str | Path, values: Sequence[Any] | None = None) -> Path:
    """Run ``sweep_def`` from Python as its ``webgear`` command would (``values`` replaces the
    swept values, for small test runs) and write ``demo_dir/NAME.csv`` atomically."""
    rows = _bearing_rows(sweep_def, values) if sweep_def is BEARING_SWEEP else _sweep_rows(sweep_def, values)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
    return write_atomic(Path(demo_dir) / f"{sweep_def.name}.csv", buf.getvalue(), overwrite=True)


def _bearing_rows(s: DemoSweep, values: Sequence[Any] | None) -> list[dict]:
    from webgear.physics.bearing.sweep import speed_sweep
    from webgear.physics.design import load_design
    speeds = np.asarray(values if values is not None else np.linspace(2000.0, 16000.0, 15), float)
    return speed_sweep(load_design(s.design).bearing.journal, speeds, (0.3, 0.5, 0.7), 2000.0)


def _sweep_rows(s: DemoSweep, values: Sequence[Any] | None) -> list[dict]:
    from webgear.physics.design import load_design
    from webgear.physics.dynamics.settings import SolverSettings
    from webgear.physics.dynamics.sweep import sweep
    d = load_design(s.design)
    if s.pinion_axial_N_per_m is not None:
        d = d.updated({"bearing.pinion_axial.stiffness_N_per_m": s.pinion_axial_N_per_m})
    vals = list(values) if values is not None else s.values()
    # the CLI records the series of a material sweep (for its figure); the same here, same numbers
    settings = SolverSettings().updated(record_series=s.param == "ring_material")
    return sweep(d, s.param, vals, settings=settings, shared_mesh=s.shared_mesh).rows()


def make_missing(demo_dir: str | Path, progress: Callable[[str], None] | None = None) -> list[str]:
    """Compute every CSV of ``DEMO_SWEEPS`` that ``demo_dir`` lacks (the long speed sweep takes
    minutes); returns their names. A CSV that is there is left as it is."""
    out = []
    Path(demo_dir).mkdir(parents=True, exist_ok=True)
    for name, s in DEMO_SWEEPS.items():
        if not (Path(demo_dir) / f"{name}.csv").is_file():
            if progress is not None:
                progress(f"computing demo/{name}.csv ({s.command})")
            make_csv(s, demo_dir)
            out.append(name)
    return out
