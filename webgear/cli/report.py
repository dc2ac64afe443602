"""``webgear report campaign|paper``: design reports as one self-contained HTML file and a PDF
(``webgear.reports.render``; the PDF is headless Chromium's print of the HTML)."""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

from ._progress import Stages, note_cold_kernels
from .common import Output, add_force_arg, check_outputs, emit_json, wrote

_CAMPAIGN = """\
Write the report of a campaign run folder (webgear campaign run): the problem, the data, the
surrogate, the search (optuna's views, Sobol' indices on the surrogate), verification, the
recommended design beside the baseline (full-model histories, spectra, a speed sweep) and
provenance, after the answer (the recommended design against the baseline and the best
material, the objective predicted and verified, the limits' margins). What the report needs
beyond the run's own files (the search problem's tables, the Sobol' indices, the full-model
runs) is computed once and stored in RUN_DIR/report/; --force then only renders again, in
seconds. One self-contained HTML file (default RUN_DIR/report.html), readable offline and
printable on A4; --pdf also prints it to PDF with headless Chromium (apt-get install chromium)."""

_PAPER = """\
Write the report of the seed paper's studies re-run with webgear, beside what the paper reports,
from the CSVs of `make demo` (--demo-dir); --run-missing computes the ones that are missing
first."""


def _write(doc: Any, out: Path, pdf: str | None, as_json: bool, t0: float) -> int:
    from webgear.reports.render import render_html, render_pdf
    html = render_html(doc, out)
    wrote(html, "report")
    result: dict[str, Any] = {"html": str(html), "html_bytes": html.stat().st_size, "pdf": None, "pages": None,
                              "sections": doc.section_titles()}
    if pdf:
        p = render_pdf(html, pdf)
        wrote(p, "PDF")
        result["pdf"], result["pages"] = str(p), _pages(p)
    result["seconds"] = round(time.perf_counter() - t0, 1)
    if as_json:
        emit_json(result)
    else:
        print(f"report: {html} ({result['html_bytes'] / 1e6:.2f} MB)"
              + (f", {result['pdf']} ({result['pages']} pages)" if pdf else "") + f" in {result['seconds']} s")
    return 0


def _browser(pdf: str | None) -> None:
    """A PDF needs a browser: without one, --pdf is refused before the report is built."""
    if pdf:
        from webgear.reports.render import require_chromium
        require_chromium(pdf)


def _pages(pdf: Path) -> int | None:
    try:
        import pypdf
    except ImportError:   # pypdf is a test dependency: the page count is a courtesy
        return None
    return len(pypdf.PdfReader(str(pdf)).pages)


def _campaign(args: argparse.Namespace) -> int:
    from webgear.reports.campaign import campaign_report
    t0 = time.perf_counter()
    run = Path(args.run_dir)
    out = Path(args.out) if args.out else run / "report.html"
    check_outputs(args.force, Output("--out", str(out)), Output("--pdf", args.pdf))
    _browser(args.pdf)
    from webgear.optimize.report_data import needs_full_model, report_data
    if not args.no_full_model and needs_full_model(run):
        note_cold_kernels()
    stage = Stages()
    # what the report shows beyond the run's own files: computed once, stored in the run folder
    report_data(run, full_model=not args.no_full_model, progress=stage, on_write=lambda f: wrote(f, "report record"))
    doc = campaign_report(run, full_model=not args.no_full_model, progress=stage)
    stage("writing the HTML" + (" and printing the PDF" if args.pdf else ""))
    return _write(doc, out, args.pdf, args.json, t0)


def _paper(args: argparse.Namespace) -> int:
    from webgear.physics.errors import InputError, Problem
    t0 = time.perf_counter()
    try:
        from webgear.reports.paper import paper_report
    except ImportError as err:
        raise InputError(Problem("report paper", "", f"is not available in this installation ({err})"))
    out = Path(args.out or "paper_report.html")
    check_outputs(args.force, Output("--out", str(out)), Output("--pdf", args.pdf))
    _browser(args.pdf)
    computed: list[str] = []
    if args.run_missing:
        from webgear.physics.studies import make_missing
        note_cold_kernels()
        computed = make_missing(args.demo_dir, progress=Stages())
    return _write(paper_report(args.demo_dir, computed=computed), out, args.pdf, args.json, t0)


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``webgear report`` (campaign, paper) to the command parser."""
    p = sub.add_parser("report", help="design reports (HTML and PDF): a campaign's, the seed paper's studies")
    s = p.add_subparsers(dest="report_command", metavar="REPORT", required=True)
    c = s.add_parser("campaign", help="the report of a campaign run folder", description=_CAMPAIGN,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    c.add_argument("run_dir", metavar="RUN_DIR", help="a campaign run folder (webgear campaign run --out RUN_DIR)")
    c.add_argument("--out", metavar="FILE.html", help="the HTML file (default RUN_DIR/report.html)")
    c.add_argument("--pdf", metavar="FILE.pdf", help="also print the report to this PDF (headless Chromium)")
    c.add_argument("--no-full-model", action="store_true",
                   help="leave out the full-model histories, spectra and speed sweep (not computed when they are "
                        "not stored yet)")
    c.add_argument("--json", action="store_true", help="print the paths written, the page count and the sections")
    add_force_arg(c, "an existing --out or --pdf file")
    c.set_defaults(func=_campaign)
    q = s.add_parser("paper", help="the seed paper's studies re-run, beside the paper", description=_PAPER)
    q.add_argument("--out", metavar="FILE.html", help="the HTML file (default paper_report.html)")
    q.add_argument("--pdf", metavar="FILE.pdf", help="also print the report to this PDF (headless Chromium)")
    q.add_argument("--demo-dir", default="demo", metavar="DIR", help="the folder of the demo's CSVs (default demo)")
    q.add_argument("--run-missing", action="store_true",
                   help="compute the CSVs DIR lacks first (the demo's sweeps; the long speed sweep takes minutes)")
    q.add_argument("--json", action="store_true", help="print the paths written, the page count and the sections")
    add_force_arg(q, "an existing --out or --pdf file")
    q.set_defaults(func=_paper)
