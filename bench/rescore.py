"""Benchmark: ``grade --rescore`` against grading the same class, in the same run.

Run from the repository root::

    .venv/bin/python bench/rescore.py [--n 12] [--jobs 2] [--rows 500]

Two measurements, each a fresh ``python -m flexjoint`` process as the
instructor runs it:

1. **The same class.** ``--n`` real notebooks (the sheets' solutions and blank
   copies, in turn) are graded with ``grade --jobs`` (sandboxed kernels), then
   ``grade --rescore`` scores the stored answers again; it prints both wall
   times and their ratio.
2. **Hundreds of rows.** ``--rows`` submissions, the blank sheets in turn with a
   variant each (as a class has), are graded in this process with a runner
   that returns the right answers at once (``bench/grading.py --bookkeeping``'s:
   no kernel), then rescored by the command; it prints the wall time, the part
   spent computing the variants' keys (what a sheet costs, not the rescore) and
   the cost per row.

A rescore pays the start of the command and the variants' keys (the sheet's
own cost: grading computes the same keys) once, then a few milliseconds per
row, so on a small class the first part dominates. PASS when the rescore of
``--rows`` rows finishes within :data:`TARGET_S` s and a row costs at most
:data:`TARGET_SHARE` of what grading one submission of the real class costs.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import grading as bench_grading  # noqa: E402  (bench/grading.py: its classes and fake runner)

ROOT = Path(__file__).resolve().parents[1]
#: Most seconds a rescore of ``--rows`` rows may take (keys included).
TARGET_S = 30.0
#: Most a rescored row may cost, as a share of grading one submission.
TARGET_SHARE = 0.05


def _flexjoint(*args) -> tuple[float, str]:
    start = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "flexjoint", *map(str, args)], cwd=ROOT,
                       capture_output=True, text=True)
    wall = time.perf_counter() - start
    if r.returncode:
        raise SystemExit(f"python -m flexjoint {' '.join(map(str, args))} failed:\n{r.stderr}")
    return wall, r.stdout


def _total(stdout: str) -> str:
    return next(line for line in reversed(stdout.splitlines()) if line.startswith("rescored "))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=12, help="real notebooks graded and rescored")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--rows", type=int, default=500, help="rows of the larger rescore")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="fj-bench-") as tmp:
        tmp = Path(tmp)
        paths = bench_grading.make_class(tmp / "class", args.n)
        out = tmp / "grades.csv"
        graded, _ = _flexjoint("grade", *paths, "--out", out, "--jobs", args.jobs,
                               "--feedback", tmp / "fb")
        again, said = _flexjoint("grade", "--out", out, "--rescore")
        print(f"{args.n} submissions: grade --jobs {args.jobs} {graded:.1f} s; grade --rescore "
              f"{again:.1f} s ({again / graded:.1%} of grading); {_total(said)}", flush=True)

        from flexjoint.grading import batch

        batch.Runner = bench_grading._FakeRunner
        batch.sandbox.resolve = lambda *a, **k: bench_grading._Box()
        many = bench_grading.make_variants(tmp / "many", args.rows)
        big = tmp / "many.csv"
        start = time.perf_counter()
        batch.grade_files(many, big, jobs=2, feedback=tmp / "fb-many", log=lambda line: None)
        fake = time.perf_counter() - start
        wall, said = _flexjoint("grade", "--out", big, "--rescore")
        total = _total(said)
        keys = float(re.search(r"\(([\d.]+) s computing keys\)", total).group(1))
        print(f"{args.rows} rows (no kernel: graded in {fake:.1f} s with the bookkeeping "
              f"runner): grade --rescore {wall:.1f} s, of which {keys:.1f} s computing the "
              f"variants' keys; {(wall - keys) / args.rows * 1e3:.1f} ms per row besides; "
              f"{total}")
        shutil.rmtree(tmp / "fb-many", ignore_errors=True)
    share = (wall / args.rows) / (graded / args.n)
    passed = wall <= TARGET_S and share <= TARGET_SHARE
    print(f"{'PASS' if passed else 'FAIL'}: {args.rows} rows rescored in {wall:.1f} s (target <= "
          f"{TARGET_S:.0f} s); a row rescored costs {share:.1%} of grading one submission "
          f"({wall / args.rows * 1e3:.0f} ms vs {graded / args.n:.2f} s; target <= "
          f"{TARGET_SHARE:.0%})")
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
