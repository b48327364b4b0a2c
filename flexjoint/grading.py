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

``status`` is ``ok``; ``timeout: cell N did not finish within --timeout S s;
later cells never ran`` (the kernel was interrupted where it was and the
answers defined by then were graded; the feedback names the cell and the
answers whose cells never ran; a kernel that ignores the interrupt is killed
and scores 0); or ``error: <reason>`` (not a notebook, unknown sheet, the
kernel died, the grader could not read the answers...), which scores 0.
Every file gets a row; the CSV is rewritten atomically after each finished
submission, and rows already in ``--out`` are kept on a restart (those
submissions are not run again unless ``--regrade``).

Variants: without ``--roster`` the seed stored in the notebook's metadata is
trusted. With ``--roster roster.csv`` (the file given to ``build-exercises
--roster``) each submission is graded as the variant issued to the student
its metadata names; if the metadata claims another seed, the status gets
:data:`MISMATCH` appended (``ok (variant mismatch: graded as issued)``), and
a notebook naming no student, or one not in the roster, is an ``error:`` row.
The CSV's ``student`` and ``seed`` columns say who and which variant.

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

#: The CSV's first columns; one column per question follows. ``student`` is the id in
#: the notebook's metadata, ``seed`` the variant it was graded as.
BASE_COLUMNS = ["submission", "sheet", "status", "score", "max_score", "student", "seed"]

#: Appended to the status when ``--roster`` issued another variant than the notebook claims.
MISMATCH = " (variant mismatch: graded as issued)"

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


