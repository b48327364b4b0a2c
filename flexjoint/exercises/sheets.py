"""Student sheets from the solution notebooks: ``python -m flexjoint build-exercises``.

``solutions/NN_*.ipynb`` are the masters. Three kinds of cell are special:

* the **setup** cell (cell metadata ``{"flexjoint": {"role": "setup"}}``) makes
  the :class:`~flexjoint.checks.Checker` and defines the sheet's numbers; it
  is generated from the question bank for each variant;
* **question** cells (Markdown, ``{"flexjoint": {"role": "question",
  "question": ID}}``) hold the question text, generated for each variant;
* **answer** cells hold solution code between ``### BEGIN SOLUTION`` and
  ``### END SOLUTION``. In the student copy that region becomes a
  placeholder for each answer it defines (``hold_u = ...  # your answer, in
  N m``, or a ``def`` with an empty body).

Every student copy has all outputs removed, so it shows no solution values;
its check cells print "not answered yet" until the student answers. The
notebook metadata ``flexjoint`` records the sheet id, the variant seed, the
student id and the parameters, which is how the grader recognises a sheet
whatever its file is called.

Commands::

    python -m flexjoint build-exercises                 # solutions/ -> exercises/
    python -m flexjoint build-exercises --check         # exit 1 if exercises/ is stale
    python -m flexjoint build-exercises --roster roster.csv --out DIR
                                                        # DIR/<student>/<sheet>.ipynb
    python -m flexjoint build-exercises --feedback form --roster roster.csv --out DIR
                                                        # assessed: check() says only
                                                        # whether an answer is well formed
"""

from __future__ import annotations

import copy
import re
import sys
from pathlib import Path

from ..core.validate import UsageError
from ..view.progress import Progress
from .questions import SHEETS, Question, Sheet, seed_for
from .questions import sheet as _sheet
from .roster import read_roster

__all__ = ["BEGIN", "END", "HOW", "how_it_works", "setup_source", "placeholder", "strip_solution",
           "defined_names", "read_roster", "light_imports", "make_variant", "build_exercise", "add_arguments", "run",
           "same_numbers"]

def light_imports():
    """Skip jsonschema's IRI format checker (1.5-2.5 s to import here, never used
    for notebooks): nbformat's schema has no "iri" formats."""
    sys.modules.setdefault("rfc3987_syntax", None)


BEGIN = "### BEGIN SOLUTION"
END = "### END SOLUTION"


def setup_source(sheet: Sheet, seed: int = 0, student: str | None = None,
                 feedback: str = "full") -> str:
    """Source of a sheet's setup cell for a variant.

    Parameters
    ----------
    sheet : Sheet
    seed : int, default 0
        Variant (0: the standard numbers).
    student : str, optional
        Student id, only quoted in a comment.
    feedback : {"full", "form"}, default "full"
        What the sheet's ``check()`` says (:class:`flexjoint.checks.Checker`).

    Returns
    -------
    str
        Python source: imports, the checker and one line per parameter with
        its unit.
    """
    params = sheet.params(seed)
    who = f" for {student}" if student else ""
    lines = [f"# Sheet {sheet.id}, variant {seed}{who}. These are your numbers (SI units);",
             "# the checks and the grader use exactly these.",
             "import flexjoint as fj",
             "from flexjoint.checks import Checker",
             "",
             f"check = Checker({sheet.id!r}, variant={seed}"
             + (f", feedback={feedback!r})" if feedback != "full" else ")")]
    for name, (unit, text) in sheet.info.items():
        unit = f"{unit}: " if unit else ""
        value = params[name]
        if isinstance(value, tuple):  # measured data: a list, wrapped
            lines.append(f"# {name}: {unit}{text} ({len(value)} samples)")
            lines += _wrapped(name, value)
        else:
            lines.append(f"{name} = {float(value)!r}  # {unit}{text}")
    return "\n".join(lines)


def _wrapped(name: str, values, width: int = 96) -> list[str]:
    """``name = [v, v, ...]`` over lines of at most `width` characters."""
    items = [repr(float(v)) for v in values]
    lines, line = [], f"{name} = ["
    for i, item in enumerate(items):
        piece = item + ("," if i < len(items) - 1 else "]")
        if len(line) + len(piece) + 1 > width:
            lines.append(line.rstrip())
            line = "    "
        line += piece + " "
    lines.append(line.rstrip() if items else f"{name} = []")
    return lines


