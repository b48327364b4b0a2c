"""Batch grading: ``python -m flexjoint grade SUBMISSIONS... --out grades.csv``.

How one submission is graded
----------------------------
1. The grader reads the notebook file itself. Broken JSON, or metadata that
   names no known sheet, gives an ``error: ...`` row at once; the sheet and
   the variant seed come from the notebook metadata (``flexjoint.sheet``,
   ``flexjoint.seed``) that ``build-exercises`` wrote, never from the file name.
2. A worker process runs the notebook top to bottom in a **fresh kernel**
   (nbclient), in an empty scratch directory, under a time budget of
   ``--timeout`` seconds for the student's cells. A cell that raises does not
   stop the run: later cells still run, answers are graded, and the
   feedback lists the cells that raised (the status stays ``ok``).
3. After the student's cells, the worker runs the grader's own cells in the
   same kernel. They import nothing but ``json``, read each answer **by
   name** and, for function questions, call the student's function on the
   grader's inputs, then print the values as JSON behind a random token.
4. Back in the grader's process, :func:`flexjoint.checks.evaluate` scores
   the values against expected answers computed here from the model for the
   sheet's variant. Nothing the notebook prints, patches or writes is read
   as a score.

``status`` is ``ok``; ``timeout`` (the kernel was interrupted where it was
and the answers defined by then were graded; a kernel that ignores the
interrupt is killed and scores 0); or ``error: <reason>`` (not a notebook,
unknown sheet, the kernel died, the grader could not read the answers...),
which scores 0. Every file gets a row; the CSV is rewritten atomically after
each finished submission, and rows already in ``--out`` are kept on a
restart (those submissions are not run again unless ``--regrade``).

Student code runs with the permissions of whoever runs the grader.
"""

from __future__ import annotations

import csv
import json
import math
import os
import re
import secrets
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

__all__ = ["BASE_COLUMNS", "grade_files", "add_arguments", "run"]

#: The CSV's first columns; one column per question follows.
BASE_COLUMNS = ["submission", "sheet", "status", "score", "max_score"]

#: Seconds each of the grader's own cells may take (beyond ``--timeout``).
GRADER_CELL_TIMEOUT = 10
#: Seconds allowed for starting the worker and the kernel.
STARTUP_ALLOWANCE = 30


# -- in the kernel -----------------------------------------------------------------
_ENCODER = r'''
def __fj_grader_encode(v, depth=0):
    try:
        if v is None:
            return {"t": "none"}
        if v is Ellipsis:
            return {"t": "ellipsis"}
        if isinstance(v, bool):
            return {"t": "bool", "v": v}
        if isinstance(v, (int, float)) and type(v).__module__ == "builtins":
            return {"t": "num", "v": float(v)}
        if isinstance(v, str):
            return {"t": "str", "v": v[:200]}
        if callable(v):
            return {"t": "function", "name": str(getattr(v, "__name__", "?"))[:60]}
        if hasattr(v, "dtype") and hasattr(v, "tolist") and getattr(v, "size", 101) <= 100:
            v = v.tolist()
            if not isinstance(v, list):
                return __fj_grader_encode(v, depth)
        if isinstance(v, (list, tuple)) and depth < 2 and len(v) <= 100:
            return {"t": "list", "v": [__fj_grader_encode(x, depth + 1) for x in v]}
    except Exception:
        pass
    try:
        text = repr(v)[:100]
    except Exception:
        text = "?"
    return {"t": "other", "type": type(v).__name__[:60], "repr": text}
'''


def _values_cell(token: str, names: list[str]) -> str:
    return _ENCODER + f'''
def __fj_grader_values(names):
    import json
    g = globals()
    return json.dumps({{n: (__fj_grader_encode(g[n]) if n in g else {{"t": "missing"}})
                       for n in names}})
print({token!r} + __fj_grader_values({names!r}))
'''


def _call_cell(token: str, name: str, inputs: list) -> str:
    return f'''
def __fj_grader_calls(name, inputs):
    import json
    f = globals().get(name)
    out = []
    if callable(f):
        for args in inputs:
            try:
                out.append({{"ok": __fj_grader_encode(f(*args))}})
            except Exception as exc:
                out.append({{"raised": (type(exc).__name__ + ": " + str(exc))[:120]}})
    return json.dumps(out)
print({token!r} + __fj_grader_calls({name!r}, {inputs!r}))
'''


# -- the worker (one process per submission) ------------------------------------------
def _light_imports():
    """Skip jsonschema's IRI format checker (1.5-2.5 s to import here, never used
    for notebooks): nbformat's schema has no "iri" formats."""
    sys.modules.setdefault("rfc3987_syntax", None)


