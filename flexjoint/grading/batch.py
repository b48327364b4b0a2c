"""Batch grading: ``python -m flexjoint grade SUBMISSIONS... --out grades.csv``.

Student code is hostile input. How a batch runs:

1. **Freeze.** Before anything of a student's runs, the grader imports every
   module it needs, reads every submitted file into memory, computes every
   expected value it will use (a :class:`flexjoint.exercises.checks.Key` per question
   and variant) and keeps an in-memory copy of the ``flexjoint`` package.
   Kernels import that copy (written read-only for them), never the
   installed package, so no submission can change how a later one is
   scored. Without the sandbox, the installed package is hashed again after
   each job; if it changed, the batch stops and names the submission(s) that
   ran (in the sandbox it is read-only to them).
2. **One sandbox per submission** (:mod:`flexjoint.grading.sandbox`, ``--sandbox``):
   by default bubblewrap -- read-only system and Python folders only, no
   network, its own PID namespace, a private ``/tmp`` and working folder,
   its own user id, limits on memory (``--memory``), processes, file size
   and CPU time. Submissions, the CSV and the feedback folder are not even
   visible inside.
   **Warm job slots** (:mod:`flexjoint.grading.pool`; bwrap run as root, the
   usual case): what a fresh sandbox and worker cost -- starting Python,
   importing nbclient, ipykernel, numpy and the package -- is
   paid once per job slot, not per submission. Each slot keeps a worker
   server (outside the sandbox) and a kernel server (``_zygote.py``, inside
   the slot's sandbox) that have imported everything and never run a
   student's code; per submission each forks a fresh process from that
   pristine memory. Isolation is the same as a sandbox per submission: the
   forked kernel gets mount, PID, IPC, network and UTS namespaces of its own
   -- an empty ``/tmp`` and ``/scratch``, a ``/proc`` with only its own
   processes, its own loopback -- then the slot's user id with no
   capabilities (bounding set emptied) and ``no_new_privs``, with every
   inherited descriptor closed, before the notebook's first cell; the frozen
   package stays read-only; the limits (address space, CPU seconds from zero,
   processes, file size, the slot's control group) hold per kernel as
   before. A module it changes, a variable it sets, a file it leaves, a
   process it starts die with it: the job's PID namespace is killed, every
   process in it included, before the slot's next submission starts. The
   kernel server itself is invisible from inside (another PID namespace), so
   nothing reaches the next fork. ``tests/exercises/test_warm_slots.py``
   proves it against a submission that litters every such place (and fails
   against a pool that forks without those walls). Measured on 2 cores
   (``bench/grading.py --n 30``, one run): 0.86 s of grading per submission
   per slot, against 1.48 s for plain nbclient execution of the same
   notebooks (0.58x; before: a worker start ~0.9 s plus a sandboxed kernel
   start ~1.1 s per submission, 0.91x).
   Without root (no user id per slot) each submission gets its own sandbox
   and worker, as before.
3. **A worker per submission** (``flexjoint/grading/_worker.py``) runs the
   notebook's code cells in the fresh kernel under ``--timeout`` seconds,
   then the grader's own cells, which read each answer **by name** (and
   call the student's functions on the grader's inputs, 2 s per call) and
   print them behind a random token. It keeps only errors and those lines
   (its output is bounded); a kernel that dies in cell N is started again
   without cells N…, so the answers before it still count.
4. **Scoring here.** The worker's result is validated (types, nesting,
   size) and scored with :func:`flexjoint.exercises.checks.evaluate` against the keys
   computed in step 1. Every per-submission step is guarded: a failure is
   that file's ``error: ...`` row and the batch goes on.

``status`` is ``ok``; ``timeout: cell N did not finish within --timeout S
s; later cells never ran``; ``error: the kernel died in cell N; answers
before it graded``; or ``error: <reason>`` (not a notebook, unknown sheet,
...; a notebook whose metadata was lost is graded by what its setup cell says,
and its note says so). A notebook that ran but whose answers the grader could not read (its
printing broken, the kernel dead or silent while the grader read, another
program driving the kernel, the worker failing, ...) is **not graded**: its
status is ``error: <reason>`` + :data:`flexjoint.grading.scoring.NOT_GRADED`,
its ``score`` and question columns are blank (never a 0 that looks like the
student's), and the batch's last lines list it with the command that grades
it again. Every file of a submitted folder gets a row; two submissions of one
student and sheet get a ``note``, and so does a submission that looks like
another student's (the same file, identical answer-cell code, identical number
answers not all right: :mod:`flexjoint.grading.similarity`, a hint, never a
change of score; the batch's last lines list them). Each finished submission's row is appended
(and flushed) to ``--out``'s journal, ``grades.csv.partial``; the CSV is
written once, atomically, when the batch ends (the cost per submission does
not grow with the class). Rows already in ``--out``, or in the journal of a
batch that was killed, are kept on a restart (not graded again unless
``--regrade``). A question marked by hand is left to mark (a blank column, a
note; its answer is in the answer store), and the marks merged with ``python -m
flexjoint manual`` are applied again whenever the CSV is written
(:mod:`flexjoint.grading.manual`), so no rerun loses them.

``--cluster ADDRESS`` (:mod:`flexjoint.grading.cluster`) runs steps 2 and 3
on the workers of a Dask cluster (``local:N``: N worker processes here),
each with its own sandbox and warm slots; steps 1 and 4, the keys, the
journal and the CSV stay in this process, so the CSV is the one a local run
writes, and a batch on a cluster resumes like a local one.

Progress: each finished submission's line is numbered ``[n/N]``, with a bar
and an estimate of the time left on a terminal
(:class:`flexjoint.view.progress.Progress`).

Variants: without ``--roster`` the seed stored in the notebook's metadata is
trusted. With ``--roster roster.csv`` each submission is graded as the
variant issued to the student its metadata names; a different claimed seed
adds :data:`MISMATCH` to the status, and a student not in the roster is an
``error:`` row.
"""

