"""Cross-field checks of a design: materials exist, parts fit together, geometry is sound.

Each check returns ``Problem`` records naming the key, the value, the unit and what is
allowed; ``Design.__post_init__`` raises them all together.
"""

from __future__ import annotations

from contextlib import contextmanager
from contextvars import ContextVar
from typing import TYPE_CHECKING, Iterator

from .errors import DesignError, Problem
from .limits import operating_problems
from .materials import RIGID
from .mesh.geometry import HelicalGeometry, geometry_problems, helical_geometry, same_geometry
from .ring_radial import radial_fit_problems

if TYPE_CHECKING:
    from .design import Design, GearPair

_KNOWN: ContextVar[tuple["GearPair", HelicalGeometry] | None] = ContextVar("known_geometry", default=None)


@contextmanager
def known_geometry(pair: "GearPair", geometry: HelicalGeometry) -> Iterator[None]:
    """Inside the block, a design checked whose gear pair has ``pair``'s geometry (``same_geometry``:
    a design that changes another section, or the pair's errors) takes ``geometry``
    (``helical_geometry(pair)``, which the caller has) instead of deriving it again: a model build at
    another operating point, or a batch of space points of one base design, derives it once."""
    token = _KNOWN.set((pair, geometry))
    try:
        yield
    finally:
        _KNOWN.reset(token)


def geometry_of(pair: "GearPair") -> HelicalGeometry:
    """``helical_geometry(pair)``, or the one ``known_geometry`` gives for a pair of the same geometry."""
    known = _KNOWN.get()
    if known is not None and same_geometry(known[0], pair):
        return known[1]
    return helical_geometry(pair)


def fit_problems(d: "Design") -> list[Problem]:
    """The cross-field problems of ``d``, whose sections are of the right types (``Design`` checks
    that first, where the types are defined: this module reads a design, it never builds one)."""
    try:
        lib = d.library
    except DesignError as err:
        return list(err.problems)
    out: list[Problem] = []
    names = sorted(lib)
    if d.gear_pair.material not in lib:
        out.append(Problem("gear_pair.material", d.gear_pair.material,
                           "is not a known material; choose one of " + ", ".join(names)))
    if d.ring.material != RIGID and d.ring.material not in lib:
        out.append(Problem("ring.material", d.ring.material,
                           f"is not a known material; choose '{RIGID}' or one of " + ", ".join(names)))
    g = geometry_of(d.gear_pair)  # once, for every check below (or the caller's: known_geometry)
    out += geometry_problems(d.gear_pair, geometry=g)
    if out:
        return out
    out += operating_problems(d, g)
    r = d.ring
    if r.outer_diameter_m >= g.root_diameter_gear_m:
        out.append(Problem("ring.thickness_m", r.thickness_m,
                           f"makes the ring's outer diameter {r.outer_diameter_m * 1e3:.3f} mm (big end) reach "
                           f"the gear root circle {g.root_diameter_gear_m * 1e3:.3f} mm: the ring must fit "
                           "inside the rim", "m"))
    if r.load_path == "radial":
        out += radial_fit_problems(d)
    if r.min_aperture_m <= d.groove.gear.bore_m:
        out.append(Problem("ring.min_aperture_m", r.min_aperture_m,
                           f"must exceed the web bore groove.gear.bore_m = {d.groove.gear.bore_m}", "m"))
    for name, root in (("pinion", g.root_diameter_pinion_m), ("gear", g.root_diameter_gear_m)):
        gr = getattr(d.groove, name)
        if gr.diameter_m >= root:
            out.append(Problem(f"groove.{name}.diameter_m", gr.diameter_m,
                               f"must be < the {name} root diameter {root * 1e3:.3f} mm (a relief groove is "
                               "cut below the teeth)", "m"))
    j = d.bearing.journal
    if d.groove.pinion.bore_m >= j.diameter_m:
        out.append(Problem("groove.pinion.bore_m", d.groove.pinion.bore_m,
                           f"must be < the journal diameter bearing.journal.diameter_m = {j.diameter_m}", "m"))
    t = d.bearing.thrust
    if t.inner_radius_m <= 0.5 * d.groove.pinion.bore_m:
        out.append(Problem("bearing.thrust.inner_radius_m", t.inner_radius_m,
                           "must exceed the pinion bore radius", "m"))
    return out
