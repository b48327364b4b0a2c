"""The grading worker: run one submission in a fresh (sandboxed) kernel, print one JSON result.

(About 650 lines: this is the standalone worker, which imports nothing from
``flexjoint``, so its notebook clients, the forked kernel and the job loop cannot live in
other modules of the package.)

The grader starts ``python -I grading/_worker.py`` from its frozen copy of the
package, writes the job (JSON) to the worker's stdin and reads one JSON line
from its stdout. This file imports nothing from ``flexjoint``: everything it
needs -- the kernel command and environment made by
:mod:`flexjoint.grading.sandbox`, the notebook's code cells, the grader's own cells
-- comes in the job, so a submission cannot change how a later one is run.

What it keeps of the notebook's output is bounded: errors (name and a short
message), the byte count of everything else, and the grader's own payload
lines; messages over :data:`MAX_MESSAGE` bytes are dropped by ZeroMQ itself.
A kernel that dies is restarted without the cell that killed it (or without
the function call that killed it), so the answers before it still count.

The kernel must run only what this worker sends. Its sockets and connection
file are on the grader's machine, so another program there (e.g. a kernel of
another batch graded without the sandbox) could connect and run code in it;
the worker notices (:meth:`Job._watch`, :meth:`Job._run_cell`) and the result's
``foreign`` lists what it saw, so the grader does not score that run.
"""

import asyncio
import ctypes
import json
import os
import resource
import signal
import subprocess
import sys
import time

MAX_MESSAGE = 32 << 20  # bytes: a larger kernel message is dropped unread
WORKER_MEMORY = 4 << 30  # bytes of address space for this process (a backstop)
STARTUP_TIMEOUT = 60  # s for a kernel to answer its first request
MAX_ATTEMPTS = 3  # kernels started for one submission at most


def _parse(text):
    try:
        return json.loads(text)
    except (ValueError, RecursionError):
        return None


def _light_imports():
    """Skip jsonschema's IRI format checker (slow to import, unused for notebooks)."""
    sys.modules.setdefault("rfc3987_syntax", None)


class _Stop(Exception):
    """The kernel died; ``where`` says during which step."""

    def __init__(self, where):
        super().__init__(where)
        self.where = where


def _client_class():
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionComplete

    class BoundedClient(NotebookClient):
        """Keeps errors and the grader's payload lines; counts the rest."""

        def __init__(self, *args, token="", payload_cap=1 << 20, **kw):
            super().__init__(*args, **kw)
            self.token, self.payload_cap = token, payload_cap
            self.output_bytes = 0
            self.grader_cell = False
            self.payload = []  # token lines of the current grader cell
            self.payload_bytes = 0
            self.comm_open_handlers = {}
            self.sent = 0  # execute requests this client sent to the current kernel
            self.counted = None  # the execution count the kernel gave the current cell
            self.on_cell_execute = self._sending

        def _sending(self, **_):  # nbclient's hook, called just before each execute request
            self.sent += 1

        def process_message(self, msg, cell, cell_index):
            kind = msg.get("msg_type")
            content = msg.get("content") or {}
            if kind == "status":
                if content.get("execution_state") == "idle":
                    cell["done"] = True  # this cell's output reader stops here
                    raise CellExecutionComplete()
                return None
            if kind == "execute_input":
                count = content.get("execution_count")
                self.counted = count if type(count) is int else None
                return None
            if kind == "error":
                text = f"{str(content.get('ename'))[:60]}: {str(content.get('evalue'))[:200]}"
                if len(cell.outputs) < 20:
                    cell.outputs.append({"output_type": "error", "text": text})
                return None
            if kind == "stream":
                text = content.get("text")
                text = text if isinstance(text, str) else ""
                self.output_bytes += len(text)
                if self.grader_cell and content.get("name") == "stdout":
                    for line in text.splitlines():
                        if line.startswith(self.token):
                            self.payload_bytes += len(line)
                            if self.payload_bytes <= self.payload_cap:
                                self.payload.append(line[len(self.token):])
                return None
            if kind in ("display_data", "execute_result", "update_display_data"):
                data = content.get("data")
                if isinstance(data, dict):
                    self.output_bytes += sum(len(str(v)) for v in data.values())
            return None

    return BoundedClient


