"""Batch grading: ``python -m flexjoint grade SUBMISSIONS... --out grades.csv``.

Student code is hostile input. How a batch runs:

1. **Freeze.** Before anything of a student's runs, the grader imports every
   module it needs, reads every submitted file into memory, computes every
   expected value it will use (a :class:`flexjoint.checks.Key` per question
   and variant) and keeps an in-memory copy of the ``flexjoint`` package.
   Kernels import that copy (written read-only for them), never the
   installed package, so no submission can change how a later one is
   scored. Without the sandbox, the installed package is hashed again after
   each job; if it changed, the batch stops and names the submission(s) that
   ran (in the sandbox it is read-only to them).
2. **One sandbox per submission** (:mod:`flexjoint.sandbox`, ``--sandbox``):
   by default bubblewrap -- read-only system and Python folders only, no
   network, its own PID namespace, a private ``/tmp`` and working folder,
   its own user id, limits on memory (``--memory``), processes, file size
   and CPU time. Submissions, the CSV and the feedback folder are not even
   visible inside.
3. **A worker per submission** (``flexjoint/_gradeworker.py``) runs the
   notebook's code cells in the fresh kernel under ``--timeout`` seconds,
   then the grader's own cells, which read each answer **by name** (and
   call the student's functions on the grader's inputs, 2 s per call) and
   print them behind a random token. It keeps only errors and those lines
   (its output is bounded); a kernel that dies in cell N is started again
   without cells N…, so the answers before it still count.
4. **Scoring here.** The worker's result is validated (types, nesting,
   size) and scored with :func:`flexjoint.checks.evaluate` against the keys
   computed in step 1. Every per-submission step is guarded: a failure is
   that file's ``error: ...`` row and the batch goes on.

``status`` is ``ok``; ``timeout: cell N did not finish within --timeout S
s; later cells never ran``; ``error: the kernel died in cell N; answers
before it graded``; or ``error: <reason>`` (not a notebook, unknown sheet,
the answers could not be read, ...). Every file of a submitted folder gets a
row; two submissions of one student and sheet get a ``note``. The CSV is
rewritten atomically after each finished submission, and rows already in
``--out`` are kept on a restart (not graded again unless ``--regrade``).

Variants: without ``--roster`` the seed stored in the notebook's metadata is
trusted. With ``--roster roster.csv`` each submission is graded as the
variant issued to the student its metadata names; a different claimed seed
adds :data:`MISMATCH` to the status, and a student not in the roster is an
``error:`` row.
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
import os
import queue
import re
import secrets
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass, field, replace
from pathlib import Path

from . import answers, sandbox
from ._checks import UsageError
from .checks import CALL_LIMIT, Raised, Verdict, evaluate, make_key
from .questions import SHEETS
from .sheets import defined_names, light_imports, read_roster

__all__ = ["BASE_COLUMNS", "MISMATCH", "grade_files", "score", "GradingStopped",
           "add_arguments", "run"]

#: The CSV's first columns; one column per question follows. ``student`` is the id in
#: the notebook's metadata, ``seed`` the variant it was graded as, ``note`` flags e.g. a
#: second submission of the same sheet by the same student.
BASE_COLUMNS = ["submission", "sheet", "status", "score", "max_score", "student", "seed", "note"]

#: Appended to the status when ``--roster`` issued another variant than the notebook claims.
MISMATCH = " (variant mismatch: graded as issued)"

#: Seconds each of the grader's own cells may take (beyond ``--timeout``).
GRADER_CELL_TIMEOUT = 10
#: Seconds allowed for starting the worker and the kernel.
STARTUP_ALLOWANCE = 30
#: Largest submitted file read, bytes.
MAX_FILE = 20 << 20
#: Most bytes of the grader's payload per grader cell.
MAX_PAYLOAD = 1 << 20
#: Output a notebook may print before the feedback says it was cut (the grader keeps none).
OUTPUT_NOTE = 4 << 20
#: Most bytes read back from a worker.
MAX_RESULT = 16 << 20
#: Kernels started for one submission at most (the worker's own MAX_ATTEMPTS).
ATTEMPTS = 3

#: Suffixes read as notebooks (case does not matter).
NOTEBOOK_SUFFIX = ".ipynb"


class GradingStopped(Exception):
    """The batch had to stop (the package changed under it); the message says why."""


# -- the grader's own cells, run in the student's kernel --------------------------------
def _prelude(encoder: str) -> str:
    """Source shared by the grader's cells: the encoder in a private namespace, a time-up signal."""
    return f'''    import io, signal, sys
    ns = {{"__name__": "flexjoint_grader_encode"}}
    exec({encoder!r}, ns)
    class TimeUp(BaseException):
        pass
    def alarm(signum, frame):
        raise TimeUp
'''


