"""The item-analysis report read in Chromium from the file system: no server, every figure there.

``python -m flexjoint report`` writes one page; an instructor opens it with a double
click. Here a small class (graded without kernels, ``tests/exercises/fakegrade.py``)
gets its report, which Chromium opens from a ``file://`` URL: every figure has loaded
(a decoded PNG, not a broken image) and has an alt text, the page made no request
(it is self-contained), ran no script (the hostile answer and note stay text), and
the "similar submissions" section lists the flagged row. The page's screenshot is
saved in ``test-artifacts/`` to be looked at.
"""

from __future__ import annotations

import sys

import pytest
import servers

sys.path.insert(0, str(servers.REPO / "tests" / "exercises"))
import fakegrade  # noqa: E402

from flexjoint.cli import main  # noqa: E402

pytestmark = [pytest.mark.browser, pytest.mark.timeout(300)]


def test_the_report_opens_from_the_file_system_with_every_figure_and_its_alt_text(
        tmp_path, monkeypatch, browser, page):
    grades = fakegrade.report_class(tmp_path, monkeypatch)
    assert main(["report", str(grades), "--out", str(tmp_path / "report")]) == 0
    requests, dialogs = [], []
    page.on("request", lambda r: requests.append(r.url))
    page.on("dialog", lambda d: (dialogs.append(d.message), d.dismiss()))
    # the session's browser aborts every request not to 127.0.0.1; a file of this test is local
    page.route("file://**", lambda route: route.continue_())
    page.goto((tmp_path / "report" / "index.html").as_uri())
    page.wait_for_load_state("load")
    figures = page.evaluate("""() => [...document.images].map(img => ({
        loaded: img.complete && img.naturalWidth > 0, width: img.naturalWidth,
        alt: img.alt, caption: img.closest('figure')?.querySelector('figcaption')?.textContent,
        src: img.src.slice(0, 22)}))""")
    assert len(figures) == 2 * 2  # two sheets, a histogram and a bar chart each
    for f in figures:
        assert f["loaded"] and f["width"] >= 600, f
        assert f["src"] == "data:image/png;base64,"
        assert len(f["alt"]) > 40 and f["alt"] == f["caption"]
    assert figures[0]["alt"].startswith("Histogram of the 9 scores of sheet 02_twist_under_load")
    assert [r for r in requests if not r.startswith(("file:", "data:"))] == []
    assert [r for r in requests if r.startswith("file:")] == [page.url]  # nothing beside it
    assert dialogs == [] and page.page_errors == []
    assert page.evaluate("document.scripts.length") == 0
    text = page.inner_text("body")
    assert fakegrade.HOSTILE.split("=cmd")[0] in text  # shown as text, not as an image
    similar = page.inner_text("#similar")
    assert "ed/02_twist_under_load.ipynb" in similar and "<script>alert(2)</script>" in similar
    servers.REPO.joinpath("test-artifacts").mkdir(exist_ok=True)
    page.screenshot(path=str(servers.REPO / "test-artifacts" / "report.png"), full_page=True)