def _quick_client_class():
    """jupyter_client's kernel client, without the 0.2 s pause after the kernel is ready.

    ``wait_for_ready`` ends by reading IOPub until it has been quiet for 0.2 s,
    to drop the messages of the startup requests. The cells run next read only
    the messages whose parent is their own request, so a short pause does.
    """
    from jupyter_client.asynchronous import AsyncKernelClient

    class QuickClient(AsyncKernelClient):
        async def _async_wait_for_ready(self, timeout=None):
            end = time.monotonic() + (float("inf") if timeout is None else timeout)
            while True:
                self.kernel_info()
                try:
                    msg = await self.shell_channel.get_msg(timeout=1)
                except Exception:  # queue.Empty: not yet
                    msg = None
                if isinstance(msg, dict) and msg.get("msg_type") == "kernel_info_reply":
                    try:  # its IOPub status shows IOPub is connected
                        await self.iopub_channel.get_msg(timeout=0.2)
                    except Exception:
                        pass
                    else:
                        self._handle_kernel_info_reply(msg)
                        break
                if not await self._async_is_alive():
                    raise RuntimeError("Kernel died before replying to kernel_info")
                if time.monotonic() > end:
                    raise RuntimeError(f"Kernel didn't respond in {timeout:.0f} seconds")
            while True:
                try:
                    await self.iopub_channel.get_msg(timeout=0.02)
                except Exception:
                    break

    return QuickClient


def _subreaper():
    """Adopt orphaned descendants (sandbox none), so none outlives the job."""
    try:
        ctypes.CDLL(None).prctl(36, 1, 0, 0, 0)  # PR_SET_CHILD_SUBREAPER
    except (OSError, AttributeError):
        pass


def _kill_descendants():
    me = os.getpid()
    for _ in range(3):
        children = []
        for task in os.listdir("/proc"):
            if not task.isdigit():
                continue
            try:
                with open(f"/proc/{task}/stat") as fh:
                    ppid = int(fh.read().rsplit(")", 1)[1].split()[1])
            except (OSError, ValueError, IndexError):
                continue
            if ppid == me:
                children.append(int(task))
        if not children:
            return
        for pid in children:
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
        for pid in children:
            try:
                os.waitpid(pid, 0)
            except OSError:
                pass


