"""The readouts one step either side of the focused slider, sent before they are asked for.

A key press on a focused slider moves it one step. The kernel sends, after
each answer and when a slider gains focus, the readouts (and status line) of
the values one step either side along that slider, so the browser can show
them in the same frame as the key press; the kernel's own answer follows and
is what stays. Each entry here is checked against a second view moved to
those values the ordinary way (``ControlHandle.value``, what a drag does).
Also: the kernel still echoes the browser's values, and values a view refused
neither break the look-ahead nor leave an error on screen once undone.
"""

from __future__ import annotations

import numpy as np
import pytest

from flexjoint.lessons import modal, numerical
from flexjoint.lessons.lab import Lab
from flexjoint.view import panel as view_panel
from flexjoint.view.chart import Curve, Plot
from flexjoint.view.live import neighbours


def _focus(view, name):
    view.widget._on_custom_msg(view.widget, {"event": "focus", "name": name}, [])


def _moved(make, **values):
    """A fresh view moved to `values` one slider at a time, as a student would."""
    other = make()
    handles = other.sliders if isinstance(other, Lab) else other.controls
    for name, value in values.items():
        handles[name].value = value
    return other.widget


def _check_entries(view, make, name, expected_values):
    ahead = view.widget.ahead
    assert ahead["name"] == name
    got = [entry["values"][name] for entry in ahead["entries"]]
    assert got == pytest.approx(expected_values, rel=1e-12, abs=1e-12)
    for entry in ahead["entries"]:
        others = {n: v for n, v in entry["values"].items() if n != name}
        assert others == {n: v for n, v in view.widget.values.items() if n != name}
        truth = _moved(make, **{name: entry["values"][name]})
        assert entry["readouts"] == truth.readouts
        assert entry["status"] == truth.status


def test_focusing_a_lab_slider_sends_the_readouts_one_step_either_side():
    lab = Lab()
    assert lab.widget.ahead == {}              # nothing is computed before it can be used
    _focus(lab, "k")
    _check_entries(lab, Lab, "k", [8.5, 7.5])
    assert "3.558813" not in lab.widget.ahead["entries"][0]["readouts"]


def test_after_a_move_the_moved_slider_is_looked_ahead_at_its_new_value():
    lab = Lab()
    _focus(lab, "k")
    lab.sliders["time"].value = 0.2
    ahead = lab.widget.ahead
    assert ahead["name"] == "time"
    assert [e["values"]["time"] for e in ahead["entries"]] == pytest.approx([0.21, 0.19])
    for entry in ahead["entries"]:
        truth = _moved(Lab, time=entry["values"]["time"])
        assert entry["readouts"] == truth.readouts and entry["status"] == truth.status


def test_a_preset_keeps_looking_ahead_along_the_focused_slider():
    lab = Lab()
    _focus(lab, "c")
    lab.buttons["damped"].click()              # moves several sliders at once
    ahead = lab.widget.ahead
    c = lab.widget.values["c"]
    assert ahead["name"] == "c"
    step = lab.sliders["c"].slider.step
    assert [e["values"]["c"] for e in ahead["entries"]] == pytest.approx([c + step, c - step])


def test_at_the_end_of_its_range_a_slider_has_one_neighbour():
    lab = Lab()
    top = lab.sliders["k"].slider.max
    lab.sliders["k"].value = top
    assert [e["values"]["k"] for e in lab.widget.ahead["entries"]] == pytest.approx(
        [top - lab.sliders["k"].slider.step])


def test_a_lesson_panel_looks_ahead_too():
    panel = modal.panel()
    name = next(iter(panel.controls))
    _focus(panel, name)
    s = panel.controls[name].slider
    v = panel.controls[name].value
    _check_entries(panel, modal.panel, name,
                   [x for x in (v + s.step, v - s.step) if s.min <= x <= s.max])


def test_a_choice_slider_looks_at_the_options_beside_it():
    panel = numerical.panel()
    options = [v for _, v in panel.controls["h"].slider.options]
    i = options.index(panel.controls["h"].value)
    _focus(panel, "h")
    expected = [options[j] for j in (i + 1, i - 1) if 0 <= j < len(options)]
    _check_entries(panel, numerical.panel, "h", expected)


def test_values_that_cannot_be_computed_are_left_out():
    def view(x):
        if x > 1.0:
            raise ValueError(f"x (m) must be at most 1, got {x}")
        t = np.linspace(0.0, 1.0, 5)
        return view_panel.View([Plot([Curve("y", "y", t, x * t)], xlabel="t (s)", ylabel="y (m)")],
                            "A line.", [("x (m)", f"{x:.2f}")])

    panel = view_panel.LivePanel(view, {"x": view_panel.slider("x", 1.0, 0.0, 2.0, 0.5, "m")})
    _focus(panel, "x")
    assert [e["values"]["x"] for e in panel.widget.ahead["entries"]] == [0.5]


@pytest.mark.parametrize("message", [
    {"event": "focus", "name": "no-such-slider"}, {"event": "focus"},
    {"event": "focus", "name": ["k"]}, {"event": "focus", "name": None}])