def _values_cell(token: str, names: list[str], encoder: str) -> str:
    """Read each answer by name and print it, encoded, behind `token`.

    Each answer gets at most 1 s to describe itself (a hostile ``__float__``
    costs only itself).
    """
    return f'''
def __fj_grader_values():
{_prelude(encoder)}    g = globals()
    out = {{}}
    previous = signal.signal(signal.SIGALRM, alarm)
    try:
        for name in {names!r}:
            if name not in g:
                out[name] = {{"t": "missing"}}
                continue
            try:
                signal.setitimer(signal.ITIMER_REAL, 1.0)
                out[name] = ns["encode"](g[name])
            except TimeUp:
                out[name] = {{"t": "other", "type": "?", "repr": "took more than 1 s to read"}}
            finally:
                signal.setitimer(signal.ITIMER_REAL, 0)
    finally:
        signal.signal(signal.SIGALRM, previous)
    print({token!r} + ns["dumps"](out))
__fj_grader_values()
del __fj_grader_values
'''


def _call_cell(token: str, name: str, inputs: list, limit: float, encoder: str) -> str:
    """Call the student's function `name` on each input, each call limited to `limit` s."""
    return f'''
def __fj_grader_calls(name, inputs, limit):
{_prelude(encoder)}    f = globals().get(name)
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
                    out.append({{"ok": ns["encode"](value)}})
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
    print({token!r} + ns["dumps"](out))
__fj_grader_calls({name!r}, {inputs!r}, {float(limit)!r})
del __fj_grader_calls
'''


# -- freezing -----------------------------------------------------------------------------
def _package_files(folder: Path) -> dict:
    """relative path -> bytes of the package's source and data files."""
    out = {}
    for p in sorted(folder.rglob("*")):
        if p.is_file() and "__pycache__" not in p.parts and p.suffix not in (".pyc", ".pyo"):
            out[str(p.relative_to(folder))] = p.read_bytes()
    return out


def _digest(files: dict) -> str:
    h = hashlib.sha256()
    for name in sorted(files):
        h.update(name.encode() + b"\0" + hashlib.sha256(files[name]).digest())
    return h.hexdigest()


def _changed(frozen: dict, folder: Path) -> list[str]:
    """Files of `folder` that differ from the frozen copy (added, changed or removed)."""
    try:
        now = _package_files(folder)
    except OSError as exc:
        return [f"(cannot read the package: {exc.strerror})"]
    names = set(frozen) | set(now)
    return sorted(n for n in names if frozen.get(n) != now.get(n))


@dataclass
class _Frozen:
    """Everything the grader fixed before running any student code."""

    source: Path  # the installed package folder
    files: dict  # its files, as read at the start
    digest: str
    encoder: str  # source text of flexjoint._encode
    keys: dict = field(default_factory=dict)  # (sheet id, seed) -> {qid: Key}

    def write(self, folder: Path) -> Path:
        """Write the frozen package into ``folder/flexjoint``, read-only; returns `folder`."""
        root = folder / "flexjoint"
        for name, data in self.files.items():
            target = root / name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
            target.chmod(0o444)
        for d in sorted({root, *(p for p in root.rglob("*") if p.is_dir())}, reverse=True):
            d.chmod(0o555)
        return folder


def _freeze() -> _Frozen:
    source = Path(__file__).resolve().parent
    files = _package_files(source)
    encoder = files["_encode.py"].decode("utf-8")
    return _Frozen(source, files, _digest(files), encoder)


def _key_of(frozen: _Frozen, sheet, seed: int) -> dict:
    k = (sheet.id, seed)
    if k not in frozen.keys:
        params = sheet.params(seed)
        frozen.keys[k] = {q.id: make_key(q, params) for q in sheet.questions}
    return frozen.keys[k]


# -- reading the submissions -------------------------------------------------------------
@dataclass
class _Submission:
    """What the grader reads from a file before anything of it runs."""

    path: Path
    sheet: object = None
    seed: int | None = None
    student: str | None = None
    cells: list = field(default_factory=list)  # [[cell number (1-based), source], ...] code only
    sources: list = field(default_factory=list)  # every cell's source, for messages
    problem: str | None = None
    issued: int | None = None  # the roster's seed, when it differs from the claimed one


