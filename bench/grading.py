"""Benchmark: grade 100 submissions with ``--jobs 2``, sandboxed and not, in the same run.

Run from the repository root::

    .venv/bin/python bench/grading.py [--n 100] [--jobs 2] [--rounds 2] [--peer 10]

The class is made from the real sheets (solutions and blank copies, in
turn). It is graded with ``--sandbox bwrap`` and with ``--sandbox none``,
alternating, ``--rounds`` times each (the machine is shared: the best time
of each is compared). The last lines print the overhead of the sandbox
(target: at most 1.3x) and whether 100 sandboxed submissions finish in under
3 minutes. A peer measured in the same run, bare nbclient execution of the
same notebooks (one fresh kernel each, nothing graded), says what grading
costs on top of running the notebooks at all.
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
TARGET_RATIO = 1.3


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


def grade(paths, out: Path, jobs: int, sandbox: str) -> tuple[float, list]:
    out.unlink(missing_ok=True)
    start = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "flexjoint", "grade", *map(str, paths),
                        "--out", str(out), "--jobs", str(jobs), "--timeout", "60",
                        "--sandbox", sandbox], cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if r.returncode:
        raise SystemExit(f"grade --sandbox {sandbox} failed:\n{r.stderr}")
    with open(out, newline="") as fh:
        return wall, list(csv.DictReader(fh))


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
    ap.add_argument("--rounds", type=int, default=2, help="runs of each mode (best is kept)")
    ap.add_argument("--peer", type=int, default=10, help="notebooks in the peer measurement")
    args = ap.parse_args()
    if shutil.which("bwrap") is None:
        print("bwrap is not installed (apt-get install bubblewrap)", file=sys.stderr)
        return 1
    times = {"bwrap": [], "none": []}
    with tempfile.TemporaryDirectory(prefix="fj-bench-") as tmp:
        tmp = Path(tmp)
        paths = make_class(tmp / "class", args.n)
        for _ in range(args.rounds):
            for mode in ("bwrap", "none"):
                wall, rows = grade(paths, tmp / f"grades-{mode}.csv", args.jobs, mode)
                ok = sum(row["status"] == "ok" for row in rows)
                full = sum(row["status"] == "ok" and row["score"] == row["max_score"] for row in rows)
                times[mode].append(wall)
                print(f"--sandbox {mode}: {len(rows)} submissions ({ok} ok, {full} full marks) in "
                      f"{wall:.1f} s", flush=True)
                if ok != args.n:
                    print(f"FAIL: only {ok} of {args.n} graded ok", file=sys.stderr)
                    return 1
        per_peer = peer(paths[: args.peer])
    best = {m: min(t) for m, t in times.items()}
    ratio = best["bwrap"] / best["none"]
    per_job = best["bwrap"] * args.jobs / args.n
    print(f"per submission per job (sandboxed): {per_job:.2f} s; bare nbclient execution (peer, "
          f"{args.peer} notebooks): {per_peer:.2f} s; ratio grader/peer = {per_job / per_peer:.2f}")
    limit = TARGET_S * args.n / 100
    passed = ratio <= TARGET_RATIO and best["bwrap"] < limit
    print(f"{'PASS' if passed else 'FAIL'}: sandbox overhead bwrap/none = {ratio:.2f}x (target "
          f"<= {TARGET_RATIO}x); {args.n} sandboxed submissions in {best['bwrap']:.1f} s (target "
          f"< {limit:.0f} s), --jobs {args.jobs}")
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
