"""docs/writing-questions.md, followed step by step on a copy of the course.

The page's code blocks are run in order, as written: the question entry is
put where the page says (the end of sheet 02's questions), the Python blocks
run as scripts, the shell blocks line by line. Then the grades and the
feedback must say what the page promises.
"""

from __future__ import annotations

import csv
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "writing-questions.md"


def blocks():
    """The page's fenced code blocks in order: [(language, text)]."""
    return re.findall(r"```(\w+)\n(.*?)```", PAGE.read_text(), re.S)


def test_the_page_has_the_blocks_this_test_follows():
    langs = [lang for lang, _ in blocks()]
    assert langs == ["python", "python", "bash", "python", "bash"]


def test_following_the_page_adds_a_question_that_grades_right_and_wrong(tmp_path):
    for part in ("flexjoint", "solutions", "exercises"):
        shutil.copytree(ROOT / part, tmp_path / part, ignore=shutil.ignore_patterns("__pycache__"))
    env = dict(os.environ, PYTHONPATH=str(tmp_path))
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env['PATH']}"
    (entry, add_cells, rebuild, make_answers, grade) = [text for _, text in blocks()]

    # 1. the entry goes at the end of SHEET's questions tuple, as the page says
    module = tmp_path / "flexjoint" / "exercises" / "questions" / "twist.py"
    source = module.read_text()
    end = source.rindex("\n    ),\n)")
    module.write_text(source[:end + 1] + entry + source[end + 1:])

    def python(code):
        r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env,
                           capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr

    def shell(text):
        for line in text.strip().splitlines():
            r = subprocess.run(line, shell=True, cwd=tmp_path, env=env, capture_output=True,
                               text=True, timeout=600)
            assert r.returncode == 0, (line, r.stdout, r.stderr)

    python(add_cells)  # 2. the master's three cells
    shell(rebuild)  # 3. rebuild: update the master, execute it, check the copies
    student = (tmp_path / "exercises" / "02_twist_under_load.ipynb").read_text()
    assert "hold_twist_deg = ...  # your answer, in °" in student
    master = (tmp_path / "solutions" / "02_twist_under_load.ipynb").read_text()
    assert "✓ hold_twist_deg: correct" in master  # executed: the master's own check passes

    python(make_answers)  # 4. a right and a wrong answer, graded
    shell(grade)
    with open(tmp_path / "try" / "grades.csv", newline="") as fh:
        rows = {Path(r["submission"]).name: r for r in csv.DictReader(fh)}
    assert rows["right.ipynb"]["hold_twist_deg"] == "1"
    assert rows["wrong.ipynb"]["hold_twist_deg"] == "0"
    feedback = next((tmp_path / "try" / "feedback").glob("*wrong*.md")).read_text()
    assert "That is the twist in radians; multiply by 180/π." in feedback