#: How the paragraph that explains the sheet starts (in the master's first Markdown cell).
HOW = "**How this sheet works.**"


def _code_list(names) -> str:
    names = [f"`{n}`" for n in names]
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def how_it_works(sheet: Sheet, feedback: str = "full") -> str:
    """The paragraph that tells a student how the sheet works and what ``check()`` prints.

    Generated for every sheet (the masters hold it too; ``build-exercises
    --update-solutions`` writes it), so it always says what the checker does and
    which package calls the sheet refuses (:mod:`flexjoint.exercises.lookups`).

    Parameters
    ----------
    sheet : Sheet
    feedback : {"full", "form"}, default "full"

    Returns
    -------
    str
        Markdown, one paragraph.
    """
    from .calls import CALL_LIMIT
    from .lookups import banned

    out = [HOW, "Run the first code cell: it defines your numbers. Under each question, replace "
                "the `...` with your answer (a number in SI units, an option in quotes, or a "
                "function body) and run the check cell below it."]
    if feedback == "form":
        out.append("The check says only whether an answer is well formed — *recorded* for a "
                   "number, one of the options or a function taking the right arguments, "
                   "*not answered yet*, or what is wrong with its form — never whether it is "
                   "right: every answer is marked when you hand the sheet in.")
    else:
        out.append("For a number or a function it prints *correct*, *not yet* with a hint, or "
                   "*not answered yet*. For a choice (an option in quotes) it prints only "
                   "*recorded*: the option is one of the list, and it is marked when you hand "
                   "the sheet in, so trying the options one by one tells you nothing.")
    out.append("Keep the answer names as they are: the grader reads your answers by name, so "
               "you may add cells or reorder your working freely.")
    if feedback == "form":
        out.append("Each number question says how precisely it is marked — most to 4 "
                   "significant figures (within 0.1 %) — so store the value you computed "
                   "rather than a rounded copy.")
    else:
        out.append("Each number question says how precisely it is checked — most to 4 "
                   "significant figures (within 0.1 %) — so store the value you computed "
                   "rather than a rounded copy; an answer that is near but outside that "
                   "precision gets *close — give more digits*.")
    out.append("Questions marked *Predict* ask for your expectation before the computation: "
               "write it down first, then check it.")
    if sheet.manual:
        out.append("Questions *marked by hand* (an explanation in your own words, a figure you "
                   "make) are marked by a person after you hand the sheet in; their check only "
                   "says *recorded*.")
    if feedback != "form":
        out.append(f"Each call of a function you write may take {CALL_LIMIT:g} s in a check.")
    names = list(banned(sheet.id))
    if names:
        they = "they raise" if len(names) > 1 else "it raises"
        out.append(f"Work from the lesson's formulas: {_code_list(names)} would hand you "
                   f"answers, so on this sheet {they} an error that says what to compute "
                   "instead, and a question one answers scores 0.")
    return " ".join(out)


def _with_how(text: str, sheet: Sheet, feedback: str) -> str:
    """`text` with its :data:`HOW` paragraph replaced by :func:`how_it_works`."""
    start = text.index(HOW)
    end = text.find("\n\n", start)
    return text[:start] + how_it_works(sheet, feedback) + ("" if end < 0 else text[end:])


def _question_markdown(sheet: Sheet, q: Question, params: dict) -> str:
    number = [x.id for x in sheet.questions].index(q.id) + 1
    return f"#### Question {number}\n\n{q.render(params)}"


def placeholder(q: Question) -> str:
    """What replaces the solution to question `q` in the student copy.

    Parameters
    ----------
    q : flexjoint.exercises.questions.Question
        A question of the bank.

    Returns
    -------
    str
        A stub ``def`` for a function question, else ``"<id> = ...  # your
        answer, in <unit>"`` (or the list of choices, or what a question marked
        by hand asks for).
    """
    if q.kind == "manual" and q.manual == "figure":
        return f"{q.id} = ...  # your answer: the matplotlib figure you made (e.g. fig)"
    if q.kind == "manual":
        return f'{q.id} = ...  # your answer: a few sentences in quotes, "..."'
    if q.kind == "function":
        return (f"def {q.signature}:\n"
                f'    """Return {q.returns}."""\n'
                f"    ...  # your code here")
    if q.kind == "choice":
        opts = ", ".join(f'"{c}"' for c in q.choices)
        return f"{q.id} = ...  # your answer: one of {opts}"
    unit = f", in {q.unit}" if q.unit else " (dimensionless)"
    return f"{q.id} = ...  # your answer{unit}"