class Job:
    """One submission: its cells, the kernel to run them in, the grader's cells."""

    def __init__(self, spec, zygote=None):
        self.spec = spec
        self.zygote = zygote  # the slot's warm kernel server (a socket), or None: start kernels
        self.cells = spec["cells"]  # [[notebook cell number, source], ...]
        self.n_cells = spec["n_cells"]
        self.token = spec["token"]
        self.output_bytes = 0
        self.foreign = set()  # what showed that another program ran requests in the kernel
        self.miscounted = False

    def _foreign(self, what):
        if len(self.foreign) < 8:
            self.foreign.add(str(what)[:80])

    def _watch(self, client):
        """Note every kernel message that answers a request from another client session.

        The kernel publishes its status (and any output) for each request it
        handles, with that request's header as parent: one that is not this
        worker's session came from another program.
        """
        channel, own = client.kc.iopub_channel, client.kc.session.session
        get = channel.get_msg

        async def get_msg(*args, **kwargs):
            msg = await get(*args, **kwargs)
            parent = msg.get("parent_header") if isinstance(msg, dict) else None
            if isinstance(parent, dict) and parent.get("session") not in (None, "", own):
                self._foreign(f"{str(parent.get('msg_type'))[:40]} from another client")
            return msg

        channel.get_msg = get_msg

    # -- one kernel ------------------------------------------------------------------
    def _kernel(self, attempt):
        import zmq.asyncio
        from jupyter_client.kernelspec import KernelSpec
        from jupyter_client.manager import AsyncKernelManager

        k = self.spec["kernel"]
        ipc = os.path.join(k["job"], "ipc")
        uid = self.spec.get("kernel_uid")
        if uid is not None:  # the kernel's user makes its sockets here
            os.chown(ipc, uid, uid)
            os.chmod(ipc, 0o700)

        zygote = self.zygote

        class Manager(AsyncKernelManager):
            def format_kernel_cmd(self, extra_arguments=None):
                if uid is not None:  # the kernel's user may read it, not change it
                    os.chmod(self.connection_file, 0o644)
                return super().format_kernel_cmd(extra_arguments)

            async def _async_launch_kernel(self, kernel_cmd, **kw):
                if zygote is None:
                    return await super()._async_launch_kernel(kernel_cmd, **kw)
                # the slot's warm kernel server forks it (see _zygote.py); nothing is executed
                kernel = ForkedKernel(zygote, f"{os.getpid()}-{attempt}")
                kernel.spawn(self.connection_file)
                prov = self.provisioner
                prov.process, prov.pid, prov.pgid, prov.cwd = kernel, kernel.pid, None, k["cwd"]
                self._reconcile_connection_info(prov.connection_info)

        context = self.context = zmq.asyncio.Context()
        context.setsockopt(zmq.MAXMSGSIZE, MAX_MESSAGE)
        name = f"{k.get('name', '')}{attempt}"  # a warm slot's jobs share its folder
        km = Manager(transport="ipc", ip=os.path.join(ipc, f"k{name}"),
                     connection_file=os.path.join(ipc, f"kernel{name}.json"), context=context)
        km._kernel_spec = KernelSpec(argv=k["argv"], display_name="grader", language="python",
                                     interrupt_mode="message")
        km.client_factory = _quick_client_class()
        return km

    def _interrupt(self, client, cell, wait=5.0):
        """Interrupt the kernel and let nbclient finish reading the interrupted `cell`."""
        from jupyter_core.utils import run_sync

        try:
            run_sync(client.km.interrupt_kernel)()
        except Exception:  # a dead kernel: the next cell reports it
            return
        # nbclient leaves a timed-out cell's output reader running, and until it has seen
        # that cell end it would swallow the next cell's output: wait for it.
        end = time.monotonic() + wait
        while time.monotonic() < end and not cell.get("done"):
            run_sync(asyncio.sleep)(0.05)

    def _run_cell(self, client, source, timeout, grader=False):
        """Execute one cell; returns (outputs, timed_out). Raises _Stop if the kernel died."""
        import nbformat
        from nbclient.exceptions import CellTimeoutError, DeadKernelError

        # a code cell as nbformat.v4.new_code_cell makes it, without validating it against
        # the notebook schema (jsonschema, ~3 ms a cell): the worker made it itself
        cell = nbformat.from_dict({"cell_type": "code", "metadata": {}, "execution_count": None,
                                   "source": source, "outputs": []})
        client.grader_cell, client.payload, client.payload_bytes = grader, [], 0
        client.counted = None
        client.timeout = max(1, int(timeout + 0.999))
        client.nb.cells.append(cell)
        try:
            client.execute_cell(cell, len(client.nb.cells) - 1)
            return cell, False
        except CellTimeoutError:
            return cell, True
        except DeadKernelError:
            raise _Stop("dead") from None
        finally:
            client.grader_cell = False
            # The kernel counts every execute request, whoever sent it (also one sent while it
            # started, whose messages nobody here read): more than this worker sent is another's.
            # (Fewer is no sign of one: a cell interrupted at its very end may not be counted.)
            if client.counted is not None and client.counted > client.sent and not self.miscounted:
                self.miscounted = True
                self._foreign(f"the kernel counted {client.counted} cells, the grader sent "
                              f"{client.sent}")

    def attempt(self, number, last_cell=None, skip_calls=()):
        """Run the notebook (cells before `last_cell`) and the grader's cells in one kernel."""
        import nbformat
        from jupyter_core.utils import run_sync

        spec = self.spec
        result = {"status": "ok", "values": None, "calls": {}, "cell_errors": []}
        nb = nbformat.v4.new_notebook()
        client = _client_class()(nb, km=self._kernel(number), timeout=spec["timeout"],
                                 allow_errors=True, record_timing=False,
                                 interrupt_on_timeout=False, store_widget_state=False,
                                 startup_timeout=STARTUP_TIMEOUT, token=self.token,
                                 payload_cap=spec["payload_cap"])
        k = spec["kernel"]
        step = ("start", None)
        try:
            with client.setup_kernel(env=k["env"], cwd=k["cwd"], stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL):
                if spec.get("kernel_uid") is not None:  # the sockets exist: no new files there
                    ipc = os.path.join(k["job"], "ipc")
                    os.chown(ipc, os.getuid(), os.getgid())
                    os.chmod(ipc, 0o755)
                self._watch(client)
                deadline = time.monotonic() + spec["timeout"]
                stopped = False
                for number_, source in self.cells:
                    if last_cell is not None and number_ >= last_cell:
                        break
                    left = deadline - time.monotonic()
                    if left <= 0:
                        result["status"] = "timeout"
                        result["stopped"] = {"cell": number_, "started": False}
                        stopped = True
                        break
                    step = ("cell", number_)
                    cell, timed_out = self._run_cell(client, source, left)
                    result["cell_errors"] += [{"cell": number_, "error": o["text"]}
                                              for o in cell.outputs
                                              if o.get("output_type") == "error"]
                    if timed_out:
                        result["status"] = "timeout"
                        result["stopped"] = {"cell": number_, "started": True}
                        stopped = True
                        self._interrupt(client, cell)
                        break
                step = ("values", None)
                cell, timed_out = self._run_cell(client, spec["values_cell"],
                                                 spec["grader_cell_timeout"], grader=True)
                if timed_out:
                    if stopped:
                        result["ignored_interrupt"] = True
                    else:
                        result["status"] = ("error: reading the answers took longer than "
                                            f"{spec['grader_cell_timeout']} s")
                    return result
                values = _parse(client.payload[-1]) if client.payload else None
                if not isinstance(values, dict):
                    result["status"] = ("error: the grader could not read the answers (the "
                                        "notebook broke printing, or its output was too large)")
                    return result
                result["values"] = values
                for qid, source in spec["call_cells"].items():
                    entry = values.get(qid)
                    if qid in skip_calls or not (isinstance(entry, dict)
                                                 and entry.get("t") == "function"):
                        continue
                    step = ("call", qid)
                    cell, timed_out = self._run_cell(client, source,
                                                     spec["grader_cell_timeout"], grader=True)
                    if timed_out:
                        result["calls"][qid] = "timeout"
                        self._interrupt(client, cell)
                    else:
                        result["calls"][qid] = _parse(client.payload[-1]) if client.payload else None
        except _Stop:
            result["died"] = [*step, "died"]
        except Exception as exc:  # the kernel would not start, or its messages are garbage
            print(f"worker: {step}: {type(exc).__name__}: {exc}"[:500], file=sys.stderr)
            if step[0] == "start":
                result["status"] = f"error: the kernel did not start ({type(exc).__name__})"
            else:
                result["died"] = [*step, "garbled"]
        finally:
            self.output_bytes += client.output_bytes
            try:
                if client.kc is not None:
                    client.kc.stop_channels()
                if client.km is not None and run_sync(client.km.is_alive)():
                    run_sync(client.km.shutdown_kernel)(now=True)
            except Exception:
                pass
            if spec.get("subreaper"):
                _kill_descendants()
            self.context.destroy(linger=0)
        return result

    def run(self):
        """All attempts; the result the grader reads.

        A kernel that dies in a notebook cell is started again without that
        cell and those after it; one that dies in the grader's call of a
        function is started again without that call; at most
        :data:`MAX_ATTEMPTS` kernels in all. ``deaths`` lists each death as
        ``[step, cell number or question id, "died" or "garbled"]`` (garbled:
        the kernel kept running but its messages could not be read, e.g. after
        the notebook patched ``json``). ``foreign``, when present, says what
        showed that another program sent requests to a kernel of this job.
        """
        result = self.attempt(0)
        deaths, skip, last = [], set(), None
        while result.get("died"):
            died = result.pop("died")
            deaths.append(died)
            if died[0] == "cell":
                last = died[1] if last is None else min(last, died[1])
            elif died[0] == "call":
                skip.add(died[1])
            if died[0] not in ("cell", "call") or len(deaths) >= MAX_ATTEMPTS:
                result["values"] = None
                break
            result = self.attempt(len(deaths), last_cell=last, skip_calls=skip)
        result["deaths"] = deaths
        result["output_bytes"] = self.output_bytes
        if self.foreign:
            result["foreign"] = sorted(self.foreign)
        return result