def _token_payload(cell, token):
    for out in cell.get("outputs", []):
        if out.get("output_type") == "stream" and out.get("name") == "stdout":
            for line in out.get("text", "").splitlines():
                if line.startswith(token):
                    return json.loads(line[len(token):])
    return None


def _interrupt(client, cell, wait: float = 5.0) -> None:
    """Interrupt the kernel and let nbclient finish reading the interrupted `cell`.

    nbclient leaves the timed-out cell's output reader running; until it has
    seen that cell end, it would swallow the next cell's output. So wait (up
    to `wait` seconds) for the interrupted cell's error to arrive.
    """
    import asyncio

    from jupyter_core.utils import run_sync

    try:
        run_sync(client.km.interrupt_kernel)()
    except Exception:  # a dead kernel: the next cell reports it
        return
    end = time.monotonic() + wait
    while time.monotonic() < end and not any(
            o.get("output_type") == "error" for o in cell.get("outputs", [])):
        run_sync(asyncio.sleep)(0.05)


def _worker_main(argv) -> int:
    return _run_job(argv[0], argv[1])


def _run_job(job_path: str, result_path: str) -> int:
    """Execute one notebook, then the grader's cells, in one fresh kernel."""
    _light_imports()
    import nbformat
    from nbclient import NotebookClient
    from nbclient.exceptions import CellTimeoutError, DeadKernelError

    job = json.loads(Path(job_path).read_text())
    token = job["token"]
    result = {"status": "ok", "values": None, "calls": {}, "cell_errors": []}

    def save():
        tmp = result_path + ".tmp"
        Path(tmp).write_text(json.dumps(result))
        os.replace(tmp, result_path)

    nb = nbformat.read(job["notebook"], as_version=4)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (job["pythonpath"], env.get("PYTHONPATH")) if p)
    env.setdefault("MPLBACKEND", "Agg")
    client = NotebookClient(nb, timeout=job["timeout"], allow_errors=True, kernel_name="python3",
                            record_timing=False, interrupt_on_timeout=False,
                            shutdown_kernel="immediate",
                            resources={"metadata": {"path": job["scratch"]}})
    deadline = time.monotonic() + job["timeout"]
    try:
        with client.setup_kernel(cwd=job["scratch"], env=env):
            pid = getattr(client.km.provisioner, "pid", None)
            if pid:
                Path(job["kernel_pid_file"]).write_text(str(pid))
            try:
                for i, cell in enumerate(nb.cells):
                    if cell.cell_type != "code":
                        continue
                    left = deadline - time.monotonic()
                    if left <= 0:
                        result["status"] = "timeout"
                        break
                    client.timeout = max(1, math.ceil(left))
                    client.execute_cell(cell, i)
                    for out in cell.outputs:
                        if out.get("output_type") == "error":
                            result["cell_errors"].append(
                                {"cell": i,
                                 "error": f"{out.get('ename')}: {str(out.get('evalue'))[:120]}"})
            except CellTimeoutError:
                result["status"] = "timeout"
                _interrupt(client, cell)
            # The grader's own cells, in the same kernel, each with its own budget.
            client.timeout = GRADER_CELL_TIMEOUT
            cell = nbformat.v4.new_code_cell(_values_cell(token, job["names"]))
            nb.cells.append(cell)
            try:
                client.execute_cell(cell, len(nb.cells) - 1)
            except CellTimeoutError:
                if result["status"] == "timeout":
                    # A kernel that ignores the interrupt: nothing to read.
                    save()
                    return 0
                raise
            result["values"] = _token_payload(cell, token)
            if result["values"] is None:
                result["status"] = ("error: the grader could not read the answers "
                                    "(the notebook broke printing or JSON)")
                save()
                return 0
            for name, inputs in job["calls"].items():
                if result["values"].get(name, {}).get("t") != "function":
                    continue
                cell = nbformat.v4.new_code_cell(_call_cell(token, name, inputs))
                nb.cells.append(cell)
                try:
                    client.execute_cell(cell, len(nb.cells) - 1)
                    result["calls"][name] = _token_payload(cell, token)
                except CellTimeoutError:
                    result["calls"][name] = [{"raised": f"TimeoutError: did not return within "
                                                        f"{GRADER_CELL_TIMEOUT} s"}] * len(inputs)
                    _interrupt(client, cell)
    except DeadKernelError:
        result["status"] = "error: the kernel died (the notebook exited or crashed it)"
        result["values"] = None
    except Exception as exc:  # nbclient or kernel failure: one row, never a crash
        result["status"] = f"error: could not run the notebook ({type(exc).__name__}: {exc})"[:200]
        result["values"] = None
    save()
    return 0


