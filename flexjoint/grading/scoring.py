"""Scoring a worker's result here, in the grader's process, against the frozen keys.

:func:`clean` validates what the worker sent (types, nesting, size);
:func:`score` evaluates every answer with :func:`flexjoint.exercises.checks.evaluate`;
:func:`grade_one` turns one finished submission into its CSV row and its
status (``ok``, ``timeout: …`` or ``error: …``).
"""

from __future__ import annotations

import re
from dataclasses import replace

from ..exercises import answers, lookups
from ..exercises.checks import MANUAL, Raised, Verdict, evaluate, make_key, round_points
from ..exercises.sheets import defined_names
from .freeze import Frozen
from .runner import GRADER_CELL_TIMEOUT
from .submission import Submission, graded_seed

__all__ = ["MISMATCH", "NOT_GRADED", "clean", "score", "status_of", "never_ran", "no_lookups",
           "grade_one", "total"]


#: Appended to the status when ``--roster`` issued another variant than the notebook claims.
MISMATCH = " (variant mismatch: graded as issued)"

#: Appended to the ``error:`` status of a notebook that ran but whose answers the grader could
#: not read; such a row has a blank score (see :func:`flexjoint.grading.results.not_graded`).
NOT_GRADED = "; not graded (no score): grade it again with --regrade"


def clean(result) -> dict:
    """The worker's result with every field checked.

    Parameters
    ----------
    result : object
        The parsed JSON the worker printed.

    Returns
    -------
    dict
        ``status``, ``values``, ``calls``, ``cell_errors``, ``deaths``,
        ``output_bytes`` (and ``stopped``, ``ignored_interrupt``), each bounded.

    Raises
    ------
    ValueError
        The result is unusable (no status, answers that are not a mapping).
    """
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
    foreign = result.get("foreign")
    if isinstance(foreign, list) and foreign:
        # another program ran requests in the kernel: whatever came back is not the notebook's
        out["foreign"] = [re.sub(r"[^ -~]", "?", str(x))[:80] for x in foreign[:8]]
        out["values"], out["calls"] = None, {}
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
    sheet : flexjoint.exercises.questions.Sheet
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
        ``status``, ``score``, ``max_score``, ``points`` (question id -> points,
        an int or a float to 0.01; ``""`` for an answer a person marks, which the
        score leaves out) and ``verdicts`` (question id -> :class:`flexjoint.checks.Verdict`).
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
        raw = values.get(q.id, {"t": "missing"})
        value = answers.decode_manual(raw, q.manual) if q.kind == "manual" else answers.decode(raw)
        outputs = None
        if q.kind == "function" and isinstance(value, answers.Function):
            outputs = _outputs((result.get("calls") or {}).get(q.id), len(keys[q.id].inputs),
                               q.id, result.get("deaths") or [])
        verdicts[q.id] = evaluate(q, params, value, outputs, key=keys[q.id])
    points = _points(verdicts)
    return {"status": result["status"], "score": total(points.values()),
            "max_score": sheet.max_score, "points": points, "verdicts": verdicts}


def _points(verdicts: dict) -> dict:
    """Question id -> points of each verdict; blank for an answer a person is to mark."""
    return {qid: "" if v.state == MANUAL else round_points(v.points)
            for qid, v in verdicts.items()}


def total(points) -> int | float:
    """The score of a row's question points: their sum, the blank ones (to mark) left out.

    Parameters
    ----------
    points : iterable
        Points of the questions: numbers, text that is a number (a CSV cell), or blank.

    Returns
    -------
    int or float
        Rounded to 0.01 (:func:`flexjoint.exercises.checks.round_points`).
    """
    return round_points(sum(float(x) for x in points if str(x).strip() != ""))


#: How the status names a kernel's end: it died, or its messages became unreadable.
_DEATH = {"died": "the kernel died", "garbled": "the kernel's messages became unreadable"}