class ForkedKernel:
    """A kernel the slot's warm kernel server forked, as jupyter_client sees a kernel process.

    ``poll``/``wait``/``kill``/``send_signal`` as :class:`subprocess.Popen`; the
    server reports the kernel's end (every process of its job gone) on the socket.
    """

    stdin = stdout = stderr = None

    def __init__(self, sock, job):
        self.sock, self.job = sock, job
        self.pid = self.returncode = None
        self.buf = b""

    def _send(self, **msg):
        try:
            self.sock.sendall(json.dumps({"job": self.job, **msg}).encode() + b"\n")
        except OSError:
            self.returncode = -9 if self.returncode is None else self.returncode

    def _read(self, timeout):
        import select

        ready, _, _ = select.select([self.sock], [], [], timeout)
        if not ready:
            return
        data = self.sock.recv(1 << 16)
        if not data:  # the server is gone, and its jobs with it
            self.returncode = -9 if self.returncode is None else self.returncode
            return
        self.buf += data
        while b"\n" in self.buf:
            line, self.buf = self.buf.split(b"\n", 1)
            msg = _parse(line)
            if not isinstance(msg, dict) or msg.get("job") != self.job:
                continue  # a line of an earlier job's
            if type(msg.get("pid")) is int:
                self.pid = msg["pid"]
            if "exit" in msg:
                self.returncode = msg["exit"] if type(msg["exit"]) is int else -9

    def spawn(self, connection_file, timeout=STARTUP_TIMEOUT):
        self._send(op="spawn", connection_file=connection_file)
        end = time.monotonic() + timeout
        while self.pid is None and self.returncode is None and time.monotonic() < end:
            self._read(0.5)
        if self.pid is None:
            raise RuntimeError("the warm kernel server did not fork a kernel")

    def poll(self):
        while self.returncode is None:
            before = len(self.buf)
            self._read(0)
            if len(self.buf) == before and self.returncode is None:
                break
        return self.returncode

    def wait(self, timeout=None):
        end = None if timeout is None else time.monotonic() + timeout
        while self.poll() is None:
            if end is not None and time.monotonic() > end:
                raise subprocess.TimeoutExpired("kernel", timeout)
            self._read(0.05)
        return self.returncode

    def send_signal(self, signum):
        if self.returncode is not None:
            return
        if signum != signal.SIGKILL:
            self._send(op="signal", sig=int(signum))
            return
        self._send(op="kill")
        try:  # the server reaps the job at once: then poll() knows, without jupyter_client's
            self.wait(timeout=5)  # 0.1 s polling
        except subprocess.TimeoutExpired:
            pass

    def kill(self):
        self.send_signal(signal.SIGKILL)

    def terminate(self):
        self.send_signal(signal.SIGTERM)


