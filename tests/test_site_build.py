"""``python -m flexjoint site``: the static site's files, equations, links and panels, and its errors.

Without a browser (``tests/browser/test_site.py`` opens the site in Chromium): the site is
built once from ``notebooks/`` into a temporary folder, and its pages are read as text.
Also here: a figure's ``text/html`` (its PNG in an ``<img alt>``) and the nbval sanitizer
that blanks the pixels inside it but not the words.
"""

from __future__ import annotations

import json
import re
from html import unescape
from pathlib import Path

import nbformat
import pytest

from flexjoint.cli import main
from flexjoint.site import build_panel, latex_mathml, markdown_html

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"
LESSONS = sorted(p.name for p in NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("site")
    assert main(["site", "--out", str(out), "--notebooks", str(NOTEBOOKS)]) == 0
    return out


def test_the_site_is_the_contents_every_lesson_and_its_own_scripts(site):
    names = {p.name for p in site.iterdir()}
    pages = {name.replace(".ipynb", ".html") for name in LESSONS}
    assert names == pages | {"index.html", "flexjoint.js", "site.js", "site.css", "live.css",
                             "uPlot.min.css", "uPlot.LICENSE"}
    index = (site / "index.html").read_text(encoding="utf-8")
    assert re.findall(r'<li><a href="([^"]+)"', index) == sorted(pages)
    bundle = (site / "flexjoint.js").read_text(encoding="utf-8")
    assert "export const { render, mount, mountAll }" in bundle


def test_pages_load_nothing_from_outside_the_folder(site):
    local = {p.name for p in site.iterdir()}
    for page in site.glob("*.html"):
        text = page.read_text(encoding="utf-8")
        for attr, url in re.findall(r'\b(src|href)="([^"]*)"', text):
            if url.startswith(("data:", "#")):
                continue
            assert url.split("#")[0] in local, f"{page.name}: {attr}={url!r}"
        assert re.findall(r"<script\b[^>]*>", text) in ([], ['<script type="module" src="site.js">'])
        assert "mathjax" not in text.lower() and "require.js" not in text
    assert "import " not in (site / "site.css").read_text(encoding="utf-8")     # no @import
    assert re.findall(r'from "([^"]+)"', (site / "site.js").read_text(encoding="utf-8")) == [
        "./flexjoint.js"]


def test_every_equation_is_mathml_and_no_dollar_is_left(site):
    for name in LESSONS:
        text = (site / name.replace(".ipynb", ".html")).read_text(encoding="utf-8")
        cells = re.findall(r'<section class="fj-cell fj-markdown-cell">(.*?)</section>', text, re.S)
        words = unescape(re.sub(r"<math\b.*?</math>|<[^>]+>", " ", " ".join(cells), flags=re.S))
        assert "$" not in words, (name, words[words.find("$") - 60:words.find("$") + 60])
        assert "\\" not in words, (name, words[words.find("\\") - 60:words.find("\\") + 60])
    assert "<math" in (site / "03_modal_decomposition.html").read_text(encoding="utf-8")


def test_every_figure_has_its_description_as_alt_text(site):
    for name in LESSONS:
        text = (site / name.replace(".ipynb", ".html")).read_text(encoding="utf-8")
        images = re.findall(r"<img\b[^>]*>", text)
        assert images, name
        for img in images:
            alt = re.search(r'\balt="([^"]*)"', img)
            assert alt and len(alt.group(1)) > 20, (name, img[:60] + "..." + img[-200:])


def test_each_panel_is_a_mount_point_beside_its_static_copy(site):
    text = (site / "03_modal_decomposition.html").read_text(encoding="utf-8")
    boxes = re.findall(r'<div class="fj-site-panel"[^>]*>.*?(?=</section>)', text, re.S)
    assert len(boxes) == 1
    mount = re.search(r'<div class="fj-mount" data-fj-state="([^"]*)">', boxes[0])
    if mount is None:   # the notebook was saved before its static block named its builder
        pytest.skip("03's stored outputs predate data-fj-panel: execute the notebooks again")
    state = json.loads(unescape(mount.group(1)))
    assert state == build_panel("flexjoint.lessons.modal:panel", state["values"])
    assert state["spec"]["view"] == "modal" and set(state["values"]) == {"k", "u", "load"}
    assert '<div class="fj-site-static">' in boxes[0] and "<img" in boxes[0]
    assert "fj-static-view" in boxes[0]           # the readouts, for a page without JavaScript


# -- equations and links ----------------------------------------------------------------
def test_markdown_equations_become_mathml():
    out, n = markdown_html(r"The twist $\delta = \theta - q$ and $$\omega_n = \sqrt{k/\mu}$$")
    assert n == 2 and "$" not in out
    assert out.count("<math") == 2 and 'display="block"' in out and "&#x003B4;" in out


def test_every_lesson_equation_renders():
    for name in LESSONS:
        nb = nbformat.read(NOTEBOOKS / name, as_version=4)
        for cell in nb.cells:
            if cell.cell_type == "markdown":
                out, _ = markdown_html(cell.source)        # raises on an equation it cannot render
                assert "merror" not in out, name


def test_latex_it_cannot_render_is_an_error_that_quotes_it():
    with pytest.raises(ValueError, match=r"cannot render the equation \$\\frobnicate x\$"):
        latex_mathml(r"\frobnicate x")
    assert "\\" not in latex_mathml(r"\operatorname{atan2}(y, x) + \arg X")


def test_links_to_lessons_point_at_their_pages_and_others_keep_their_words():
    pages = {"03_modal_decomposition.ipynb": "03_modal_decomposition.html"}
    out, _ = markdown_html("See [lesson 03](03_modal_decomposition.ipynb#top), "
                           "[the sheet](../exercises/03_modal.ipynb) and [numpy](https://numpy.org).",
                           pages)
    assert '<a href="03_modal_decomposition.html#top">lesson 03</a>' in out
    assert '<span class="fj-offsite" title="../exercises/03_modal.ipynb">the sheet</span>' in out
    assert '<a href="https://numpy.org">numpy</a>' in out


def test_a_panel_is_built_only_from_the_lessons_and_with_values_its_sliders_take():
    state = build_panel("flexjoint.lessons.modal:panel", {"k": 16.0})
    assert state["values"] == {"k": 16.0, "u": 0.0, "load": 0.0}
    lab = build_panel("flexjoint.lessons.lab:Lab", {"k": 10.0, "c": 0.8})
    assert lab["spec"]["view"] == "lab" and lab["values"]["c"] == 0.8
    for source in ("os:system", "flexjoint.lessons.modal:nothing", "flexjoint.lessons.modal",
                   "flexjoint.lessons.modal:modal_plots"):
        with pytest.raises(ValueError, match="data-fj-panel"):
            build_panel(source, {})
    with pytest.raises(ValueError, match=r"k \(N m/rad\) slider value must lie in"):
        build_panel("flexjoint.lessons.modal:panel", {"k": 99.0})


# -- the command line's errors ------------------------------------------------------------
def _one_line_error(capsys, argv, option):
    code = main(["site", *argv])
    out, err = capsys.readouterr()
    assert code == 2 and out == "", (code, out, err)
    assert len(err.strip().splitlines()) == 1 and option in err and "Traceback" not in err, err
    return err


def test_an_out_folder_that_cannot_be_written_is_a_one_line_error(tmp_path, capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    _one_line_error(capsys, ["--out", str(blocker), "--notebooks", str(NOTEBOOKS)], "--out")
    err = _one_line_error(capsys, ["--out", str(blocker / "site"), "--notebooks", str(NOTEBOOKS)],
                          "--out")
    assert "cannot write" in err
    _one_line_error(capsys, ["--notebooks", str(NOTEBOOKS)], "--out")        # --out is required


def test_a_notebook_that_cannot_be_read_is_a_one_line_error(tmp_path, capsys):
    notebooks = tmp_path / "notebooks"
    notebooks.mkdir()
    (notebooks / "01_broken.ipynb").write_text("{ not json", encoding="utf-8")
    err = _one_line_error(capsys, ["--out", str(tmp_path / "site"), "--notebooks", str(notebooks)],
                          "--notebooks")
    assert "01_broken.ipynb" in err
    _one_line_error(capsys, ["--out", str(tmp_path / "site"), "--notebooks", str(tmp_path / "none")],
                    "--notebooks")
    (notebooks / "01_broken.ipynb").unlink()
    err = _one_line_error(capsys, ["--out", str(tmp_path / "site"), "--notebooks", str(notebooks)],
                          "--notebooks")
    assert "no lesson notebooks" in err


def test_an_equation_that_cannot_be_rendered_names_its_notebook_and_cell(tmp_path, capsys):
    notebooks = tmp_path / "notebooks"
    notebooks.mkdir()
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# 01 · A test"),
                                         nbformat.v4.new_markdown_cell(r"Bad: $\frobnicate$")])
    nbformat.write(nb, notebooks / "01_test.ipynb")
    err = _one_line_error(capsys, ["--out", str(tmp_path / "site"), "--notebooks", str(notebooks)],
                          "--notebooks")
    assert "01_test.ipynb, cell 2" in err and r"\frobnicate" in err


# -- alt text in the notebooks, and what nbval compares -------------------------------------
def test_nbval_sanitizer_blanks_the_pixels_of_a_figure_but_keeps_its_words():
    from nbval.plugin import get_sanitize_patterns

    from flexjoint.view.chart import png_html

    patterns = get_sanitize_patterns((ROOT / "tests" / "nbval-sanitize.cfg").read_text())
    assert patterns, "pyproject.toml's addopts point nbval at this file"

    def sanitize(text):
        for regex, replace in patterns:
            text = re.sub(regex, replace, text)
        return text

    one, other = png_html("iVBORw0KGgo+/AAA=", "Twist: k = 8"), png_html("iVBORw0KGgoBBBB", "Twist: k = 8")
    assert sanitize(one) == sanitize(other) == '<img src="data:image/png;base64,PNG" alt="Twist: k = 8">'
    assert sanitize(png_html("iVBORw0KGgo", "Twist: k = 9")) != sanitize(one)
    addopts = (ROOT / "pyproject.toml").read_text()
    assert "--nbval-sanitize-with=tests/nbval-sanitize.cfg" in addopts
