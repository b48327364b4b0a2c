"""Independent references for the core tests (scipy's matrix exponential), and the browser.

Kept small on purpose: other test folders add their own conftest files. The session's
headless Chromium is here (:func:`browser`) because tests outside ``tests/browser`` use it too.

The reference integrates nothing of flexjoint's modal split. It writes the two
original equations of motion as ``z' = A z`` for the augmented state
``z = [theta, q, theta_dot, q_dot, 1]`` (the constant row carries the torques)
and evaluates ``expm(A t) z0`` with :func:`scipy.linalg.expm`.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).with_name("browser")))  # servers.py


def augmented_matrix(joint, u=0.0, load=0.0):
    """5x5 matrix of the joint with constant torques, state ``[theta, q, theta_dot, q_dot, 1]``."""
    k, c, Jm, Jl = joint.k, joint.c, joint.Jm, joint.Jl
    return np.array([
        [0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 1.0, 0.0],
        [-k / Jm, k / Jm, -c / Jm, c / Jm, u / Jm],
        [k / Jl, -k / Jl, c / Jl, -c / Jl, -load / Jl],
        [0.0, 0.0, 0.0, 0.0, 0.0],
    ])


def expm_state(joint, t, x0, u=0.0, load=0.0):
    """Reference state ``[theta, q, theta_dot, q_dot]`` at times `t`, shape ``(4,) + shape(t)``."""
    from scipy.linalg import expm

    A = augmented_matrix(joint, u, load)
    z0 = np.append(np.asarray(x0, dtype=float), 1.0)
    t = np.asarray(t, dtype=float)
    # one batched call: scipy exponentiates each (5, 5) slice as it would alone (the same
    # numbers as a loop over the times, bit for bit), without a Python call per time
    out = (expm(A[None] * t.reshape(-1, 1, 1)) @ z0).T[:4]
    return out.reshape((4,) + t.shape)


@pytest.fixture(scope="session")
def expm_reference():
    """``expm_reference(joint, t, x0, u=0, load=0)``: the scipy.linalg.expm state."""
    return expm_state


@pytest.fixture(scope="session")
def augmented():
    """``augmented(joint, u=0, load=0)``: the 5x5 augmented system matrix."""
    return augmented_matrix


def chart_layout_problems(chart):
    """What is cut off or overlapping in a :class:`flexjoint.view_chart.Chart`, as sentences.

    Checks, in pixels of the rendered PNG: every artist lies inside the
    canvas; each legend is no wider than its axes and overlaps neither its
    own axes nor any other axes' ticks and labels.
    """
    fig = chart.figure
    chart.png()
    renderer = chart._canvas.get_renderer()
    width, height = fig.bbox.width, fig.bbox.height
    out = []
    box = fig.get_tightbbox(renderer).transformed(fig.dpi_scale_trans)
    if box.x0 < -0.5 or box.y0 < -0.5 or box.x1 > width + 0.5 or box.y1 > height + 0.5:
        out.append(f"drawn outside the {width:.0f}x{height:.0f} canvas: {box.bounds}")
    for i, ax in enumerate(fig.axes):
        legend = ax.get_legend()
        if legend is None:
            continue
        extent = legend.get_window_extent(renderer)
        if extent.width > ax.bbox.width + 0.5:
            out.append(f"legend {i} wider than its axes")
        if extent.overlaps(ax.bbox):
            out.append(f"legend {i} overlaps its axes")
        for j, other in enumerate(fig.axes):
            if j != i and extent.overlaps(other.get_tightbbox(renderer)):
                out.append(f"legend {i} overlaps axes {j}")
    return out


@pytest.fixture(scope="session")
def layout_problems():
    """``layout_problems(chart)``: list of clipping/overlap problems (empty when fine)."""
    return chart_layout_problems


@pytest.fixture(scope="session")
def need_browser():
    """Skip without ``/usr/bin/chromium``, unless ``FLEXJOINT_REQUIRE_BROWSER=1`` (CI) makes it a failure."""
    import servers

    if servers.CHROMIUM.exists():
        return
    message = f"{servers.CHROMIUM} is missing (install it with: apt-get install -y chromium)"
    if os.environ.get("FLEXJOINT_REQUIRE_BROWSER") == "1":
        pytest.fail(message + "; FLEXJOINT_REQUIRE_BROWSER=1 requires the browser tests")
    pytest.skip(message)


@pytest.fixture(scope="session")
def browser(need_browser, tmp_path_factory):
    """``(context, blocked)``: one headless Chromium for the session; non-local requests are aborted.

    Playwright's sync API runs one instance per process, so every test that drives Chromium
    takes it from here; the root ``conftest.py`` puts every test that asks for it in the
    ``browser`` xdist group, so one worker has it.
    """
    import servers

    with servers.chromium(tmp_path_factory.mktemp("chromium")) as pair:
        yield pair