def defined_names(lines) -> list[str]:
    """Names a cell's top-level lines assign or ``def``ine (the answers it gives).

    Parameters
    ----------
    lines : list of str
        The cell's source lines.

    Returns
    -------
    list of str
    """
    names = []
    for line in lines:
        m = re.match(r"^def\s+([A-Za-z_]\w*)\s*\(", line)
        if m:
            names.append(m.group(1))
            continue
        m = re.match(r"^([A-Za-z_]\w*(?:\s*,\s*[A-Za-z_]\w*)*)\s*,?\s*=(?!=)", line)
        if m:
            names.extend(n.strip() for n in m.group(1).split(","))
    return names


def strip_solution(source: str, sheet: Sheet, where: str = "cell") -> tuple[str, bool]:
    """Replace each solution region of a cell's source by placeholders.

    Parameters
    ----------
    source : str
        The cell's source.
    sheet : Sheet
        Its questions decide the placeholders: each question id the region
        assigns or defines gets one; a region with none gets ``# your code here``.
    where : str
        Names the cell in error messages.

    Returns
    -------
    (str, bool)
        The student source, and whether the cell had a solution region.

    Raises
    ------
    ValueError
        Unbalanced or nested markers.
    """
    ids = {q.id: q for q in sheet.questions}
    out, region, inside, found = [], [], False, False
    for line in source.splitlines():
        mark = line.strip()
        if mark == BEGIN:
            if inside:
                raise ValueError(f"{where}: nested {BEGIN}")
            inside, region, found = True, [], True
        elif mark == END:
            if not inside:
                raise ValueError(f"{where}: {END} without {BEGIN}")
            inside = False
            names = [n for n in dict.fromkeys(defined_names(region)) if n in ids]
            out.extend(placeholder(ids[n]) for n in names)
            if not names:
                out.append("# your code here")
        elif inside:
            region.append(line)
        else:
            out.append(line)
    if inside:
        raise ValueError(f"{where}: {BEGIN} without {END}")
    return "\n".join(out), found


def _role(cell) -> dict:
    return cell.get("metadata", {}).get("flexjoint", {})


def make_variant(nb, seed: int = 0, student: str | None = None, feedback: str = "full"):
    """A copy of a sheet notebook with the setup and question cells for a variant.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        A solution (or student) notebook with ``metadata.flexjoint.sheet``.
    seed : int
    student : str, optional
    feedback : {"full", "form"}, default "full"
        What its ``check()`` says; the paragraph that explains the sheet says it too.

    Returns
    -------
    nbformat.NotebookNode
        Outputs untouched; metadata ``flexjoint`` set to sheet, seed, student
        and the numbers its setup cell shows (measured data only in the cell).
    """
    sheet = _sheet(nb.metadata.get("flexjoint", {}).get("sheet"))
    params = sheet.params(seed)
    new = copy.deepcopy(nb)
    for cell in new.cells:
        role = _role(cell)
        if role.get("role") == "setup":
            cell.source = setup_source(sheet, seed, student, feedback)
        elif role.get("role") == "question":
            cell.source = _question_markdown(sheet, sheet.question(role["question"]), params)
        elif cell.cell_type == "markdown" and HOW in cell.source:
            cell.source = _with_how(cell.source, sheet, feedback)
    shown = {k: v for k, v in params.items() if k in sheet.info and not isinstance(v, tuple)}
    new.metadata["flexjoint"] = {"sheet": sheet.id, "seed": int(seed), "student": student,
                                 "params": {k: float(v) for k, v in shown.items()}}
    if feedback != "full":
        new.metadata["flexjoint"]["feedback"] = feedback
    return new


def build_exercise(solution, seed: int = 0, student: str | None = None, name: str = "sheet",
                   feedback: str = "full"):
    """The student copy of a solution notebook.

    Parameters
    ----------
    solution : nbformat.NotebookNode
    seed : int, default 0
    student : str, optional
    name : str
        For error messages.
    feedback : {"full", "form"}, default "full"
        ``"form"``: a sheet for assessed work, whose ``check()`` says only whether an
        answer is well formed (``build-exercises --feedback form``).

    Returns
    -------
    nbformat.NotebookNode
        Solutions replaced by placeholders, every output and execution count
        removed, setup/question cells rendered for the variant.
    """
    nb = make_variant(solution, seed, student, feedback)
    sheet = _sheet(nb.metadata["flexjoint"]["sheet"])
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        cell.source, _ = strip_solution(cell.source, sheet, f"{name} cell {i}")
        cell.outputs = []
        cell.execution_count = None
        cell.metadata.pop("execution", None)
    return nb


