"""Fixtures for the real-browser tests: JupyterLab and Voila, in the session's Chromium.

Every server is started here and stopped in teardown; the browser itself, and the check
that it is there, are ``tests/conftest.py``'s (a test outside this folder may use them,
and that file also puts this folder on ``sys.path`` for ``servers``). A failing test leaves
a screenshot in ``test-artifacts/`` (git-ignored).
"""

from __future__ import annotations

import pytest
import servers

ARTIFACTS = servers.REPO / "test-artifacts"


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    setattr(item, f"report_{report.when}", report)


@pytest.fixture(scope="session")
def jupyterlab(need_browser, tmp_path_factory):
    """One JupyterLab server on 127.0.0.1 for the session, serving copies of the lessons."""
    with servers.jupyter_lab(tmp_path_factory.mktemp("jupyterlab")) as server:
        yield server


@pytest.fixture(scope="session")
def voila_server(need_browser, tmp_path_factory):
    """One Voila server on 127.0.0.1 for the session, serving the lab notebook as a page."""
    with servers.voila(tmp_path_factory.mktemp("voila")) as server:
        yield server


def _new_tab(context):
    tab = context.new_page()
    errors = []
    tab.on("pageerror", lambda exc: errors.append(str(exc)))
    tab.page_errors = errors
    return tab


def _screenshot_on_failure(request, tabs):
    report = getattr(request.node, "report_call", None)
    if report is None or not report.failed:
        return
    ARTIFACTS.mkdir(exist_ok=True)
    for i, tab in enumerate(tabs):
        shot = ARTIFACTS / f"{request.node.name}{'-' + str(i) if i else ''}.png"
        try:
            tab.screenshot(path=str(shot), full_page=True)
            print(f"screenshot saved to {shot}")
        except Exception as exc:  # a dead page must not hide the real failure
            print(f"no screenshot: {exc}")


@pytest.fixture
def page(browser, request):
    """A new tab; on failure its screenshot goes to test-artifacts/."""
    tab = _new_tab(browser[0])
    yield tab
    _screenshot_on_failure(request, [tab])
    tab.close()


@pytest.fixture(scope="session")
def _voila_tab(voila_server, browser):
    """The lab as a Voila page, loaded once (each load runs the notebook in a new kernel)."""
    tab = _new_tab(browser[0])
    tab.goto(f"{voila_server.url}?token={voila_server.token}")
    servers.wait_for_lab(tab)
    yield tab
    tab.close()


@pytest.fixture
def voila_page(_voila_tab, request):
    """The session's Voila page of the lab, as earlier tests left it.

    Page errors are cleared after each test, so the first test also sees those of the
    load. On failure the page is saved as a screenshot in test-artifacts/.
    """
    yield _voila_tab
    _screenshot_on_failure(request, [_voila_tab])
    _voila_tab.page_errors.clear()


@pytest.fixture(scope="session")
def _opened(browser, jupyterlab):
    """Notebooks opened (and run) once in the session's JupyterLab: name -> tab."""
    tabs = {}
    yield tabs
    for tab in tabs.values():
        tab.close()


@pytest.fixture
def notebook(_opened, browser, jupyterlab, request):
    """``notebook(name, wait=..., viewport=...)``: the tab where `name` is open and has run.

    The first test that asks for a notebook opens it in JupyterLab and runs all its cells
    (``servers.open_lab_in_jupyterlab``); later tests get the same tab as that test left
    it, so a test that needs the starting state puts it back first (the lab's Reset
    button). A tab's page errors are cleared for each test. On failure the tabs the test
    used are saved as screenshots in test-artifacts/.
    """
    used = []

    def get(name, wait=None, viewport=None):
        tab = _opened.get(name)
        if tab is None:
            tab = _opened[name] = _new_tab(browser[0])
            if viewport:
                tab.set_viewport_size(viewport)
            servers.open_lab_in_jupyterlab(tab, jupyterlab, name=name, wait=wait, timeout=120_000)
        tab.page_errors.clear()
        tab.bring_to_front()
        used.append(tab)
        return tab

    yield get
    _screenshot_on_failure(request, used)