def _call_cell(token: str, name: str, inputs: list, limit: float) -> str:
    # Each call gets `limit` seconds (SIGALRM, as flexjoint.checks.time_limit does, but
    # without importing flexjoint, which the notebook may have patched); the first call
    # that runs out of time ends the calls. Output the function prints is thrown away.
    return f'''
def __fj_grader_calls(name, inputs, limit):
    import io, json, signal, sys
    class TimeUp(BaseException):
        pass
    def alarm(signum, frame):
        raise TimeUp
    f = globals().get(name)
    out = []
    if callable(f):
        previous = signal.signal(signal.SIGALRM, alarm)
        stdout = sys.stdout
        try:
            for args in inputs:
                sys.stdout = io.StringIO()
                try:
                    signal.setitimer(signal.ITIMER_REAL, limit)
                    value = f(*args)
                    signal.setitimer(signal.ITIMER_REAL, 0)
                    out.append({{"ok": __fj_grader_encode(value)}})
                except TimeUp:
                    out.append({{"raised": "TimeoutError: did not return within %g s "
                                           "(an endless loop?)" % limit}})
                    break
                except Exception as exc:
                    signal.setitimer(signal.ITIMER_REAL, 0)
                    out.append({{"raised": (type(exc).__name__ + ": " + str(exc))[:120]}})
                finally:
                    sys.stdout = stdout
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)
        out += [out[-1]] * (len(inputs) - len(out))
    return json.dumps(out)
print({token!r} + __fj_grader_calls({name!r}, {inputs!r}, {float(limit)!r}))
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
    n_cells = len(nb.cells)

    def stopped(i, started):
        result["status"] = "timeout"
        result["stopped"] = {"cell": i + 1, "of": n_cells, "started": started,
                             "source": next((x.strip() for x in nb.cells[i].source.splitlines()
                                             if x.strip()), "")[:60]}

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
                        stopped(i, False)
                        break
                    client.timeout = max(1, math.ceil(left))
                    client.execute_cell(cell, i)
                    for out in cell.outputs:
                        if out.get("output_type") == "error":
                            result["cell_errors"].append(
                                {"cell": i + 1,
                                 "error": f"{out.get('ename')}: {str(out.get('evalue'))[:120]}"})
            except CellTimeoutError:
                stopped(i, True)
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
                    result["ignored_interrupt"] = True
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
                cell = nbformat.v4.new_code_cell(_call_cell(token, name, inputs,
                                                             job["call_limit"]))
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


class _Submission:
    """What the grader reads from a notebook file before running it."""

    def __init__(self, sheet=None, seed=None, student=None, nb=None, problem=None):
        self.sheet, self.seed, self.student, self.nb, self.problem = sheet, seed, student, nb, problem


def _prepare(path: Path) -> _Submission:
    """The sheet, variant seed and student id from the file itself, or the problem with it."""
    import nbformat

    from .questions import SHEETS

    try:
        nb = nbformat.read(path, as_version=4)
    except OSError as exc:
        return _Submission(problem=f"error: cannot read the file ({exc.strerror})")
    except Exception as exc:
        if "JSON" in type(exc).__name__ or isinstance(exc, ValueError):
            return _Submission(problem="error: not a notebook (broken JSON)")
        return _Submission(problem=f"error: not a valid notebook ({type(exc).__name__})")
    meta = nb.metadata.get("flexjoint")
    if not isinstance(meta, dict) or "sheet" not in meta:
        return _Submission(problem="error: unknown sheet (no flexjoint metadata; use a sheet "
                                   "from build-exercises)")
    sid = meta.get("sheet")
    if not isinstance(sid, str) or sid not in SHEETS:
        return _Submission(problem=f"error: unknown sheet {str(sid)[:60]!r}")
    student = meta.get("student")
    student = student.strip() if isinstance(student, str) and student.strip() else None
    seed = meta.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        return _Submission(SHEETS[sid], None, student, nb,
                           f"error: bad variant seed {str(seed)[:40]!r} in the metadata")
    return _Submission(SHEETS[sid], seed, student, nb)


def _against_roster(sub: _Submission, roster: dict) -> int | None:
    """Check a submission against the roster; return the issued seed when it differs.

    Sets ``sub.problem`` when the notebook names no student or one not in the roster.
    """
    if sub.problem:
        return None
    if sub.student is None:
        sub.problem = ("error: the notebook names no student (metadata flexjoint.student); "
                       "with --roster only copies issued by build-exercises --roster are graded")
        return None
    if sub.student not in roster:
        sub.problem = f"error: student {sub.student[:60]!r} (notebook metadata) is not in the roster"
        return None
    issued = roster[sub.student]
    return issued if issued != sub.seed else None


def _defined_in_later_cells(nb, names, first: int) -> dict:
    """Question name -> number (1-based) of the first cell from `first` on that defines it."""
    from .sheets import _defined_names

    found = {}
    for i, cell in enumerate(nb.cells[first - 1:], start=first):
        if cell.cell_type == "code":
            for n in _defined_names(cell.source.splitlines()):
                if n in names:
                    found.setdefault(n, i)
    return found


def _timeout_status(result: dict, timeout: float) -> str:
    stop = result.get("stopped")
    if not stop:
        return ("timeout: the notebook did not stop within its time budget (--timeout "
                f"{timeout:g} s) and was killed; no answers could be read")
    if stop["started"]:
        text = (f"timeout: cell {stop['cell']} did not finish within --timeout {timeout:g} s; "
                "later cells never ran")
    else:
        text = (f"timeout: --timeout {timeout:g} s ran out before cell {stop['cell']}; it and "
                "later cells never ran")
    if result.get("ignored_interrupt"):
        text += "; the kernel ignored the interrupt, so no answers could be read"
    return text


def _kill_group(pid):
    try:
        os.killpg(pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError, OSError):
        pass


def _execute(path: Path, sheet, seed: int, timeout: float, rundir: Path) -> dict:
    """Run one submission in a worker process; return its result dict."""
    from .checks import CALL_LIMIT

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
        # each call's seconds, as in the in-notebook check; GRADER_CELL_TIMEOUT
        # stays the backstop for code that ignores signals
        "call_limit": CALL_LIMIT,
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
    if result.get("status") == "timeout":
        result["status"] = _timeout_status(result, timeout)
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

    values = result.get("values")
    params = sheet.params(seed) if values is not None else None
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


def _never_ran(graded: dict, unrun: dict, stop_cell: int) -> None:
    """Say so for unanswered questions whose defining cell never ran (in place)."""
    from dataclasses import replace

    for qid, cell in unrun.items():
        v = graded["verdicts"].get(qid)
        if v is not None and v.state == "unanswered":
            graded["verdicts"][qid] = replace(
                v, shown="never ran",
                message=f"never ran: cell {cell}, which defines it, comes after the cell that "
                        f"did not finish (cell {stop_cell})")


def _feedback(path_text: str, sub: _Submission, graded: dict, result: dict, folder: Path,
              issued: int | None = None):
    folder.mkdir(parents=True, exist_ok=True)
    name = re.sub(r"[^A-Za-z0-9._-]+", "_", path_text).strip("_") or "submission"
    sheet = sub.sheet
    seed = issued if issued is not None else sub.seed
    if sheet is None:
        head = ["- sheet: unknown"]
    else:
        who = f", student {sub.student}" if sub.student else ""
        head = [f"- sheet: {sheet.id} (variant {seed if seed is not None else 'unknown'}{who})"]
    if issued is not None:
        head.append(f"- variant: graded as issued by the roster (seed {issued}); the notebook's "
                    f"metadata says seed {sub.seed}")
    max_score = graded.get("max_score")
    head += [f"- status: {graded['status']}",
             f"- score: {graded['score']}" + (f" / {max_score}" if max_score else "")]
    lines = [f"# Feedback: {path_text}", ""] + head + [""]
    stop = result.get("stopped")
    if stop:
        what = "did not finish within" if stop["started"] else "was not reached within"
        later = (f"cells {stop['cell'] + 1}–{stop['of']} never ran"
                 if stop["cell"] < stop["of"] else "no cells came after it")
        src = f" (`{stop['source']}`)" if stop["source"] else ""
        lines += [f"**The run stopped at cell {stop['cell']} of {stop['of']}**{src}: it {what} "
                  f"the time budget (--timeout), so {later}; answers defined there were not "
                  "graded.", ""]
    cell_errors = result.get("cell_errors") or []
    if cell_errors:
        lines.append("Cells that raised an error (later cells still ran and were graded):")
        lines += [f"- cell {e['cell']}: {e['error']}" for e in cell_errors] + [""]
    if sheet is not None and graded.get("verdicts"):
        lines += ["| question | points | your value | reason |", "|---|---|---|---|"]
        for q in sheet.questions:
            v = graded["verdicts"][q.id]
            reason = "correct" if v.state == "correct" else (
                ("not answered: " if v.state == "unanswered" and not
                 v.message.startswith("never ran") else "") + v.message)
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
                feedback: Path | None = None, regrade: bool = False, log=None,
                roster: dict | None = None) -> dict:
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
    roster : dict, optional
        Student id -> issued variant seed (from ``--roster``). Each submission
        is then graded as the variant issued to the student its metadata
        names, whatever seed the metadata claims; a different claimed seed
        adds :data:`MISMATCH` to the status, and a student not in the roster
        is an ``error:`` row. Without a roster the stored seed is trusted.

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
        sub = _prepare(p)
        issued = _against_roster(sub, roster) if roster is not None else None
        seed = issued if issued is not None else sub.seed
        if sub.problem:
            result = {"status": sub.problem, "values": None}
        else:
            result = _execute(p, sub.sheet, seed, timeout, rundir)
        return p, sub, issued, seed, result

    try:
        with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            futures = [pool.submit(one, p) for p in todo]
            for fut in as_completed(futures):
                p, sub, issued, seed, result = fut.result()
                if issued is not None and not result["status"].startswith("error"):
                    result["status"] += MISMATCH
                sheet = sub.sheet
                row = {"submission": str(p), "sheet": sheet.id if sheet else "",
                       "status": result["status"], "student": sub.student or "",
                       "seed": "" if seed is None else seed}
                if sheet is not None:
                    graded = score(sheet, 0 if seed is None else seed, result)
                    stop = result.get("stopped")
                    if stop and sub.nb is not None:
                        names = [q.id for q in sheet.questions]
                        _never_ran(graded, _defined_in_later_cells(sub.nb, names, stop["cell"]),
                                   stop["cell"])
                    row.update(score=graded["score"], max_score=graded["max_score"], **graded["points"])
                else:
                    graded = {"status": result["status"], "score": 0, "max_score": None,
                              "verdicts": {}}
                    row.update(score=0, max_score="")
                rows[str(p)] = row
                _write_rows(out, rows, _columns(rows))
                if feedback is not None:
                    _feedback(str(p), sub, graded, result, feedback, issued)
                if log:
                    most = f"/{row['max_score']}" if row["max_score"] != "" else ""
                    log(f"{p}: {row['status']} {row['score']}{most}")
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
        ``--timeout`` (s), ``--jobs``, ``--feedback``, ``--regrade`` and ``--roster``.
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
    parser.add_argument("--roster", default=None, metavar="CSV",
                        help="the roster given to build-exercises --roster: grade each submission "
                             "as the variant issued to its student, not the seed it claims")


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
    roster = None
    if args.roster:
        from .sheets import _read_roster

        roster = dict(_read_roster(Path(args.roster)))
    out = Path(args.out)
    rows = grade_files(paths, out, timeout=timeout, jobs=jobs,
                       feedback=Path(args.feedback) if args.feedback else None,
                       regrade=args.regrade, log=lambda line: print(line, flush=True),
                       roster=roster)
    ok = sum(1 for p in paths if rows.get(str(p), {}).get("status") == "ok")
    print(f"{len(paths)} submissions, {ok} ok; grades in {out}")
    return 0


if __name__ == "__main__" and sys.argv[1:2] == ["--worker"]:
    sys.exit(_worker_main(sys.argv[2:]))
