"""The sandbox a student's kernel runs in when the grader runs a submission.

(About 800 lines, one job: all that isolates a kernel -- the limits, the user ids, the
cgroups and the bubblewrap command -- is here, so what a submission can reach is reviewed
in one file.)

``python -m flexjoint grade --sandbox {auto,bwrap,none}`` resolves to a
:class:`Sandbox` once per batch (:func:`resolve`); each submission's kernel
is then started with :meth:`Sandbox.kernel_command`.

``bwrap`` (bubblewrap, the sandbox Flatpak uses; Debian package
``bubblewrap``) gives every kernel

* a filesystem of read-only system folders, the Python installation, the
  virtual environment and a frozen copy of ``flexjoint`` -- nothing else of
  the machine: the instructor's checkout, home folder, other submissions, the
  grades CSV and the feedback folder are not there at all;
* a private, size-limited ``/tmp`` and working directory ``/scratch`` (the
  only writable places) and its own Jupyter runtime directory;
* no network (its own network namespace: even 127.0.0.1 is its own), its
  own PID namespace (every process it starts dies with it) and IPC
  namespace; when run by root, its own unprivileged user id per job slot;
* a minimal environment (an allow-list, never the grader's ``os.environ``);
* limits: address space (``--memory``, default 2 GiB), processes, file
  size, CPU time and open files, per process; and, when the grader runs as
  root on a machine with control groups (v1 memory and cpu, or v2), one
  control group per job slot (:class:`JobGroups`): ``--memory`` is also the
  cap on **all** of a job's processes together, kernel memory included (so
  the files a job makes in its private ``/tmp`` and ``/scratch`` count
  against it, however many and however small), and the job gets at most
  :data:`JOB_CPUS` CPU at a time.

``none`` applies only the limits (``setrlimit``) and the minimal environment;
``auto`` is ``bwrap`` when it is on the PATH and works here, else ``none``
with one warning line saying what is not isolated.

The kernel talks to the grader over ZeroMQ **IPC** sockets in a folder only
its own sandbox can see (TCP cannot cross the network namespace).
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import pwd
import secrets
import shutil
import site
import stat
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["MODES", "Limits", "Sandbox", "resolve", "SandboxError", "LIMIT_SHIM", "UidClaim",
           "claim_uids", "uid_claimed", "busy_uids", "JobGroups", "job_groups", "JOB_CPUS",
           "ZYGOTE_CAPS"]

#: The values of ``--sandbox``.
MODES = ("auto", "bwrap", "none")

#: System folders bound read-only into the sandbox (those that exist).
SYSTEM_DIRS = ("/usr", "/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32", "/etc")

#: First user id tried for a job slot when the grader runs as root.
FIRST_UID = 61000
#: How many user ids from :data:`FIRST_UID` on a batch may look through for free ones.
UID_SPAN = 1000
#: Where batches claim their user ids: one lock file per id, locked while a batch holds it.
#: ``/run`` is root's own tmpfs; a machine without it falls back to a root-only /tmp folder.
UID_LOCKS = ("/run/flexjoint-grader-uids", "/tmp/.flexjoint-grader-uids")

#: Joins the job's control groups (the ``cgroup.procs`` files listed), sets resource limits,
#: then becomes the given command (runs with ``python -I -S``, as the grader's user).
LIMIT_SHIM = (
    "import json, os, resource, sys\n"
    "spec = json.loads(sys.argv[1])\n"
    "for path in spec.pop('cgroup.procs', []):\n"
    "    with open(path, 'w') as fh:\n"
    "        fh.write(str(os.getpid()))\n"
    "for name, (soft, hard) in spec.items():\n"
    "    resource.setrlimit(getattr(resource, name), (soft, hard))\n"
    "os.execv(sys.argv[2], sys.argv[2:])\n"
)

#: The capabilities a job slot's warm kernel server keeps in its sandbox (to give each kernel
#: it forks mount, PID, IPC and network namespaces of its own, then drop it to the slot's user).
ZYGOTE_CAPS = ("CAP_SYS_ADMIN", "CAP_SETUID", "CAP_SETGID", "CAP_SETPCAP")

#: Where the control-group filesystems are mounted.
CGROUP_FS = Path("/sys/fs/cgroup")
#: CPUs one job may use at once (its control group's CPU quota).
JOB_CPUS = 1
_PERIOD_US = 100_000


class SandboxError(Exception):
    """The sandbox asked for cannot run here; the message says why in one line."""


@dataclass(frozen=True)
class Limits:
    """Resource limits of one submission's kernel.

    Attributes
    ----------
    memory_mb : int
        Address space of each process, MiB (``RLIMIT_AS``; ``--memory``), and,
        with control groups (:func:`job_groups`), the memory of all of a job's
        processes together.
    processes : int
        Processes and threads of the job's user (``RLIMIT_NPROC``).
    file_size_mb : int
        Largest file it may write, MiB (``RLIMIT_FSIZE``).
    cpu_s : int
        CPU seconds (``RLIMIT_CPU``); the kernel is killed after 5 more.
    open_files : int
        Open file descriptors (``RLIMIT_NOFILE``).
    scratch_mb, tmp_mb : int
        Sizes of the private ``/scratch`` and ``/tmp`` (``bwrap`` only), MiB.
    """

    memory_mb: int = 2048
    processes: int = 512
    file_size_mb: int = 64
    cpu_s: int = 300
    open_files: int = 1024
    scratch_mb: int = 512
    tmp_mb: int = 256

    def rlimits(self, processes: int | None = None) -> dict:
        """The limits as ``{resource name: (soft, hard)}`` for :data:`LIMIT_SHIM`.

        Parameters
        ----------
        processes : int, optional
            The ``RLIMIT_NPROC`` value to use instead of :attr:`processes`.

        Returns
        -------
        dict
        """
        mib = 1 << 20
        nproc = self.processes if processes is None else processes
        return {"RLIMIT_AS": (self.memory_mb * mib,) * 2,
                "RLIMIT_NPROC": (nproc, nproc),
                "RLIMIT_FSIZE": (self.file_size_mb * mib,) * 2,
                "RLIMIT_CPU": (self.cpu_s, self.cpu_s + 5),
                "RLIMIT_NOFILE": (self.open_files, self.open_files),
                "RLIMIT_CORE": (0, 0)}


def _user_tasks(uid: int) -> int:
    """Processes and threads the user `uid` runs now (what ``RLIMIT_NPROC`` counts)."""
    n = 0
    for status in Path("/proc").glob("[0-9]*/status"):
        try:
            text = status.read_text()
        except OSError:
            continue
        fields = dict(line.split(":", 1) for line in text.splitlines() if ":" in line)
        try:
            if int(fields.get("Uid", "-1").split()[0]) == uid:
                n += int(fields.get("Threads", "1"))
        except ValueError:
            continue
    return n


def busy_uids() -> set[int]:
    """The real user ids of every process running now.

    Returns
    -------
    set of int
    """
    out = set()
    for status in Path("/proc").glob("[0-9]*/status"):
        try:
            for line in status.read_text().splitlines():
                if line.startswith("Uid:"):
                    out.add(int(line.split()[1]))
                    break
        except (OSError, ValueError, IndexError):
            continue
    return out


def _lock_folder() -> Path:
    """The folder of the user-id locks: made if needed, and refused unless only root can use it."""
    for name in UID_LOCKS:
        folder = Path(name)
        if not folder.parent.is_dir() or not os.access(folder.parent, os.W_OK):
            continue
        try:
            folder.mkdir(mode=0o700, exist_ok=True)
            st = os.lstat(folder)
        except OSError:
            continue
        if stat.S_ISDIR(st.st_mode) and st.st_uid == 0 and not st.st_mode & 0o077:
            return folder
        raise SandboxError(f"the user-id locks folder {folder} must be a folder only root can use "
                           f"(owner root, mode 700); it is not: remove it and grade again")
    raise SandboxError("no folder for the user-id locks (" + ", ".join(UID_LOCKS) + ")")


@dataclass
class UidClaim:
    """User ids one batch holds for its job slots, locked against every other batch.

    Attributes
    ----------
    uids : list of int
        One per job slot, in slot order.
    fds : list of int
        The open, locked lock files (one per id); closing one releases its id.
    """

    uids: list
    fds: list = field(default_factory=list, repr=False)

    def release(self) -> None:
        """Let other batches use the ids again (also happens when this process ends)."""
        for fd in self.fds:
            with contextlib.suppress(OSError):
                os.close(fd)  # closing the file releases its lock
        self.fds = []


def _lock(folder: Path, uid: int):
    """An open, locked descriptor of `uid`'s lock file, or None when another batch holds it."""
    fd = os.open(folder / f"{uid}.lock", os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC,
                 0o600)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        return None
    return fd


