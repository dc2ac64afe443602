"""A ``Document`` as one self-contained HTML file (``render_html``) and as a PDF (``render_pdf``).

The HTML comes from the jinja2 template ``webgear/reports/templates/report.html.j2``: a title block, a
table of contents, the sections, the provenance table, and a print style sheet for A4 (figures and
tables scale to the text width, long lines wrap, a figure is never split across pages). Figures
are inline SVG (text kept as text, so it is searchable and sharp in the PDF); nothing refers to
anything outside the file: no URL, no font, no script, and the SVG's XML namespace declarations
and RDF metadata (URIs, never fetched, but URLs all the same) are dropped, as HTML5 places inline
``<svg>`` in the SVG namespace by itself. Each figure's element ids get a prefix of their own, so
two figures never share an id.

The PDF is headless Chromium's print of that same HTML file (see ``render_pdf`` for why).
"""

from __future__ import annotations

import io
import math
import os
import re
import shutil
import subprocess
from pathlib import Path
from typing import Any

from markupsafe import Markup, escape

from webgear.physics.errors import InputError, Problem
from webgear.physics.fileio import atomic_output, write_atomic

from .document import Code, Document, Figure, Section, Table

CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome", "chrome")
"""Executables tried for the browser, in order (Debian's package installs ``chromium``)."""


def format_number(value: Any, digits: int = 4) -> Markup:
    """A table cell: ``digits`` significant digits, powers of ten as 1.23×10<sup>-5</sup> outside
    [1e-3, 1e6), booleans as yes/no, None and NaN as an en dash, text escaped."""
    if value is None:
        return Markup("&ndash;")
    if isinstance(value, bool):
        return Markup("yes" if value else "no")
    if isinstance(value, int):
        return Markup(f"{value:d}")
    if isinstance(value, float) or hasattr(value, "dtype"):
        try:
            v = float(value)
        except (TypeError, ValueError):
            return escape(str(value))
        if not math.isfinite(v):
            return Markup("&ndash;")
        if v == 0.0:
            return Markup("0")
        if 1e-3 <= abs(v) < 1e6:
            return Markup(f"{v:.{digits}g}".replace("-", "&minus;"))
        mant, exp = f"{v:.{max(digits - 1, 0)}e}".split("e")
        return Markup(f"{mant.replace('-', '&minus;')}&times;10<sup>{int(exp)}</sup>")
    return escape(str(value))


_ID = re.compile(r'\bid="([^"]+)"')


def svg_of(fig: Any, prefix: str) -> Markup:
    """A matplotlib figure as inline SVG markup (closed afterwards), ids prefixed by ``prefix``."""
    import matplotlib
    buf = io.StringIO()
    with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": prefix}):
        fig.savefig(buf, format="svg", bbox_inches="tight", dpi=150, metadata={"Date": None})
    _close(fig)
    text = buf.getvalue()
    text = text[text.index("<svg"):]                                   # no XML prolog or DOCTYPE
    text = re.sub(r"<metadata>.*?</metadata>", "", text, flags=re.S)    # RDF with its namespace URIs
    text = re.sub(r'\s+xmlns(:\w+)?="[^"]*"', "", text)                 # HTML5 knows inline svg
    for name in set(_ID.findall(text)):
        new = f"{prefix}-{name}"
        text = text.replace(f'id="{name}"', f'id="{new}"').replace(f"#{name})", f"#{new})") \
                   .replace(f'href="#{name}"', f'href="#{new}"')
    # the page sizes it: full text width at most, its own width at least (height from the viewBox)
    text = re.sub(r'<svg([^>]*?)\swidth="([^"]*)"\sheight="[^"]*"', r'<svg\1 style="max-width: \2"', text, count=1)
    return Markup(text)


def _close(fig: Any) -> None:
    try:
        import matplotlib.pyplot as plt
        plt.close(fig)
    except Exception:  # a Figure made without pyplot has nothing to close
        pass


def _cell(v: Any, digits: int) -> dict[str, Any]:
    num = isinstance(v, (int, float)) and not isinstance(v, bool) or hasattr(v, "dtype")
    return {"text": format_number(v, digits), "num": bool(num)}


def _block(b: Any, n: int) -> dict[str, Any]:
    if isinstance(b, Figure):
        return {"kind": "figure", "svg": svg_of(b.fig, f"f{n}"), "caption": b.caption, "n": n}
    if isinstance(b, Table):
        return {"kind": "table", "headers": list(b.headers), "caption": b.caption,
                "rows": [[_cell(v, b.digits) for v in row] for row in b.rows]}
    if isinstance(b, Code):
        return {"kind": "code", "text": b.text, "caption": b.caption}
    if isinstance(b, str):
        return {"kind": "text", "text": b}
    raise InputError(Problem("block", type(b).__name__, "must be str, Table, Figure or Code"))


