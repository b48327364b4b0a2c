"""Which submission a file is (resolved path and content hash), and which duplicate counts.

A rerun of ``grade`` with another spelling of the paths (relative instead of
absolute, ``./x/../x``) used to grade every file again and add a duplicate row
for each; a changed file must be graded again, under its row. Of a student's
submissions of one sheet, ``--duplicates highest`` (the default, as before) or
``latest`` decides which counts; the others keep their row with a note, and the
export takes the one that counts. The kernel is left out (``fakegrade``): what
is tested is the batch's bookkeeping, so each class grades in well under a
second; expected scores come from the question bank.
"""

from __future__ import annotations

import csv
import os

import pytest

import fakegrade
from flexjoint.cli import main
from flexjoint.exercises.questions import SHEETS

SID = "02_twist_under_load"
FULL = SHEETS[SID].max_score


@pytest.fixture
def ran(monkeypatch):
    return fakegrade.install(monkeypatch)


def _rows(out):
    with open(out, newline="", encoding="utf-8") as fh:
        return {r["submission"]: r for r in csv.DictReader(fh)}


def _grade(*args):
    assert main(["grade", *map(str, args)]) == 0


def test_a_rerun_with_another_spelling_of_the_paths_resumes(tmp_path, monkeypatch, ran, capsys):
    a = fakegrade.write(fakegrade.answered(SID), tmp_path / "subs" / "a.ipynb")
    b = fakegrade.write(fakegrade.answered(SID, {"hold_u": -0.5}), tmp_path / "subs" / "b.ipynb")
    out = tmp_path / "grades.csv"
    _grade(a, b, "--out", out)
    assert sorted(ran) == [a, b]
    before = out.read_bytes()
    ran.clear()
    monkeypatch.chdir(tmp_path)
    _grade("subs/a.ipynb", "./subs/../subs/b.ipynb", "subs", "--out", "grades.csv")
    assert ran == []  # nothing graded again
    assert out.read_bytes() == before  # no new row, no duplicate note
    said = capsys.readouterr().out
    assert "2 submissions, 2 ok; grades in grades.csv" in said
    assert "2 of them graded before and unchanged" in said
    assert set(_rows(out)) == {str(a), str(b)}


def test_a_changed_file_is_graded_again_under_its_row(tmp_path, monkeypatch, ran, capsys):
    a = fakegrade.write(fakegrade.answered(SID), tmp_path / "subs" / "a.ipynb")
    b = fakegrade.write(fakegrade.answered(SID, {"hold_u": ...}), tmp_path / "subs" / "b.ipynb")
    out = tmp_path / "grades.csv"
    _grade(a, b, "--out", out)
    assert _rows(out)[str(b)]["score"] == str(FULL - 1)
    fakegrade.write(fakegrade.answered(SID), b)  # the student handed in again: all right now
    ran.clear()
    monkeypatch.chdir(tmp_path / "subs")
    _grade("a.ipynb", "b.ipynb", "--out", out)
    assert ran == [tmp_path / "subs" / "b.ipynb"]  # graded under its row's name
    rows = _rows(out)
    assert set(rows) == {str(a), str(b)} and rows[str(b)]["score"] == str(FULL)
    assert "graded again, changed since they were graded: b.ipynb" in capsys.readouterr().out
    import hashlib

    from flexjoint.grading.store import read_answers

    assert read_answers(out)[str(b)]["sha256"] == hashlib.sha256(b.read_bytes()).hexdigest()


def test_a_row_graded_before_the_answer_store_is_kept_as_before(tmp_path, ran):
    a = fakegrade.write(fakegrade.answered(SID), tmp_path / "subs" / "a.ipynb")
    out = tmp_path / "grades.csv"
    out.write_text(f"submission,sheet,status,score,max_score\n{a},{SID},ok,3,{FULL}\n")
    _grade(a, "--out", out)
    assert ran == [] and _rows(out)[str(a)]["score"] == "3"


def _twice(tmp_path):
    """Ada hands in sheet 02 twice: right first, then a copy with 2 answers left out."""
    folder = tmp_path / "in" / "ada"
    old = fakegrade.write(fakegrade.answered(SID, student="ada"), folder / "v2.ipynb")
    new = fakegrade.write(fakegrade.answered(SID, {"hold_u": ..., "hold_twist": ...},
                                             student="ada"), folder / "v1.ipynb")
    os.utime(old, (1_700_000_000, 1_700_000_000))
    os.utime(new, (1_700_000_900, 1_700_000_900))  # 15 minutes later; its name sorts first
    return old, new


