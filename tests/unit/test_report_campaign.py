"""The campaign report (webgear.reports.campaign, webgear.reports.render, webgear report campaign), made from the
tiny campaign of the session fixture ``campaign_run``: the HTML parses, has every section, refers
to nothing outside itself and embeds every figure; the PDF opens, has the sections as its outline,
and every page renders; a real browser (headless Chromium) loads the HTML without a console error
and draws a page that is not blank.

Without Chromium (Debian: apt-get install chromium poppler-utils) the browser and PDF tests skip,
unless WEBGEAR_REQUIRE_CHROMIUM=1 (set by .ci/run), where they fail."""

from __future__ import annotations

import io
import json
import os
import re
import shutil
import subprocess
from contextlib import redirect_stdout

import numpy as np
import pytest

SECTIONS = {"answer": "The answer",
            "problem": "The problem", "data": "The data", "surrogate": "The surrogate", "search": "The search",
            "verification": "Verification", "recommended": "The recommended design", "provenance": "Provenance"}


def need(tool: str) -> str:
    """The tool's path; skip (or fail under WEBGEAR_REQUIRE_CHROMIUM=1) when it is missing."""
    from webgear.reports.render import find_chromium
    path = find_chromium() if tool == "chromium" else shutil.which(tool)
    if path is None:
        msg = (f"{tool} is not installed: the report's browser and PDF tests need headless Chromium and poppler "
               "(Debian/Ubuntu: apt-get install chromium poppler-utils; or set WEBGEAR_CHROMIUM to a Chrome binary)")
        if os.environ.get("WEBGEAR_REQUIRE_CHROMIUM") == "1":
            pytest.fail(msg + "; WEBGEAR_REQUIRE_CHROMIUM=1 makes this a failure")
        pytest.skip(msg)
    return path


@pytest.fixture(scope="module")
def report(campaign_run, tmp_path_factory):
    """The report made by the CLI (--json) in-process: (json result, html text, pdf path or None)."""
    from webgear.reports.render import find_chromium
    from webgear.cli.main import main
    out = tmp_path_factory.mktemp("report")
    run = shutil.copytree(campaign_run.run_dir, out / "run")   # the report stores its records there
    args = ["report", "campaign", str(run), "--out", str(out / "report.html"), "--json", "--no-full-model"]
    if find_chromium() is not None:
        args += ["--pdf", str(out / "report.pdf")]
    buf = io.StringIO()
    with redirect_stdout(buf):
        assert main(args) == 0
    result = json.loads(buf.getvalue())
    return result, (out / "report.html").read_text(encoding="utf-8"), result["pdf"]


def test_cli_json_names_paths_sections(report):
    result, html, _ = report
    assert result["sections"] == list(SECTIONS.values())
    assert result["html_bytes"] == len(html.encode("utf-8"))
    assert result["seconds"] < 120   # the report build (without the full-model runs); ~40-60 s on two busy cores


def test_html_parses_with_every_section_and_figure(report):
    import html5lib
    _, html, _ = report
    parser = html5lib.HTMLParser(strict=False, namespaceHTMLElements=False)
    root = parser.parse(html)
    assert not [e for e in parser.errors if "unexpected" in str(e[1])], parser.errors[:5]
    sections = {s.get("id"): s for s in root.iter("section")}
    assert set(SECTIONS) <= set(sections)
    toc = [a.get("href") for a in root.find(".//nav").iter("a")]
    assert toc == [f"#{k}" for k in SECTIONS]
    figures = list(root.iter("figure"))
    # the shipped-surrogate campaign: coverage; parity, residuals, calibration, confusion, verified parity;
    # history, parallel coordinates, importances, Sobol'
    assert len(figures) >= 10
    for f in figures:
        svg = [e for e in f.iter() if isinstance(e.tag, str) and e.tag.endswith("svg")]
        assert len(svg) == 1, f.get("id")
        drawn = [e for e in svg[0].iter() if isinstance(e.tag, str) and e.tag.split("}")[-1] in ("path", "use", "image")]
        assert len(drawn) > 10, f.get("id")
        assert f.find("figcaption") is not None
    ids = re.findall(r'\bid="([^"]+)"', html)
    assert len(ids) == len(set(ids)), "two elements share an id"


def test_html_refers_to_nothing_outside(report):
    _, html, _ = report
    assert "http:" not in html and "https:" not in html
    values = re.findall(r'\b(?:href|src|xlink:href)\s*=\s*"([^"]*)"', html)
    outside = [v for v in values if not (v.startswith("#") or v.startswith("data:image/png;base64,"))]
    assert outside == []
    assert "src=" not in re.sub(r'src="data:[^"]*"', "", html)
    non_data = re.sub(r'"data:[^"]*"', '""', html)
    assert "//" not in non_data
    assert re.findall(r"url\((?!#)", html) == []
    assert "<script" not in html and "<link" not in html and "@import" not in html


