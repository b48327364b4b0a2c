"""Start and stop JupyterLab / Voila and drive the lab in headless Chromium.

Shared by the browser tests (``tests/browser``) and ``bench/lab_latency.py``.
Servers run on 127.0.0.1 with a random token, in their own process group,
with fresh config/runtime/settings directories so nothing global is touched,
and serve a temporary copy of the lab notebook (so a browser session never
rewrites the committed one). Chromium is Debian's ``/usr/bin/chromium``.
"""

from __future__ import annotations

import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from contextlib import contextmanager
from pathlib import Path
from urllib.parse import urlsplit

REPO = Path(__file__).resolve().parents[2]
NOTEBOOK = REPO / "notebooks" / "07_lab.ipynb"
#: Lessons served beside the lab (the browser tests open their panels): all of them.
LESSONS = tuple(sorted(p.name for p in NOTEBOOK.parent.glob("*.ipynb") if p != NOTEBOOK))
CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync"]
LOCAL_HOSTS = {"127.0.0.1", "localhost"}


def free_port() -> int:
    """A TCP port on 127.0.0.1 that is free right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _isolated_env(home: Path) -> dict:
    env = dict(os.environ)
    for name, sub in (("JUPYTER_CONFIG_DIR", "config"), ("JUPYTER_RUNTIME_DIR", "runtime"),
                      ("JUPYTERLAB_SETTINGS_DIR", "settings"),
                      ("JUPYTERLAB_WORKSPACES_DIR", "workspaces"), ("IPYTHONDIR", "ipython"),
                      ("MPLCONFIGDIR", "mpl")):
        path = home / sub
        path.mkdir(parents=True, exist_ok=True)
        env[name] = str(path)
    # The kernel imports flexjoint from this checkout even without an install.
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH")]))
    env.pop("JUPYTER_TOKEN", None)
    return env


def _die_with_parent():
    """In the child, before exec: ask Linux to SIGTERM it when pytest dies.

    Teardown stops servers normally; this covers a test run that is itself
    killed (a CI timeout, Ctrl-C twice), so no server outlives it.
    """
    try:
        import ctypes

        PR_SET_PDEATHSIG = 1
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
    except (OSError, AttributeError):  # not Linux: rely on teardown alone
        pass


class Server:
    """A server process started in its own process group.

    Parameters
    ----------
    argv : list of str
        Command line.
    url : str
        Base URL, ending with ``/``.
    token : str
        The server's token.
    ready_path : str
        Path polled (with the token) until it answers 200.
    env : dict
        Environment of the process.
    log : Path
        File receiving stdout and stderr.
    """

    def __init__(self, argv, url, token, ready_path, env, log, cwd):
        self.url, self.token, self.log = url, token, log
        self._log_file = open(log, "wb")
        self.process = subprocess.Popen(argv, env=env, cwd=cwd, stdout=self._log_file,
                                        stderr=subprocess.STDOUT, start_new_session=True,
                                        preexec_fn=_die_with_parent)
        self._wait(ready_path)

    def _wait(self, path, timeout=60.0):
        deadline = time.monotonic() + timeout
        target = f"{self.url}{path}?token={self.token}"
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                break
            try:
                with urllib.request.urlopen(target, timeout=2) as reply:
                    if reply.status == 200:
                        return
            except urllib.error.HTTPError as err:
                if err.code == 404 and path.startswith("voila/"):
                    return  # Voila answers: it is up (polling "/" would start a kernel)
            except (urllib.error.URLError, ConnectionError, OSError):
                pass
            time.sleep(0.2)
        self.stop()
        raise RuntimeError(f"server did not start; log:\n{self.log.read_text(errors='replace')[-3000:]}")

    def stop(self):
        """Terminate the process group by the server's PID, then kill if needed."""
        if self.process.poll() is None:
            try:
                os.killpg(self.process.pid, signal.SIGTERM)
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(self.process.pid, signal.SIGKILL)
                self.process.wait(timeout=10)
            except ProcessLookupError:
                pass
        self._log_file.close()


def _serve_copy(home: Path, extra: dict | None = None) -> Path:
    root = home / "root"
    root.mkdir(parents=True, exist_ok=True)
    shutil.copy(NOTEBOOK, root / NOTEBOOK.name)
    for name in LESSONS:
        shutil.copy(NOTEBOOK.parent / name, root / name)
    for name, text in (extra or {}).items():
        (root / name).write_text(text, encoding="utf-8")
    return root


