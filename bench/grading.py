"""Benchmark: grade 100 submissions with ``--jobs 2``, sandboxed and not, in the same run.

Run from the repository root::

    .venv/bin/python bench/grading.py [--n 100] [--jobs 2] [--rounds 2] [--peer N]
    .venv/bin/python bench/grading.py --bookkeeping [--sizes 100 5000]

``--bookkeeping`` measures the grader's own cost per submission -- everything
but the kernel's run: reading and checking the files and links, scoring, the
journal and the CSV, feedback, the log lines -- with a runner that returns
the right answers at once instead of starting a worker and a kernel. The
class is the blank sheets in turn, each student with a variant of their own.
Computing each variant's answer keys (a model solve per variant, what the
sheet costs, not the grader) is timed apart and printed beside it. Each class
size is graded ``--rounds`` times in the same run, alternating (the best is
kept); the peer, measured in the same run, is reading and parsing the same
notebooks with nbformat and nothing else. It prints the cost per submission
at each size, the ratio largest/smallest (flat means about 1) and PASS/FAIL
against 20 ms each (keys apart) and a ratio of at most 1.5.

The class is made from the real sheets (solutions and blank copies, in
turn). It is graded with ``--sandbox bwrap`` and with ``--sandbox none``,
alternating, ``--rounds`` times each (the machine is shared: the best time
of each is compared). The last lines print the overhead of the sandbox
(target: at most 1.3x) and whether 100 sandboxed submissions finish in under
3 minutes. A peer measured in the same run, bare nbclient execution of the
same notebooks (one fresh kernel each, nothing graded, one at a time; by
default all of them, ``--peer N`` for the first N; measured in every round,
the best kept, like the grading times), says what grading costs
against running the notebooks at all: the sandboxed time per submission per
job must be at most 0.67x the peer's per notebook (warm job slots,
:mod:`flexjoint.grading.pool`, make grading cheaper than a fresh kernel).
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
#: Grading (per submission per job, sandboxed) over plain nbclient execution of the same notebooks.
TARGET_PEER_RATIO = 0.67
#: The grader's own cost per submission (s), at every class size, and how much it may grow.
TARGET_BOOKKEEPING_S = 0.020
TARGET_FLAT = 1.5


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


def make_variants(folder: Path, n: int) -> list[Path]:
    """`n` blank sheets (in turn), each a student's own variant: one file per student folder."""
    import nbformat

    sources = sorted((ROOT / "exercises").glob("*.ipynb"))
    blanks = [nbformat.read(p, as_version=4) for p in sources]
    out = []
    for i in range(n):
        nb = blanks[i % len(blanks)]
        nb.metadata["flexjoint"]["student"] = f"s{i:05d}"
        nb.metadata["flexjoint"]["seed"] = i % 997  # many variants, as a class has
        dst = folder / f"s{i:05d}" / sources[i % len(sources)].name
        dst.parent.mkdir(parents=True)
        nbformat.write(nb, dst)
        out.append(dst)
    return out


class _Box:
    """Stands for the sandbox: nothing to isolate, nothing to check after a job."""
    mode, warning = "bwrap", None

    def release(self):
        pass


class _FakeRunner:
    """Returns each question's expected answer at once, encoded as a kernel sends it."""

    def __init__(self, frozen, *args):
        self.frozen = frozen

    def job(self, sub, slot):
        from flexjoint.exercises._encode import encode
        from flexjoint.grading.submission import graded_seed

        keys = self.frozen.keys[(sub.sheet.id, graded_seed(sub))]
        values, calls = {}, {}
        for q in sub.sheet.questions:
            key = keys[q.id]
            if q.kind == "function":
                values[q.id] = {"t": "function", "name": q.id}
                calls[q.id] = [{"ok": encode(e)} for e in key.expected]
            else:
                values[q.id] = encode(key.expected)
        return {"status": "ok", "values": values, "calls": calls, "cell_errors": [],
                "deaths": [], "output_bytes": 0}

    def stop(self):
        pass

    def close(self):
        pass