def claim_uids(n: int) -> UidClaim:
    """Claim `n` user ids for a batch's job slots, none of which another batch holds.

    From :data:`FIRST_UID` on, an id is taken when no account has it, no
    process runs as it (a leftover of an earlier batch would count against
    ``RLIMIT_NPROC``) and its lock is free; the lock is held until
    :meth:`UidClaim.release` or the end of this process. So two batches
    graded at once on one machine never share an id, and a process bomb in
    one cannot starve the other's kernels. Needs root (only root can run a
    kernel as another user).

    Parameters
    ----------
    n : int
        Job slots (``--jobs``).

    Returns
    -------
    UidClaim

    Raises
    ------
    SandboxError
        The locks' folder is unsafe, or fewer than `n` ids are free among
        :data:`UID_SPAN` ids.
    """
    folder = _lock_folder()
    busy = busy_uids()
    claim = UidClaim([])
    for uid in range(FIRST_UID, FIRST_UID + UID_SPAN):
        if len(claim.uids) == n:
            return claim
        if uid in busy:
            continue
        try:
            pwd.getpwuid(uid)
            continue  # an account has it
        except KeyError:
            pass
        fd = _lock(folder, uid)
        if fd is not None:
            claim.uids.append(uid)
            claim.fds.append(fd)
    if len(claim.uids) == n:
        return claim
    claim.release()
    raise SandboxError(f"fewer than {n} free user ids for the job slots among {FIRST_UID}-"
                       f"{FIRST_UID + UID_SPAN - 1} (other batches hold them, or their processes "
                       "still run)")


