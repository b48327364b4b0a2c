"""Grading on a Dask cluster: ``grade --cluster ADDRESS`` (or ``--cluster local:N``).

The batch runs as without the option -- the grader's process reads the
files, computes the keys, writes the journal and the CSV and scores every
result -- but each submission's job runs on a worker of a `Dask distributed
<https://distributed.dask.org>`_ cluster, in a job slot of that worker's own
(its sandbox, user ids, control groups and warm servers, exactly as a local
slot: :class:`flexjoint.grading.runner.Runner`). What a worker is sent is
what a local worker process is sent -- the notebook's cells, the grader's
cells with their token and a function question's inputs -- and once per
batch the keyless package copy the kernels import
(:class:`flexjoint.grading.freeze.KernelPackage`): never a key, an expected
value, a variant's hidden numbers or a solution. Results come back to the
grader, which validates and scores them as it does a local worker's.

``ADDRESS`` is a running scheduler's (``tcp://host:8786``; every worker
needs flexjoint, the same version, and bubblewrap) or ``local:N``: a
``LocalCluster`` of N worker processes on 127.0.0.1, one job at a time each.
"""

from __future__ import annotations

import atexit
import dataclasses
import logging
import queue
import re
import secrets
import threading

from ..core.validate import UsageError
from . import sandbox
from .freeze import Frozen, KernelPackage
from .runner import Runner, new_rundir, remove

__all__ = ["parse_cluster", "ClusterRunner", "RemoteBox", "remote_job", "close_batch",
           "CONNECT_TIMEOUT", "MAX_LOCAL_WORKERS"]

#: Seconds to reach a scheduler.
CONNECT_TIMEOUT = 30
#: Most worker processes ``local:N`` starts.
MAX_LOCAL_WORKERS = 64


def parse_cluster(text: str):
    """Read ``--cluster``: ``local:N`` -> N (an int), else a scheduler address (str).

    Parameters
    ----------
    text : str

    Returns
    -------
    int or str

    Raises
    ------
    flexjoint.core.validate.UsageError
        Neither ``local:N`` with 1 <= N <= 64 nor ``[tcp://]HOST:PORT``.

    >>> parse_cluster("local:2"), parse_cluster("10.0.0.5:8786")
    (2, 'tcp://10.0.0.5:8786')
    """
    m = re.fullmatch(r"local:(\d{1,3})", text)
    if m:
        n = int(m.group(1))
        if not 1 <= n <= MAX_LOCAL_WORKERS:
            raise UsageError(f"--cluster local:N needs 1 <= N <= {MAX_LOCAL_WORKERS}, got {text!r}")
        return n
    m = re.fullmatch(r"((?:tcp|tls)://)?([A-Za-z0-9._-]+|\[[0-9A-Fa-f:]+\]):(\d{1,5})", text)
    if not m or not 0 < int(m.group(3)) < 65536:
        raise UsageError(f"--cluster must be local:N or a Dask scheduler's address "
                         f"(tcp://HOST:PORT), got {text!r}")
    return (m.group(1) or "tcp://") + m.group(2) + ":" + m.group(3)


@dataclasses.dataclass
class RemoteBox:
    """Stands for the sandbox in the grader's process: the workers have their own.

    Attributes
    ----------
    mode : {"bwrap", "none"}
        ``"bwrap"`` only when ``--sandbox bwrap`` insists on it; otherwise a
        worker may run kernels unsandboxed, and the grader checks its
        installed package after every job, as it does without the sandbox.
    warning : str or None
    """
    mode: str
    warning: str | None = None

    def release(self) -> None:
        """Nothing to give back here (each worker releases its own)."""


