"""Built for 10,000 submissions: a row appended per submission, the CSV written once.

The batch used to rewrite the whole CSV after every row (500 -> 2,000 files:
15x the bytes). Now each finished row is appended, flushed, to a journal next
to the CSV and the CSV is written once, atomically, at the end; a batch
killed half-way resumes from the journal. The files here are not notebooks,
so no kernel starts and each test takes well under a second; the cost per
submission is measured by ``bench/grading.py --bookkeeping``, not here.
"""

from __future__ import annotations

import csv
import json

from flexjoint.grading import results
from flexjoint.grading.batch import grade_files
from flexjoint.grading.results import journal_path


def _files(folder, n):
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for i in range(n):
        p = folder / f"{i:03d}.txt"
        p.write_text("not a notebook\n")
        paths.append(p)
    return paths


def test_rows_are_appended_as_graded_and_the_csv_is_written_once(tmp_path, monkeypatch):
    paths = _files(tmp_path / "subs", 40)
    out = tmp_path / "grades.csv"
    writes, seen = [], []
    real = results.write_rows
    monkeypatch.setattr(results, "write_rows", lambda *a: writes.append(a[0]) or real(*a))

    def log(line):
        seen.append(line)
        lines = journal_path(out).read_text(encoding="utf-8").splitlines()
        assert len(lines) == len(seen)  # this row is in the journal, flushed, before the log line
        assert json.loads(lines[-1])["submission"] in line
        assert not out.exists()  # the CSV is not rewritten per row

    grade_files(paths, out, log=log)
    assert writes == [out]  # once, at the end
    assert not journal_path(out).exists()
    with open(out, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["submission"] for r in rows] == [str(p) for p in paths]
    assert all(r["status"].startswith("error: not a notebook") for r in rows)


def test_a_batch_killed_half_way_resumes_from_its_journal(tmp_path):
    paths = _files(tmp_path / "subs", 3)
    out = tmp_path / "grades.csv"
    done = {"submission": str(paths[0]), "sheet": "", "status": "error: from the killed run",
            "score": "0", "max_score": "", "student": "", "seed": "", "note": ""}
    journal_path(out).write_text(json.dumps(done) + "\n" + '{"submission": "' + str(paths[1]),
                                 encoding="utf-8")  # killed while writing the second row
    seen = []
    rows = grade_files(paths, out, log=seen.append)
    assert [line.split(":")[0] for line in seen] == [str(paths[1]), str(paths[2])]
    assert rows[str(paths[0])]["status"] == "error: from the killed run"  # kept, not graded again
    assert not journal_path(out).exists()
    with open(out, newline="", encoding="utf-8") as fh:
        assert [r["submission"] for r in csv.DictReader(fh)] == [str(p) for p in paths]