def _root_flag() -> list:
    return ["--allow-root"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []


@contextmanager
def jupyter_lab(home: Path, extra: dict | None = None):
    """Run JupyterLab on a copy of the lab notebook; yield the :class:`Server`.

    `extra` maps further file names to their text, written beside the copy.
    """
    root = _serve_copy(home, extra)
    port, token = free_port(), secrets.token_hex(16)
    argv = [sys.executable, "-m", "jupyter", "lab", *_root_flag(), "--no-browser",
            "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}",
            f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={root}",
            "--LabApp.news_url=None", "--LabApp.check_for_updates_class="
            "jupyterlab.NeverCheckForUpdate"]
    env = _isolated_env(home)
    # Never ask about Jupyter news: the question is a toast over the notebook, and a test
    # that waited to dismiss it would wait on every page that does not show it.
    news = Path(env["JUPYTERLAB_SETTINGS_DIR"]) / "@jupyterlab" / "apputils-extension"
    news.mkdir(parents=True, exist_ok=True)
    (news / "notification.jupyterlab-settings").write_text(
        '{"fetchNews": "false", "checkForUpdates": false}', encoding="utf-8")
    server = Server(argv, f"http://127.0.0.1:{port}/", token, "api/status", env,
                    home / "jupyterlab.log", root)
    try:
        yield server
    finally:
        server.stop()


@contextmanager
def voila(home: Path):
    """Serve the lab notebook with Voila; yield the :class:`Server`."""
    root = _serve_copy(home)
    port, token = free_port(), secrets.token_hex(16)
    argv = [sys.executable, "-m", "voila", NOTEBOOK.name, "--no-browser",
            f"--port={port}", "--Voila.ip=127.0.0.1", f"--Voila.token={token}"]
    server = Server(argv, f"http://127.0.0.1:{port}/", token, "voila/static/voila.js",
                    _isolated_env(home),
                    home / "voila.log", root)
    try:
        yield server
    finally:
        server.stop()


@contextmanager
def chromium(home: Path):
    """A fresh headless Chromium context (Playwright) that blocks non-local requests.

    Yields ``(context, blocked)`` where `blocked` lists every URL that tried
    to leave 127.0.0.1 (each was aborted).
    """
    from playwright.sync_api import sync_playwright

    blocked = []

    def only_local(route):
        host = urlsplit(route.request.url).hostname
        if route.request.url.startswith(("data:", "blob:")) or host in LOCAL_HOSTS:
            route.continue_()
        else:
            blocked.append(route.request.url)
            route.abort()

    with sync_playwright() as p:
        context = p.chromium.launch_persistent_context(
            str(home / "chromium-profile"), executable_path=str(CHROMIUM), headless=True,
            args=CHROMIUM_ARGS, viewport={"width": 1400, "height": 2200})
        context.route("**/*", only_local)
        try:
            yield context, blocked
        finally:
            context.close()


def open_lab_in_jupyterlab(page, server, timeout=60_000, name=NOTEBOOK.name, wait=None):
    """Open a notebook in JupyterLab, wait for an idle kernel, Run All, wait for the lab.

    `wait` (default :func:`wait_for_lab`) waits for the live view the notebook shows.
    """
    page.goto(f"{server.url}lab/tree/{name}?token={server.token}&reset")
    page.locator("#jp-main-statusbar").get_by_text("| Idle").wait_for(timeout=timeout)
    page.locator(".lm-MenuBar-itemLabel", has_text="Run").first.click()
    page.locator(".lm-Menu-itemLabel", has_text="Run All Cells").first.click()
    (wait or wait_for_lab)(page, timeout)
    # The cells after the lab (the static figure) keep the kernel busy for a
    # moment; slider messages would queue behind them. Wait for the last cell.
    page.wait_for_function(
        r"""() => {
            const prompts = [...document.querySelectorAll('.jp-CodeCell .jp-InputPrompt')];
            const bar = document.querySelector('#jp-main-statusbar');
            return prompts.length > 0 && prompts.every(p => /\[\d+\]/.test(p.textContent))
                && bar && bar.textContent.includes('| Idle');
        }""", timeout=timeout)


def wait_for_lab(page, timeout=60_000):
    """Wait until the live lab shows its readouts and has drawn its charts."""
    page.locator(".fj-lab .fj-readouts [data-key=twist]").first.wait_for(timeout=timeout)
    page.wait_for_function(
        "() => { const c = document.querySelector('.fj-lab .fj-live');"
        " return c && Number(c.dataset.frame || 0) >= 1; }", timeout=timeout)


def wait_for_panel(page, timeout=60_000):
    """Wait until a lesson's live panel shows its readouts and has drawn its charts."""
    page.locator(".fj-panel .fj-readout-box table").first.wait_for(timeout=timeout)
    page.wait_for_function(
        "() => { const c = document.querySelector('.fj-panel .fj-live');"
        " return c && Number(c.dataset.frame || 0) >= 1; }", timeout=timeout)


def readout(page, key) -> str:
    """Text of one readout of the live lab (``data-key`` = a flexjoint.core.readouts key)."""
    return page.locator(f".fj-lab .fj-readouts [data-key={key}]").first.inner_text().strip()


def settle(page, quiet_ms=400, timeout_ms=10_000):
    """Wait until the lab's charts and readouts have not changed for `quiet_ms`."""
    page.evaluate(
        """([quiet, limit]) => new Promise((resolve, reject) => {
            const lab = document.querySelector('.fj-lab');
            let timer = setTimeout(done, quiet);
            const start = performance.now();
            const obs = new MutationObserver(() => {
                clearTimeout(timer);
                if (performance.now() - start > limit) { obs.disconnect(); reject('never settled'); }
                timer = setTimeout(done, quiet);
            });
            function done() { obs.disconnect(); resolve(true); }
            obs.observe(lab, {subtree: true, childList: true, attributes: true, characterData: true});
        })""", [quiet_ms, timeout_ms])


def readouts_during_key_press(page, root, name, key="ArrowRight") -> dict:
    """Press `key` on slider `name` of the live view under `root`: the readouts' text seen
    inside the slider's ``input`` event -- the same task as the key press, before the page
    can handle any message from a kernel -- and before the press."""
    handle = page.locator(f"{root} .fj-slider-{name} input").first
    handle.focus()
    before = page.evaluate("""([root, name]) => {
        const input = document.querySelector(`${root} .fj-slider-${name} input`);
        const box = document.querySelector(`${root} .fj-readout-box`);
        window.__fjSeen = null;
        // added after the view's own listener, so it runs right after it, in the same task
        input.addEventListener('input', () => { window.__fjSeen = box.textContent; },
                               {once: true});
        return box.textContent;
    }""", [root, name])
    page.keyboard.press(key)
    page.wait_for_function("() => window.__fjSeen !== null", timeout=10_000)
    during = page.evaluate("() => window.__fjSeen")
    return {"before": before, "during": during}