# -- the grader's process ----------------------------------------------------------
def _decode(e):
    from .checks import MISSING, Opaque

    t = e.get("t") if isinstance(e, dict) else None
    if t == "num":
        return float(e["v"])
    if t == "str":
        return str(e["v"])
    if t == "bool":
        return bool(e["v"])
    if t == "none":
        return None
    if t == "ellipsis":
        return Ellipsis
    if t == "missing":
        return MISSING
    if t == "list":
        return [_decode(x) for x in e["v"]]
    if t == "function":
        return _StudentFunction(str(e.get("name", "?")))
    return Opaque(str(e.get("type", "?")), str(e.get("repr", "")))


class _StudentFunction:
    """Stands for a function that lives in the student's kernel (never called here)."""

    def __init__(self, name):
        self.__name__ = name

    def __call__(self, *args):
        raise RuntimeError("the student's function is evaluated in its kernel")


def _prepare(path: Path):
    """``(sheet, seed, None)`` or ``(None, None, error_status)`` from the file itself."""
    import nbformat

    from .questions import SHEETS

    try:
        nb = nbformat.read(path, as_version=4)
    except OSError as exc:
        return None, None, f"error: cannot read the file ({exc.strerror})"
    except Exception as exc:
        if "JSON" in type(exc).__name__ or isinstance(exc, ValueError):
            return None, None, "error: not a notebook (broken JSON)"
        return None, None, f"error: not a valid notebook ({type(exc).__name__})"
    meta = nb.metadata.get("flexjoint")
    if not isinstance(meta, dict) or "sheet" not in meta:
        return None, None, "error: unknown sheet (no flexjoint metadata; use a sheet from build-exercises)"
    sid = meta.get("sheet")
    if sid not in SHEETS:
        return None, None, f"error: unknown sheet {str(sid)[:60]!r}"
    seed = meta.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        return None, None, f"error: bad variant seed {seed!r} in the metadata"
    return SHEETS[sid], seed, None


def _kill_group(pid):
    try:
        os.killpg(pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError, OSError):
        pass


def _execute(path: Path, sheet, seed: int, timeout: float, rundir: Path) -> dict:
    """Run one submission in a worker process; return its result dict."""
    params = sheet.params(seed)
    work = Path(tempfile.mkdtemp(prefix="job-", dir=rundir))
    scratch = Path(tempfile.mkdtemp(prefix="fj-scratch-"))
    job = {
        "notebook": str(path.resolve()),
        "timeout": timeout,
        "token": "FJGRADE-" + secrets.token_hex(16) + ":",
        "names": [q.id for q in sheet.questions],
        "calls": {q.id: [list(a) for a in q.call_inputs(params)]
                  for q in sheet.questions if q.kind == "function"},
        "scratch": str(scratch),
        "pythonpath": str(Path(__file__).resolve().parent.parent),
        "kernel_pid_file": str(work / "kernel.pid"),
    }
    (work / "job.json").write_text(json.dumps(job))
    result_path = work / "result.json"
    hard = timeout + GRADER_CELL_TIMEOUT * (1 + len(job["calls"])) + STARTUP_ALLOWANCE
    proc = subprocess.Popen([sys.executable, "-m", "flexjoint.grading", "--worker",
                             str(work / "job.json"), str(result_path)],
                            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, start_new_session=True)
    try:
        _, err = proc.communicate(timeout=hard)
        if result_path.exists():
            result = json.loads(result_path.read_text())
        else:
            last = (err or b"").decode(errors="replace").strip().splitlines()[-1:] or ["no output"]
            result = {"status": f"error: the grading worker failed ({last[0][:120]})"}
    except subprocess.TimeoutExpired:
        _kill_group(proc.pid)
        proc.wait()
        result = {"status": "timeout", "values": None}
    finally:
        pid_file = work / "kernel.pid"
        if pid_file.exists():  # the kernel runs in its own session
            try:
                _kill_group(int(pid_file.read_text()))
            except ValueError:
                pass
        shutil.rmtree(scratch, ignore_errors=True)
        shutil.rmtree(work, ignore_errors=True)
    return result


