"""Every file a row: no file stops, hangs or doubles the batch, and no feedback overwrites another.

FIFOs, devices, ``/proc`` files, links to another student's submission or
outside the submissions, names that are not UTF-8, folders nested a
thousand deep: each gets its own row (or is reported), the rest of the class
is graded. The submissions here never reach a kernel (they name a student
the roster lacks, or are not notebooks), so the tests run in seconds; each
``grade`` run has a time limit, so a hang fails instead of blocking.
"""

from __future__ import annotations

import csv
import os
import threading
import unicodedata
from pathlib import Path

import pytest

from flexjoint.grading.feedback import write_feedback
from flexjoint.grading.submission import MAX_DEPTH, Submission, expand, prepare

GRADE_LIMIT = 120  # s for one grade run of files that never reach a kernel


def _rows(out: Path) -> dict:
    with open(out, newline="", encoding="utf-8") as fh:
        return {r["submission"]: r for r in csv.DictReader(fh)}


def _stranger(fjx, path: Path, student: str = "mallory") -> Path:
    """A real sheet naming a student the roster lacks: a row with a sheet, never a kernel."""
    nb = fjx.read(fjx.EXERCISES / "02_twist_under_load.ipynb")
    nb.metadata["flexjoint"]["student"] = student
    return fjx.write(nb, path)


@pytest.fixture
def roster(tmp_path):
    path = tmp_path / "roster.csv"
    path.write_text("student\nada\n", encoding="utf-8")
    return path


def _within(seconds, fn, *args):
    """fn(*args) in a thread, or a failure if it has not returned after `seconds`."""
    out = {}
    t = threading.Thread(target=lambda: out.setdefault("v", fn(*args)), daemon=True)
    t.start()
    t.join(seconds)
    assert not t.is_alive(), f"{fn.__name__}{args} did not return within {seconds} s"
    return out["v"]


@pytest.mark.parametrize("make, words", [
    (lambda p: os.mkfifo(p), "not a regular file (a FIFO)"),
    (lambda p: p.symlink_to("/dev/zero"), "not a regular file (a device)"),
    (lambda p: p.symlink_to("/proc/kmsg"), "system"),
    (lambda p: p.symlink_to("/proc/self/status"), "system"),
    (lambda p: p.write_bytes(b""), "an empty file"),
])
def test_only_regular_files_are_opened_and_nothing_blocks(tmp_path, make, words):
    path = tmp_path / "x.ipynb"
    make(path)
    sub = _within(10, prepare, path)
    assert sub.problem is not None and words in sub.problem, sub.problem


def test_a_fifo_and_a_proc_link_among_the_files_get_rows_and_the_rest_is_graded(fjx, tmp_path,
                                                                                roster):
    subs = tmp_path / "subs"
    _stranger(fjx, subs / "a.ipynb")
    os.mkfifo(subs / "fifo.ipynb")
    (subs / "kmsg.ipynb").symlink_to("/proc/kmsg")
    _stranger(fjx, subs / "z.ipynb")
    r = fjx.flexjoint("grade", *sorted(subs.iterdir()), "--out", tmp_path / "g.csv", "--roster",
                      roster, timeout=GRADE_LIMIT)
    assert r.returncode == 0, r.stderr
    rows = _rows(tmp_path / "g.csv")
    assert len(rows) == 4
    assert rows[str(subs / "fifo.ipynb")]["status"].startswith("error: not a regular file")
    assert rows[str(subs / "kmsg.ipynb")]["status"].startswith("error: ")
    assert "not in the roster" in rows[str(subs / "z.ipynb")]["status"]


def test_a_link_to_another_submission_is_reported_not_graded_twice(fjx, tmp_path, roster):
    subs = tmp_path / "subs"
    real = _stranger(fjx, subs / "ada" / "02.ipynb")
    (subs / "bob").mkdir()
    (subs / "bob" / "02.ipynb").symlink_to("../ada/02.ipynb")
    os.link(real, subs / "cy.ipynb")  # a second name for the same file
    r = fjx.flexjoint("grade", subs, "--out", tmp_path / "g.csv", "--roster", roster,
                      timeout=GRADE_LIMIT)
    assert r.returncode == 0, r.stderr
    rows = _rows(tmp_path / "g.csv")
    assert len(rows) == 3
    for other in ("bob/02.ipynb", "cy.ipynb"):
        row = rows[str(subs / other)]
        assert row["status"] == (f"error: the same file as {real}, graded once, as that "
                                 "submission"), row
        assert row["student"] == "" and row["score"] == "0"
    assert rows[str(real)]["note"] == ""  # not flagged as its own duplicate


def test_a_link_out_of_the_submitted_folder_is_not_followed(fjx, tmp_path, roster):
    secret = _stranger(fjx, tmp_path / "solutions" / "02.ipynb", "ada")
    subs = tmp_path / "subs"
    subs.mkdir()
    (subs / "ada.ipynb").symlink_to(secret)
    (subs / "loop").symlink_to(subs, target_is_directory=True)
    r = fjx.flexjoint("grade", subs, "--out", tmp_path / "g.csv", "--roster", roster,
                      timeout=GRADE_LIMIT)
    assert r.returncode == 0, r.stderr
    rows = _rows(tmp_path / "g.csv")
    assert rows[str(subs / "ada.ipynb")]["status"].startswith(
        "error: a link to a file outside the submissions")
    assert rows[str(subs / "loop")]["status"].startswith("error: a link to a folder")
    assert len(rows) == 2