def _prepare(path: Path) -> _Submission:
    """The sheet, variant, student and code cells from the file itself, or the problem with it."""
    import nbformat

    sub = _Submission(path)
    if path.suffix.lower() != NOTEBOOK_SUFFIX:
        what = f"a {path.suffix} file" if path.suffix else "a file without a suffix"
        sub.problem = f"error: not a notebook ({what}; hand in the sheet's .ipynb file)"
        return sub
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_FILE + 1)
    except OSError as exc:
        sub.problem = f"error: cannot read the file ({exc.strerror})"
        return sub
    if len(data) > MAX_FILE:
        sub.problem = f"error: the file is larger than {MAX_FILE >> 20} MB"
        return sub
    try:
        nb = nbformat.reads(data.decode("utf-8"), as_version=4)
    except UnicodeDecodeError:
        sub.problem = "error: not a notebook (not UTF-8 text)"
        return sub
    except Exception as exc:
        sub.problem = ("error: not a notebook (broken JSON)"
                       if "JSON" in type(exc).__name__ or isinstance(exc, ValueError)
                       else f"error: not a valid notebook ({type(exc).__name__})")
        return sub
    cells = nb.get("cells") if isinstance(nb, dict) else None
    if not isinstance(cells, list):
        sub.problem = "error: not a valid notebook (no list of cells)"
        return sub
    for i, cell in enumerate(cells, start=1):
        if not isinstance(cell, dict) or not isinstance(cell.get("source"), str):
            sub.problem = f"error: not a valid notebook (cell {i} has no text source)"
            return sub
        sub.sources.append(cell["source"])
        if cell.get("cell_type") == "code":
            sub.cells.append([i, cell["source"]])
    meta = nb.get("metadata", {}).get("flexjoint") if isinstance(nb.get("metadata"), dict) else None
    if not isinstance(meta, dict) or "sheet" not in meta:
        sub.problem = ("error: unknown sheet (no flexjoint metadata; use a sheet from "
                       "build-exercises)")
        return sub
    sid = meta.get("sheet")
    if not isinstance(sid, str) or sid not in SHEETS:
        sub.problem = f"error: unknown sheet {str(sid)[:60]!r}"
        return sub
    sub.sheet = SHEETS[sid]
    student = meta.get("student")
    sub.student = student.strip()[:100] if isinstance(student, str) and student.strip() else None
    seed = meta.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        sub.problem = f"error: bad variant seed {str(seed)[:40]!r} in the metadata"
        return sub
    sub.seed = seed
    return sub


def _against_roster(sub: _Submission, roster: dict) -> None:
    """Grade as issued: set ``sub.issued`` (when it differs) or ``sub.problem``."""
    if sub.problem:
        return
    if sub.student is None:
        sub.problem = ("error: the notebook names no student (metadata flexjoint.student); "
                       "with --roster only copies issued by build-exercises --roster are graded")
    elif sub.student not in roster:
        sub.problem = f"error: student {sub.student[:60]!r} (notebook metadata) is not in the roster"
    elif roster[sub.student] != sub.seed:
        sub.issued = roster[sub.student]


def _graded_seed(sub: _Submission):
    return sub.issued if sub.issued is not None else sub.seed


# -- running one submission ----------------------------------------------------------------
class _Runner:
    """Starts workers for one batch, one job slot at a time."""

    def __init__(self, frozen: _Frozen, box: sandbox.Sandbox, rundir: Path, timeout: float,
                 snapshot: Path | None):
        self.frozen, self.box, self.rundir, self.timeout = frozen, box, rundir, timeout
        self.snapshot = snapshot  # shared read-only copy (bwrap); None: a copy per job
        self.procs = {}
        self.lock = threading.Lock()
        self.stopping = False

    def job(self, sub: _Submission, slot: int) -> dict:
        sheet, seed = sub.sheet, _graded_seed(sub)
        keys = self.frozen.keys[(sheet.id, seed)]
        token = "FJGRADE-" + secrets.token_hex(16) + ":"
        names = [q.id for q in sheet.questions]
        calls = {q.id: _call_cell(token, q.id, [list(a) for a in keys[q.id].inputs], CALL_LIMIT,
                                  self.frozen.encoder)
                 for q in sheet.questions if q.kind == "function"}
        work = Path(tempfile.mkdtemp(prefix="j", dir=self.rundir))
        snapshot = self.snapshot or self.frozen.write(work / "pkg")
        uid = self.box.prepare_job(work, slot)
        argv, env, cwd = self.box.kernel_command(work, snapshot, slot)
        spec = {
            "cells": sub.cells, "n_cells": len(sub.sources), "timeout": self.timeout,
            "token": token, "values_cell": _values_cell(token, names, self.frozen.encoder),
            "call_cells": calls, "grader_cell_timeout": GRADER_CELL_TIMEOUT,
            "payload_cap": MAX_PAYLOAD, "kernel_uid": uid,
            "kernel": {"argv": argv, "env": env, "cwd": cwd, "job": str(work)},
            "subreaper": self.box.mode == "none",
        }
        hard = ((self.timeout + GRADER_CELL_TIMEOUT * (1 + len(calls)) + STARTUP_ALLOWANCE)
                * ATTEMPTS + 10)
        err_path = work / "worker.err"
        try:
            with open(err_path, "wb") as err:
                proc = subprocess.Popen(
                    [sys.executable, "-I", str(snapshot / "flexjoint" / "_gradeworker.py")],
                    stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=err, cwd=work,
                    start_new_session=True)
            with self.lock:
                if self.stopping:
                    _kill_group(proc.pid)
                self.procs[slot] = proc
            try:
                out, _ = proc.communicate(json.dumps(spec).encode(), timeout=hard)
            except subprocess.TimeoutExpired:
                _kill_group(proc.pid)
                proc.wait()
                return {"status": "timeout", "values": None}
            finally:
                with self.lock:
                    self.procs.pop(slot, None)
            if self.stopping:
                return {"status": "error: not graded (the batch stopped)", "values": None}
            if len(out) > MAX_RESULT:
                return {"status": "error: the grading worker's result was too large", "values": None}
            try:
                result = json.loads(out.decode("utf-8"))
            except (UnicodeDecodeError, ValueError):
                result = None
            if not isinstance(result, dict):
                return {"status": f"error: the grading worker failed ({_tail(err_path)})",
                        "values": None}
            return result
        finally:
            _remove(work)

    def stop(self):
        with self.lock:
            self.stopping = True
            for proc in self.procs.values():
                _kill_group(proc.pid)