def status_of(result: dict, timeout: float) -> str:
    """The CSV status of a validated result.

    Parameters
    ----------
    result : dict
        From :func:`clean`.
    timeout : float
        ``--timeout``, s (quoted in a timeout status).

    Returns
    -------
    str
        ``ok``, ``timeout: ...`` or ``error: ...``.
    """
    status = result["status"]
    if result.get("foreign"):
        return ("error: another program sent requests to this notebook's kernel while it was "
                f"graded ({'; '.join(result['foreign'])[:160]}), so its answers cannot be trusted")
    deaths = result.get("deaths") or []
    for step, _, how in deaths:
        if step == "values":
            return f"error: {_DEATH[how]} while the grader read the answers"
    cells = sorted((n, how) for step, n, how in deaths if step == "cell" and isinstance(n, int))
    if cells and result.get("values") is None:  # every kernel started again died too
        return f"error: {_DEATH[cells[0][1]]} in cell {cells[0][0]}; no answers could be read"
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


def never_ran(graded: dict, sub: Submission, names, stop_cell: int) -> None:
    """Say so for unanswered questions whose defining cell never ran (in place).

    Parameters
    ----------
    graded : dict
        From :func:`score`; its ``verdicts`` are updated.
    sub : flexjoint.grading.submission.Submission
    names : set of str
        The sheet's question ids.
    stop_cell : int
        The cell (1-based) that did not finish.
    """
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


def no_lookups(graded: dict, sub: Submission, result: dict) -> None:
    """Score 0 every question a banned look-up answers, where the notebook used one (in place).

    A name is used when a code cell of the submission names it
    (:func:`flexjoint.exercises.lookups.audit`) or the kernel refused it at run time
    (:func:`flexjoint.exercises.lookups.used_in_errors`); the message quotes it and the
    cell.

    Parameters
    ----------
    graded : dict
        From :func:`score`; its ``verdicts``, ``points`` and ``score`` are updated.
    sub : flexjoint.grading.submission.Submission
    result : dict
        The validated result (its ``cell_errors``).
    """
    used = lookups.audit(sub.sheet.id, sub.cells)
    for qid, found in lookups.used_in_errors(sub.sheet.id,
                                             result.get("cell_errors") or []).items():
        used.setdefault(qid, []).extend(f for f in found if f not in used[qid])
    for qid, found in used.items():
        v = graded["verdicts"].get(qid)
        if v is None:
            continue
        found = sorted(found, key=lambda x: x[1])
        where = [f"{name} (cell {cell})" for name, cell in found]
        where = where[0] if len(where) == 1 else ", ".join(where[:-1]) + " and " + where[-1]
        hand = "hands" if len({name for name, _ in found}) == 1 else "each hand"
        advice = lookups.banned(sub.sheet.id)[found[0][0]][1]
        graded["verdicts"][qid] = replace(
            v, state="wrong", points=0,
            message=f"look-ups do not score: the notebook uses {where}, which {hand} you this "
                    f"answer; work it out from the model ({advice})")
    if "points" in graded:
        graded["points"] = _points(graded["verdicts"])
        graded["score"] = total(graded["points"].values())


def grade_one(sub: Submission, result: dict, frozen: Frozen, timeout: float):
    """One finished submission's CSV row, scores and result; raises only on a grader bug.

    Parameters
    ----------
    sub : flexjoint.grading.submission.Submission
    result : dict
        What its worker returned (or the problem that kept it from running).
    frozen : flexjoint.grading.freeze.Frozen
        Holds the keys of the submission's variant.
    timeout : float
        ``--timeout``, s.

    Returns
    -------
    (dict, dict, dict)
        The CSV row, the scores (:func:`score`'s dict) and the validated result.
    """
    seed = graded_seed(sub)
    row = {"submission": str(sub.path), "sheet": sub.sheet.id if sub.sheet else "",
           "student": sub.student or "", "seed": "" if seed is None else seed}
    if sub.problem:
        result = {"status": sub.problem, "values": None}
    else:
        try:
            result = clean(result)
        except ValueError as exc:
            result = {"status": f"error: {exc}", "values": None}
        result["status"] = status_of(result, timeout)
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
    if (sub.problem is None and result.get("values") is None
            and result["status"].startswith("error")):
        # it ran, but the grader has no answers: not a grade at all, so no score (not 0)
        result["status"] = graded["status"] = row["status"] = result["status"] + NOT_GRADED
        graded["score"] = None
        row.update(score="", max_score=graded["max_score"])
        return row, graded, result
    stop = result.get("stopped")
    if stop:
        never_ran(graded, sub, {q.id for q in sub.sheet.questions}, stop["cell"])
    no_lookups(graded, sub, result)
    row.update(score=graded["score"], max_score=graded["max_score"], **graded["points"])
    return row, graded, result
