"""A code cell's outputs as HTML, and each panel's state built again for its live view.

Text, tables, errors and figures (every ``<img>`` with the figure's description
as ``alt``) as the notebook stored them; a panel (a widget output and its
static block, ``data-fj-panel`` and ``data-fj-values``) becomes a
``<div class="fj-mount" data-fj-state="...">`` beside its static copy, its
state made by :func:`build_panel`, which runs the named builder of
:mod:`flexjoint.lessons` again in Python; the code itself is highlighted with
pygments. May import: the site's :mod:`.equations` (markdown outputs) and
:mod:`.records`; the lessons (a panel's builder and the bundle's registered
views, both lazily) and pygments (lazily).
"""

from __future__ import annotations

import functools
import html
import importlib
import json
import re
import sys
from html.parser import HTMLParser

from .equations import markdown_html
from .records import Page

__all__ = ["build_panel"]

#: The only modules a page's ``data-fj-panel`` may name (the site imports them).
_BUILDERS = "flexjoint.lessons."
_WIDGET = "application/vnd.jupyter.widget-view+json"
#: Which of an output's forms the page shows, best first (a widget view is a panel).
_PRIORITY = ("text/html", "text/markdown", "image/svg+xml", "image/png", "image/jpeg", "text/plain")
_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")
_MISSING_VIEW = ("This panel's sliders do not work on this page yet: the course's browser bundle "
                 "has no view for it. The figure and readouts below show its starting state.")
_NOT_NAMED = ("This panel is shown in its starting state only: its notebook's saved outputs "
              "do not name the panel's builder, so the site cannot make it live.")


# -- panels --------------------------------------------------------------------------
class _FirstTag(HTMLParser):
    def __init__(self):
        super().__init__()
        self.attrs = None

    def handle_starttag(self, tag, attrs):
        if self.attrs is None:
            self.attrs = dict(attrs)


def _panel_source(block: str):
    """``(builder, values)`` named by a static block's HTML, or None."""
    if "data-fj-panel" not in block:
        return None
    parser = _FirstTag()
    parser.feed(block)
    attrs = parser.attrs or {}
    if "data-fj-panel" not in attrs:
        return None
    return attrs["data-fj-panel"], json.loads(attrs.get("data-fj-values") or "{}")


def build_panel(source: str, values: dict) -> dict:
    """Build a panel again in Python at `values`: the state its live view mounts from.

    Parameters
    ----------
    source : str
        ``"module:function"`` (a static block's ``data-fj-panel``), a module of
        :mod:`flexjoint.lessons`; the function takes no argument and returns a
        :class:`flexjoint.view.panel.LivePanel` or a :class:`flexjoint.lessons.lab.Lab`.
    values : dict
        Slider values by name (its ``data-fj-values``).

    Returns
    -------
    dict
        ``{"spec": ..., "values": ...}`` of the panel's widget, what live.js's
        ``mount`` takes.

    Raises
    ------
    ValueError
        A builder outside :mod:`flexjoint.lessons`, one that does not exist,
        or values its sliders refuse.
    """
    module_name, _, function = source.partition(":")
    if not module_name.startswith(_BUILDERS) or not function.isidentifier():
        raise ValueError(f"data-fj-panel must name a builder in {_BUILDERS[:-1]}, "
                         f"as module:function, got {source!r}")
    try:
        builder = getattr(importlib.import_module(module_name), function)
    except (ImportError, AttributeError) as exc:
        raise ValueError(f"data-fj-panel names {source!r}, which does not exist: {exc}") from None
    try:
        panel = builder()
    except TypeError as exc:          # a function that wants arguments: not a panel builder
        raise ValueError(f"data-fj-panel names {source!r}, which builds no panel: {exc}") from None
    if not hasattr(getattr(panel, "widget", None), "spec"):
        raise ValueError(f"data-fj-panel names {source!r}, which builds no live view "
                         f"(got {type(panel).__name__})")
    if hasattr(panel, "set"):                      # a LivePanel checks every value
        panel.set(**values)
    else:                                          # the lab: its sliders check theirs
        handles = getattr(panel, "sliders", None) or getattr(panel, "controls", {})
        unknown = sorted(set(values) - set(handles))
        if unknown:
            raise ValueError(f"{source} has no control(s) {', '.join(unknown)}")
        for name, value in values.items():
            handles[name].value = value
    return {"spec": panel.widget.spec, "values": dict(panel.widget.values)}


@functools.lru_cache(maxsize=None)
def _panel_state(source: str, values: str) -> str:
    state = build_panel(source, json.loads(values))
    return json.dumps(state, sort_keys=True, allow_nan=False, ensure_ascii=False)


@functools.lru_cache(maxsize=1)
def _registered_views() -> frozenset:
    from ..lessons.browser import ENTRY

    return frozenset(re.findall(r"""register\(\s*["'](\w+)["']""",
                                ENTRY.read_text(encoding="utf-8")))


# -- outputs -------------------------------------------------------------------------
def _text(value) -> str:
    return "".join(value) if isinstance(value, list) else str(value)