from __future__ import annotations

import math
import queue
import sys
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

from ..core.validate import UsageError
from ..exercises.sheets import light_imports, read_roster
from ..view.progress import Progress
from . import sandbox, similarity
from .escape import path_text, shell_word, terminal_text
from .feedback import write_feedback
from .freeze import changed_files, freeze, key_of
from .identity import Plan, mtime, resume
from .manual import Marks
from .rescore import rescore
from .results import DUPLICATES, Journal, not_graded, read_rows
from .runner import GRADER_CELL_TIMEOUT, STARTUP_ALLOWANCE, Runner, new_rundir, remove
from .scoring import NOT_GRADED, grade_one
from .store import AnswerStore, make_record, read_answers
from .submission import (
    RECOVERED,
    Submission,
    against_roster,
    expand,
    graded_seed,
    prepare,
    same_files,
)

__all__ = ["GradingStopped", "grade_files", "add_arguments", "run", "MIN_MEMORY_MB"]


class GradingStopped(Exception):
    """The batch had to stop (the package changed under it); the message says why."""


def grade_files(paths, out: Path, timeout: float = 60.0, jobs: int = 1,
                feedback: Path | None = None, regrade: bool = False, log=None,
                roster: dict | None = None, sandbox_mode: str = "auto",
                memory_mb: int = sandbox.Limits.memory_mb, warn=None, roots=None,
                progress=None, duplicates: str = "highest",
                resumed: Plan | None = None, cluster=None) -> dict:
    """Grade submissions: a row per submission in `out` (CSV), kept as each one finishes.

    Parameters
    ----------
    paths : list of Path
        Submitted files (every one gets a row; only notebooks are run).
    out : Path
        The CSV; existing rows are kept (also those of a batch that was killed,
        from its journal), and their submissions skipped unless `regrade` or
        their bytes changed (a file is matched to its row by resolved path and
        content hash, :func:`flexjoint.grading.identity.resume`, so another
        spelling of its path finds it). Each finished row is appended to the
        journal (:class:`~flexjoint.grading.results.Journal`) and what it
        answered to the answer store (:mod:`flexjoint.grading.store`); the CSV
        is written once, atomically, at the end.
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
        See :mod:`flexjoint.grading.sandbox`.
    memory_mb : int, default 2048
        Address-space limit of each kernel, MiB.
    warn : callable, optional
        Called with the sandbox's one warning line, if any.
    roots : list of Path, optional
        The submitted folders (and named files' folders): a link to a file
        outside them is not followed (:func:`~flexjoint.grading.submission.same_files`).
    progress : callable, optional
        Called once with the number of submissions to grade, before the first
        runs; returns a :class:`flexjoint.view.progress.Progress`, which then
        prints each finished submission's line (numbered ``[n/N]``, escaped)
        instead of `log`.
    duplicates : {"highest", "latest"}, default "highest"
        Which of a student's submissions of a sheet counts
        (:func:`flexjoint.grading.results.mark_duplicates`).
    resumed : flexjoint.grading.identity.Plan, optional
        Filled with what the run does with each file (its row; graded or kept).
    cluster : int or str, optional
        Run the jobs on a Dask cluster (``--cluster``,
        :func:`flexjoint.grading.cluster.parse_cluster`: N for a local one of N
        workers, else a scheduler's address); `jobs` is then at least the
        cluster's threads. Scoring, the journal and the CSV stay here.

    Returns
    -------
    dict
        submission (:func:`~flexjoint.grading.escape.path_text` of its path) -> CSV
        row (all rows, old and new).

    Raises
    ------
    flexjoint.grading.sandbox.SandboxError
        The sandbox asked for cannot run here.
    GradingStopped
        The installed package changed while a submission ran.
    """
    light_imports()
    import nbformat  # noqa: F401  (imported now, before any student code runs)

    rows = read_rows(out)
    records = read_answers(out)
    marks = Marks(out, rows)  # the marks by hand, applied to every row written
    twice = same_files(paths, roots)  # over the whole batch: a link to a row graded before too
    plan = resume(paths, rows, records, regrade, unhashed=twice)
    if resumed is not None:
        vars(resumed).update(vars(plan))
    when = {k: r.get("mtime") for k, r in records.items()}
    frozen = freeze()
    rundir = new_rundir()
    box = meter = runner = None
    journal = Journal(out)
    answers = AnswerStore(out)
    finished = False
    try:
        subs, origin = [], {}  # origin: the file each submission was read from
        for p in plan.todo:
            sub = Submission(p, problem=twice[p]) if p in twice else prepare(p)
            sub.path = plan.spelling.get(p, p)  # its row's name, when first graded as another
            origin[id(sub)] = p
            subs.append(sub)
        for sub in subs:
            if roster is not None:
                against_roster(sub, roster)
            if sub.problem is None:
                try:
                    key_of(frozen, sub.sheet, graded_seed(sub))
                except Exception as exc:  # a bug in the bank: this file's row, not the batch
                    sub.problem = f"error: the grader could not compute its answers ({exc})"[:200]
        runnable = [s for s in subs if s.problem is None]
        calls = max((sum(q.kind == "function" for q in s.sheet.questions) for s in runnable),
                    default=0)
        limits = sandbox.Limits(memory_mb=memory_mb, cpu_s=int(
            timeout + GRADER_CELL_TIMEOUT * (1 + calls) + STARTUP_ALLOWANCE))
        if cluster is not None and runnable:  # the jobs run on the cluster's workers
            from .cluster import ClusterRunner

            runner = ClusterRunner(frozen, cluster, limits, sandbox_mode, timeout, warn)
            box, jobs = runner.box, max(jobs, runner.threads())
        else:
            snapshot = frozen.write(rundir / "pkg")
            box = sandbox.resolve(sandbox_mode, limits, rundir, snapshot, jobs) if runnable else None
            if box is not None and box.warning and warn:
                warn(box.warning)
            runner = Runner(frozen, box, rundir, timeout,
                            snapshot if box is not None and box.mode == "bwrap" else None)
        slots = queue.Queue()
        for i in range(max(1, jobs)):
            slots.put(i)
        running = set()
        prints = {}  # submission -> what similarity.mark compares it by

        def one(sub: Submission):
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

        meter = progress(len(subs)) if progress else None
        with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            futures = [pool.submit(one, s) for s in subs]
            try:
                for fut in as_completed(futures):
                    sub, raw = fut.result()
                    try:
                        row, graded, result = grade_one(sub, raw, frozen, timeout)
                    except Exception as exc:
                        sheet = sub.sheet.id if sub.sheet and not sub.problem else ""
                        row = {"submission": path_text(sub.path), "sheet": sheet,
                               "score": "" if sheet else 0, "max_score": "",
                               "student": sub.student or "",
                               "status": f"error: the grader failed on this submission "
                                         f"({type(exc).__name__}: {exc})"[:200]
                                         + (NOT_GRADED if sheet else "")}
                        graded, result = {"status": row["status"],
                                          "score": None if sheet else 0,
                                          "max_score": None, "verdicts": {}}, {}
                    row["submission"] = key = plan.keys[origin[id(sub)]]
                    if sub.recovered:
                        row["note"] = RECOVERED
                    ran = str(sub.path)
                    suspects = sorted({ran} | running)
                    running.discard(ran)
                    # Only unsandboxed code can write the package; with bwrap a change is the
                    # instructor's own, and the kernels use the frozen copy anyway.
                    changed = changed_files(frozen.files, frozen.source) if box and box.mode == "none" \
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
                    marks.record(key, sub, row, graded, result)
                    rows[key] = row
                    journal.add(row)
                    prints[key] = similarity.fingerprint(
                        sub.sheet, sub.student or key, sub.digest, sub.cells,
                        graded.get("verdicts") if graded.get("score") is not None else None)
                    try:
                        record = make_record(
                            sub, raw, row, graded, timeout=timeout, feedback=feedback,
                            keys=frozen.keys.get((sub.sheet.id, graded_seed(sub)))
                            if sub.sheet else None, source=origin[id(sub)])
                        answers.add(record)
                        when[key] = record["mtime"]
                    except Exception as exc:  # never the batch: the row stands, not rescorable
                        if log:
                            log(f"{sub.path}: answers not stored ({type(exc).__name__}: {exc})"
                                "; --rescore will say it needs --regrade")
                    if feedback is not None:
                        try:
                            write_feedback(sub, graded, result, feedback)
                        except Exception as exc:
                            if log:
                                log(f"{sub.path}: feedback not written ({type(exc).__name__})")
                    most = f"/{row['max_score']}" if row.get("max_score") not in ("", None) else ""
                    line = (f"{sub.path}: {row['status']}" if not_graded(row) else
                            f"{sub.path}: {row['status']} {row['score']}{most}")
                    if meter is not None:
                        meter.advance(line=terminal_text(line))
                    elif log:
                        log(line)
            except GradingStopped:
                runner.stop()
                raise
        try:
            for p in paths:  # the batch's files graded before: their code, read again
                k = plan.keys[p]
                if k in rows and k not in prints:
                    prints[k] = similarity.kept_print(p, k, rows[k])
            similarity.mark(rows, prints)
        except Exception as exc:  # a hint, never the batch
            if log:
                log(f"similarity hints not written ({type(exc).__name__}: {exc})")
        finished = True
    finally:
        if meter is not None:
            meter.close()
        if runner is not None:
            runner.close()  # the warm slots' servers, before their user ids are given back
        if box is not None:
            box.release()  # the user ids, for other batches
        remove(rundir)
        marks.finish(rows)  # applied again to every row (also those graded before)
        # the CSV, once, atomically (also when the batch stopped after some rows)
        for key in rows.keys() - when.keys():  # rows graded before the answer store
            when[key] = mtime(key)
        journal.finish(out, rows, write=finished, duplicates=duplicates, when=when)
        answers.finish(rows, write=finished)
    return rows