def bookkeeping(sizes, rounds: int) -> int:
    """The grader's own cost per submission at each class size; see the module docstring."""
    from flexjoint.exercises.sheets import light_imports

    light_imports()  # as the grader does, before nbformat
    import nbformat

    from flexjoint.grading import batch

    batch.Runner = _FakeRunner
    batch.sandbox.resolve = lambda *a, **k: _Box()
    spent = [0.0]
    key_of = batch.key_of

    def timed_key_of(*args):
        start = time.perf_counter()
        try:
            return key_of(*args)
        finally:
            spent[0] += time.perf_counter() - start

    batch.key_of = timed_key_of
    best, peers, full, keys = {}, {}, {}, {}
    with tempfile.TemporaryDirectory(prefix="fj-bench-") as tmp:
        tmp = Path(tmp)
        classes = {n: make_variants(tmp / f"class{n}", n) for n in sizes}
        for r in range(rounds):
            for n in sizes:
                out = tmp / f"grades{n}.csv"
                out.unlink(missing_ok=True)
                shutil.rmtree(tmp / f"fb{n}", ignore_errors=True)
                spent[0] = 0.0
                start = time.perf_counter()
                rows = batch.grade_files(classes[n], out, jobs=2, feedback=tmp / f"fb{n}",
                                         log=lambda line: None)
                per_keys = spent[0] / n
                per = (time.perf_counter() - start) / n - per_keys
                full[n] = sum(row["status"] == "ok" and row["score"] == row["max_score"]
                              for row in rows.values())
                start = time.perf_counter()
                for p in classes[n]:
                    nbformat.reads(p.read_text(encoding="utf-8"), as_version=4)
                peer_per = (time.perf_counter() - start) / n
                if per < best.get(n, float("inf")):
                    best[n], keys[n] = per, per_keys
                peers[n] = min(peers.get(n, peer_per), peer_per)
                print(f"round {r + 1}: {n} submissions ({full[n]} full marks): "
                      f"{per * 1e3:.2f} ms each (+ {per_keys * 1e3:.2f} ms computing keys); "
                      f"peer (nbformat reads only) {peer_per * 1e3:.2f} ms each", flush=True)
    for n in sizes:
        print(f"{n:>6} submissions: grader's own cost {best[n] * 1e3:.2f} ms per submission "
              f"(+ {keys[n] * 1e3:.2f} ms computing the variant's keys); peer "
              f"{peers[n] * 1e3:.2f} ms; grader/peer = {best[n] / peers[n]:.1f}")
    flat = best[max(sizes)] / best[min(sizes)]
    worst = max(best.values())
    passed = worst <= TARGET_BOOKKEEPING_S and flat <= TARGET_FLAT and all(
        full[n] == n for n in sizes)
    print(f"{'PASS' if passed else 'FAIL'}: at most {worst * 1e3:.2f} ms per submission (target "
          f"<= {TARGET_BOOKKEEPING_S * 1e3:.0f} ms); {max(sizes)} vs {min(sizes)} submissions: "
          f"{flat:.2f}x per submission (target <= {TARGET_FLAT}x, flat)")
    return 0 if passed else 1


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bookkeeping", action="store_true",
                    help="the grader's own cost per submission (no kernels), at --sizes")
    ap.add_argument("--sizes", type=int, nargs="+", default=[100, 5000])
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=2, help="runs of each mode (best is kept)")
    ap.add_argument("--peer", type=int, default=0,
                    help="notebooks in the peer measurement (default: all of them)")
    args = ap.parse_args()
    if args.bookkeeping:
        return bookkeeping(sorted(args.sizes), args.rounds)
    if shutil.which("bwrap") is None:
        print("bwrap is not installed (apt-get install bubblewrap)", file=sys.stderr)
        return 1
    times = {"bwrap": [], "none": []}
    with tempfile.TemporaryDirectory(prefix="fj-bench-") as tmp:
        tmp = Path(tmp)
        paths = make_class(tmp / "class", args.n)
        peer_n, peers = args.peer or args.n, []
        for _ in range(args.rounds):
            # the peer in every round too, between the two modes: the machine is shared, and
            # the best of each is compared
            start = time.perf_counter()
            peer(paths[:peer_n])
            peers.append(time.perf_counter() - start)
            print(f"peer (plain nbclient, one at a time): {peer_n} notebooks in {peers[-1]:.1f} s",
                  flush=True)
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
        peer_wall = min(peers)
        per_peer = peer_wall / peer_n
    best = {m: min(t) for m, t in times.items()}
    ratio = best["bwrap"] / best["none"]
    per_job = best["bwrap"] * args.jobs / args.n
    print(f"grading (sandboxed, --jobs {args.jobs}): {args.n} submissions in {best['bwrap']:.1f} s; "
          f"plain nbclient execution (peer, one at a time): {peer_n} notebooks in "
          f"{peer_wall:.1f} s")
    per_ratio = per_job / per_peer
    print(f"per submission per job (sandboxed): {per_job:.2f} s; plain nbclient execution (peer, "
          f"{peer_n} notebooks): {per_peer:.2f} s per notebook; ratio grader/peer = "
          f"{per_ratio:.2f} (target <= {TARGET_PEER_RATIO})")
    limit = TARGET_S * args.n / 100
    passed = ratio <= TARGET_RATIO and best["bwrap"] < limit and per_ratio <= TARGET_PEER_RATIO
    print(f"{'PASS' if passed else 'FAIL'}: grader/peer = {per_ratio:.2f}x (target <= "
          f"{TARGET_PEER_RATIO}x); sandbox overhead bwrap/none = {ratio:.2f}x (target "
          f"<= {TARGET_RATIO}x); {args.n} sandboxed submissions in {best['bwrap']:.1f} s (target "
          f"< {limit:.0f} s), --jobs {args.jobs}")
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