def score(sheet, seed: int, result: dict) -> dict:
    """Score a worker's result in this process.

    Parameters
    ----------
    sheet : flexjoint.questions.Sheet
    seed : int
        The variant seed.
    result : dict
        The worker's ``status``, ``values`` (encoded answers by name), ``calls``
        (encoded outputs of function questions) and ``cell_errors``.

    Returns
    -------
    dict
        ``status``, ``score``, ``max_score``, ``points`` (question id -> int)
        and ``verdicts`` (question id -> :class:`flexjoint.checks.Verdict`).
    """
    from .checks import MISSING, Raised, Verdict, evaluate

    params = sheet.params(seed)
    values = result.get("values")
    verdicts = {}
    for q in sheet.questions:
        if values is None:
            verdicts[q.id] = Verdict("wrong", 0, q.points, "not graded: " + result["status"], "—")
            continue
        value = _decode(values.get(q.id, {"t": "missing"}))
        outputs = None
        if q.kind == "function" and isinstance(value, _StudentFunction):
            raw = (result.get("calls") or {}).get(q.id)
            if not isinstance(raw, list) or len(raw) != len(q.call_inputs(params)):
                raw = [{"raised": "NoResult: the grader got no output for this call"}] * len(
                    q.call_inputs(params))
            outputs = [Raised(str(r["raised"])) if "raised" in r else _decode(r.get("ok"))
                       for r in raw]
        elif q.kind == "function" and value is MISSING:
            outputs = None
        verdicts[q.id] = evaluate(q, params, value, outputs)
    points = {qid: v.points for qid, v in verdicts.items()}
    return {"status": result["status"], "score": sum(points.values()),
            "max_score": sheet.max_score, "points": points, "verdicts": verdicts}


