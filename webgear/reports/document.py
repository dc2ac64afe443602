"""A report as plain records: a ``Document`` of ``Section``s, each a list of blocks (paragraphs,
``Table``s, ``Figure``s). The campaign report and the paper report build one; the renderer
(``webgear.reports.render``) turns it into one self-contained HTML file and a PDF.

Blocks:

- ``str``: a paragraph of plain text (escaped when rendered; no markup);
- ``Table``: headers with units, rows of values (numbers formatted by the renderer with
  ``digits`` significant digits), a caption;
- ``Figure``: a matplotlib figure (embedded as SVG, no external file), a caption;
- ``Code``: preformatted text (a design file, a command line).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence


@dataclass
class Table:
    """A table: ``headers`` (each with its unit, e.g. "imbalance (fraction)", "speed (rpm)"), ``rows``
    (one list per row; numbers are formatted to ``digits`` significant digits), ``caption``."""

    headers: Sequence[str]
    rows: Sequence[Sequence[Any]]
    caption: str = ""
    digits: int = 4


@dataclass
class Figure:
    """A matplotlib ``Figure`` (``fig``) with its ``caption``; the renderer embeds it as SVG and
    closes it. Size it for an A4 page (at most 6.5 x 8 inches)."""

    fig: Any
    caption: str = ""


@dataclass
class Code:
    """Preformatted text: a design file, a command line, a log excerpt."""

    text: str
    caption: str = ""


Block = Any  # str | Table | Figure | Code


@dataclass
class Section:
    """One section: an ``id`` (HTML anchor and PDF heading), a ``title`` and its blocks."""

    id: str
    title: str
    blocks: list[Block] = field(default_factory=list)


@dataclass
class Document:
    """A whole report: ``title``, ``subtitle``, ``sections`` in order, and ``provenance``
    (key -> value: webgear version, git revision, machine, seeds, commands, timings)."""

    title: str
    subtitle: str = ""
    sections: list[Section] = field(default_factory=list)
    provenance: dict[str, Any] = field(default_factory=dict)

    def section_titles(self) -> list[str]:
        """The titles of the sections, in order."""
        return [s.title for s in self.sections]
