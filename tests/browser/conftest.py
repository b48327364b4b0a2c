"""Fixtures for the real-browser tests: JupyterLab, Voila and headless Chromium.

Every server and browser is started here and stopped in teardown. Without
``/usr/bin/chromium`` the tests skip, unless ``FLEXJOINT_REQUIRE_BROWSER=1``
(CI), where a missing browser is a failure. A failing test leaves a
screenshot in ``test-artifacts/`` (git-ignored).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
import servers  # noqa: E402

ARTIFACTS = servers.REPO / "test-artifacts"


def _need_browser():
    if servers.CHROMIUM.exists():
        return
    message = f"{servers.CHROMIUM} is missing (install it with: apt-get install -y chromium)"
    if os.environ.get("FLEXJOINT_REQUIRE_BROWSER") == "1":
        pytest.fail(message + "; FLEXJOINT_REQUIRE_BROWSER=1 requires the browser tests")
    pytest.skip(message)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    setattr(item, f"report_{report.when}", report)


@pytest.fixture(scope="module")
def jupyterlab(tmp_path_factory):
    """A JupyterLab server on 127.0.0.1 serving a copy of the lab notebook."""
    _need_browser()
    with servers.jupyter_lab(tmp_path_factory.mktemp("jupyterlab")) as server:
        yield server


@pytest.fixture(scope="module")
def voila_server(tmp_path_factory):
    """A Voila server on 127.0.0.1 serving the lab notebook as a page."""
    _need_browser()
    with servers.voila(tmp_path_factory.mktemp("voila")) as server:
        yield server


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    """``(context, blocked)``: a fresh headless Chromium; non-local requests are aborted."""
    _need_browser()
    with servers.chromium(tmp_path_factory.mktemp("chromium")) as pair:
        yield pair


@pytest.fixture
def page(browser, request):
    """A new tab; on failure its screenshot goes to test-artifacts/."""
    context, _ = browser
    tab = context.new_page()
    errors = []
    tab.on("pageerror", lambda exc: errors.append(str(exc)))
    tab.page_errors = errors
    yield tab
    report = getattr(request.node, "report_call", None)
    if report is not None and report.failed:
        ARTIFACTS.mkdir(exist_ok=True)
        shot = ARTIFACTS / f"{request.node.name}.png"
        try:
            tab.screenshot(path=str(shot), full_page=True)
            print(f"screenshot saved to {shot}")
        except Exception as exc:  # a dead page must not hide the real failure
            print(f"no screenshot: {exc}")
    tab.close()