def _feedback(path_text: str, sheet, seed: int, graded: dict, cell_errors, folder: Path):
    folder.mkdir(parents=True, exist_ok=True)
    name = re.sub(r"[^A-Za-z0-9._-]+", "_", path_text).strip("_") or "submission"
    lines = [f"# Feedback: {path_text}", "",
             f"- sheet: {sheet.id if sheet else 'unknown'} (variant {seed})",
             f"- status: {graded['status']}",
             f"- score: {graded['score']} / {graded['max_score']}", ""]
    if cell_errors:
        lines.append("Cells that raised an error (later cells still ran and were graded):")
        lines += [f"- cell {e['cell']}: {e['error']}" for e in cell_errors] + [""]
    if sheet is not None:
        lines += ["| question | points | your value | reason |", "|---|---|---|---|"]
        for q in sheet.questions:
            v = graded["verdicts"][q.id]
            reason = "correct" if v.state == "correct" else (
                ("not answered: " if v.state == "unanswered" else "") + v.message)
            cells = [f"`{q.id}`", f"{v.points} / {v.max_points}", v.shown, reason]
            lines.append("| " + " | ".join(c.replace("|", "\\|").replace("\n", " ")
                                           for c in cells) + " |")
    text = "\n".join(lines) + "\n"
    target = folder / f"{name}.md"
    tmp = target.with_suffix(".md.tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, target)


def _read_rows(path: Path) -> dict:
    if not path.exists():
        return {}
    with open(path, newline="", encoding="utf-8") as fh:
        return {r["submission"]: r for r in csv.DictReader(fh) if r.get("submission")}


def _write_rows(path: Path, rows: dict, columns: list[str]) -> None:
    """Write the CSV atomically: a temporary file in the same folder, then os.replace."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    with os.fdopen(fd, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=columns, extrasaction="ignore", restval="")
        w.writeheader()
        for key in sorted(rows):
            w.writerow(rows[key])
    os.replace(tmp, path)


def _columns(rows: dict) -> list[str]:
    from .questions import SHEETS

    cols = list(BASE_COLUMNS)
    for s in SHEETS.values():
        cols += [q.id for q in s.questions if any(r.get("sheet") == s.id for r in rows.values())]
    extra = sorted({k for r in rows.values() for k in r} - set(cols))
    return cols + extra


def _expand(items) -> list[Path]:
    from .cli import UsageError

    out = []
    for item in items:
        p = Path(item)
        if p.is_dir():
            out += sorted(x for x in p.rglob("*.ipynb") if ".ipynb_checkpoints" not in x.parts)
        elif p.exists() or p.suffix == ".ipynb":
            out.append(p)
        else:
            raise UsageError(f"SUBMISSIONS: {item} is neither a file nor a folder")
    return list(dict.fromkeys(out))


def grade_files(paths, out: Path, timeout: float = 60.0, jobs: int = 1,
                feedback: Path | None = None, regrade: bool = False, log=None) -> dict:
    """Grade notebooks and keep `out` (CSV) up to date after each one.

    Parameters
    ----------
    paths : list of Path
        Submitted notebooks.
    out : Path
        The CSV; existing rows are kept, and their submissions skipped unless
        `regrade`.
    timeout : float, default 60
        Seconds for the student's cells of one notebook.
    jobs : int, default 1
        Submissions graded at once (each in its own process and kernel).
    feedback : Path, optional
        Folder for one Markdown report per submission.
    regrade : bool
    log : callable, optional
        Called with one line per finished submission.

    Returns
    -------
    dict
        submission -> CSV row (all rows, old and new).
    """
    _light_imports()
    rows = _read_rows(out)
    todo = [p for p in paths if regrade or str(p) not in rows]
    rundir = Path(tempfile.mkdtemp(prefix="flexjoint-grade-"))

    def one(p: Path):
        sheet, seed, problem = _prepare(p)
        if problem:
            result = {"status": problem, "values": None}
        else:
            result = _execute(p, sheet, seed, timeout, rundir)
        return p, sheet, seed, result

    try:
        with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            futures = [pool.submit(one, p) for p in todo]
            for fut in as_completed(futures):
                p, sheet, seed, result = fut.result()
                row = {"submission": str(p), "sheet": sheet.id if sheet else "",
                       "status": result["status"]}
                if sheet is not None:
                    graded = score(sheet, seed, result)
                    row.update(score=graded["score"], max_score=graded["max_score"], **graded["points"])
                else:
                    graded = {"status": result["status"], "score": 0, "max_score": 0, "verdicts": {}}
                    row.update(score=0, max_score="")
                rows[str(p)] = row
                _write_rows(out, rows, _columns(rows))
                if feedback is not None:
                    _feedback(str(p), sheet, seed, graded, result.get("cell_errors") or [], feedback)
                if log:
                    log(f"{p}: {row['status']} {row['score']}/{row['max_score']}")
    finally:
        shutil.rmtree(rundir, ignore_errors=True)
    if not todo:
        _write_rows(out, rows, _columns(rows))
    return rows


def add_arguments(parser):
    """Add the ``grade`` options to a subcommand parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``grade`` subparser; gets the ``SUBMISSION`` paths and ``--out``,
        ``--timeout`` (s), ``--jobs``, ``--feedback`` and ``--regrade``.
    """
    parser.add_argument("submissions", nargs="+", metavar="SUBMISSION",
                        help="notebooks, or folders searched for *.ipynb")
    parser.add_argument("--out", required=True, metavar="CSV", help="grades file to write")
    parser.add_argument("--timeout", default="60", metavar="S",
                        help="seconds for one notebook's cells (default 60)")
    parser.add_argument("--jobs", default="1", metavar="N",
                        help="submissions graded at once, each in its own process (default 1)")
    parser.add_argument("--feedback", default=None, metavar="DIR",
                        help="write one Markdown report per submission here")
    parser.add_argument("--regrade", action="store_true",
                        help="grade again submissions that already have a row in --out")


def run(args) -> int:
    """Grade the submissions the options name and write the grades CSV.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of ``grade`` (see :func:`add_arguments`).

    Returns
    -------
    int
        0; how each submission went is in its row's ``status``. Bad
        options raise :class:`flexjoint.cli.UsageError`.
    """
    from .cli import UsageError

    try:
        timeout = float(args.timeout)
    except ValueError:
        raise UsageError(f"--timeout (s) must be a number, got {args.timeout!r}") from None
    if not (math.isfinite(timeout) and timeout > 0):
        raise UsageError(f"--timeout (s) must be greater than 0, got {args.timeout!r}")
    try:
        jobs = int(args.jobs)
    except ValueError:
        raise UsageError(f"--jobs must be a whole number, got {args.jobs!r}") from None
    if jobs < 1:
        raise UsageError(f"--jobs must be 1 or more, got {jobs}")
    paths = _expand(args.submissions)
    if not paths:
        raise UsageError("SUBMISSIONS: no notebooks found")
    out = Path(args.out)
    rows = grade_files(paths, out, timeout=timeout, jobs=jobs,
                       feedback=Path(args.feedback) if args.feedback else None,
                       regrade=args.regrade, log=lambda line: print(line, flush=True))
    ok = sum(1 for p in paths if rows.get(str(p), {}).get("status") == "ok")
    print(f"{len(paths)} submissions, {ok} ok; grades in {out}")
    return 0


if __name__ == "__main__" and sys.argv[1:2] == ["--worker"]:
    sys.exit(_worker_main(sys.argv[2:]))