def _tail(path: Path, n: int = 2000) -> str:
    try:
        with open(path, "rb") as fh:
            fh.seek(0, os.SEEK_END)
            fh.seek(max(0, fh.tell() - n))
            lines = fh.read().decode("utf-8", "replace").strip().splitlines()
    except OSError:
        lines = []
    return (lines[-1] if lines else "no output")[:120]


def _kill_group(pid):
    try:
        os.killpg(pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError, OSError):
        pass


def _remove(folder: Path):
    """Delete a folder of the grader's, including read-only package copies in it."""
    for p in [folder, *folder.rglob("*")] if folder.exists() else []:
        try:
            if p.is_dir() and not p.is_symlink():
                os.chown(p, os.getuid(), os.getgid())
                p.chmod(0o700)
        except OSError:
            pass
    shutil.rmtree(folder, ignore_errors=True)


# -- validating and scoring a worker's result ----------------------------------------------
def _clean(result) -> dict:
    """The worker's result with every field checked; raises ValueError if unusable."""
    if not isinstance(result, dict) or not isinstance(result.get("status"), str):
        raise ValueError("the grading worker returned an unreadable result")
    out = {"status": result["status"][:300], "values": None, "calls": {}, "cell_errors": [],
           "deaths": [], "output_bytes": 0}
    values = result.get("values")
    if values is not None:
        if not isinstance(values, dict):
            raise ValueError("the answers the kernel sent were not a mapping")
        out["values"] = values
    calls = result.get("calls") or {}
    if isinstance(calls, dict):
        out["calls"] = calls
    for e in result.get("cell_errors") or []:
        if isinstance(e, dict) and type(e.get("cell")) is int and isinstance(e.get("error"), str):
            out["cell_errors"].append({"cell": e["cell"], "error": e["error"][:300]})
    stop = result.get("stopped")
    if isinstance(stop, dict) and type(stop.get("cell")) is int:
        out["stopped"] = {"cell": stop["cell"], "started": bool(stop.get("started"))}
    out["ignored_interrupt"] = bool(result.get("ignored_interrupt"))
    for d in result.get("deaths") or []:
        if isinstance(d, list) and len(d) == 3 and all(isinstance(x, str) for x in d[::2]):
            out["deaths"].append([d[0][:20], d[1] if type(d[1]) in (int, str) else None,
                                  "garbled" if d[2] == "garbled" else "died"])
    if type(result.get("output_bytes")) is int:
        out["output_bytes"] = result["output_bytes"]
    return out


def _outputs(raw, n: int, qid: str, deaths) -> list:
    """A function question's outputs from the worker's call payload."""
    if any(d[:2] == ["call", qid] for d in deaths):
        return [Raised("KernelDied: calling it ended the kernel (os._exit, a crash or a "
                       "memory limit)")] * n
    if raw == "timeout":
        return [Raised(f"TimeoutError: did not return within {GRADER_CELL_TIMEOUT} s")] * n
    if not isinstance(raw, list) or len(raw) != n:
        return [Raised("NoResult: the grader got no output for this call")] * n
    out = []
    for r in raw:
        if isinstance(r, dict) and isinstance(r.get("raised"), str):
            out.append(Raised(r["raised"][:200]))
        elif isinstance(r, dict) and "ok" in r:
            out.append(answers.decode(r["ok"]))
        else:
            out.append(Raised("NoResult: the grader got an unreadable output"))
    return out


