"""The warm kernel server of one job slot: imports once, forks a fresh, walled-in kernel per job.

The grader starts ``python grading/_zygote.py FD UID TMP_MB SCRATCH_MB`` from its
frozen copy of the package, inside the slot's bubblewrap sandbox, as root in
that sandbox with ``CAP_SYS_ADMIN``, ``CAP_SETUID``, ``CAP_SETGID`` and
``CAP_SETPCAP`` only (see :meth:`flexjoint.grading.sandbox.Sandbox.zygote_command`).
It imports what every kernel imports -- ipykernel, IPython, numpy,
the frozen ``flexjoint`` -- once, and never runs a student's code
itself. Per job it forks a kernel that starts from this pristine memory and,
before any of the notebook runs, is walled off from everything the jobs
before and after it could touch:

* new mount, PID, IPC, network and UTS namespaces: a fresh, empty ``/tmp``
  and ``/scratch`` (tmpfs, sized as the slot's), a fresh ``/proc`` that shows
  only the job's own processes, no SysV/POSIX IPC or loopback of another job;
* the job's process tree has its own init (the job leader, PID 1 of the new
  PID namespace): when the kernel ends, or the grader kills the job, every
  process the notebook started dies with it -- the kernel guarantees it;
* the slot's user id (never root), no capabilities (bounding set emptied),
  ``no_new_privs``, so the walls cannot be taken down from inside;
* every inherited file descriptor closed (the control socket included),
  the random generators reseeded, the working folder ``/scratch``.

The job slot's limits (address space, CPU seconds, processes, file size,
open files; the control group) are inherited from the sandbox; a forked
process starts with no CPU time used. This file imports nothing from
``flexjoint`` at start: the control protocol works before anything is warm.

Protocol (JSON lines on the socket ``FD``, to the slot's worker server):
``{"ready": ...}`` once warm; then per job ``{"op": "spawn", "job": ID,
"connection_file": PATH}`` -> ``{"job": ID, "pid": N}`` and, when its kernel
has ended, ``{"job": ID, "exit": CODE}`` (negative: killed by that signal);
``{"op": "kill", "job": ID}`` ends a job at once (``exit`` follows); a spawn
first ends any job still running. End of input ends the server and its job.
"""

import ctypes
import json
import os
import re
import select
import signal
import sys

#: Modules every kernel imports (a sheet's setup cell and the grader's cells included).
#: (Not matplotlib: only a sheet with a figure question needs it, and what a kernel has
#: imported counts against its address-space limit, ``--memory``, as in a kernel started for
#: the job.)
WARM = ("ipykernel.kernelapp", "ipykernel.ipkernel", "ipykernel.zmqshell", "ipykernel.debugger",
        "IPython", "IPython.core.debugger", "IPython.core.completerlib",
        "IPython.extensions.storemagic", "numpy", "flexjoint", "flexjoint.checks")

CLONE_NEWNS, CLONE_NEWUTS, CLONE_NEWIPC = 0x00020000, 0x04000000, 0x08000000
CLONE_NEWPID, CLONE_NEWNET = 0x20000000, 0x40000000
MS_RDONLY, MS_NOSUID, MS_NODEV, MS_NOEXEC, MS_REMOUNT = 1, 2, 4, 8, 32
MS_BIND, MS_REC, MS_PRIVATE = 4096, 0x4000, 1 << 18
PR_SET_DUMPABLE, PR_CAPBSET_DROP = 4, 24
PR_SET_CHILD_SUBREAPER, PR_SET_NO_NEW_PRIVS = 36, 38

_libc = ctypes.CDLL(None, use_errno=True)


def _check(result, what):
    if result != 0:
        err = ctypes.get_errno()
        raise OSError(err, f"{what}: {os.strerror(err)}")


def _prctl(option, arg):
    _check(_libc.prctl(option, ctypes.c_ulong(arg), 0, 0, 0), f"prctl {option}")


def _mount(source, target, kind, flags, data=None):
    _check(_libc.mount(source.encode(), target.encode(), kind.encode() if kind else None,
                       ctypes.c_ulong(flags), data.encode() if data else None),
           f"mount {target}")


def _quiet_stdio():
    null = os.open("/dev/null", os.O_RDWR)
    for fd in (0, 1, 2):
        os.dup2(null, fd)
    os.closerange(3, 1 << 16)  # the control socket and anything else inherited


