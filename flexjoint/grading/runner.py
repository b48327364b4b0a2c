"""Running one submission: a grading worker in its sandbox, one job slot at a time.

:class:`Runner` starts ``grading/_worker.py`` (from the frozen package copy)
for a submission in a job slot, hands it the notebook's cells and the
grader's cells, and reads back its result (bounded in size and time).
"""

from __future__ import annotations

import json
import os
import secrets
import shutil
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

from ..exercises.calls import CALL_LIMIT
from . import sandbox
from .cells import call_cell, values_cell
from .freeze import Frozen, KernelPackage
from .pool import SlotUnavailable, WarmSlot, kill_group, tail
from .submission import Submission, graded_seed

__all__ = ["GRADER_CELL_TIMEOUT", "STARTUP_ALLOWANCE", "MAX_PAYLOAD", "FIGURE_SHARE", "MAX_RESULT",
           "ATTEMPTS", "Runner", "kill_group", "remove", "new_rundir"]


#: Seconds each of the grader's own cells may take (beyond ``--timeout``).
GRADER_CELL_TIMEOUT = 10
#: Seconds allowed for starting the worker and the kernel.
STARTUP_ALLOWANCE = 30
#: Most bytes of the grader's payload per grader cell.
MAX_PAYLOAD = 1 << 20
#: Most bytes of the values payload the figures of one sheet may take together (base64); the
#: rest of :data:`MAX_PAYLOAD` is for the other answers.
FIGURE_SHARE = MAX_PAYLOAD // 2
#: Most bytes read back from a worker.
MAX_RESULT = 16 << 20
#: Kernels started for one submission at most (the worker's own MAX_ATTEMPTS).
ATTEMPTS = 3