def score(sheet, seed: int, result: dict, keys: dict | None = None) -> dict:
    """Score a worker's (validated) result in this process.

    Parameters
    ----------
    sheet : flexjoint.questions.Sheet
    seed : int
        The variant seed.
    result : dict
        The worker's ``status``, ``values`` (encoded answers by name),
        ``calls`` (encoded outputs of function questions) and ``deaths``.
    keys : dict, optional
        Question id -> :class:`flexjoint.checks.Key` for this variant (the
        grader passes the keys it froze); computed here when omitted.

    Returns
    -------
    dict
        ``status``, ``score``, ``max_score``, ``points`` (question id -> int)
        and ``verdicts`` (question id -> :class:`flexjoint.checks.Verdict`).
    """
    values = result.get("values")
    params = sheet.params(seed)
    if keys is None:
        keys = {q.id: make_key(q, params) for q in sheet.questions}
    verdicts = {}
    for q in sheet.questions:
        if values is None:
            verdicts[q.id] = Verdict("wrong", 0, q.points, "not graded: " + result["status"], "—")
            continue
        value = answers.decode(values.get(q.id, {"t": "missing"}))
        outputs = None
        if q.kind == "function" and isinstance(value, answers.Function):
            outputs = _outputs((result.get("calls") or {}).get(q.id), len(keys[q.id].inputs),
                               q.id, result.get("deaths") or [])
        verdicts[q.id] = evaluate(q, params, value, outputs, key=keys[q.id])
    points = {qid: v.points for qid, v in verdicts.items()}
    return {"status": result["status"], "score": sum(points.values()),
            "max_score": sheet.max_score, "points": points, "verdicts": verdicts}


#: How the status names a kernel's end: it died, or its messages became unreadable.
_DEATH = {"died": "the kernel died", "garbled": "the kernel's messages became unreadable"}


def _status(result: dict, timeout: float) -> str:
    """The CSV status of a validated result."""
    status = result["status"]
    deaths = result.get("deaths") or []
    for step, _, how in deaths:
        if step == "values":
            return f"error: {_DEATH[how]} while the grader read the answers"
    cells = sorted((n, how) for step, n, how in deaths if step == "cell" and isinstance(n, int))
    if cells:
        return f"error: {_DEATH[cells[0][1]]} in cell {cells[0][0]}; answers before it graded"
    if status == "timeout":
        stop = result.get("stopped")
        if not stop:
            return ("timeout: the notebook did not stop within its time budget (--timeout "
                    f"{timeout:g} s) and was killed; no answers could be read")
        if stop["started"]:
            text = (f"timeout: cell {stop['cell']} did not finish within --timeout {timeout:g} "
                    "s; later cells never ran")
        else:
            text = (f"timeout: --timeout {timeout:g} s ran out before cell {stop['cell']}; it "
                    "and later cells never ran")
        if result.get("ignored_interrupt"):
            text += "; the kernel ignored the interrupt, so no answers could be read"
        return text
    return status


def _never_ran(graded: dict, sub: _Submission, names, stop_cell: int) -> None:
    """Say so for unanswered questions whose defining cell never ran (in place)."""
    found = {}
    for i, source in enumerate(sub.sources[stop_cell - 1:], start=stop_cell):
        if [i, source] in sub.cells:
            for n in defined_names(source.splitlines()):
                if n in names:
                    found.setdefault(n, i)
    for qid, cell in found.items():
        v = graded["verdicts"].get(qid)
        if v is not None and v.state == "unanswered":
            graded["verdicts"][qid] = replace(
                v, shown="never ran",
                message=f"never ran: cell {cell}, which defines it, comes after the cell that "
                        f"did not finish (cell {stop_cell})")


def _grade_one(sub: _Submission, result: dict, frozen: _Frozen, timeout: float):
    """(row, graded, result) for one finished submission; raises only on a grader bug."""
    seed = _graded_seed(sub)
    row = {"submission": str(sub.path), "sheet": sub.sheet.id if sub.sheet else "",
           "student": sub.student or "", "seed": "" if seed is None else seed}
    if sub.problem:
        result = {"status": sub.problem, "values": None}
    else:
        try:
            result = _clean(result)
        except ValueError as exc:
            result = {"status": f"error: {exc}", "values": None}
        result["status"] = _status(result, timeout)
        if sub.issued is not None and not result["status"].startswith("error"):
            result["status"] += MISMATCH
        stop = result.get("stopped")
        if stop and stop["cell"] <= len(sub.sources):
            i = stop["cell"] - 1
            stop.update(of=len(sub.sources), source=next(
                (x.strip() for x in sub.sources[i].splitlines() if x.strip()), "")[:60])
    row["status"] = result["status"]
    if sub.sheet is None:
        graded = {"status": result["status"], "score": 0, "max_score": None, "verdicts": {}}
        row.update(score=0, max_score="")
        return row, graded, result
    keys = frozen.keys.get((sub.sheet.id, seed))
    graded = score(sub.sheet, seed, result, keys)
    stop = result.get("stopped")
    if stop:
        _never_ran(graded, sub, {q.id for q in sub.sheet.questions}, stop["cell"])
    row.update(score=graded["score"], max_score=graded["max_score"], **graded["points"])
    return row, graded, result


