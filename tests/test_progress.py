"""flexjoint.view.progress: [n/N], elapsed and time left, a bar on a terminal, bounded lines in a log."""

from __future__ import annotations

import fcntl
import io
import os
import pty
import re
import struct
import subprocess
import sys
import termios
from pathlib import Path

import pytest

from flexjoint.view.progress import Progress, clock_text

ROOT = Path(__file__).resolve().parents[1]


class Clock:
    """A clock the test moves by hand (s)."""

    def __init__(self):
        self.now = 1000.0

    def __call__(self):
        return self.now


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_lines_are_numbered_and_the_estimate_follows_the_rate():
    clock, log = Clock(), io.StringIO()
    p = Progress(10, "grade", stream=log, terminal=io.StringIO(), clock=clock, every=1e9)
    clock.now += 20.0
    p.advance(line="a.ipynb: ok")
    clock.now += 20.0
    p.advance(line="b.ipynb: ok")
    assert log.getvalue().splitlines() == ["[1/10] a.ipynb: ok", "[2/10] b.ipynb: ok"]
    # 2 done in 40 s: 20 s each, 8 to go
    assert p.done == 2 and p.left() == pytest.approx(40.0 / 2 * 8)
    assert p.status() == f"grade: [2/10] {clock_text(40)} elapsed, about {clock_text(160)} left"
    p.close()


def test_items_done_before_the_start_do_not_count_in_the_rate():
    clock = Clock()
    p = Progress(10, "grade", stream=io.StringIO(), terminal=io.StringIO(), clock=clock, done=6)
    assert p.left() is None  # nothing measured yet
    clock.now += 30.0
    p.advance()
    assert p.done == 7 and p.left() == pytest.approx(30.0 * 3)


def test_clock_text():
    assert [clock_text(s) for s in (0, 9.6, 61, 3599, 3600 + 62)] == [
        "0:00", "0:10", "1:01", "59:59", "1:01:02"]


def test_status_lines_in_a_log_are_bounded_in_frequency():
    clock, log = Clock(), io.StringIO()
    every = 5.0
    p = Progress(1000, "build-exercises", stream=log, terminal=io.StringIO(), clock=clock,
                 every=every)
    for _ in range(1000):
        clock.now += 0.1  # 100 s in all
        p.advance()
    p.close()
    lines = log.getvalue().splitlines()
    assert 0 < len(lines) <= 100 / every + 1
    assert all(re.fullmatch(r"build-exercises: \[\d+/1000\] \d+:\d\d elapsed, about \d+:\d\d left",
                            line) for line in lines[:-1]), lines[:3]
    assert lines[-1].startswith("build-exercises: [1000/1000] 1:40 elapsed")


def test_a_quick_run_prints_no_status_line():
    log = io.StringIO()
    with Progress(3, "x", stream=log, terminal=io.StringIO(), every=60) as p:
        for _ in range(3):
            p.advance()
    assert log.getvalue() == ""


def test_on_a_terminal_a_bar_and_the_lines_stay_readable():
    tty, log = Terminal(), io.StringIO()
    with Progress(4, "grade", stream=log, terminal=tty) as p:
        for i in range(4):
            p.advance(line=f"s{i}: ok")
    assert log.getvalue().splitlines() == [f"[{i + 1}/4] s{i}: ok" for i in range(4)]
    assert "4/4" in tty.getvalue() and "grade" in tty.getvalue()  # tqdm's bar


def _on_a_terminal(argv):
    """Run ``python -m flexjoint ARGV`` with stderr a terminal; (returncode, stdout, what the terminal got)."""
    main, sub = pty.openpty()
    fcntl.ioctl(sub, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))  # 24 x 100
    try:
        proc = subprocess.Popen([sys.executable, "-m", "flexjoint", *map(str, argv)], cwd=ROOT,
                                stdout=subprocess.PIPE, stderr=sub, stdin=subprocess.DEVNULL)
        os.close(sub)
        seen = b""
        while True:  # read as it comes: a full terminal buffer would block the command
            try:
                chunk = os.read(main, 65536)
            except OSError:  # the command closed the terminal
                break
            if not chunk:
                break
            seen += chunk
        out = proc.stdout.read().decode()
        proc.stdout.close()
        return proc.wait(timeout=300), out, seen.decode("utf-8", "replace")
    finally:
        os.close(main)


def test_build_exercises_shows_a_bar_on_a_terminal(tmp_path):
    roster = tmp_path / "roster.csv"
    roster.write_text("student\nada\ngrace\n")
    code, out, seen = _on_a_terminal(["build-exercises", "--roster", roster, "--out",
                                      tmp_path / "out"])
    assert code == 0, seen
    assert "2/2" in seen and "build-exercises" in seen, seen[-300:]
    assert out.startswith("wrote ")


def test_grade_numbers_its_lines_and_shows_a_bar_on_a_terminal(tmp_path):
    subs = tmp_path / "subs"
    subs.mkdir()
    for name in ("a.txt", "b.ipynb", "c.ipynb"):
        (subs / name).write_text("not a notebook")
    code, out, seen = _on_a_terminal(["grade", subs, "--out", tmp_path / "g.csv", "--sandbox",
                                      "none"])
    assert code == 0, seen
    lines = out.splitlines()
    assert [line.split(" ", 1)[0] for line in lines[:3]] == ["[1/3]", "[2/3]", "[3/3]"], out
    assert "3/3" in seen and "grade" in seen, seen[-300:]
    # resumed: nothing is left to grade, so no numbered line
    code, out, seen = _on_a_terminal(["grade", subs, "--out", tmp_path / "g.csv", "--sandbox",
                                      "none"])
    assert code == 0 and not out.startswith("["), out