def uid_claimed(uid: int) -> bool:
    """Whether a running batch holds `uid` now (its lock is taken).

    Parameters
    ----------
    uid : int

    Returns
    -------
    bool
    """
    folder = _lock_folder()
    if not (folder / f"{uid}.lock").exists():
        return False
    fd = _lock(folder, uid)
    if fd is None:
        return True
    os.close(fd)
    return False


@dataclass
class JobGroups:
    """One control group per job slot, made for one batch (see :func:`job_groups`).

    Attributes
    ----------
    version : {1, 2}
        cgroup v1 (separate ``memory`` and ``cpu`` hierarchies) or v2.
    folders : list of Path
        The batch's own folders, one per hierarchy, each holding ``slot0``,
        ``slot1``, ...; removed by :meth:`release`.
    slots : list of list of Path
        Per job slot, the ``cgroup.procs`` files its kernel joins.
    """

    version: int
    folders: list
    slots: list

    def procs(self, slot: int) -> list[str]:
        """The ``cgroup.procs`` files of a job slot (for :data:`LIMIT_SHIM`).

        Parameters
        ----------
        slot : int
            The job slot (0 … jobs-1).

        Returns
        -------
        list of str
        """
        return [str(p) for p in self.slots[slot % len(self.slots)]]

    def release(self, wait: float = 2.0) -> None:
        """Remove the batch's groups, waiting up to `wait` s for their last processes to go.

        A process the memory cap killed may linger a moment (a sandbox's
        inner process, handed to PID 1 to be reaped); a group still busy
        after `wait` stays, and :func:`job_groups` removes it later.

        Parameters
        ----------
        wait : float, default 2.0
            Seconds to wait for busy groups.
        """
        deadline = time.monotonic() + wait
        for folder in self.folders:
            for slot in [*sorted(folder.glob("slot*")), folder]:
                while True:
                    try:
                        slot.rmdir()
                        break
                    except FileNotFoundError:
                        break
                    except OSError:
                        if time.monotonic() > deadline:
                            break
                        time.sleep(0.05)
        self.folders = []


def _own_cgroups() -> dict:
    """This process's control group per v1 controller (``""``: its v2 group)."""
    out = {}
    try:
        lines = Path("/proc/self/cgroup").read_text().splitlines()
    except OSError:
        return out
    for line in lines:
        parts = line.split(":", 2)
        if len(parts) != 3:
            continue
        if parts[1] == "":
            out[""] = parts[2]
        for name in parts[1].split(","):
            if name:
                out[name.removeprefix("name=")] = parts[2]
    return out


