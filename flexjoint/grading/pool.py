"""Warm job slots: a worker server and a kernel server per slot, paid once, a fresh kernel per job.

A :class:`WarmSlot` keeps, for one job slot of a batch graded in the bwrap
sandbox as root, two long-lived processes:

* a **worker server** (``python -I grading/_worker.py --serve``, the grader's
  user, outside the sandbox) that has imported nbclient, jupyter_client and
  ZeroMQ; for each job it forks a fresh worker process, which runs the job
  exactly as a worker started for it would, and exits;
* the slot's **kernel server** (``grading/_zygote.py``, in the slot's sandbox,
  started by the worker server) that has imported ipykernel, IPython,
  numpy and the frozen ``flexjoint``; for each kernel a job
  asks for it forks one that gets mount, PID, IPC, network and UTS
  namespaces of its own (a fresh ``/tmp``, ``/scratch`` and ``/proc``), the
  slot's user id with no capabilities, and is killed with every process it
  started when the job ends.

Neither server ever runs a student's code: every job starts from their
pristine memory, so nothing a notebook changes -- a module, a file, the
environment, a process it leaves behind -- reaches the next job. A slot
whose worker process ended badly, or whose servers went away, is started
again before its next job; after :data:`MAX_JOBS` jobs it is started again anyway.
"""

from __future__ import annotations

import json
import os
import selectors
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from . import sandbox

__all__ = ["WarmSlot", "SlotUnavailable", "MAX_JOBS", "START_TIMEOUT", "kill_group", "tail"]

#: Jobs one slot's servers run before they are started again (a bound on what they accumulate).
MAX_JOBS = 200
#: Seconds for a slot's servers to start and import everything.
START_TIMEOUT = 90


class SlotUnavailable(Exception):
    """A warm slot's servers would not start here; the message says why (one line)."""