def add_arguments(parser):
    """Add the ``grade`` options to a subcommand parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``grade`` subparser; gets the ``SUBMISSION`` paths and ``--out``,
        ``--timeout`` (s), ``--jobs``, ``--feedback``, ``--regrade``,
        ``--rescore``, ``--duplicates``, ``--roster``, ``--sandbox``, ``--cluster`` and
        ``--memory`` (MB).
    """
    parser.add_argument("submissions", nargs="*", metavar="SUBMISSION",
                        help="files, or folders: every file in them gets a row (with --rescore: "
                             "rescore only these; default all)")
    parser.add_argument("--out", required=True, metavar="CSV", help="grades file to write")
    parser.add_argument("--timeout", default="60", metavar="S",
                        help="seconds for one notebook's cells (default 60)")
    parser.add_argument("--jobs", default="1", metavar="N",
                        help="submissions graded at once, each in its own sandbox (default 1)")
    parser.add_argument("--feedback", default=None, metavar="DIR",
                        help="write one Markdown report per submission here")
    parser.add_argument("--regrade", action="store_true",
                        help="grade again submissions that already have a row in --out (a file "
                             "is matched to its row by resolved path and content: a changed file "
                             "is graded again without it)")
    parser.add_argument("--rescore", action="store_true",
                        help="run no notebook: score the answers stored beside --out "
                             "(NAME.answers.jsonl) again against the question bank as it is now, "
                             "rewrite --out and the feedback, and list the rows that changed")
    parser.add_argument("--duplicates", default="highest", metavar="{highest,latest}",
                        help="which of a student's submissions of a sheet counts: the highest "
                             "score (default) or the latest file (modification time); the others "
                             "stay in --out, noted 'not counted'")
    parser.add_argument("--roster", default=None, metavar="CSV",
                        help="the roster given to build-exercises --roster: grade each submission "
                             "as the variant issued to its student, not the seed it claims")
    parser.add_argument("--sandbox", default="auto", metavar="{auto,bwrap,none}",
                        help="isolate each submission with bubblewrap (auto: when bwrap is on "
                             "the PATH; none: limits only)")
    parser.add_argument("--cluster", default=None, metavar="ADDRESS",
                        help="run the jobs on a Dask cluster: a scheduler's tcp://HOST:PORT, or "
                             "local:N for N worker processes here; each worker sandboxes its "
                             "jobs, the keys and the scoring stay in this process")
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
        :class:`flexjoint.core.validate.UsageError`.
    """
    if args.duplicates not in DUPLICATES:
        raise UsageError(f"--duplicates must be one of {', '.join(DUPLICATES)}, "
                         f"got {args.duplicates!r}")
    if args.rescore:
        return _rescore(args)
    if not args.submissions:
        raise UsageError("SUBMISSIONS: give the files or folders to grade (or --rescore)")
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
    cluster = None
    if getattr(args, "cluster", None):
        from .cluster import parse_cluster

        cluster = parse_cluster(args.cluster)
    paths = expand(args.submissions)
    if not paths:
        raise UsageError("SUBMISSIONS: no files found")
    roster = dict(read_roster(Path(args.roster))) if args.roster else None
    out = Path(args.out)
    roots = [Path(x) if Path(x).is_dir() else Path(x).parent for x in args.submissions]
    meter = []  # the Progress, once grade_files knows how many submissions it runs

    def start(total):
        meter.append(Progress(total, "grade"))
        return meter[0]

    def log(line):  # under the bar, if there is one
        meter[0].write(terminal_text(line)) if meter and meter[0].bar else _say(line)

    plan = Plan()
    try:
        rows = grade_files(paths, out, timeout=timeout, jobs=jobs,
                           feedback=Path(args.feedback) if args.feedback else None,
                           regrade=args.regrade, log=log, roster=roster,
                           sandbox_mode=args.sandbox, memory_mb=memory,
                           warn=lambda line: _say(line, sys.stderr), roots=roots,
                           progress=start, duplicates=args.duplicates, resumed=plan,
                           cluster=cluster)
    except sandbox.SandboxError as exc:
        raise UsageError(str(exc)) from None
    except GradingStopped as exc:
        _say(f"python -m flexjoint grade: {exc}", sys.stderr)
        return 3
    first = {}  # each row's first path: two spellings of one file are one submission
    for p in paths:
        first.setdefault(plan.keys[p], p)
    ok = sum(1 for k in first if rows.get(k, {}).get("status") == "ok")
    again = [p for k, p in first.items() if not_graded(rows.get(k, {}))]
    _say(f"{len(first)} submissions, {ok} ok" + (f", {len(again)} not graded" if again else "")
         + f"; grades in {out}")
    kept = len(first) - len(plan.todo)
    if kept:
        _say(f"{kept} of them graded before and unchanged: their rows in --out are kept "
             "(--regrade grades them again)")
    if plan.changed:
        _say("graded again, changed since they were graded: "
             + ", ".join(str(p) for p in plan.changed))
    for line in similarity.flagged(rows, list(first)):
        _say(line)
    if again:
        _say("not graded (the grader could not read their answers; their score is blank, not 0): "
             + ", ".join(str(p) for p in again))
        _say("grade them again: " + " ".join(_regrade_command(args, again)))
    return 0


def _rescore(args) -> int:
    """``grade --rescore``: score the stored answers again; print the changes and a total."""
    if args.regrade:
        raise UsageError("--rescore and --regrade: give one (--rescore runs no notebook, "
                         "--regrade runs them all again)")
    if args.roster:
        raise UsageError("--rescore scores each answer as the variant it was graded as; drop "
                         "--roster (to grade with a new roster, use --regrade)")
    out = Path(args.out)
    only = None
    if args.submissions:
        rows, records = read_rows(out), read_answers(out)
        only = set(resume(expand(args.submissions), rows, records).keys.values()) & rows.keys()
        if not only:
            raise UsageError("SUBMISSIONS: none of them has a row in --out to rescore")
    done = rescore(out, feedback=Path(args.feedback) if args.feedback else None, only=only,
                   duplicates=args.duplicates, progress=lambda total: Progress(total, "rescore"))
    for line in done.lines():
        _say(line)
    if done.needs:
        again = [Path(key) for key, _ in done.needs]
        _say("grade them again: " + " ".join(_regrade_command(args, again)))
    return 0


def _say(line: str, stream=None) -> None:
    """Print one line for the instructor, control characters (a file name's too) escaped."""
    print(terminal_text(line), file=stream or sys.stdout, flush=True)


def _regrade_command(args, paths) -> list[str]:
    """The ``grade`` command line that grades `paths` again with this run's options, quoted."""
    cmd = ["python", "-m", "flexjoint", "grade", *map(shell_word, paths), "--out",
           shell_word(args.out), "--regrade"]
    if float(args.timeout) != 60:
        cmd += ["--timeout", shell_word(str(args.timeout))]
    for option, value, default in (("--roster", args.roster, None),
                                   ("--feedback", args.feedback, None),
                                   ("--sandbox", args.sandbox, "auto"),
                                   ("--cluster", getattr(args, "cluster", None), None),
                                   ("--memory", str(args.memory), str(sandbox.Limits.memory_mb)),
                                   ("--duplicates", args.duplicates, "highest")):
        if value is not None and value != default:
            cmd += [option, shell_word(value)]
    return cmd