class ClusterRunner(Runner):
    """A :class:`~flexjoint.grading.runner.Runner` whose jobs run on a Dask cluster.

    Parameters
    ----------
    frozen : flexjoint.grading.freeze.Frozen
        The frozen package and keys (the keys stay here).
    cluster : int or str
        :func:`parse_cluster`'s result.
    limits : flexjoint.grading.sandbox.Limits
        Each job's limits.
    sandbox_mode : {"auto", "bwrap", "none"}
        ``--sandbox``, applied on every worker.
    timeout : float
        ``--timeout``.
    warn : callable, optional
        Called once with each distinct warning line a worker's sandbox gives.
    """

    def __init__(self, frozen: Frozen, cluster, limits: sandbox.Limits, sandbox_mode: str,
                 timeout: float, warn=None):
        from distributed import Client, LocalCluster

        super().__init__(frozen, RemoteBox("bwrap" if sandbox_mode == "bwrap" else "none"),
                         None, timeout, None, warm=False)
        self.local = None
        try:
            if isinstance(cluster, int):
                self.local = LocalCluster(n_workers=cluster, threads_per_worker=1, processes=True,
                                          host="127.0.0.1", dashboard_address=None,
                                          silence_logs=logging.CRITICAL)
                self.client = Client(self.local, timeout=CONNECT_TIMEOUT)
            else:
                self.client = Client(cluster, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError) as exc:
            self._close_cluster()
            raise UsageError(f"--cluster: cannot reach the Dask scheduler {cluster} "
                             f"({type(exc).__name__}: {exc})"[:300]) from None
        self.warn, self.warned = warn, set()
        self.config = {"batch": secrets.token_hex(8), "mode": sandbox_mode,
                       "limits": dataclasses.asdict(limits), "timeout": timeout}
        self.shared = self.client.scatter(frozen.kernel_package().files, broadcast=True)
        self.futures = set()

    def threads(self) -> int:
        """Jobs the cluster runs at once (its workers' threads).

        Returns
        -------
        int
        """
        workers = self.client.scheduler_info().get("workers", {})
        return max(1, sum(int(w.get("nthreads", 1)) for w in workers.values()))

    def execute(self, spec: dict, hard: float, slot: int) -> dict:
        """Run one job on a worker of the cluster; its result, as a local worker's.

        Parameters
        ----------
        spec : dict
            :meth:`~flexjoint.grading.runner.Runner.spec` (no key in it).
        hard : float
            Seconds before the worker kills the job (a minute more here).
        slot : int
            Unused: the worker picks its own slot.

        Returns
        -------
        dict
        """
        if self.stopping:
            return {"status": "error: not graded (the batch stopped)", "values": None}
        future = self.client.submit(remote_job, self.config, self.shared, spec, hard, pure=False)
        with self.lock:
            self.futures.add(future)
        try:
            result, warning = future.result(timeout=hard + 60)
        except TimeoutError:
            future.cancel()
            return {"status": "timeout", "values": None}
        except Exception as exc:  # the worker or the connection failed: this file's row
            return {"status": f"error: the grading worker failed (the cluster: "
                              f"{type(exc).__name__}: {exc})"[:200], "values": None}
        finally:
            with self.lock:
                self.futures.discard(future)
        if warning and self.warn and warning not in self.warned:
            self.warned.add(warning)
            self.warn(warning)
        return result if isinstance(result, dict) else {
            "status": "error: the grading worker failed (no result)", "values": None}

    def stop(self):
        """Cancel the jobs still queued or running, and refuse new ones."""
        with self.lock:
            self.stopping = True
            futures = list(self.futures)
        for future in futures:
            future.cancel()

    def close(self):
        """End the batch on every worker (their slots, sandboxes, user ids) and the connection."""
        try:
            self.client.run(close_batch, self.config["batch"])
        except Exception:
            pass  # a worker that is gone took its slots with it
        self._close_cluster()

    def _close_cluster(self):
        for thing in (getattr(self, "client", None), self.local):
            if thing is not None:
                try:
                    thing.close()
                except Exception:
                    pass


# -- on a worker ------------------------------------------------------------------------------
_BATCHES = {}
_LOCK = threading.Lock()


class _Batch:
    """One batch's job slots on one worker process: its sandbox, package copy and runner."""

    def __init__(self, config: dict, files: dict, slots: int):
        self.rundir = new_rundir()
        package = KernelPackage(files)
        snapshot = package.write(self.rundir / "pkg")
        limits = sandbox.Limits(**config["limits"])
        try:
            self.box = sandbox.resolve(config["mode"], limits, self.rundir, snapshot, slots)
        except sandbox.SandboxError:
            remove(self.rundir)
            raise
        self.runner = Runner(None, self.box, self.rundir, config["timeout"],
                             snapshot if self.box.mode == "bwrap" else None, package=package)
        self.slots = queue.Queue()
        for i in range(slots):
            self.slots.put(i)

    def close(self):
        self.runner.close()
        self.box.release()
        remove(self.rundir)


def remote_job(config: dict, files: dict, spec: dict, hard: float):
    """Run one job on this Dask worker (the task ``grade --cluster`` submits).

    Parameters
    ----------
    config : dict
        The batch's id, ``--sandbox``, limits and ``--timeout``.
    files : dict of str to bytes
        The keyless package the kernels import (sent once per batch).
    spec : dict
        The job (:meth:`flexjoint.grading.runner.Runner.spec`).
    hard : float
        Seconds before the job's worker is killed.

    Returns
    -------
    (dict, str or None)
        The worker's result, and the sandbox's warning line on this worker.
    """
    from distributed import get_worker

    with _LOCK:
        batch = _BATCHES.get(config["batch"])
        if batch is None:
            try:
                batch = _Batch(config, files, max(1, int(get_worker().state.nthreads)))
            except sandbox.SandboxError as exc:
                return {"status": f"error: the sandbox cannot run on this worker ({exc})"[:200],
                        "values": None}, None
            _BATCHES[config["batch"]] = batch
            if len(_BATCHES) == 1:
                atexit.register(_close_all)
    slot = batch.slots.get()
    try:
        return batch.runner.execute(spec, hard, slot), batch.box.warning
    finally:
        batch.slots.put(slot)


def close_batch(batch_id: str) -> None:
    """End a batch on this worker: stop its slots' servers, release its sandbox, remove its files.

    Parameters
    ----------
    batch_id : str
    """
    with _LOCK:
        batch = _BATCHES.pop(batch_id, None)
    if batch is not None:
        batch.close()


def _close_all():
    for batch_id in list(_BATCHES):
        close_batch(batch_id)
