"""Every lesson notebook has the same shape and is saved ready to read without a kernel.

Checked on every ``notebooks/NN_*.ipynb`` (lessons 00-12, whoever wrote them):
opens with what you'll learn and what you'll need; ends with a "Try it"
section linking to an exercise sheet in ``exercises/`` (the one with the same
number when there is one); code cells of at most 15 lines; saved executed,
top to bottom in one fresh kernel, with deterministic outputs; every figure
accompanied by a one-line description; at least one slider widget; kernel
spec ``python3``.
"""

import re
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
LESSONS = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
EXERCISES = ROOT / "exercises"
MAX_CODE_LINES = 15
#: Lessons 08-11 and the exercise sheets their "Try it" links to by these exact names. The
#: sheets are written beside the lessons; while one is not in the checkout yet, the checks
#: that need its file skip and name it (they pass once it is there).
NEW_LESSONS = {"08_what_the_encoder_sees": "08_encoder.ipynb",
               "09_identify_from_a_ringdown": "09_ringdown.ipynb",
               "10_move_without_ringing": "10_shaping.ipynb",
               "11_close_the_loop": "11_close_the_loop.ipynb",
               "12_plan_the_move": "12_plan_the_move.ipynb"}
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


def _heading_text(cells, pattern):
    """A markdown heading, or a bold lead-in (``**What you'll learn.**``), matching `pattern`."""
    rx = re.compile(rf"^(#+\s*|\*\*){pattern}", re.I | re.M)
    return any(rx.search(c.source) for c in cells if c.cell_type == "markdown")


def _load(path):
    return nbformat.read(path, as_version=4)


def _outputs(nb):
    for cell in nb.cells:
        if cell.cell_type == "code":
            for i, out in enumerate(cell.outputs):
                yield cell, i, out


def _text(out) -> str:
    if out.output_type == "stream":
        return out.text
    data = out.get("data", {})
    return data.get("text/markdown") or data.get("text/plain") or ""


def test_there_are_lessons():
    names = [p.name[:2] for p in LESSONS]
    assert names[:4] == ["00", "01", "02", "03"], names
    assert set(NEW_LESSONS) <= {p.stem for p in LESSONS}, [p.stem for p in LESSONS]


def _pending_sheet(link):
    """A sheet of lessons 08-10 that is linked but not in this checkout yet (or None)."""
    name = Path(link).name
    if name in NEW_LESSONS.values() and not (EXERCISES / name).is_file():
        return name
    return None


@pytest.fixture(params=LESSONS, ids=lambda p: p.stem)
def lesson(request):
    return request.param, _load(request.param)


def test_kernel_spec_is_python3(lesson):
    _, nb = lesson
    assert nb.metadata.get("kernelspec", {}).get("name") == "python3"


def test_opens_with_what_you_learn_and_need(lesson):
    _, nb = lesson
    first_code = next(i for i, c in enumerate(nb.cells) if c.cell_type == "code")
    opening = nb.cells[:first_code]
    assert opening and opening[0].source.lstrip().startswith("# "), "starts with a title"
    for part in ("learn", "need"):
        assert _heading_text(opening, rf"What you['’]ll {part}"), \
            f"the opening (before the first code cell) needs a 'What you'll {part}' heading " \
            "or bold lead-in"


def test_ends_with_try_it_pointing_to_its_exercise_sheet(lesson):
    path, nb = lesson
    last = nb.cells[-1]
    assert last.cell_type == "markdown", "the last cell is markdown (the 'Try it' section)"
    start = re.search(r"^(#+\s*|\*\*)(Try it|On your own)", last.source, re.I | re.M)
    assert start, "the last cell is a 'Try it' section"
    tail = last.source[start.start():]
    links = re.findall(r"\]\((\.\./exercises/[^)#\s]+\.ipynb)\)", tail)
    assert links, "the 'Try it' section links to a sheet in ../exercises/"
    number = path.name[:2]
    if path.stem in NEW_LESSONS:
        assert f"../exercises/{NEW_LESSONS[path.stem]}" in links, links
    sheets = sorted(EXERCISES.glob(f"{number}_*.ipynb"))
    if sheets:
        assert any(Path(link).name == s.name for link in links for s in sheets), \
            f"link to the sheet with the same number: {[s.name for s in sheets]}"
    pending = [link for link in links if _pending_sheet(link)]
    for link in links:
        if link not in pending:
            assert (path.parent / link).resolve().is_file(), f"{link} does not exist"
    if pending:
        pytest.skip(f"{', '.join(pending)}: sheet not in this checkout yet")


def test_local_notebook_links_resolve(lesson):
    path, nb = lesson
    pending = []
    for cell in nb.cells:
        if cell.cell_type != "markdown":
            continue
        for link in re.findall(r"\]\(([^)#\s]+)\)", cell.source):
            if "://" in link or link.startswith("mailto:"):
                continue
            if _pending_sheet(link):
                pending.append(link)
                continue
            assert (path.parent / link).resolve().exists(), f"broken link {link}"
    if pending:
        pytest.skip(f"{', '.join(pending)}: sheet not in this checkout yet")


def test_code_cells_are_short(lesson):
    _, nb = lesson
    for cell in nb.cells:
        if cell.cell_type == "code":
            n = len(cell.source.rstrip().splitlines())
            assert n <= MAX_CODE_LINES, f"{n} lines > {MAX_CODE_LINES}:\n{cell.source}"


def test_saved_executed_top_to_bottom_in_one_kernel(lesson):
    _, nb = lesson
    code = [c for c in nb.cells if c.cell_type == "code"]
    counts = [c.execution_count for c in code]
    assert counts == list(range(1, len(code) + 1)), f"execution counts {counts}"
    assert any(c.outputs for c in code), "saved with outputs"


def test_outputs_are_clean_and_deterministic(lesson):
    _, nb = lesson
    for cell, _, out in _outputs(nb):
        assert out.output_type != "error", cell.source
        assert not (out.output_type == "stream" and out.name == "stderr"), out.text
        text = _text(out) + out.get("data", {}).get("text/html", "")
        assert not re.search(r" at 0x[0-9a-f]+", text), f"memory address in output: {text[:200]}"
        assert not re.search(r"<matplotlib\.", text), f"matplotlib repr in output: {text[:200]}"


def test_every_figure_has_a_one_line_description(lesson):
    _, nb = lesson
    figures = 0
    for cell, i, out in _outputs(nb):
        if "image/png" not in out.get("data", {}):
            continue
        figures += 1
        own = out.data.get("text/plain", "").strip()
        accompanied = bool(own) and not own.startswith("<") and "\n" not in own
        following = cell.outputs[i + 1] if i + 1 < len(cell.outputs) else None
        followed = (following is not None and "image/png" not in following.get("data", {})
                    and _text(following).strip() != ""
                    and not _text(following).lstrip().startswith("<"))
        assert accompanied or followed, f"figure without a description in:\n{cell.source}"
    assert figures >= 1, "a lesson shows at least one figure"


def test_has_a_slider_widget(lesson):
    _, nb = lesson
    assert any(WIDGET_VIEW in out.get("data", {}) for _, _, out in _outputs(nb)), \
        "at least one cell displays a widget"