def _limit_memory():
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    if hard == resource.RLIM_INFINITY or hard > WORKER_MEMORY:
        resource.setrlimit(resource.RLIMIT_AS, (WORKER_MEMORY, hard))


def _run_job(spec, zygote=None):
    if spec.get("subreaper"):
        _subreaper()
    try:
        return Job(spec, zygote).run()
    except MemoryError:
        return {"status": "error: the notebook's output exhausted the grader's memory "
                          "limit", "values": None}


def _say(obj):
    data = memoryview((json.dumps(obj) + "\n").encode())
    while data:
        data = data[os.write(1, data):]


def _start_zygote(how):
    """Start the slot's warm kernel server in its sandbox; (its socket, its process)."""
    import socket

    ours, theirs = socket.socketpair()
    argv = [str(theirs.fileno()) if a == "{control}" else a for a in how["argv"]]
    with open(how["err"], "ab") as err:
        proc = subprocess.Popen(argv, env=how["env"], cwd=how["cwd"], stdin=subprocess.DEVNULL,
                                stdout=subprocess.DEVNULL, stderr=err,
                                pass_fds=(theirs.fileno(),), start_new_session=True)
    theirs.close()
    return ours, proc


def _zygote_ready(ours, proc):
    """Wait for the kernel server to be warm; (socket, process) or (None, reason)."""
    import select

    ready, _, _ = select.select([ours], [], [], STARTUP_TIMEOUT)
    line = ours.recv(1 << 16).split(b"\n", 1)[0] if ready else b""
    msg = _parse(line)
    if not (isinstance(msg, dict) and msg.get("ready")):
        proc.kill()
        proc.wait()
        ours.close()
        return None, (msg or {}).get("error") if isinstance(msg, dict) else "no answer"
    return ours, proc