def _sweep(own: dict) -> None:
    """Remove the empty groups of batches that are gone (their grader's process id is not alive)."""
    for hierarchy in {CGROUP_FS / c / own[c].lstrip("/") for c in ("memory", "cpu") if c in own} | (
            {CGROUP_FS / own[""].lstrip("/")} if "" in own else set()):
        for folder in hierarchy.glob("flexjoint-*-*"):
            try:
                pid = int(folder.name.split("-")[1])
            except ValueError:
                continue
            if pid == os.getpid() or Path(f"/proc/{pid}").exists():
                continue
            JobGroups(1, [folder], []).release(wait=0)


def _write(path: Path, text: str) -> None:
    with open(path, "w") as fh:
        fh.write(text)


def job_groups(slots: int, limits: Limits) -> JobGroups | None:
    """Make one control group per job slot, inside this process's own groups.

    Each caps the memory of all its processes together at
    ``limits.memory_mb`` (v1: ``memory.limit_in_bytes`` and, with swap
    accounting, ``memory.memsw.limit_in_bytes``; v2: ``memory.max`` and
    ``memory.swap.max = 0``) -- kernel memory included, so files in a job's
    tmpfs count -- and gives it :data:`JOB_CPUS` CPU at most (v1
    ``cpu.cfs_quota_us``, v2 ``cpu.max``). The groups are made inside the
    grader's own, so they stay within whatever bounds the grader.

    Parameters
    ----------
    slots : int
        Job slots (``--jobs``).
    limits : Limits

    Returns
    -------
    JobGroups or None
        None when this is not root or the machine has no writable memory and
        cpu controllers (the per-process limits still hold).
    """
    if os.geteuid() != 0:
        return None
    own = _own_cgroups()
    _sweep(own)
    name = f"flexjoint-{os.getpid()}-{secrets.token_hex(4)}"
    cap = limits.memory_mb << 20
    groups = JobGroups(1, [], [[] for _ in range(slots)])
    try:
        memory, cpu = CGROUP_FS / "memory", CGROUP_FS / "cpu"
        if ((memory / "memory.limit_in_bytes").exists() and (cpu / "cpu.cfs_quota_us").exists()
                and "memory" in own and "cpu" in own):
            for hierarchy, files in (
                    (memory / own["memory"].lstrip("/"), {"memory.limit_in_bytes": cap,
                                                          "memory.memsw.limit_in_bytes": cap}),
                    (cpu / own["cpu"].lstrip("/"), {"cpu.cfs_period_us": _PERIOD_US,
                                                    "cpu.cfs_quota_us": JOB_CPUS * _PERIOD_US})):
                folder = hierarchy / name
                folder.mkdir()
                groups.folders.append(folder)
                for i in range(slots):
                    slot = folder / f"slot{i}"
                    slot.mkdir()
                    for key, value in files.items():
                        if key == "memory.memsw.limit_in_bytes" and not (slot / key).exists():
                            continue  # no swap accounting: nothing to swap past the cap
                        _write(slot / key, str(value))
                    groups.slots[i].append(slot / "cgroup.procs")
            return groups
        unified = CGROUP_FS / own.get("", "/").lstrip("/")
        wanted = {"memory", "cpu"}
        if "" not in own or not wanted <= set((CGROUP_FS / "cgroup.controllers").read_text()
                                              .split()):
            return None
        if not wanted <= set((unified / "cgroup.subtree_control").read_text().split()):
            return None  # not delegated here (a group with processes cannot enable them)
        folder = unified / name
        folder.mkdir()
        groups.version, groups.folders = 2, [folder]
        _write(folder / "cgroup.subtree_control", "+memory +cpu")
        for i in range(slots):
            slot = folder / f"slot{i}"
            slot.mkdir()
            _write(slot / "memory.max", str(cap))
            if (slot / "memory.swap.max").exists():
                _write(slot / "memory.swap.max", "0")
            _write(slot / "cpu.max", f"{JOB_CPUS * _PERIOD_US} {_PERIOD_US}")
            groups.slots[i].append(slot / "cgroup.procs")
        return groups
    except OSError:
        groups.release()
        return None