def _mounts_under(folders):
    """The sandbox's mounts inside `folders` (the frozen package, the sockets' folder, ...):
    [(path, read-only)], outermost first."""
    out = []
    with open("/proc/self/mountinfo") as fh:
        for line in fh:
            fields = line.split()
            path = re.sub(r"\\([0-7]{3})", lambda m: chr(int(m.group(1), 8)), fields[4])
            if any(path.startswith(f + "/") for f in folders):
                out.append((path, "ro" in fields[5].split(",")))
    return sorted(set(out), key=lambda m: m[0].count("/"))


def _walls(tmp_mb, scratch_mb):
    """In PID 1 of the job's namespaces: private mounts, fresh /tmp, /scratch and /proc.

    What the sandbox binds inside ``/tmp`` (the frozen package, the sockets'
    folder: the grader's batch folder lives there) is bound again, at the
    same place and as read-only as before, on the fresh ``/tmp``.
    """
    _mount("none", "/", None, MS_REC | MS_PRIVATE)
    keep = [(path, ro, os.open(path, os.O_PATH | os.O_DIRECTORY))
            for path, ro in _mounts_under(("/tmp", "/scratch"))]
    _mount("tmpfs", "/tmp", "tmpfs", MS_NOSUID | MS_NODEV, f"size={tmp_mb}m,mode=1777")
    _mount("tmpfs", "/scratch", "tmpfs", MS_NOSUID | MS_NODEV, f"size={scratch_mb}m,mode=1777")
    for path, ro, fd in keep:
        os.makedirs(path, mode=0o755, exist_ok=True)
        _mount(f"/proc/self/fd/{fd}", path, None, MS_BIND)
        if ro:
            _mount("none", path, None, MS_REMOUNT | MS_BIND | MS_RDONLY | MS_NOSUID | MS_NODEV)
        os.close(fd)
    _mount("proc", "/proc", "proc", MS_NOSUID | MS_NODEV | MS_NOEXEC)


def _drop(uid):
    """Become `uid` for good: no capabilities (bounding set too), no new privileges."""
    for cap in range(64):
        if _libc.prctl(PR_CAPBSET_DROP, ctypes.c_ulong(cap), 0, 0, 0) != 0:
            if ctypes.get_errno() == 22:  # EINVAL: past the last capability
                break
            raise OSError(ctypes.get_errno(), "capbset")
    os.setgroups([])
    os.setresgid(uid, uid, uid)
    os.setresuid(uid, uid, uid)  # clears the permitted and effective capabilities
    header = (ctypes.c_uint32 * 2)(0x20080522, 0)  # _LINUX_CAPABILITY_VERSION_3, this process
    data = (ctypes.c_uint32 * 6)()  # effective, permitted, inheritable (x2): none
    _check(_libc.capset(header, data), "capset")  # the inheritable ones too
    _prctl(PR_SET_NO_NEW_PRIVS, 1)
    _prctl(PR_SET_DUMPABLE, 1)  # as after an exec: its own /proc/self is its own


def _kernel(connection_file, uid):
    """The job's kernel process (PID 2 of its namespace): drop privileges, reseed, run ipykernel."""
    _drop(uid)
    os.chdir("/scratch")
    import random

    random.seed()
    if "numpy" in sys.modules:
        sys.modules["numpy"].random.seed()
    from ipykernel import kernelapp

    # history in memory, as a kernel started for the job ends up with in the sandbox (no
    # SQLite file, no saving thread)
    sys.argv = [kernelapp.__file__, "-f", connection_file, "--HistoryManager.hist_file=:memory:"]
    kernelapp.launch_new_instance()


def _job_init(connection_file, uid, tmp_mb, scratch_mb):
    """PID 1 of the job: build its walls, start the kernel, reap everything, exit as the kernel did."""
    _walls(tmp_mb, scratch_mb)
    kernel = os.fork()
    if kernel == 0:
        try:
            _kernel(connection_file, uid)
            os._exit(0)
        except BaseException:
            os._exit(70)
    _prctl(PR_SET_DUMPABLE, 0)

    def forward(signum, _frame):
        try:
            os.kill(kernel, signum)
        except OSError:
            pass

    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(sig, forward)
    while True:
        try:
            pid, status = os.wait()
        except ChildProcessError:
            os._exit(70)
        except InterruptedError:
            continue
        if pid == kernel:
            os._exit(os.WEXITSTATUS(status) if os.WIFEXITED(status) else 128 + os.WTERMSIG(status))