def test_a_name_that_is_not_utf8_gets_its_row_and_a_rerun_resumes(fjx, tmp_path, roster):
    subs = tmp_path / "subs"
    _stranger(fjx, subs / "plain.ipynb")
    odd = os.fsencode(subs) + b"/caf\xe9\x1b[2J.ipynb"
    with open(odd, "wb") as fh:
        fh.write((subs / "plain.ipynb").read_bytes())
    out = tmp_path / "g.csv"
    r = fjx.flexjoint("grade", subs, "--out", out, "--roster", roster, "--feedback",
                      tmp_path / "fb", timeout=GRADE_LIMIT)
    assert r.returncode == 0, r.stderr
    rows = _rows(out)
    shown = f"{subs}/caf\\xe9\x1b[2J.ipynb"  # the CSV: the byte as \xe9, the escape kept (quoted)
    assert set(rows) == {str(subs / "plain.ipynb"), shown}
    assert "not in the roster" in rows[shown]["status"]
    assert "caf\\xe9\\x1b[2J.ipynb" in r.stdout  # the terminal: both escaped
    assert len(list((tmp_path / "fb").glob("*.md"))) == 2
    again = fjx.flexjoint("grade", subs, "--out", out, "--roster", roster, timeout=GRADE_LIMIT)
    assert again.returncode == 0, again.stderr
    assert "caf" not in again.stdout.split("\n2 submissions")[0]  # nothing graded again
    assert set(_rows(out)) == set(rows)


@pytest.fixture
def deep_folders(tmp_path):
    """`tmp_path`/subs/d/d/.../d, 1,000 deep, removed bottom-up afterwards (pytest's own
    clean-up, shutil.rmtree, recurses and fails on it)."""
    top = tmp_path / "subs"
    top.mkdir()
    folders = [str(top)]
    for _ in range(1000):  # one by one: Path.mkdir(parents=True) itself recurses too deep
        folders.append(folders[-1] + "/d")
        os.mkdir(folders[-1])
    yield Path(folders[-1])
    for folder in reversed(folders[1:]):
        for name in os.listdir(folder):
            if name != "d":
                os.unlink(os.path.join(folder, name))
        os.rmdir(folder)


def test_folders_nested_a_thousand_deep_are_walked_without_recursion(fjx, tmp_path, roster,
                                                                     deep_folders):
    subs = tmp_path / "subs"
    _stranger(fjx, subs / "top.ipynb")
    deep = deep_folders
    _stranger(fjx, deep / "bottom.ipynb")
    found = _within(30, expand, [subs])
    cut = subs.joinpath(*["d"] * (MAX_DEPTH + 1))
    assert found == [cut, subs / "top.ipynb"]
    r = fjx.flexjoint("grade", subs, "--out", tmp_path / "g.csv", "--roster", roster,
                      timeout=GRADE_LIMIT)
    assert r.returncode == 0, r.stderr
    rows = _rows(tmp_path / "g.csv")
    assert rows[str(cut)]["status"] == (f"error: a folder nested more than {MAX_DEPTH} levels "
                                        "deep; its files were not searched")
    assert len(rows) == 2


def test_every_file_of_a_folder_gets_a_row_special_ones_too(tmp_path):
    (tmp_path / "a.ipynb").write_text("{}")
    os.mkfifo(tmp_path / "pipe")
    (tmp_path / ".hidden.ipynb").write_text("{}")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "b.txt").write_text("x")
    assert expand([tmp_path]) == [tmp_path / "a.ipynb", tmp_path / "pipe",
                                  tmp_path / "sub" / "b.txt"]


# -- feedback file names -----------------------------------------------------------------------
NAMES = ["ada/02.ipynb", "ada_02.ipynb", unicodedata.normalize("NFC", "zoë.ipynb"),
         unicodedata.normalize("NFD", "zoë.ipynb"), "zoé.ipynb", "zoe.ipynb", "../subs/x.ipynb",
         "subs/x.ipynb", ".hidden/x.ipynb", "-rf.ipynb", "a" * 300 + ".ipynb"]


def test_feedback_file_names_are_unique_normalised_and_never_hidden(tmp_path):
    folder = tmp_path / "fb"
    for name in NAMES:
        write_feedback(Submission(Path(name), problem="error: x"), {"status": "error: x",
                       "score": 0, "max_score": None, "verdicts": {}}, {}, folder)
    files = sorted(p.name for p in folder.iterdir())
    assert len(files) == len(NAMES), files
    assert not [f for f in files if f.startswith((".", "-"))], files
    assert all(f == unicodedata.normalize("NFC", f) and len(f.encode()) <= 200 for f in files)
    assert all(f.endswith(".md") for f in files)
    # graded again, a submission writes the same file (no new one)
    write_feedback(Submission(Path(NAMES[0]), problem="error: y"), {"status": "error: y",
                   "score": 0, "max_score": None, "verdicts": {}}, {}, folder)
    assert sorted(p.name for p in folder.iterdir()) == files