def _img(data: dict, mime: str, alt: str) -> str:
    return (f'<img src="data:{mime};base64,{_text(data[mime]).strip()}" '
            f'alt="{html.escape(alt)}">')


def _output_html(out, pages: dict, counter: list) -> str:
    kind = out.get("output_type")
    if kind == "stream":
        cls = "fj-stderr" if out.get("name") == "stderr" else "fj-stdout"
        return f'<pre class="fj-output {cls}">{html.escape(_text(out.get("text", "")))}</pre>'
    if kind == "error":
        trace = _ANSI.sub("", "\n".join(out.get("traceback", [])))
        return f'<pre class="fj-output fj-error">{html.escape(trace)}</pre>'
    data = out.get("data", {})
    alt = _alt(out)
    for mime in _PRIORITY:
        if mime not in data:
            continue
        value = _text(data[mime])
        if mime == "text/html":
            return f'<div class="fj-output fj-html">{value}</div>'
        if mime == "text/markdown":
            body, n = markdown_html(value, pages)
            counter[0] += n
            return f'<div class="fj-output fj-markdown">{body}</div>'
        if mime == "image/svg+xml":
            return f'<div class="fj-output fj-figure" role="img" aria-label="{html.escape(alt)}">{value}</div>'
        if mime.startswith("image/"):
            return f'<div class="fj-output fj-figure">{_img(data, mime, alt)}</div>'
        return f'<pre class="fj-output fj-text">{html.escape(value)}</pre>'
    return ""


def _alt(out) -> str:
    meta = out.get("metadata", {})
    for mime in ("image/png", "image/jpeg", "image/svg+xml"):
        alt = meta.get(mime, {}).get("alt") if isinstance(meta.get(mime), dict) else None
        if alt:
            return alt
    return _text(out.get("data", {}).get("text/plain", "")).strip() or "Figure"


def _static_copy(out) -> str:
    """A panel's static figure (from its widget output), with its alt text."""
    if out is None:
        return ""
    data = out.get("data", {})
    if "text/html" in data and "<img" in _text(data["text/html"]):
        return f'<div class="fj-output fj-figure">{_text(data["text/html"])}</div>'
    for mime in ("image/png", "image/jpeg"):
        if mime in data:
            return f'<div class="fj-output fj-figure">{_img(data, mime, _alt(out))}</div>'
    return ""


def _panel_html(widget_out, block_out, page: Page, where: str) -> str:
    block = _text(block_out.data["text/html"]) if block_out is not None else ""
    named = _panel_source(block) if block else None
    static = _static_copy(widget_out) + (f'<div class="fj-output fj-html">{block}</div>' if block else "")
    if named is None:
        page.static += 1
        print(f"site: {where}: a panel whose saved outputs name no builder (data-fj-panel: "
              "its panel() passes no source=, as lessons/browser.py's live_panel does, or the "
              "notebook was saved before); it stays static", file=sys.stderr)
        return (f'<div class="fj-site-panel" data-fj-live="static">'
                f'<p class="fj-site-message">{html.escape(_NOT_NAMED)}</p>'
                f'<div class="fj-site-static">{static}</div></div>')
    source, values = named
    try:
        state = _panel_state(source, json.dumps(values, sort_keys=True))
    except (ValueError, TypeError) as exc:
        raise ValueError(f"{where}: panel {source}: {exc}") from None
    view = json.loads(state)["spec"].get("view")
    if view not in _registered_views():
        needs = f"the browser view {view!r}, which the course bundle does not register" if view \
            else "no browser view (its panel() passes no browser=)"
        print(f"site: {where}: panel {source} has {needs}; the page says so and shows its "
              "static copy", file=sys.stderr)
    page.panels.append(source)
    return (f'<div class="fj-site-panel" data-fj-panel="{html.escape(source)}">'
            f'<div class="fj-mount" data-fj-state="{html.escape(state)}"></div>'
            f'<p class="fj-site-message" hidden>{html.escape(_MISSING_VIEW)}</p>'
            f'<div class="fj-site-static">{static}</div></div>')


def _is_block(out) -> bool:
    return (out.get("output_type") in ("display_data", "execute_result")
            and "fj-static-view" in _text(out.get("data", {}).get("text/html", "")))


def _outputs_html(cell, pages: dict, page: Page, counter: list, where: str) -> str:
    outs = list(cell.get("outputs", []))
    parts, i = [], 0
    while i < len(outs):
        out = outs[i]
        data = out.get("data", {})
        if _WIDGET in data:
            block = outs[i + 1] if i + 1 < len(outs) and _is_block(outs[i + 1]) else None
            parts.append(_panel_html(out, block, page, where))
            i += 2 if block is not None else 1
            continue
        if _is_block(out) and _panel_source(_text(data["text/html"])):
            parts.append(_panel_html(None, out, page, where))
        else:
            parts.append(_output_html(out, pages, counter))
        i += 1
    return "".join(parts)


def _code_html(source: str) -> str:
    from pygments import highlight
    from pygments.formatters import HtmlFormatter
    from pygments.lexers import PythonLexer

    return highlight(source, PythonLexer(), HtmlFormatter(cssclass="highlight"))