def _spawn(connection_file, uid, tmp_mb, scratch_mb):
    """Fork the job leader; returns the pid (in this sandbox) of the job's PID 1."""
    r, w = os.pipe()
    leader = os.fork()
    if leader == 0:
        try:
            os.close(r)
            _check(_libc.unshare(CLONE_NEWNS | CLONE_NEWPID | CLONE_NEWIPC | CLONE_NEWNET
                                 | CLONE_NEWUTS), "unshare")
            init = os.fork()
            if init == 0:
                os.close(w)
                try:
                    _quiet_stdio()
                    _job_init(connection_file, uid, tmp_mb, scratch_mb)
                finally:
                    os._exit(70)
            os.write(w, str(init).encode())
        finally:
            os._exit(0)
    os.close(w)
    with os.fdopen(r, "rb") as fh:
        text = fh.read()
    os.waitpid(leader, 0)
    return int(text) if text.strip().isdigit() else None


class Server:
    """The control loop: one job at a time."""

    def __init__(self, sock, uid, tmp_mb, scratch_mb):
        self.sock, self.uid, self.tmp_mb, self.scratch_mb = sock, uid, tmp_mb, scratch_mb
        self.job = self.pid = None
        self.buf = b""

    def send(self, obj):
        self.sock.sendall(json.dumps(obj).encode() + b"\n")

    def end_job(self):
        if self.pid is not None:
            try:
                os.kill(self.pid, signal.SIGKILL)
            except OSError:
                pass
            self.reap(block=True)

    def reap(self, block=False):
        while self.pid is not None:
            try:
                pid, status = os.waitpid(-1, 0 if block else os.WNOHANG)
            except ChildProcessError:
                pid, status = self.pid, 0
            if pid == 0:
                return
            if pid == self.pid:
                self.send({"job": self.job, "exit": os.waitstatus_to_exitcode(status)})
                self.job = self.pid = None

    def handle(self, msg):
        op = msg.get("op")
        if op == "spawn":
            self.end_job()
            self.job = msg.get("job")
            self.pid = _spawn(str(msg["connection_file"]), self.uid, self.tmp_mb, self.scratch_mb)
            self.send({"job": self.job, "pid": self.pid})
            if self.pid is None:
                self.send({"job": self.job, "exit": 70})
                self.job = None
        elif op == "kill" and msg.get("job") == self.job:
            self.end_job()
        elif op == "signal" and msg.get("job") == self.job and self.pid is not None:
            try:
                os.kill(self.pid, int(msg.get("sig", signal.SIGTERM)))
            except OSError:
                pass

    def loop(self):
        while True:
            ready, _, _ = select.select([self.sock], [], [], 0.05)
            self.reap()
            if not ready:
                continue
            data = self.sock.recv(1 << 16)
            if not data:
                self.end_job()
                return
            self.buf += data
            while b"\n" in self.buf:
                line, self.buf = self.buf.split(b"\n", 1)
                try:
                    msg = json.loads(line)
                except ValueError:
                    continue
                if isinstance(msg, dict):
                    self.handle(msg)


def _shared_writable():
    """Writable shared mappings of this process (a fork would share them: must be none)."""
    with open("/proc/self/maps") as fh:
        return [line.strip() for line in fh if line.split()[1:2] and line.split()[1][1] == "w"
                and line.split()[1][3] == "s"]


def main():
    import socket

    if sys.path and sys.path[0] == os.path.dirname(os.path.abspath(__file__)):
        sys.path.pop(0)  # as a kernel's sys.path: no folder of the grader's
    control, uid, tmp_mb, scratch_mb = (int(a) for a in sys.argv[1:5])
    sock = socket.socket(fileno=control)
    _prctl(PR_SET_CHILD_SUBREAPER, 1)
    _prctl(PR_SET_DUMPABLE, 0)
    failed = []
    for name in WARM:
        try:
            __import__(name)
        except Exception as exc:  # the kernel imports it itself, later
            failed.append(f"{name}: {type(exc).__name__}")
    threads = len(os.listdir("/proc/self/task"))
    if threads != 1:  # a fork copies only the thread that forks: the kernel would miss the rest
        sock.sendall(json.dumps({"error": f"{threads} threads after the imports"}).encode() + b"\n")
        return 1
    shared = _shared_writable()
    if shared:
        sock.sendall(json.dumps({"error": f"writable shared memory after the imports: "
                                          f"{shared[0][:80]}"}).encode() + b"\n")
        return 1
    sock.sendall(json.dumps({"ready": True, "failed": failed}).encode() + b"\n")
    Server(sock, uid, tmp_mb, scratch_mb).loop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