def _dumps(nb) -> str:
    import nbformat

    text = nbformat.writes(nb)
    return text if text.endswith("\n") else text + "\n"


def _solutions(folder: Path):
    import nbformat

    paths = sorted(folder.glob("*.ipynb"))
    if not paths:
        raise UsageError(f"--solutions: no notebooks in {folder}")
    out = []
    for p in paths:
        nb = nbformat.read(p, as_version=4)
        sid = nb.metadata.get("flexjoint", {}).get("sheet")
        if sid not in SHEETS:
            raise UsageError(f"{p}: metadata flexjoint.sheet is {sid!r}, not a known sheet")
        out.append((p, nb))
    return out


def _stale_solution_cells(path, nb) -> list[str]:
    """Setup/question cells of a solution that differ from the bank's rendering, and questions
    of the bank without a question cell."""
    sheet = _sheet(nb.metadata["flexjoint"]["sheet"])
    asked = [_role(c).get("question") for c in nb.cells if _role(c).get("role") == "question"]
    out = [f"{path}: the bank has no question {qid!r} (a question cell names it)"
           for qid in asked if qid not in {q.id for q in sheet.questions}]
    if out:
        return out
    out += [f"{path}: question {q.id!r} of the bank has no question cell (metadata "
            f'{{"flexjoint": {{"role": "question", "question": "{q.id}"}}}})'
            for q in sheet.questions if q.id not in asked]
    fresh = make_variant(nb, 0)
    out += [f"{path}: cell {i} ({_role(a).get('role')}) differs from the question bank"
            for i, (a, b) in enumerate(zip(nb.cells, fresh.cells)) if a.source != b.source]
    return out


def _update_solution(path, nb) -> bool:
    """Render a solution's setup and question cells from the bank, in place (outputs kept)."""
    fresh = make_variant(nb, 0)
    if [c.source for c in fresh.cells] == [c.source for c in nb.cells] and \
            fresh.metadata == nb.metadata:
        return False
    path.write_text(_dumps(fresh), encoding="utf-8")
    return True


def same_numbers(students) -> str | None:
    """Why a roster's variants are not all distinct, or None: two students with one sheet's numbers.

    Two students whose setup cells show the same numbers on a sheet have the same answer
    key there. The draws make that rare (``tests/exercises/test_distinct_variants.py``);
    when it happens, a student whose seed comes from their id (no ``seed`` in the roster)
    gets a seed that is free on every sheet proposed instead. Students who all have a seed
    of the instructor's own (e.g. 0 for everyone) are left as they are.

    Parameters
    ----------
    students : list of (str, int)
        Student id and variant seed, as :func:`read_roster` returns them.

    Returns
    -------
    str or None
        One sentence for ``--roster``, naming the sheet, the students and the seed to give.
    """
    def numbers(sheet, seed):
        return repr(sorted(sheet.shown(seed).items()))

    taken = {sid: {} for sid in SHEETS}
    for student, seed in students:
        for sid, sheet in SHEETS.items():
            key = numbers(sheet, seed)
            other = taken[sid].setdefault(key, (student, seed))
            derived = [who for who, s in (other, (student, seed))
                       if other[0] != student and seed_for(who) == s]
            if derived:
                who = derived[-1]
                free = next(s for n in range(1, 1000)
                            if all(numbers(sh, s := seed_for(f"{who}#{n}")) not in taken[i]
                                   for i, sh in SHEETS.items()))
                return (f"students {other[0]} and {student} would get the same numbers on sheet "
                        f"{sid} (the same answers); give {who} another variant: seed {free} in "
                        "the roster's seed column")
    return None