def _python_dirs() -> list[str]:
    """Folders the kernel's Python needs: installation, virtual environment, site-packages."""
    dirs = [sys.base_prefix, sys.prefix, sys.exec_prefix,
            str(Path(sys.executable).resolve().parent.parent)]
    dirs += [p for p in site.getsitepackages() if os.path.isdir(p)]
    out = []
    for d in sorted({os.path.realpath(d) for d in dirs} | {os.path.abspath(d) for d in dirs}):
        if os.path.isdir(d) and not any(d == o or d.startswith(o + os.sep) for o in out):
            out.append(d)
    return out


def _parents(path: str) -> list[str]:
    p, out = Path(path).parent, []
    while str(p) != p.root:
        out.insert(0, str(p))
        p = p.parent
    return out


@dataclass
class Sandbox:
    """How this batch's kernels are started.

    Attributes
    ----------
    mode : {"bwrap", "none"}
    limits : Limits
    bwrap : str or None
        The ``bwrap`` executable (mode ``bwrap``).
    warning : str or None
        One line for the instructor when isolation is missing.
    uids : list of int
        One user id per job slot (``bwrap`` run by root), else empty; claimed
        for this batch alone (:func:`claim_uids`).
    claim : UidClaim or None
        The claim that holds `uids` (released by :meth:`release`).
    groups : JobGroups or None
        The batch's control groups, one per job slot (root with cgroups), else None.
    """

    mode: str
    limits: Limits
    bwrap: str | None = None
    warning: str | None = None
    uids: list = field(default_factory=list)
    claim: UidClaim | None = field(default=None, repr=False)
    groups: JobGroups | None = field(default=None, repr=False)

    def release(self) -> None:
        """Give back the batch's user ids (:func:`claim_uids`) and remove its control groups."""
        if self.claim is not None:
            self.claim.release()
        if self.groups is not None:
            self.groups.release()

    def environment(self, snapshot: Path, home: str, tmp: str) -> dict:
        """The kernel's whole environment: an allow-list, nothing taken from ``os.environ``.

        Parameters
        ----------
        snapshot : Path
            Folder holding the frozen ``flexjoint`` package (put on ``PYTHONPATH``).
        home, tmp : str
            The kernel's home and temporary folders.

        Returns
        -------
        dict
        """
        bindir = str(Path(sys.executable).parent)
        return {
            "PATH": os.pathsep.join([bindir, "/usr/local/bin", "/usr/bin", "/bin"]),
            "HOME": home, "TMPDIR": tmp, "LANG": "C.UTF-8", "LC_ALL": "C.UTF-8",
            "PYTHONPATH": str(snapshot), "PYTHONNOUSERSITE": "1", "PYTHONDONTWRITEBYTECODE": "1",
            "MPLBACKEND": "Agg", "MPLCONFIGDIR": f"{home}/.matplotlib",
            "IPYTHONDIR": f"{home}/.ipython", "JUPYTER_CONFIG_DIR": f"{home}/.jupyter",
            "JUPYTER_DATA_DIR": f"{home}/.jupyter-data",
            "JUPYTER_RUNTIME_DIR": f"{home}/.jupyter-runtime",
            "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
            "PYDEVD_DISABLE_FILE_VALIDATION": "1",
        }

    @property
    def warm(self) -> bool:
        """Whether job slots can keep a warm kernel server (:meth:`zygote_command`): bwrap as root."""
        return self.mode == "bwrap" and bool(self.uids)

    def zygote_command(self, slotdir: Path, snapshot: Path, slot: int = 0) -> tuple[list, dict, str]:
        """The command, environment and folder of a job slot's warm kernel server.

        The same sandbox as :meth:`kernel_command`'s (``slotdir/ipc`` is the
        folder of the job's sockets), but the process inside is
        ``grading/_zygote.py`` of the frozen copy, as root in the sandbox with
        :data:`ZYGOTE_CAPS` only: each kernel it forks gets namespaces of its
        own and then the slot's user id, no capabilities and ``no_new_privs``
        before any student code runs. ``{control}`` in the command stands for
        the number of its control socket.

        Parameters
        ----------
        slotdir : Path
            The slot's private folder on the grader's side.
        snapshot : Path
            Folder holding the frozen ``flexjoint`` package.
        slot : int
            The job slot (0 … jobs-1).

        Returns
        -------
        (list of str, dict, str)
        """
        uid = self.uids[slot % len(self.uids)]
        command = [sys.executable, str(snapshot / "flexjoint" / "grading" / "_zygote.py"),
                   "{control}", str(uid), str(self.limits.tmp_mb), str(self.limits.scratch_mb)]
        return self.kernel_command(slotdir, snapshot, slot, command=command, zygote=True)

    def kernel_command(self, job: Path, snapshot: Path, slot: int = 0,
                       command: list | None = None, zygote: bool = False) -> tuple[list, dict, str]:
        """The command, environment and working directory of one job's kernel.

        Parameters
        ----------
        job : Path
            The job's private folder on the grader's side; its ``ipc``
            subfolder holds the connection file and the kernel's sockets.
        snapshot : Path
            Folder holding the frozen ``flexjoint`` package.
        slot : int
            The job slot (0 … jobs-1): which user id the kernel runs as.
        command : list of str, optional
            What to run in the sandbox; by default the IPython kernel.
        zygote : bool, default False
            Run `command` as root in the sandbox with :data:`ZYGOTE_CAPS`
            (:meth:`zygote_command`), not as the slot's user.

        Returns
        -------
        (list of str, dict, str)
            ``argv`` (with ``{connection_file}`` where jupyter_client puts
            the connection file), ``env`` and ``cwd`` for launching it.
        """
        python = sys.executable
        kernel = command or [python, "-m", "ipykernel_launcher", "-f", "{connection_file}"]
        if self.mode == "none":
            scratch = job / "scratch"
            env = self.environment(snapshot, str(scratch), str(job / "tmp"))
            rl = self._shim(slot, _user_tasks(os.getuid()) + self.limits.processes)
            return ([python, "-I", "-S", "-c", LIMIT_SHIM, json.dumps(rl), *kernel],
                    env, str(scratch))
        mib = 1 << 20
        args = [self.bwrap, "--unshare-ipc", "--unshare-pid", "--unshare-net", "--unshare-uts",
                "--unshare-cgroup-try", "--die-with-parent", "--new-session",
                "--unsetenv", "JPY_PARENT_PID", "--hostname", "grader"]
        system = []
        for d in SYSTEM_DIRS:
            if os.path.islink(d):
                args += ["--symlink", os.readlink(d), d]
            elif os.path.isdir(d):
                args += ["--ro-bind", d, d]
                system.append(d)
        args += ["--dev", "/dev", "--proc", "/proc",
                 "--perms", "1777", "--size", str(self.limits.tmp_mb * mib), "--tmpfs", "/tmp",
                 "--perms", "1777", "--size", str(self.limits.scratch_mb * mib),
                 "--tmpfs", "/scratch"]
        made = {"/", "/tmp", *system}
        ipc = str(job / "ipc")
        for d in [*_python_dirs(), str(snapshot), ipc]:
            if any(d == s or d.startswith(s + os.sep) for s in system):
                continue  # already there, read-only
            for parent in _parents(d):
                if parent not in made:
                    made.add(parent)
                    args += ["--perms", "0755", "--dir", parent]
            args += ["--bind" if d == ipc else "--ro-bind", d, d]
        args += ["--chdir", "/scratch"]
        nproc = None
        if zygote:  # root inside, with only what it needs to wall in and drop each job's kernel
            for cap in ZYGOTE_CAPS:
                args += ["--cap-add", cap]
            args += ["--"]
        elif self.uids:
            uid = self.uids[slot % len(self.uids)]
            args += ["--cap-add", "CAP_SETUID", "--cap-add", "CAP_SETGID", "--",
                     "setpriv", f"--reuid={uid}", f"--regid={uid}", "--clear-groups",
                     "--inh-caps=-all", "--bounding-set=-all", "--no-new-privs", "--"]
        else:
            args += ["--"]
            nproc = _user_tasks(os.getuid()) + self.limits.processes
        rl = self._shim(slot, nproc)
        argv = [python, "-I", "-S", "-c", LIMIT_SHIM, json.dumps(rl), *args, *kernel]
        return argv, self.environment(snapshot, "/tmp", "/tmp"), str(job)

    def _shim(self, slot: int, nproc: int | None) -> dict:
        """What :data:`LIMIT_SHIM` applies: the job slot's control groups and the limits."""
        spec = self.limits.rlimits(nproc)
        if self.groups is not None:
            spec["cgroup.procs"] = self.groups.procs(slot)
        return spec

    def prepare_job(self, job: Path, slot: int = 0) -> int | None:
        """Make a job's folders on the grader's side.

        Parameters
        ----------
        job : Path
            An empty folder, private to the grader.
        slot : int
            The job slot (which user id the kernel runs as).

        Returns
        -------
        int or None
            The user id the kernel runs as, when it is not the grader's own;
            the worker hands that user the ``ipc`` folder while the kernel
            starts, and takes it back once its sockets exist.
        """
        (job / "ipc").mkdir(mode=0o700)
        if self.mode == "none":
            (job / "scratch").mkdir(mode=0o700)
            (job / "tmp").mkdir(mode=0o700)
            return None
        if not self.uids:
            return None
        uid = self.uids[slot % len(self.uids)]
        os.chmod(job, 0o711)  # the kernel's user may pass through, not list
        os.chown(job / "ipc", uid, uid)
        return uid