def _sections(doc: Document) -> list[dict[str, Any]]:
    """The sections as the template wants them (each block a dict with its ``kind``). The
    provenance record (``doc.provenance``) opens the section with id ``provenance`` when there
    is one, else it is a last section of its own."""
    record = Table(["item", "value"], [[k, v if isinstance(v, (int, float)) else str(v)]
                                       for k, v in doc.provenance.items()], "Provenance record.", digits=6)
    secs = list(doc.sections)
    if doc.provenance and not any(s.id == "provenance" for s in secs):
        secs.append(Section("provenance", "Provenance"))
    out, n = [], 0
    for s in secs:
        blocks = ([record] if s.id == "provenance" and doc.provenance else []) + list(s.blocks)
        rendered = []
        for b in blocks:
            n += isinstance(b, Figure)
            rendered.append(_block(b, n))
        out.append({"id": s.id, "title": s.title, "blocks": rendered})
    return out


def html_of(doc: Document) -> str:
    """The report as one HTML string (see the module docstring)."""
    import jinja2
    env = jinja2.Environment(loader=jinja2.PackageLoader("webgear.reports", "templates"),
                             autoescape=True, undefined=jinja2.StrictUndefined, trim_blocks=True,
                             lstrip_blocks=True)
    return env.get_template("report.html.j2").render(doc=doc, sections=_sections(doc))


def render_html(doc: Document, path: str | os.PathLike[str], overwrite: bool = True) -> Path:
    """Write ``doc`` as one self-contained HTML file at ``path`` (atomically) and return it."""
    return write_atomic(path, html_of(doc), overwrite=overwrite)


def find_chromium() -> str | None:
    """The headless browser's executable (``WEBGEAR_CHROMIUM`` first), or None."""
    env = os.environ.get("WEBGEAR_CHROMIUM")
    if env:
        return shutil.which(env) or (env if Path(env).is_file() else None)
    for name in CHROMIUM_NAMES:
        found = shutil.which(name)
        if found:
            return found
    return None


NO_CHROMIUM = ("needs headless Chromium to print the HTML: install it (Debian/Ubuntu: apt-get install chromium) "
               "or set WEBGEAR_CHROMIUM to a Chrome or Chromium executable")
"""What ``--pdf`` is refused with when no browser is found."""


def require_chromium(pdf_path: str | os.PathLike[str]) -> str:
    """The browser's executable, or ``InputError`` naming ``--pdf``: called before a report's work
    starts, so that a PDF asked for on a machine without a browser is refused at once."""
    exe = find_chromium()
    if exe is None:
        raise InputError(Problem("--pdf", str(pdf_path), NO_CHROMIUM))
    return exe


def render_pdf(html_path: str | os.PathLike[str], pdf_path: str | os.PathLike[str],
               overwrite: bool = True, timeout_s: float = 120.0) -> Path:
    """Print the HTML file ``html_path`` to ``pdf_path`` with headless Chromium and return it.

    Why Chromium: the PDF is the very rendering the reader sees in a browser (the same HTML, the
    same inline SVG, the same print style sheet), so the two cannot drift apart, and there is
    one layout to check, not two; WeasyPrint would be a second CSS engine with its own SVG
    support, and matplotlib's PdfPages cannot lay out text and tables. Chromium's
    ``--generate-pdf-document-outline`` (Chromium >= 122; an older one ignores the flag) turns
    the headings into the PDF outline (bookmarks); ``--no-pdf-header-footer`` drops the date and
    URL lines the browser would print on each page. The browser runs with ``--no-sandbox``
    (needed as root and in containers; it reads only our own local file).

    Raises ``InputError`` when no Chromium is installed (Debian: ``apt-get install chromium``)
    or the print fails.
    """
    exe = require_chromium(pdf_path)
    src = Path(html_path).resolve()
    with atomic_output(pdf_path, overwrite, field="--pdf", suffix=".pdf") as tmp:
        cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
               "--no-pdf-header-footer", "--generate-pdf-document-outline",
               f"--print-to-pdf={Path(tmp).resolve()}", src.as_uri()]
        try:
            res = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s, check=False)
        except subprocess.TimeoutExpired:
            raise InputError(Problem("--pdf", str(pdf_path), f"Chromium did not finish printing in {timeout_s:g} s"))
        if res.returncode != 0 or not Path(tmp).is_file() or Path(tmp).stat().st_size == 0:
            tail = (res.stderr or "").strip().splitlines()[-1:] or ["no message"]
            raise InputError(Problem("--pdf", str(pdf_path), f"Chromium failed to print (exit {res.returncode}: "
                                     f"{tail[0]})"))
    return Path(pdf_path)