def serve():
    """A job slot's worker server: every job in a fresh process forked from this warm one.

    The first line on stdin may name the slot's warm kernel server to start
    (``{"zygote": {"argv", "env", "cwd", "err"}}``, else ``{}``); it answers
    ``{"ready": true}`` or ``{"error": ...}``. Then each line is one job's
    spec: a child forked for it (its own session) reads nothing else, runs
    the job as :func:`main` would and prints ``{"result": ...}``; the server
    prints ``{"pid": N}`` before and ``{"done": exit code}`` after it.
    """
    _light_imports()
    _limit_memory()
    stdin = sys.stdin.buffer
    first = _parse(stdin.readline())
    zygote = proc = None
    if isinstance(first, dict) and first.get("zygote"):  # it imports while this does
        zygote, proc = _start_zygote(first["zygote"])
    import nbclient  # noqa: F401  (the imports every job needs, paid once)
    import nbformat  # noqa: F401
    import zmq.asyncio  # noqa: F401
    from jupyter_client.manager import AsyncKernelManager  # noqa: F401

    _client_class()
    _quick_client_class()
    nbformat.v4.new_notebook()  # compiles the notebook schema's validator once, here
    if zygote is not None:
        zygote, proc = _zygote_ready(zygote, proc)
        if zygote is None:
            _say({"error": f"the warm kernel server did not start ({proc})"[:200]})
            return 1
    _say({"ready": True})
    while True:
        line = stdin.readline()
        if not line:
            return 0
        gate_r, gate_w = os.pipe()
        child = os.fork()
        if child == 0:
            os.close(gate_w)
            os.read(gate_r, 1)  # the server has printed the pid line
            os.close(gate_r)
            os.setsid()
            code = 0
            try:
                spec = _parse(line)
                result = _run_job(spec, zygote) if isinstance(spec, dict) else {
                    "status": "error: the grading worker got no job", "values": None}
                _say({"result": result})
            except BaseException as exc:  # never let the child return into the server's loop
                print(f"worker: {type(exc).__name__}: {exc}"[:500], file=sys.stderr)
                code = 70
            finally:
                os._exit(code)
        os.close(gate_r)
        _say({"pid": child})
        os.close(gate_w)
        _, status = os.waitpid(child, 0)
        _say({"done": os.waitstatus_to_exitcode(status)})
        if proc is not None and proc.poll() is not None:
            return 1  # the warm kernel server is gone: the grader starts the slot again


def main():
    if sys.argv[1:] == ["--serve"]:
        return serve()
    _light_imports()
    _limit_memory()
    spec = json.loads(sys.stdin.read())
    result = _run_job(spec)
    sys.stdout.write(json.dumps(result) + "\n")
    sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