def _probe(box: Sandbox, rundir: Path, snapshot: Path) -> str | None:
    """Start Python inside the sandbox once; None when it works, else the reason."""
    job = Path(rundir) / "probe"
    job.mkdir()
    box.prepare_job(job)
    argv, env, cwd = box.kernel_command(
        job, snapshot, command=[sys.executable, "-c", "import ipykernel_launcher, flexjoint"])
    try:
        r = subprocess.run(argv, env=env, cwd=cwd, stdin=subprocess.DEVNULL,
                           capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return str(exc)
    finally:
        shutil.rmtree(job, ignore_errors=True)
    if r.returncode:
        lines = (r.stderr or r.stdout).strip().splitlines()
        return lines[-1] if lines else f"exit status {r.returncode}"
    return None


def resolve(mode: str, limits: Limits, rundir: Path, snapshot: Path, jobs: int = 1) -> Sandbox:
    """The sandbox for this batch, checked by starting Python inside it once.

    Parameters
    ----------
    mode : {"auto", "bwrap", "none"}
        ``--sandbox``.
    limits : Limits
    rundir : Path
        The grader's private folder for this batch.
    snapshot : Path
        Folder holding the frozen ``flexjoint`` package.
    jobs : int
        Job slots (one user id each when run by root).

    Returns
    -------
    Sandbox

    Raises
    ------
    SandboxError
        ``bwrap`` was asked for and is missing or does not work here, or the
        limits cannot be applied.
    """
    if mode not in MODES:
        raise SandboxError(f"--sandbox must be one of {', '.join(MODES)}, got {mode!r}")
    not_isolated = ("student code runs as you, can read and change your files, use the "
                    "network and see other processes")
    if mode in ("auto", "bwrap"):
        path = shutil.which("bwrap")
        if path is None:
            if mode == "bwrap":
                raise SandboxError("--sandbox bwrap: bwrap is not on the PATH (Debian/Ubuntu: "
                                   "apt-get install bubblewrap)")
            box = Sandbox("none", limits, warning=(
                "warning: bwrap (bubblewrap) not found, grading without a sandbox: "
                f"{not_isolated}; only memory, process, file-size and CPU limits apply"))
        else:
            root = os.geteuid() == 0 and shutil.which("setpriv") is not None
            claim = claim_uids(jobs) if root else None
            box = Sandbox("bwrap", limits, bwrap=path, uids=claim.uids if claim else [],
                          claim=claim, groups=job_groups(jobs, limits))
            problem = _probe(box, rundir, snapshot)
            if problem is None:
                return box
            box.release()
            if mode == "bwrap":
                raise SandboxError(f"--sandbox bwrap: bwrap does not work here ({problem[:160]})")
            box = Sandbox("none", limits, warning=(
                f"warning: bwrap does not work here ({problem[:120]}), grading without a "
                f"sandbox: {not_isolated}; only memory, process, file-size and CPU limits apply"))
    else:
        box = Sandbox("none", limits, warning=(
            f"warning: --sandbox none: {not_isolated}; only memory, process, file-size and "
            "CPU limits apply"))
    box.groups = job_groups(jobs, limits)
    problem = _probe(box, rundir, snapshot)
    if problem is not None:
        box.release()
        raise SandboxError(f"cannot start a kernel with the limits ({problem[:160]})")
    return box