# -- feedback and the CSV ----------------------------------------------------------------
def _feedback(sub: _Submission, graded: dict, result: dict, folder: Path):
    path_text = str(sub.path)
    folder.mkdir(parents=True, exist_ok=True)
    name = re.sub(r"[^A-Za-z0-9._-]+", "_", path_text).strip("_") or "submission"
    sheet = sub.sheet
    seed = _graded_seed(sub)
    if sheet is None:
        head = ["- sheet: unknown"]
    else:
        who = f", student {sub.student}" if sub.student else ""
        head = [f"- sheet: {sheet.id} (variant {seed if seed is not None else 'unknown'}{who})"]
    if sub.issued is not None:
        head.append(f"- variant: graded as issued by the roster (seed {sub.issued}); the "
                    f"notebook's metadata says seed {sub.seed}")
    max_score = graded.get("max_score")
    head += [f"- status: {graded['status']}",
             f"- score: {graded['score']}" + (f" / {max_score}" if max_score else "")]
    printed = result.get("output_bytes") or 0
    if printed > OUTPUT_NOTE:
        head.append(f"- output: the notebook printed {printed / (1 << 20):.1f} MB; the grader "
                    f"kept none of it beyond {OUTPUT_NOTE >> 20} MB (output was truncated; "
                    "answers are read by name, not from the output)")
    lines = [f"# Feedback: {path_text}", ""] + head + [""]
    deaths = result.get("deaths") or []
    cells = sorted((d[1], d[2]) for d in deaths if d[0] == "cell" and isinstance(d[1], int))
    if cells:
        n, how = cells[0]
        why = ("died (os._exit, a crash or a memory limit)" if how == "died" else
               "stopped sending readable messages (did the notebook patch json or the "
               "kernel?)")
        lines += [f"**The kernel {why} in cell {n}**: it was started again without cell {n} "
                  "and the cells after it, so only answers defined before it were graded.", ""]
    stop = result.get("stopped")
    if stop and "of" in stop:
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
        lines += [f"- cell {e['cell']}: {e['error']}" for e in cell_errors[:50]] + [""]
    if sheet is not None and graded.get("verdicts"):
        lines += ["| question | points | your value | reason |", "|---|---|---|---|"]
        for q in sheet.questions:
            v = graded["verdicts"][q.id]
            reason = "correct" if v.state == "correct" else (
                ("not answered: " if v.state == "unanswered" and not
                 v.message.startswith("never ran") else "") + v.message)
            cells_ = [f"`{q.id}`", f"{v.points} / {v.max_points}", v.shown, reason]
            lines.append("| " + " | ".join(c.replace("|", "\\|").replace("\n", " ")
                                           for c in cells_) + " |")
    text = "\n".join(lines) + "\n"
    target = folder / f"{name}.md"
    tmp = target.with_suffix(".md.tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, target)


def _read_rows(path: Path) -> dict:
    if not path.exists():
        return {}
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            return {r["submission"]: r for r in csv.DictReader(fh) if r.get("submission")}
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise UsageError(f"--out: cannot read the existing grades file {path} ({exc})") from None


def _notes(rows: dict) -> None:
    """Flag, in place, every row of a student who handed in the same sheet more than once."""
    groups = {}
    for key, r in rows.items():
        if r.get("student") and r.get("sheet"):
            groups.setdefault((r["student"], r["sheet"]), []).append(key)
    for (student, sheet), keys in groups.items():
        for key in keys:
            note = rows[key].get("note", "") or ""
            note = re.sub(r"duplicate: [^;]*(; )?", "", note).strip("; ")
            if len(keys) > 1:
                others = ", ".join(k for k in sorted(keys) if k != key)
                dup = (f"duplicate: student {student} handed in {sheet} {len(keys)} times "
                       f"(also {others})")
                note = f"{dup}; {note}" if note else dup
            rows[key]["note"] = note


def _write_rows(path: Path, rows: dict, columns: list[str]) -> None:
    """Write the CSV atomically: a temporary file in the same folder, then os.replace."""
    _notes(rows)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    with os.fdopen(fd, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=columns, extrasaction="ignore", restval="")
        w.writeheader()
        for key in sorted(rows):
            w.writerow(rows[key])
    os.replace(tmp, path)


def _columns(rows: dict) -> list[str]:
    cols = list(BASE_COLUMNS)
    for s in SHEETS.values():
        cols += [q.id for q in s.questions if any(r.get("sheet") == s.id for r in rows.values())]
    extra = sorted({k for r in rows.values() for k in r} - set(cols))
    return cols + extra


def _expand(items) -> list[Path]:
    """Submitted files: each file named, and every file (not hidden) in each folder named."""
    out = []
    for item in items:
        p = Path(item)
        if p.is_dir():
            out += sorted(x for x in p.rglob("*") if x.is_file() and not any(
                part.startswith(".") for part in x.relative_to(p).parts))
        elif p.exists() or p.suffix.lower() == NOTEBOOK_SUFFIX:
            out.append(p)
        else:
            raise UsageError(f"SUBMISSIONS: {item} is neither a file nor a folder")
    return list(dict.fromkeys(out))


def _rundir() -> Path:
    """A private folder for the batch, with a path short enough for IPC socket names."""
    base = tempfile.gettempdir()
    if len(base) > 40:
        base = "/tmp"
    return Path(tempfile.mkdtemp(prefix="fjg-", dir=base))


def grade_files(paths, out: Path, timeout: float = 60.0, jobs: int = 1,
                feedback: Path | None = None, regrade: bool = False, log=None,
                roster: dict | None = None, sandbox_mode: str = "auto",
                memory_mb: int = sandbox.Limits.memory_mb, warn=None) -> dict:
    """Grade submissions and keep `out` (CSV) up to date after each one.

    Parameters
    ----------
    paths : list of Path
        Submitted files (every one gets a row; only notebooks are run).
    out : Path
        The CSV; existing rows are kept, and their submissions skipped unless
        `regrade`.
    timeout : float, default 60
        Seconds for the student's cells of one notebook.
    jobs : int, default 1
        Submissions graded at once (each in its own worker, sandbox and kernel).
    feedback : Path, optional
        Folder for one Markdown report per submission.
    regrade : bool
    log : callable, optional
        Called with one line per finished submission.
    roster : dict, optional
        Student id -> issued variant seed (from ``--roster``): each submission
        is graded as the variant issued to the student its metadata names.
    sandbox_mode : {"auto", "bwrap", "none"}, default "auto"
        See :mod:`flexjoint.sandbox`.
    memory_mb : int, default 2048
        Address-space limit of each kernel, MiB.
    warn : callable, optional
        Called with the sandbox's one warning line, if any.

    Returns
    -------
    dict
        submission -> CSV row (all rows, old and new).

    Raises
    ------
    flexjoint.sandbox.SandboxError
        The sandbox asked for cannot run here.
    GradingStopped
        The installed package changed while a submission ran.
    """
    light_imports()
    import nbformat  # noqa: F401  (imported now, before any student code runs)

    rows = _read_rows(out)
    todo = [p for p in paths if regrade or str(p) not in rows]
    frozen = _freeze()
    rundir = _rundir()
    try:
        subs = [_prepare(p) for p in todo]
        for sub in subs:
            if roster is not None:
                _against_roster(sub, roster)
            if sub.problem is None:
                try:
                    _key_of(frozen, sub.sheet, _graded_seed(sub))
                except Exception as exc:  # a bug in the bank: this file's row, not the batch
                    sub.problem = f"error: the grader could not compute its answers ({exc})"[:200]
        runnable = [s for s in subs if s.problem is None]
        calls = max((sum(q.kind == "function" for q in s.sheet.questions) for s in runnable),
                    default=0)
        limits = sandbox.Limits(memory_mb=memory_mb, cpu_s=int(
            timeout + GRADER_CELL_TIMEOUT * (1 + calls) + STARTUP_ALLOWANCE))
        snapshot = frozen.write(rundir / "pkg")
        box = sandbox.resolve(sandbox_mode, limits, rundir, snapshot, jobs) if runnable else None
        if box is not None and box.warning and warn:
            warn(box.warning)
        runner = _Runner(frozen, box, rundir, timeout,
                         snapshot if box is not None and box.mode == "bwrap" else None)
        slots = queue.Queue()
        for i in range(max(1, jobs)):
            slots.put(i)
        running = set()

        def one(sub: _Submission):
            if sub.problem:
                return sub, {"status": sub.problem, "values": None}
            slot = slots.get()
            running.add(str(sub.path))
            try:
                return sub, runner.job(sub, slot)
            except Exception as exc:  # never the batch: this file's row
                return sub, {"status": f"error: could not run the notebook ({type(exc).__name__}: "
                                       f"{exc})"[:200], "values": None}
            finally:
                slots.put(slot)

        with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            futures = [pool.submit(one, s) for s in subs]
            try:
                for fut in as_completed(futures):
                    sub, result = fut.result()
                    try:
                        row, graded, result = _grade_one(sub, result, frozen, timeout)
                    except Exception as exc:
                        row = {"submission": str(sub.path), "sheet": "", "score": 0,
                               "max_score": "", "student": sub.student or "",
                               "status": f"error: the grader failed on this submission "
                                         f"({type(exc).__name__}: {exc})"[:200]}
                        graded, result = {"status": row["status"], "score": 0,
                                          "max_score": None, "verdicts": {}}, {}
                    ran = str(sub.path)
                    suspects = sorted({ran} | running)
                    running.discard(ran)
                    # Only unsandboxed code can write the package; with bwrap a change is the
                    # instructor's own, and the kernels use the frozen copy anyway.
                    changed = _changed(frozen.files, frozen.source) if box and box.mode == "none" \
                        else []
                    if changed:
                        for f in futures:
                            f.cancel()
                        runner.stop()
                        raise GradingStopped(
                            f"stopped: the installed flexjoint package changed while "
                            f"{' or '.join(suspects)} ran ({', '.join(changed[:3])}); restore "
                            f"it (e.g. git checkout -- {frozen.source.name}) and grade again "
                            "with --sandbox bwrap; rows graded before are kept in the CSV")
                    rows[str(sub.path)] = row
                    _write_rows(out, rows, _columns(rows))
                    if feedback is not None:
                        try:
                            _feedback(sub, graded, result, feedback)
                        except Exception as exc:
                            if log:
                                log(f"{sub.path}: feedback not written ({type(exc).__name__})")
                    if log:
                        most = f"/{row['max_score']}" if row.get("max_score") not in ("", None) else ""
                        log(f"{sub.path}: {row['status']} {row['score']}{most}")
            except GradingStopped:
                runner.stop()
                raise
    finally:
        _remove(rundir)
    _write_rows(out, rows, _columns(rows))
    return rows


def add_arguments(parser):
    """Add the ``grade`` options to a subcommand parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``grade`` subparser; gets the ``SUBMISSION`` paths and ``--out``,
        ``--timeout`` (s), ``--jobs``, ``--feedback``, ``--regrade``,
        ``--roster``, ``--sandbox`` and ``--memory`` (MB).
    """
    parser.add_argument("submissions", nargs="+", metavar="SUBMISSION",
                        help="files, or folders: every file in them gets a row")
    parser.add_argument("--out", required=True, metavar="CSV", help="grades file to write")
    parser.add_argument("--timeout", default="60", metavar="S",
                        help="seconds for one notebook's cells (default 60)")
    parser.add_argument("--jobs", default="1", metavar="N",
                        help="submissions graded at once, each in its own sandbox (default 1)")
    parser.add_argument("--feedback", default=None, metavar="DIR",
                        help="write one Markdown report per submission here")
    parser.add_argument("--regrade", action="store_true",
                        help="grade again submissions that already have a row in --out")
    parser.add_argument("--roster", default=None, metavar="CSV",
                        help="the roster given to build-exercises --roster: grade each submission "
                             "as the variant issued to its student, not the seed it claims")
    parser.add_argument("--sandbox", default="auto", metavar="{auto,bwrap,none}",
                        help="isolate each submission with bubblewrap (auto: when bwrap is on "
                             "the PATH; none: limits only)")
    parser.add_argument("--memory", default=str(sandbox.Limits.memory_mb), metavar="MB",
                        help=f"address-space limit of each kernel (default "
                             f"{sandbox.Limits.memory_mb} MB)")


#: Smallest ``--memory`` that starts a kernel with numpy and the course package.
MIN_MEMORY_MB = 512


def run(args) -> int:
    """Grade the submissions the options name and write the grades CSV.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of ``grade`` (see :func:`add_arguments`).

    Returns
    -------
    int
        0; how each submission went is in its row's ``status``. 3 when the
        batch stopped (the package changed under it). Bad options raise
        :class:`flexjoint._checks.UsageError`.
    """
    try:
        timeout = float(args.timeout)
    except ValueError:
        raise UsageError(f"--timeout (s) must be a number, got {args.timeout!r}") from None
    if not (math.isfinite(timeout) and 0 < timeout <= 86400):
        raise UsageError(f"--timeout (s) must be greater than 0 (and at most a day), "
                         f"got {args.timeout!r}")
    try:
        jobs = int(args.jobs)
    except ValueError:
        raise UsageError(f"--jobs must be a whole number, got {args.jobs!r}") from None
    if jobs < 1:
        raise UsageError(f"--jobs must be 1 or more, got {jobs}")
    if jobs > 64:
        raise UsageError(f"--jobs must be at most 64, got {jobs}")
    try:
        memory = int(args.memory)
    except ValueError:
        raise UsageError(f"--memory (MB) must be a whole number, got {args.memory!r}") from None
    if memory < MIN_MEMORY_MB:
        raise UsageError(f"--memory (MB) must be at least {MIN_MEMORY_MB} (a kernel with numpy "
                         f"needs that much), got {memory}")
    if args.sandbox not in sandbox.MODES:
        raise UsageError(f"--sandbox must be one of {', '.join(sandbox.MODES)}, got {args.sandbox!r}")
    paths = _expand(args.submissions)
    if not paths:
        raise UsageError("SUBMISSIONS: no files found")
    roster = dict(read_roster(Path(args.roster))) if args.roster else None
    out = Path(args.out)
    try:
        rows = grade_files(paths, out, timeout=timeout, jobs=jobs,
                           feedback=Path(args.feedback) if args.feedback else None,
                           regrade=args.regrade, log=lambda line: print(line, flush=True),
                           roster=roster, sandbox_mode=args.sandbox, memory_mb=memory,
                           warn=lambda line: print(line, file=sys.stderr, flush=True))
    except sandbox.SandboxError as exc:
        raise UsageError(str(exc)) from None
    except GradingStopped as exc:
        print(f"python -m flexjoint grade: {exc}", file=sys.stderr)
        return 3
    ok = sum(1 for p in paths if rows.get(str(p), {}).get("status") == "ok")
    print(f"{len(paths)} submissions, {ok} ok; grades in {out}")
    return 0