def test_pdf_opens_has_outline_and_every_page_renders(report, tmp_path):
    import matplotlib.image as mpimg
    import pypdf
    need("chromium")
    pdftoppm = need("pdftoppm")
    result, _, pdf = report
    reader = pypdf.PdfReader(pdf)
    n = len(reader.pages)
    assert n == result["pages"] and n >= 7   # a title page and at least a page per section

    def titles(items):
        for it in items:
            yield from titles(it) if isinstance(it, list) else [it.title]
    outline = list(titles(reader.outline))
    for i, title in enumerate(SECTIONS.values(), start=1):
        assert f"{i}. {title}" in outline, outline
    for page in reader.pages:   # A4 portrait, 595 x 842 pt, to a point
        np.testing.assert_allclose([float(page.mediabox.width), float(page.mediabox.height)], [595.0, 842.0], atol=1.5)
    subprocess.run([pdftoppm, "-r", "30", "-png", pdf, str(tmp_path / "p")], check=True, capture_output=True)
    pages = sorted(tmp_path.glob("p-*.png"))
    assert len(pages) == n
    for p in pages:
        assert np.var(mpimg.imread(p)[..., :3]) > 0, p.name


def test_browser_loads_without_console_error_and_draws(report, tmp_path):
    import matplotlib.image as mpimg
    exe = need("chromium")
    result, _, _ = report
    shot = tmp_path / "shot.png"
    res = subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                          "--enable-logging=stderr", "--v=0", "--window-size=1000,1400", f"--screenshot={shot}",
                          f"file://{result['html']}"], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    console = [line for line in res.stderr.splitlines() if "CONSOLE" in line or "net::ERR" in line
               or "Failed to load resource" in line]
    assert console == []
    img = mpimg.imread(shot)[..., :3]
    assert img.shape[0] > 100 and np.var(img) > 1e-4


def test_number_format_and_svg_embedding():
    from matplotlib.figure import Figure

    from webgear.reports.render import format_number, svg_of
    assert str(format_number(1.5e-6, 4)) == "1.500&times;10<sup>-6</sup>"
    assert str(format_number(-0.0123456, 3)) == "&minus;0.0123"
    assert str(format_number(float("nan"))) == "&ndash;" and str(format_number(None)) == "&ndash;"
    assert str(format_number(True)) == "yes" and str(format_number(12)) == "12"
    assert str(format_number("<b>")) == "&lt;b&gt;"
    fig = Figure(figsize=(3, 2))
    ax = fig.subplots()
    ax.plot([0, 1], [0, 1], "o-")
    svg = str(svg_of(fig, "f7"))
    assert svg.startswith("<svg") and "xmlns" not in svg and "http" not in svg
    ids = re.findall(r'\bid="([^"]+)"', svg)
    assert ids and all(i.startswith("f7-") for i in ids)
    refs = re.findall(r'(?:href="#|url\(#)([^")]+)', svg)
    assert refs and set(refs) <= set(ids)


@pytest.mark.slow
def test_recommended_section_shows_the_full_model(campaign_run, tmp_path):
    """The full-model part (histories, spectra, speed sweep of the baseline and the recommended
    design), computed by webgear.optimize.report_data and drawn from its stored record."""
    from webgear.optimize.report_data import report_data
    from webgear.reports.campaign import campaign_report
    run = shutil.copytree(campaign_run.run_dir, tmp_path / "run")
    report_data(run, sobol=False)
    doc = campaign_report(run, sobol=False)
    rec = next(s for s in doc.sections if s.id == "recommended")
    figs = [b for b in rec.blocks if type(b).__name__ == "Figure"]
    assert len(figs) == 3
    for f in figs:
        assert len(f.fig.axes) >= 2   # baseline and recommended side by side


def test_verification_shows_the_harmonic_tiers_ranking(report, campaign_run):
    """The shipped campaign's --quick budget ranks 8 candidates on the harmonic tier: the
    verification section says so, with the pool and which went to the full model."""
    _, html, _ = report
    rnd = json.loads((campaign_run.run_dir / "verification" / "r0.json").read_text())
    assert rnd["ranking"]["pool"] == 8 and sum(c["chosen"] for c in rnd["ranking"]["candidates"]) == 2
    section = html[html.index('id="verification"'):]
    assert "the 8 best distinct candidates of the search re-ranked on the response surrogate" in section
    assert "objective, harmonic tier +- std (-)" in section
    assert "The harmonic tier that ranked: its own held-out errors on the" in section
