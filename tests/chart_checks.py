"""Checks and readers shared by the tests of figures and live panels.

Imported by the test modules (like ``seed_figures``): the course's figure
conventions in one place, and the two ways to read a curve back -- from the
view a panel computed, and as the browser receives it.
"""

from __future__ import annotations

import re

import numpy as np

#: An axis label ends with its unit in brackets: "Time (s)".
UNIT = re.compile(r"\(.+\)\s*$")


def convention_problems(chart) -> list[str]:
    """What in a :class:`flexjoint.view_chart.Chart` breaks the course's figure conventions.

    Every axis labelled with a unit, a legend naming exactly the lines drawn,
    Okabe-Ito colours, a one-line description that is the figure's text and
    its stored PNG's alt text, and no ``nan`` or memory address in the words.
    Returns sentences (empty when all hold).
    """
    from matplotlib.colors import to_hex

    from flexjoint.view.style import OKABE_ITO

    allowed = {v.lower() for v in OKABE_ITO.values()}
    out = []
    for i, ax in enumerate(chart.axes):
        for name, label in (("x", ax.get_xlabel()), ("y", ax.get_ylabel())):
            if not UNIT.search(label):
                out.append(f"axes {i}: {name} label {label!r} has no unit")
        legend = ax.get_legend()
        if legend is None:
            out.append(f"axes {i}: no legend")
        else:
            drawn = {ln.get_label() for ln in ax.get_lines() if not ln.get_label().startswith("_")}
            if {t.get_text() for t in legend.get_texts()} != drawn:
                out.append(f"axes {i}: the legend does not name the lines drawn")
        out += [f"axes {i}: colour {to_hex(ln.get_color())} is not Okabe-Ito"
                for ln in ax.get_lines() if to_hex(ln.get_color()) not in allowed]
    if not chart.description or "\n" in chart.description:
        out.append("the description is not one line")
    bundle, metadata = chart._repr_mimebundle_()
    if bundle["text/plain"] != chart.description:
        out.append("the text form is not the description")
    if metadata != {"image/png": {"alt": chart.description}}:
        out.append("the stored PNG does not carry the description as alt text")
    if re.search(r"\bnan\b", chart.description) or "0x" in repr(chart):
        out.append("nan or a memory address in the words")
    return out


def curve(source, key):
    """``(x, y)`` of curve `key`, float64, broadcast: from a panel's current view or a list of plots."""
    plot_list = source.current.plots if hasattr(source, "current") else source
    found = [c for p in plot_list for c in p.curves if c.key == key]
    assert len(found) == 1, key
    x, y = np.broadcast_arrays(np.asarray(found[0].x, float), np.asarray(found[0].y, float))
    return np.atleast_1d(x), np.atleast_1d(y)


def drawn_spec(panel, i=0):
    """The chart spec the browser builds for plot `i` of the panel's current view.

    The browser computes the view (its ``panelView``, held to the Python view by
    ``tests/js/test_panels.py``) and builds each chart with ``plotSpec``, the twin
    of :func:`flexjoint.view.live.plot_spec`.
    """
    from flexjoint.view.live import plot_spec

    return plot_spec(panel.current.plots[i], f"plot{i}")
