"""Canvas's files for the tests: its gradebook export, and how its importer reads a file.

Imported by the test modules (like ``chart_checks``). :func:`canvas_export`
writes a file shaped like the gradebook export an instructor downloads (the
roster of the Canvas tests). :func:`parse` reads an import file by the rules of
``GradebookImporter`` (canvas-lms ``lib/gradebook_importer.rb``, read in a
stored copy; ``/work/shared/notes/canvas-facts.md`` states them), written here
apart from the package's own reader so that a test checks the export against
Canvas's reading, not against flexjoint's:

* the header: its first cell holds ``Student`` and its second ``ID``; then
  ``SIS User ID, SIS Login ID`` (``Integration ID``, ``Root Account`` may
  follow), and the last student column must hold ``Section``, else the whole
  file is refused;
* every later column is an assignment, except those whose header holds
  ``Current Score``, ``Final Grade``, ... (the computed totals); a header
  ``Title (id)`` goes to assignment ``id``, else to the assignment titled
  exactly like the header, else it creates an assignment;
* a row whose first cell holds ``Points Possible`` gives the points; a row of
  nothing but blanks, ``Muted`` or ``Manual Posting`` is read past; every other
  row is a student, found by ``ID``, then SIS ids, then name;
* a cell is compared with the grade Canvas has: equal (at two decimals), or
  both blank, is no change; a blank over a grade removes it.
"""

from __future__ import annotations

import csv
import io
import re

#: A name with a comma, quotes and accents: it must survive the CSV round trip.
ODD_NAME = 'Ó\'Brien, "Séan"'
#: Canvas's computed totals: a gradebook export has them after the assignments.
TOTAL_COLUMNS = ["Current Points", "Final Points", "Current Score", "Unposted Current Score",
                 "Final Score", "Unposted Final Score", "Current Grade", "Final Grade"]
#: The class of the Canvas tests: (Student, ID, SIS User ID, SIS Login ID, Section). One name
#: with a comma and a double quote, names that are not ASCII, a student added by hand (no SIS
#: ids) and Canvas's test student.
CANVAS_CLASS = [(ODD_NAME, "1003", "S3", "cy@uni", "Section B"),
                ("Lovelace, Ada", "1001", "S1", "ada@uni", "Section A"),
                ("Zoë Ĳssel-Ødegård", "1002", "", "", "Section A"),
                ("Student, Test", "1009", "", "", "")]


def canvas_export(path, assignments, students=CANVAS_CLASS, grades=None):
    """A Canvas gradebook export as an instructor downloads it.

    `assignments` are (title, id, points possible); `grades` maps (user id, assignment id) to
    the cell Canvas shows. The file has a byte-order mark, CRLF line ends, an Integration ID
    and a custom ``Notes`` column, a posting-policy row, a ``Points Possible`` row (Canvas
    writes it indented) and the computed totals.
    """
    grades = grades or {}
    header = (["Student", "ID", "SIS User ID", "SIS Login ID", "Integration ID", "Section", "Notes"]
              + [f"{t} ({aid})" for t, aid, _ in assignments] + TOTAL_COLUMNS)
    posting = [""] * 7 + ["Manual Posting" if i == 0 else "" for i in range(len(assignments))] \
        + [""] * len(TOTAL_COLUMNS)
    points = (["    Points Possible"] + [""] * 6 + [str(p) for *_, p in assignments]
              + ["(read only)"] * len(TOTAL_COLUMNS))
    rows = [header, posting, points] + [
        [name, uid, sis, login, "", section, "a note, \"quoted\""]
        + [grades.get((uid, aid), "") for _, aid, _ in assignments] + ["0"] * len(TOTAL_COLUMNS)
        for name, uid, sis, login, section in students]
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\r\n").writerows(rows)
    path.write_bytes(buf.getvalue().encode("utf-8-sig"))
    return path


#: Headers of the computed totals, which Canvas's importer reads past.
TOTALS = re.compile("Current Score|Current Points|Current Grade|Final Score|Final Points|"
                    "Final Grade|Override Score|Override Grade")
#: A cell of a row the importer reads past (the muted or posting-policy row).
POLICY = re.compile(r"^\s*(Muted|Manual Posting.*)?\s*$", re.IGNORECASE)


class Refused(Exception):
    """Canvas refuses the whole file ("Invalid header row")."""


def title_and_id(header):
    m = re.fullmatch(r"(.*)\s\((\d+)\)", header, re.DOTALL)
    return (m.group(1), m.group(2)) if m else (header, None)


def student_columns(header):
    """How many student columns Canvas counts (refusing a header it does not accept)."""
    if not (len(header) > 3 and "Student" in header[0] and "ID" in header[1]):
        raise Refused(f"no student headers: {header[:3]}")
    count = 3
    if re.search(r"SIS\s+Login\s+ID", header[2]):
        count += 1
    elif re.search(r"SIS\s+User\s+ID", header[2]) and re.search(r"SIS\s+Login\s+ID", header[3]):
        extra = 1 if re.search(r"Integration\s+ID", header[4]) else 0
        count += 2 + extra
        if re.search(r"Root\s+Account", header[4 + extra]):
            count += 1
    if not re.search("Section", header[count - 1]):
        raise Refused(f"the last student column {header[count - 1]!r} is not Section")
    return count


def parse(text, course):
    """An import file as Canvas reads it into `course`.

    Parameters
    ----------
    text : str
        The file.
    course : dict
        ``assignments``: {id: title} (published, gradeable); ``students``:
        {user id: name}; ``grades``: {(user id, assignment id): score text}.

    Returns
    -------
    dict
        ``columns``: {header: assignment id, or ``"new: TITLE"``}; ``points``:
        {header: the Points Possible cell}; ``rows``: [{``user``: user id or
        ``"new: NAME"``, ``cells``: {assignment: cell}}]; ``changes``: [(user,
        assignment, old, new)] for every cell that changes a grade.
    """
    rows = [r for r in csv.reader(io.StringIO(text, newline="")) if any(c.strip() for c in r)]
    header = rows[0]
    count = student_columns(header)
    columns = {}
    for h in header[count:]:
        if TOTALS.search(h):
            continue
        title, aid = title_and_id(h)
        if aid is not None and aid in course["assignments"]:
            columns[h] = aid
        else:
            exact = [a for a, t in course["assignments"].items() if t == h]
            columns[h] = exact[0] if exact else f"new: {title}"
    where = {h: header.index(h) for h in columns}
    points, parsed = {}, []
    for row in rows[1:]:
        if row and "Points Possible" in row[0]:
            points = {h: row[i] for h, i in where.items()}
            continue
        if all(POLICY.match(c) for c in row):
            continue
        uid = row[1].strip()
        user = uid if uid in course["students"] else next(
            (u for u, name in course["students"].items() if name == row[0]), f"new: {row[0]}")
        parsed.append({"user": user, "cells": {columns[h]: row[i].strip() for h, i in where.items()}})
    changes = []
    for r in parsed:
        for assignment, new in r["cells"].items():
            old = course["grades"].get((r["user"], assignment), "")
            if not _no_change(new, old):
                changes.append((r["user"], assignment, old, new))
    return {"columns": columns, "points": points, "rows": parsed, "changes": changes}


def _no_change(new, old):
    if new == old or (not new and not old):
        return True
    if not (new and old):
        return False
    return f"{float(new):.2f}" == f"{float(old):.2f}"