class WarmSlot:
    """One job slot's warm worker and kernel servers.

    Parameters
    ----------
    box : flexjoint.grading.sandbox.Sandbox
        The batch's sandbox (``box.warm`` must be true).
    snapshot : Path
        The shared read-only package copy the kernels import.
    rundir : Path
        The batch's private folder; the slot gets a folder in it.
    slot : int
        The job slot (its user id and control group).
    """

    def __init__(self, box: sandbox.Sandbox, snapshot: Path, rundir: Path, slot: int):
        self.box, self.snapshot, self.slot = box, snapshot, slot
        self.dir = Path(tempfile.mkdtemp(prefix=f"s{slot}", dir=rundir))
        self.uid = box.prepare_job(self.dir, slot)
        ipc = self.dir / "ipc"
        os.chown(ipc, os.getuid(), os.getgid())
        os.chmod(ipc, 0o711)  # the kernels' user may pass through to its job's folder, no more
        self.proc = None
        self.jobs = 0
        self.count = 0
        self.child = None  # the worker process of the job running now

    # -- the servers -------------------------------------------------------------------------
    def start(self) -> str | None:
        """Start the slot's servers; None when they are ready, else why not (one line).

        Returns
        -------
        str or None
        """
        self.stop()
        argv, env, cwd = self.box.zygote_command(self.dir, self.snapshot, self.slot)
        worker = self.snapshot / "flexjoint" / "grading" / "_worker.py"
        self.err = self.dir / "worker.err"
        with open(self.err, "ab") as err:
            self.proc = subprocess.Popen([sys.executable, "-I", str(worker), "--serve"],
                                         stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                         stderr=err, cwd=self.dir, start_new_session=True)
        self.buf = b""
        self._write({"zygote": {"argv": argv, "env": env, "cwd": cwd,
                                "err": str(self.dir / "zygote.err")}})
        msg = self._line(time.monotonic() + START_TIMEOUT)
        if isinstance(msg, dict) and msg.get("ready"):
            self.jobs = 0
            return None
        self.stop()
        why = msg.get("error") if isinstance(msg, dict) else None
        return str(why or "the warm worker server did not start")[:200]

    def stop(self) -> None:
        """End the slot's servers (the kernel server's sandbox dies with the worker server)."""
        if self.child is not None:
            kill_group(self.child)
            self.child = None
        if self.proc is not None:
            kill_group(self.proc.pid)
            for f in (self.proc.stdin, self.proc.stdout):
                try:
                    f.close()
                except OSError:
                    pass
            self.proc.wait()
            self.proc = None

    def close(self) -> None:
        """Stop the servers and remove the slot's folder."""
        self.stop()
        shutil.rmtree(self.dir, ignore_errors=True)

    # -- one job -----------------------------------------------------------------------------
    def job_name(self) -> str:
        """A fresh prefix for the next job's connection files and sockets in the slot's ``ipc``.

        The folder is the grader's (mode 711): the worker lends it to the
        kernel's user only while a kernel starts, before any of the notebook
        runs, and :meth:`clean` removes a job's files after it.

        Returns
        -------
        str
        """
        self.count += 1
        return f"-{self.count}-"

    def clean(self, name: str) -> None:
        """Remove a finished job's connection files and sockets.

        Parameters
        ----------
        name : str
            :meth:`job_name`'s prefix.
        """
        for path in (self.dir / "ipc").glob(f"*{name}*"):
            try:
                path.unlink()
            except OSError:
                pass

    def run(self, spec: dict, hard: float, max_result: int) -> dict:
        """Run one job's spec in a fresh worker process of the slot's server.

        Parameters
        ----------
        spec : dict
            What ``_worker.py`` reads (its kernel's ``name`` from :meth:`job_name`).
        hard : float
            Seconds before the job's worker is killed.
        max_result : int
            Most bytes of the result.

        Returns
        -------
        dict
            The worker's result, or ``{"status": "timeout" | "error: ...", "values": None}``.

        Raises
        ------
        SlotUnavailable
            The slot's servers did not start (nothing of the job ran).
        """
        if self.proc is None or self.proc.poll() is not None or self.jobs >= MAX_JOBS:
            why = self.start()
            if why is not None:
                raise SlotUnavailable(why)
        self.jobs += 1
        deadline = time.monotonic() + hard
        result, clean = None, False
        try:
            self._write(spec)
            while True:
                msg = self._line(deadline, max_result)
                if msg == "timeout":
                    return {"status": "timeout", "values": None}
                if isinstance(msg, dict) and msg.get("too_large"):
                    return {"status": "error: the grading worker's result was too large",
                            "values": None}
                if not isinstance(msg, dict):
                    return {"status": "error: the grading worker failed (its server ended)",
                            "values": None}
                if type(msg.get("pid")) is int:
                    self.child = msg["pid"]
                elif "result" in msg:
                    result = msg["result"]
                elif "done" in msg:
                    self.child = None
                    clean = msg["done"] == 0 and isinstance(result, dict)
                    break
            if not isinstance(result, dict):
                return {"status": f"error: the grading worker failed ({tail(self.err)})",
                        "values": None}
            return result
        except OSError as exc:
            return {"status": f"error: the grading worker failed ({exc.strerror})",
                    "values": None}
        finally:
            if not clean:  # whatever went wrong, the next job gets new servers
                self.stop()

    def _write(self, obj) -> None:
        self.proc.stdin.write(json.dumps(obj).encode() + b"\n")
        self.proc.stdin.flush()

    def _line(self, deadline: float, limit: int = 1 << 20):
        """The server's next line, parsed; ``"timeout"`` past `deadline`; None at its end."""
        fd = self.proc.stdout.fileno()
        with selectors.DefaultSelector() as sel:
            sel.register(fd, selectors.EVENT_READ)
            while b"\n" not in self.buf:
                left = deadline - time.monotonic()
                if left <= 0 or not sel.select(left):
                    return "timeout"
                data = os.read(fd, 1 << 20)
                if not data:
                    return None
                self.buf += data
                if len(self.buf) > limit + 4096:
                    return {"too_large": True}
        line, self.buf = self.buf.split(b"\n", 1)
        try:
            return json.loads(line.decode("utf-8"))
        except (UnicodeDecodeError, ValueError, RecursionError):
            return None


def kill_group(pid: int) -> None:
    """Send SIGKILL to the process group `pid` leads, ignoring one that is gone.

    Parameters
    ----------
    pid : int
    """
    try:
        os.killpg(pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError, OSError):
        pass


def tail(path: Path, n: int = 2000) -> str:
    """The last line of a log file (at most 120 characters), or ``"no output"``.

    Parameters
    ----------
    path : Path
    n : int, default 2000
        Bytes read from the end.

    Returns
    -------
    str
    """
    try:
        with open(path, "rb") as fh:
            fh.seek(0, os.SEEK_END)
            fh.seek(max(0, fh.tell() - n))
            lines = fh.read().decode("utf-8", "replace").strip().splitlines()
    except OSError:
        lines = []
    return (lines[-1] if lines else "no output")[:120]