@pytest.mark.parametrize("policy", ["highest", "latest"])
def test_duplicates_decides_which_submission_counts(tmp_path, ran, policy):
    old, new = _twice(tmp_path)
    out = tmp_path / "grades.csv"
    _grade(tmp_path / "in", "--out", out, *(["--duplicates", policy] * (policy == "latest")))
    rows = _rows(out)
    assert rows[str(old)]["score"] == str(FULL) and rows[str(new)]["score"] == str(FULL - 2)
    counts, left = (old, new) if policy == "highest" else (new, old)
    why = "highest score" if policy == "highest" else "latest file"
    assert rows[str(counts)]["note"] == (f"duplicate, counted ({why}): student ada handed in {SID} "
                                         f"2 times (also {left})")
    assert rows[str(left)]["note"] == (f"duplicate, not counted ({why}): student ada handed in "
                                       f"{SID} 2 times (also {counts})")
    roster = tmp_path / "roster.csv"
    roster.write_text("student\nada\n")
    _grade_export = ["export", str(out), "--roster", str(roster), "--format", "plain", "--out",
                     str(tmp_path / "book.csv")]
    assert main(_grade_export) == 0
    book = next(csv.DictReader(open(tmp_path / "book.csv", newline="")))
    assert float(book[SID]) == float(rows[str(counts)]["score"])


def test_the_policy_is_applied_again_on_a_rerun_without_grading(tmp_path, ran):
    old, new = _twice(tmp_path)
    out = tmp_path / "grades.csv"
    _grade(tmp_path / "in", "--out", out)
    assert _rows(out)[str(old)]["note"].startswith("duplicate, counted (highest score)")
    ran.clear()
    _grade(tmp_path / "in", "--out", out, "--duplicates", "latest")
    assert ran == [] and _rows(out)[str(new)]["note"].startswith("duplicate, counted (latest file)")
    assert _rows(out)[str(old)]["note"].startswith("duplicate, not counted (latest file)")


@pytest.mark.parametrize("args, words", [
    (["--duplicates", "first"], "--duplicates must be one of highest, latest, got 'first'"),
    (["--rescore", "--regrade"], "--rescore and --regrade: give one"),
    ([], "SUBMISSIONS: give the files or folders to grade (or --rescore)"),
])
def test_bad_identity_options_are_one_line_exit_2(tmp_path, capsys, args, words):
    sub = [] if not args else [str(tmp_path / "x.ipynb")]
    assert main(["grade", *sub, "--out", str(tmp_path / "g.csv"), *args]) == 2
    err = capsys.readouterr().err
    assert words in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "g.csv").exists()


def test_the_answer_store_survives_a_batch_that_was_killed(tmp_path, ran):
    from flexjoint.grading.results import journal_path
    from flexjoint.grading.store import answers_path, read_answers

    subs = [fakegrade.write(fakegrade.answered(SID, {"hold_u": x}), tmp_path / "subs" / f"{i}.ipynb")
            for i, x in enumerate((0.5, -0.5, ...))]
    out = tmp_path / "grades.csv"
    _grade(subs[0], "--out", out)
    row = _rows(out)[str(subs[0])]
    # killed while grading subs[1]: its row never reached the journal, its record was cut short
    out.unlink()
    journal_path(out).write_text(__import__("json").dumps(row) + "\n")
    store = answers_path(out)
    store.write_text(store.read_text() + store.read_text()[:200])
    ran.clear()
    _grade(*subs, "--out", out)
    assert ran == subs[1:]  # the row the killed batch finished is kept, with its answers
    records = read_answers(out)
    assert set(records) == set(_rows(out)) == {str(p) for p in subs}
    assert [line[:7] for line in store.read_text().splitlines()] == ['{"v":1,'] * 3
    assert not journal_path(out).exists()
    assert records[str(subs[1])]["result"]["values"]["hold_u"] == {"t": "num", "v": -0.5}


def test_a_batch_that_fails_before_grading_leaves_no_answer_store(tmp_path, monkeypatch):
    from flexjoint.grading import batch
    from flexjoint.grading.store import answers_path

    def no_sandbox(*args, **kwargs):
        raise batch.sandbox.SandboxError("--sandbox bwrap: bwrap is not on the PATH")

    monkeypatch.setattr(batch.sandbox, "resolve", no_sandbox)
    sub = fakegrade.write(fakegrade.answered(SID), tmp_path / "a.ipynb")
    out = tmp_path / "g.csv"
    assert main(["grade", str(sub), "--out", str(out)]) == 2
    assert not out.exists() and not answers_path(out).exists()