def add_arguments(parser):
    """Add the ``build-exercises`` options to a subcommand parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``build-exercises`` subparser; gets ``--solutions``, ``--out``,
        ``--check``, ``--roster``, ``--feedback`` and ``--update-solutions``.
    """
    parser.add_argument("--solutions", default="solutions", metavar="DIR",
                        help="folder of solution notebooks (default solutions)")
    parser.add_argument("--out", default=None, metavar="DIR",
                        help="where to write the sheets (default exercises, or required with --roster)")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 if the sheets on disk are stale")
    parser.add_argument("--roster", default=None, metavar="CSV",
                        help="the class: a CSV with a 'student' column (optional 'seed'), or "
                             "Canvas's gradebook export as downloaded (its ID column, Canvas's "
                             "user id, is the student id); one variant per student, written to "
                             "OUT/<student>/")
    parser.add_argument("--feedback", choices=("full", "form"), default="full",
                        help="what the sheets' check() says: 'full' (default, for practice: a "
                             "verdict with hints; choice questions only 'recorded') or 'form' "
                             "(for assessed work: only whether each answer is well formed; the "
                             "checker holds no key and no parameter)")
    parser.add_argument("--update-solutions", action="store_true",
                        help="first render the solutions' setup and question cells from the question "
                             "bank (after you add or change a question); outputs are kept")


def _write_variant(sols, folder: Path, seed: int, student, args, problems: list) -> int:
    """Write (or with ``--check`` compare) one variant's sheets; returns how many were written."""
    written = 0
    for path, nb in sols:
        try:
            text = _dumps(build_exercise(nb, seed, student, name=str(path),
                                         feedback=getattr(args, "feedback", "full")))
        except ValueError as exc:
            raise UsageError(str(exc)) from None
        target = folder / path.name
        if args.check:
            if not target.exists():
                problems.append(f"{target}: missing")
            elif target.read_text(encoding="utf-8") != text:
                problems.append(f"{target}: stale (differs from {path})")
            continue
        folder.mkdir(parents=True, exist_ok=True)
        if not target.exists() or target.read_text(encoding="utf-8") != text:
            target.write_text(text, encoding="utf-8")
        written += 1
    return written


def run(args) -> int:
    """Write the student sheets (or per-student variants) from the solutions, or check them.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of ``build-exercises`` (see :func:`add_arguments`).

    Returns
    -------
    int
        0 when every sheet was written (or, with ``--check``, is up to date);
        1 when a sheet is stale or missing, or a solution cell is stale. Bad
        options raise :class:`flexjoint.core.validate.UsageError`.
    """
    light_imports()

    sols = _solutions(Path(args.solutions))
    if args.roster:
        if args.out is None:
            raise UsageError("--roster needs --out DIR")
        if args.check:
            raise UsageError("--check compares exercises/ with the solutions; do not give --roster")
        students = read_roster(Path(args.roster))
        clash = same_numbers(students)
        if clash:
            raise UsageError(f"--roster: {clash}")
        jobs = [(Path(args.out) / sid, seed, sid) for sid, seed in students]
    else:
        jobs = [(Path(args.out or "exercises"), 0, None)]
    problems, written = [], 0
    if getattr(args, "update_solutions", False):
        if args.check:
            raise UsageError("--check writes nothing; do not give --update-solutions")
        for path, nb in sols:
            unknown = [p for p in _stale_solution_cells(path, nb) if "the bank has no question" in p]
            if unknown:
                raise UsageError(unknown[0])
            if _update_solution(path, nb):
                print(f"updated {path} (setup and question cells from the bank)")
        sols = _solutions(Path(args.solutions))
    for path, nb in sols:
        problems += _stale_solution_cells(path, nb)
    meter = Progress(len(jobs), "build-exercises") if args.roster else None
    try:
        for folder, seed, student in jobs:
            written += _write_variant(sols, folder, seed, student, args, problems)
            if meter is not None:
                meter.advance()
    finally:
        if meter is not None:
            meter.close()
    if args.check:
        folder = jobs[0][0]
        names = {p.name for p, _ in sols}
        problems += [f"{p}: no solution {p.name} in {args.solutions}"
                     for p in sorted(folder.glob("*.ipynb")) if p.name not in names]
    for line in problems:
        print(line, file=sys.stderr)
    if problems and any("question bank" in p or "bank has no" in p or "no question cell" in p
                        for p in problems):
        print("run: python -m flexjoint build-exercises --update-solutions (after adding the "
              "missing question cells)", file=sys.stderr)
    if args.check:
        if problems:
            print("run: python -m flexjoint build-exercises", file=sys.stderr)
            return 1
        print(f"{len(sols)} sheets up to date")
        return 0
    print(f"wrote {written} sheets for {len(jobs)} variant(s) to "
          f"{jobs[0][0] if len(jobs) == 1 else Path(args.out)}")
    return 1 if problems else 0