class Runner:
    """Starts grading workers for one batch, one job slot at a time.

    Parameters
    ----------
    frozen : flexjoint.grading.freeze.Frozen or None
        The frozen package and keys (None where jobs only run: :meth:`execute`).
    box : flexjoint.grading.sandbox.Sandbox
        The sandbox each kernel runs in.
    rundir : Path
        The batch's private folder; each job gets a folder inside it.
    timeout : float
        Seconds for the student's cells of one notebook (``--timeout``).
    snapshot : Path or None
        A shared read-only package copy (with bwrap); None writes a copy per job.
    warm : bool, default True
        Keep a warm worker and kernel server per job slot
        (:class:`~flexjoint.grading.pool.WarmSlot`) where the sandbox allows it
        (bwrap as root); else, and with False, a worker and a sandbox are
        started for every submission.
    package : flexjoint.grading.freeze.KernelPackage, optional
        The package copy kernels import (default: `frozen`'s).
    """
    def __init__(self, frozen: Frozen | None, box: sandbox.Sandbox, rundir: Path, timeout: float,
                 snapshot: Path | None, warm: bool = True, package: KernelPackage | None = None):
        self.frozen, self.box, self.rundir, self.timeout = frozen, box, rundir, timeout
        self.package = package or (frozen.kernel_package() if frozen is not None else None)
        self.snapshot = snapshot  # shared read-only copy (bwrap); None: a copy per job
        self.procs = {}
        self.lock = threading.Lock()
        self.stopping = False
        # warm slots (bwrap as root): a worker and a kernel server per slot, see pool.py
        self.warm = warm and box is not None and box.warm and snapshot is not None
        self.slots = {}
        self.cold_reason = None  # why warm slots did not start, when they did not

    def job(self, sub: Submission, slot: int) -> dict:
        """Run one submission in job slot `slot` and return the worker's result.

        Parameters
        ----------
        sub : flexjoint.grading.submission.Submission
            A submission without a problem.
        slot : int
            The job slot (it picks the sandbox user id).

        Returns
        -------
        dict
            The worker's JSON result, or ``{"status": "timeout" | "error: ...",
            "values": None}`` when the worker overran its hard limit, failed or
            returned something unreadable.
        """
        spec, hard = self.spec(sub)
        return self.execute(spec, hard, slot)

    def spec(self, sub: Submission) -> tuple[dict, float]:
        """What a worker needs for one submission, made here, where the keys are.

        The notebook's cells and the grader's own cells (with a fresh token; a
        function question's inputs, never its expected outputs), without the
        kernel to run them in (:meth:`execute` adds it).

        Parameters
        ----------
        sub : flexjoint.grading.submission.Submission

        Returns
        -------
        (dict, float)
            The job's spec and its hard limit, s (the worker is killed after it).
        """
        sheet, seed = sub.sheet, graded_seed(sub)
        keys = self.frozen.keys[(sheet.id, seed)]
        token = "FJGRADE-" + secrets.token_hex(16) + ":"
        names = [q.id for q in sheet.questions]
        manual = {q.id: q.manual for q in sheet.manual}
        figures = sum(form == "figure" for form in manual.values())
        calls = {q.id: call_cell(token, q.id, [list(a) for a in keys[q.id].inputs], CALL_LIMIT,
                                  self.frozen.encoder)
                 for q in sheet.questions if q.kind == "function"}
        hard = ((self.timeout + GRADER_CELL_TIMEOUT * (1 + len(calls)) + STARTUP_ALLOWANCE)
                * ATTEMPTS + 10)
        return {
            "cells": sub.cells, "n_cells": len(sub.sources), "timeout": self.timeout,
            "token": token,
            "values_cell": values_cell(token, names, self.frozen.encoder, manual,
                                       FIGURE_SHARE // figures if figures else None),
            "call_cells": calls, "grader_cell_timeout": GRADER_CELL_TIMEOUT,
            "payload_cap": MAX_PAYLOAD,
        }, hard

    def execute(self, spec: dict, hard: float, slot: int) -> dict:
        """Run a job's spec (:meth:`spec`) in job slot `slot`: its sandbox, kernel and worker.

        Parameters
        ----------
        spec : dict
        hard : float
            Seconds before the worker is killed.
        slot : int

        Returns
        -------
        dict
            As :meth:`job`.
        """
        spec = {**spec, "subreaper": self.box.mode == "none"}
        if self.warm:
            return self._warm_job(slot, spec, hard)
        work = Path(tempfile.mkdtemp(prefix="j", dir=self.rundir))
        snapshot = self.snapshot or self.package.write(work / "pkg")
        spec["kernel_uid"] = self.box.prepare_job(work, slot)
        argv, env, cwd = self.box.kernel_command(work, snapshot, slot)
        spec["kernel"] = {"argv": argv, "env": env, "cwd": cwd, "job": str(work)}
        err_path = work / "worker.err"
        try:
            with open(err_path, "wb") as err:
                proc = subprocess.Popen(
                    [sys.executable, "-I", str(snapshot / "flexjoint" / "grading" / "_worker.py")],
                    stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=err, cwd=work,
                    start_new_session=True)
            with self.lock:
                if self.stopping:
                    kill_group(proc.pid)
                self.procs[slot] = proc
            try:
                out, _ = proc.communicate(json.dumps(spec).encode(), timeout=hard)
            except subprocess.TimeoutExpired:
                kill_group(proc.pid)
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
                return {"status": f"error: the grading worker failed ({tail(err_path)})",
                        "values": None}
            return result
        finally:
            remove(work)

    def _warm_job(self, slot, spec, hard) -> dict:
        """Run one job in the warm slot `slot` (started on its first job)."""
        with self.lock:
            if self.stopping:
                return {"status": "error: not graded (the batch stopped)", "values": None}
            warm = self.slots.get(slot)
            if warm is None:
                warm = self.slots[slot] = WarmSlot(self.box, self.snapshot, self.rundir, slot)
        name = warm.job_name()
        try:
            spec = {**spec, "kernel_uid": warm.uid,
                    "kernel": {"argv": [], "env": {}, "cwd": "/scratch", "job": str(warm.dir),
                               "name": name}}
            try:
                result = warm.run(spec, hard, MAX_RESULT)
            except SlotUnavailable as exc:  # e.g. no nested namespaces here: a job as before
                with self.lock:
                    self.warm, self.cold_reason = False, str(exc)
                return self.execute(spec, hard, slot)
            if self.stopping:
                return {"status": "error: not graded (the batch stopped)", "values": None}
            return result
        finally:
            warm.clean(name)

    def stop(self):
        """Kill every running worker and refuse new ones (the batch is stopping).
        """
        with self.lock:
            self.stopping = True
            for proc in self.procs.values():
                kill_group(proc.pid)
            for warm in self.slots.values():
                if warm.child is not None:
                    kill_group(warm.child)

    def close(self):
        """End the warm slots' servers and remove their folders (the batch is over)."""
        with self.lock:
            slots, self.slots = list(self.slots.values()), {}
        for warm in slots:
            warm.close()


def remove(folder: Path):
    """Delete a folder of the grader's, including read-only package copies in it.

    Parameters
    ----------
    folder : Path
    """
    for p in [folder, *folder.rglob("*")] if folder.exists() else []:
        try:
            if p.is_dir() and not p.is_symlink():
                os.chown(p, os.getuid(), os.getgid())
                p.chmod(0o700)
        except OSError:
            pass
    shutil.rmtree(folder, ignore_errors=True)


def new_rundir() -> Path:
    """A private folder for the batch, with a path short enough for IPC socket names."""
    base = tempfile.gettempdir()
    if len(base) > 40:
        base = "/tmp"
    return Path(tempfile.mkdtemp(prefix="fjg-", dir=base))