def test_a_focus_message_naming_no_slider_is_ignored(message):
    lab = Lab()
    lab.widget._on_custom_msg(lab.widget, message, [])
    assert lab.widget.ahead == {}


@pytest.mark.parametrize("control, value, expected", [
    ({"min": 1.0, "max": 20.0, "step": 0.5, "decimals": 1}, 8.0, [8.5, 7.5]),
    ({"min": 0.0, "max": 1.0, "step": 0.01, "decimals": 2}, 0.1, [0.11, 0.09]),
    ({"min": 0.0, "max": 1.0, "step": 0.01, "decimals": 2}, 1.0, [0.99]),
    ({"min": 0.0, "max": 1.0, "step": 0.01, "decimals": 2}, 0.0, [0.01]),
    ({"min": -0.2, "max": 0.2, "step": 0.01, "decimals": 2}, -0.01, [0.0, -0.02]),
    ({"min": 0.0, "max": 1.0, "step": 0.0, "decimals": 2}, 0.5, []),
    ({"options": ["a", "b", "c"], "values": [0.1, 0.2, 0.4]}, 0.2, [0.4, 0.1]),
    ({"options": ["a", "b", "c"], "values": [0.1, 0.2, 0.4]}, 0.3, []),
])
def test_neighbours_are_the_values_a_key_press_gives(control, value, expected):
    # What live.js's snap() makes of the browser's value after ArrowRight / ArrowLeft.
    assert neighbours(control, value) == pytest.approx(expected, rel=1e-12, abs=1e-12)


def test_slider_values_from_the_browser_are_echoed_back():
    # The echo is what moves the sliders back to the values the kernel took last when a
    # preset's update crosses a key press in flight (the kernel answers the press after it).
    lab = Lab()
    sent = []
    lab.widget._send = lambda msg, buffers=None: sent.append(msg)
    values = {**lab.widget.values, "k": 8.5}
    lab.widget.set_state({"values": values, "request": 1})
    echoes = [m["state"] for m in sent if m.get("method") == "echo_update"]
    assert echoes and echoes[0]["values"] == values and echoes[0]["request"] == 1
    assert lab.state.settings.k == 8.5


@pytest.mark.parametrize("bad", ["x", None, float("nan"), float("inf"), 1e308, True, [8.0]])
def test_a_focus_after_values_the_lab_refused_raises_nothing(bad):
    lab = Lab()
    lab.widget.values = {**lab.widget.values, "k": bad}      # what a tampered page could send
    assert "Cannot compute" in lab.widget.readouts
    before = dict(lab.widget.ahead)
    lab.widget._on_custom_msg(lab.widget, {"event": "focus", "name": "k"}, [])
    assert lab.widget.ahead == before


def test_moving_back_to_the_lab_state_clears_an_error():
    lab = Lab()
    good = dict(lab.widget.values)
    readouts = lab.widget.readouts
    lab.widget.values = {**good, "k": -1.0}
    assert "Cannot compute" in lab.widget.readouts
    lab.widget.values = good                    # the state never left these values
    assert lab.widget.readouts == readouts


def _updates(widget):
    """Record the names every update message of the widget carries from now on."""
    sent = []
    widget._send = lambda msg, buffers=None: sent.append(
        set(msg.get("state", {})) | {path[0] for path in msg.get("buffer_paths", [])})
    return sent


def test_every_answer_tells_the_browser_to_redraw():
    # The browser redraws on a new `frame`; Reset after moving only an initial speed gives
    # new curves with the same index, cursors, limits, description and ack.
    lab = Lab()
    lab.sliders["theta_dot0"].value = 1.0
    sent = _updates(lab.widget)
    lab.buttons["reset"].click()
    assert any("data" in s for s in sent)
    assert all("frame" in s for s in sent if "data" in s), sent
    assert any("frame" in s for s in sent)


def test_an_answer_to_the_same_request_number_still_reaches_the_browser():
    # A second view of the same widget (or a reloaded page) numbers its requests from 1
    # too; its first request must still get a frame back, or it waits for its watchdog.
    lab = Lab()
    lab.widget.set_state({"values": {**lab.widget.values, "theta_dot0": 1.0}, "request": 1})
    sent = _updates(lab.widget)
    lab.widget.set_state({"values": {**lab.widget.values, "theta_dot0": 2.0}, "request": 1})
    assert any("frame" in s for s in sent), sent
    sent.clear()
    lab.widget.acknowledge()
    assert any("frame" in s for s in sent), sent


def test_a_view_that_fails_with_an_arithmetic_error_still_answers():
    def view(x):
        inverse = 1.0 / x                        # ZeroDivisionError at x = 0
        t = np.linspace(0.0, 1.0, 5)
        return view_panel.View([Plot([Curve("y", "y", t, t * inverse)], xlabel="t (s)",
                                  ylabel="y (1/m)")], "A line.", [("1/x (1/m)", f"{inverse:.2f}")])

    panel = view_panel.LivePanel(view, {"x": view_panel.slider("x", 1.0, 0.0, 2.0, 0.5, "m")})
    panel.widget.set_state({"values": {"x": 0.0}, "request": 1})
    assert "Cannot compute" in panel.widget.readouts
    assert panel.widget.frame["ack"] == 1
