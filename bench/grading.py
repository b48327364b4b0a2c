"""Benchmark: grade 100 submissions with ``--jobs 2``; target under 3 minutes.

Run from the repository root::

    .venv/bin/python bench/grading.py [--n 100] [--jobs 2] [--peer 10]

The class is made from the real sheets (solutions and blank copies, in
turn). The peer, measured in the same run, is bare nbclient execution of the
same notebooks, one fresh kernel each, in one process with nothing graded:
the ratio says what the grader's isolation (a worker process per
submission, the grader's own cells, scoring, the CSV after each row) costs
on top of running the notebooks at all.
"""

from __future__ import annotations

import argparse
import csv
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET_S = 180.0


def make_class(folder: Path, n: int) -> list[Path]:
    sources = sorted((ROOT / "solutions").glob("*.ipynb")) + sorted((ROOT / "exercises").glob("*.ipynb"))
    out = []
    for i in range(n):
        src = sources[i % len(sources)]
        dst = folder / f"student{i:03d}" / src.name
        dst.parent.mkdir(parents=True)
        shutil.copy(src, dst)
        out.append(dst)
    return out


def peer(paths) -> float:
    """Seconds per notebook for bare nbclient execution, fresh kernel each."""
    sys.modules.setdefault("rfc3987_syntax", None)  # as the grader does
    import nbformat
    from nbclient import NotebookClient

    start = time.perf_counter()
    for p in paths:
        nb = nbformat.read(p, as_version=4)
        NotebookClient(nb, timeout=120, kernel_name="python3", allow_errors=True).execute(
            cwd=str(ROOT))
    return (time.perf_counter() - start) / len(paths)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--peer", type=int, default=10, help="notebooks in the peer measurement")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="fj-bench-") as tmp:
        tmp = Path(tmp)
        paths = make_class(tmp / "class", args.n)
        out = tmp / "grades.csv"
        start = time.perf_counter()
        r = subprocess.run([sys.executable, "-m", "flexjoint", "grade", *map(str, paths),
                            "--out", str(out), "--jobs", str(args.jobs), "--timeout", "60"],
                           cwd=ROOT, capture_output=True, text=True)
        wall = time.perf_counter() - start
        if r.returncode:
            print(r.stderr, file=sys.stderr)
            return 1
        with open(out, newline="") as fh:
            rows = list(csv.DictReader(fh))
        ok = sum(row["status"] == "ok" for row in rows)
        full = sum(row["status"] == "ok" and row["score"] == row["max_score"] for row in rows)
        per_peer = peer(paths[: args.peer])
    per_job = wall * args.jobs / args.n
    print(f"graded {len(rows)} submissions ({ok} ok, {full} full marks) with --jobs {args.jobs} "
          f"in {wall:.1f} s: {args.n / wall:.2f} submissions/s")
    print(f"per submission per job: {per_job:.2f} s; bare nbclient execution (peer, "
          f"{args.peer} notebooks): {per_peer:.2f} s; ratio grader/peer = {per_job / per_peer:.2f}")
    passed = wall < TARGET_S * args.n / 100 and ok == args.n
    print(f"{'PASS' if passed else 'FAIL'}: target {args.n} submissions in under "
          f"{TARGET_S * args.n / 100:.0f} s")
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
