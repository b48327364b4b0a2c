"""The lab's kernel-side logic, without a browser.

Reference figures come from the seed lesson's printed values, from the RK4
integration of the original equations (``fj.simulate``), or from the
Gauss-Legendre damper loss (``damper_loss_exact``), never from the lab itself.
"""

from __future__ import annotations

import base64
import re

import numpy as np
import pytest
from seed_figures import DEFAULT_READOUTS as SEED_DEFAULT  # free release at 0.10 s

import flexjoint as fj
from flexjoint.core.energy import cumulative_damper_loss
from flexjoint.lessons.lab import (
    CHART_STRIDE,
    CONTROLS,
    GRID,
    PANELS,
    STATIC_NOTE,
    Lab,
    LabState,
    Settings,
    lab_figure,
    panel_view,
    readout_html,
)
from flexjoint.view.chart import png_html
from flexjoint.view.live import STATIC_CLASS, LiveView


def shown(state, *keys):
    values = state.readouts()
    return [fj.fmt(values[k]) for k in keys]


def test_default_readouts_are_the_seeds():
    state = LabState()
    values = state.readouts()
    assert {k: fj.fmt(values[k]) for k in SEED_DEFAULT} == SEED_DEFAULT
    assert state.settings.time == 0.1 and state.preset_name == "free"


@pytest.mark.parametrize("name, time, expected", [
    # (preset, replay time, {readout: seed's printed figure})
    ("damped", 0.1, {"twist": "-0.016094", "transmitted_torque": "-0.337821",
                     "stored_energy": "0.009778", "damper_loss": "0.030222"}),
    ("balanced", 0.1, {"twist": "0.072559", "transmitted_torque": "0.711138",
                       "stored_energy": "0.024474", "relative_equilibrium_twist": "0.062500"}),
    ("held", 0.1, {"twist": "0.062500", "transmitted_torque": "0.500000",
                   "stored_energy": "0.015625"}),
    ("accelerate", 1.0, {"theta": "2.540056", "q": "2.489986", "twist": "0.050070",
                         "transmitted_torque": "0.400781", "stored_energy": "1.260028"}),
])
def test_presets_give_the_seeds_figures(name, time, expected):
    state = LabState(Settings(time=time))
    state.apply_preset(name)
    assert dict(zip(expected, shown(state, *expected))) == expected
    assert state.preset_name == name


def test_presets_keep_the_replay_time_and_reset_restores_the_free_release():
    state = LabState()
    state.update(time=0.37, k=20.0, theta_dot0=1.0)
    state.apply_preset("damped")
    assert state.settings.time == 0.37 and state.settings.theta_dot0 == 0.0
    assert state.settings.c == fj.PRESETS["damped"].c
    state.reset()
    assert state.settings == Settings() and state.settings.time == 0.1
    assert shown(state, "twist") == ["-0.061727"]


def test_moving_the_replay_time_does_not_start_a_new_experiment():
    state = LabState()
    response = state.response
    assert state.update(time=0.5) is False and state.response is response
    assert state.update(k=9.0) is True and state.response is not response


@pytest.mark.parametrize("changes", [
    {},
    {"c": 0.2},
    {"c": 1.5, "theta_dot0": 2.0, "q_dot0": -1.0, "u": 0.3, "load": -0.4},
    {"k": 1.0, "c": 0.3, "twist": -0.2, "u": -1.0, "load": 1.0},
    {"k": 32.0, "c": 0.05, "theta_dot0": -5.0, "time": 0.73},
])
def test_lab_state_agrees_with_rk4(changes):
    state = LabState()
    state.update(**changes)
    s = state.settings
    duration = round(s.time, 2)
    rk4 = fj.simulate(fj.Joint(k=s.k, c=s.c), duration, theta0=s.twist,
                      theta_dot0=s.theta_dot0, q_dot0=s.q_dot0, u=s.u, load=s.load).final
    at = state.at_cursor()
    np.testing.assert_allclose([at.theta, at.q, at.theta_dot, at.q_dot], rk4,
                               rtol=1e-8, atol=1e-9)
    # The chart's curves are the same experiment.
    i = int(round(duration * 1000))
    series = state.series()
    np.testing.assert_allclose([series["theta"][i], series["q"][i]], rk4[:2],
                               rtol=1e-8, atol=1e-9)


@pytest.mark.parametrize("c, speeds", [(0.2, (0.0, 0.0)), (0.7155, (0.0, 0.0)),
                                       (1.5, (3.0, -2.0)), (0.01, (0.0, 1.0))])
def test_cumulative_damper_loss_matches_gauss_legendre(c, speeds):
    state = LabState(Settings(c=c, theta_dot0=speeds[0], q_dot0=speeds[1]))
    loss = state.series()["loss"]
    exact = state.response.damper_loss_exact
    assert loss[0] == 0.0
    # Simpson on 0.25 ms panels: error ~h**4, a few 1e-9 J for the fastest decay here.
    np.testing.assert_allclose(loss, exact, rtol=1e-6, atol=1e-10)
    # ...and with the energy balance it closes the ledger on the whole grid.
    r = state.response
    residual = r.motor_work - r.load_work - (r.stored_energy - r.initial_energy) - loss
    np.testing.assert_allclose(residual, 0.0, atol=1e-7)


def test_cumulative_damper_loss_needs_an_even_grid():
    r = fj.solve(fj.Joint(k=8, c=0.2), np.array([0.0, 0.1, 0.3]), theta0=0.1)
    with pytest.raises(ValueError, match="evenly spaced"):
        cumulative_damper_loss(r)


def test_the_lab_view_holds_every_series_in_panel_order():
    lab = Lab(Settings(c=0.2, u=0.5))
    order = [[key for key, *_ in series] for _, _, _, series in PANELS]
    view = panel_view(**lab.widget.values)
    sent = GRID[::CHART_STRIDE]
    assert sent.size == 501 and [[c.key for c in p.curves] for p in view.plots] == order
    series = lab.state.series()
    for plot in view.plots:
        for curve in plot.curves:
            np.testing.assert_array_equal(curve.x, sent)
            np.testing.assert_array_equal(curve.y, series[curve.key][::CHART_STRIDE])
        assert plot.cursor == 0.1 and plot.cursor_label == "Replay time 0.10 s"
    eq = (0.08 * 0.5) / (0.1 * 8.0)  # (Jl*u + Jm*load) / ((Jm + Jl) k)
    np.testing.assert_allclose(series["twist_eq"], eq, rtol=1e-15)
    assert [p["title"] for p in lab.widget.spec["plots"]] == [t for _, t, _, _ in PANELS]
    assert lab.widget.spec["view"] == "lab"    # lab.js computes it in the browser


@pytest.mark.parametrize("changes, fragment", [
    ({"k": 0.5}, r"k \(N m/rad\) must lie in the lab's range \[1.0, 32.0\]"),
    ({"c": -0.1}, r"c \(N m s/rad\)"),
    ({"time": 1.5}, r"time \(s\)"),
    ({"twist": float("nan")}, r"twist \(rad\)"),
])
def test_out_of_range_controls_name_the_control_and_unit(changes, fragment):
    with pytest.raises(ValueError, match=fragment):
        LabState().update(**changes)


def test_bad_control_names_and_types_are_reported():
    with pytest.raises(ValueError, match="unknown lab control"):
        LabState().update(stiffness=8)
    with pytest.raises(TypeError, match=r"k \(N m/rad\) must be a real number"):
        Settings(k="8")
    with pytest.raises(ValueError, match="preset must be one of"):
        LabState().apply_preset("wobble")


def test_readout_html_shows_what_readouts_computes():
    state = LabState()
    page = readout_html(state)
    values = state.readouts()
    found = dict(re.findall(r'data-key="(\w+)">([^<]*)<', page))
    for key, text in found.items():
        assert text == fj.fmt(values[key]), key
    assert {"twist", "natural_frequency_hz", "kinetic_energy", "load_work"} <= set(found)
    assert "Readouts at 0.10 s" in page and "Energy and work at 0.10 s (J)" in page
    assert "Undamped twist" in page


def test_every_lab_readout_row_is_read_with_its_label():
    page = readout_html(LabState())
    rows = re.findall(r'<div class="fj-readout"[^>]*>|<tr[^>]*>', page)
    assert len(rows) > 10 and all('aria-atomic="true"' in row for row in rows), rows


def test_controls_cover_the_seed_defaults():
    defaults = Settings()
    for ctl in CONTROLS:
        value = getattr(defaults, ctl.name)
        assert ctl.low <= value <= ctl.high
        steps = (value - ctl.low) / ctl.step
        assert abs(steps - round(steps)) < 1e-9, ctl.name  # the default is on the grid
    c_ctl = next(ctl for ctl in CONTROLS if ctl.name == "c")
    assert c_ctl.high > fj.Joint(k=8).critical_damping


# -- the widget, driven from Python as the browser would ---------------------------

def test_lab_widget_buttons_and_sliders():
    lab = Lab()
    assert repr(lab) == ("Lab(k=8, c=0, twist=0.1, u=0, load=0, theta_dot0=0, "
                         "q_dot0=0, time=0.1)")
    assert "0x" not in repr(lab.widget)

    def shown():  # what the browser shows for the lab's values (lab.js is its twin)
        return panel_view(**lab.widget.values).readouts_html

    assert 'data-key="twist">-0.061727<' in shown()
    lab.buttons["damped"].click()
    assert lab.sliders["c"].value == fj.PRESETS["damped"].c
    assert lab.state.settings.c == fj.PRESETS["damped"].c            # the state followed
    assert 'data-key="twist">-0.016094<' in shown()
    assert 'data-key="transmitted_torque">-0.337821<' in shown()
    assert fj.fmt(lab.state.readouts()["twist"]) == "-0.016094"

    lab.sliders["k"].value = 16.0
    hz = fj.fmt(fj.Joint(k=16).natural_frequency_hz)
    assert f'data-key="natural_frequency_hz">{hz}<' in shown()

    # the browser moves the replay time: the kernel learns it, the experiment stays solved
    solved = lab.state.response
    lab.widget.set_state({"values": {**lab.widget.values, "time": 0.42}})
    assert lab.state.settings.time == 0.42 and lab.state.response is solved
    assert "Readouts at 0.42 s" in shown()

    lab.buttons["reset"].click()
    assert lab.state.settings == Settings()
    assert [lab.sliders[ctl.name].value for ctl in CONTROLS] == [
        getattr(Settings(), ctl.name) for ctl in CONTROLS]
    assert 'data-key="twist">-0.061727<' in shown()


def test_each_button_carries_the_values_its_preset_sets():
    buttons = {b["name"]: b for b in Lab().widget.spec["buttons"]}
    for name, p in fj.PRESETS.items():
        state = LabState(Settings(time=0.37))
        state.apply_preset(name)   # the Python reference: the preset, replay time kept
        moved = {**Lab(Settings(time=0.37)).widget.values, **buttons[name]["values"]}
        assert Settings(**moved) == state.settings, name
    assert Settings(**buttons["reset"]["values"]) == Settings()


def test_values_the_lab_refuses_leave_the_state_as_it_was():
    lab = Lab()
    before = lab.state.settings
    lab.widget.set_state({"values": {**lab.widget.values, "k": 1e9}})   # a tampered page
    assert lab.state.settings == before


def test_lab_sliders_are_labelled_with_their_units():
    spec = {c["name"]: c for c in Lab().widget.spec["controls"]}
    assert set(spec) == {ctl.name for ctl in CONTROLS}
    for ctl in CONTROLS:
        assert spec[ctl.name]["label"] == f"{ctl.label} ({ctl.unit})"
        assert spec[ctl.name]["unit"] == ctl.unit and not spec[ctl.name]["box"]
    with pytest.raises(ValueError, match=r"Stiffness k \(N m/rad\) slider value must lie"):
        Lab().sliders["k"].value = 40.0


def test_regime_line_follows_damping_across_critical():
    lab = Lab()
    critical = fj.Joint(k=8).critical_damping  # 0.715542 N m s/rad
    seen = []
    for c in (0.0, 0.5, 0.71, 0.72, 1.5):
        lab.sliders["c"].value = c
        line = panel_view(**lab.widget.values).status_html
        seen.append(re.search(r'data-regime="(\w+)"', line).group(1))
    assert 0.71 < critical < 0.72
    assert seen == ["undamped", "underdamped", "underdamped", "overdamped", "overdamped"]
    assert "0.7155 N m s/rad" in line


def test_initial_speed_without_torque_keeps_the_mean_turning():
    state = LabState(Settings(c=0.5, theta_dot0=1.0, twist=0.0))
    values = state.readouts()
    # Momentum Jm*theta_dot0 = 0.02 shared by J = 0.1: mean speed 0.2 rad/s forever.
    np.testing.assert_allclose(state.response.mean_speed, 0.2, rtol=1e-12)
    assert "keeps turning" in values["status"]


def test_static_figure_has_three_labelled_charts():
    state = LabState()
    fig = lab_figure(state)
    axes = fig.get_axes()
    assert len(axes) == 3
    assert [ax.get_ylabel() for ax in axes] == ["Twist (rad)", "Angle (rad)", "Energy (J)"]
    assert axes[-1].get_xlabel() == "Time (s)"
    for ax in axes:
        assert ax.get_legend() is not None
        assert any("Replay time 0.10 s" == t.get_text() for t in ax.get_legend().get_texts())


@pytest.mark.parametrize("preset", ["free", "accelerate"])
def test_static_figure_keeps_its_legends_off_the_curves(preset, layout_problems):
    state = LabState()
    state.apply_preset(preset)
    chart = state.figure()
    assert layout_problems(chart) == []          # legends above the axes, nothing cut off
    assert chart.description == state.description()
    twist = chart.lines["twist"]
    np.testing.assert_allclose(twist.get_ydata(), state.response.twist, rtol=0, atol=0)


def test_lab_text_uses_minus_signs_and_single_brackets():
    labels = [label for _, _, _, series in PANELS for _, label, _, _ in series]
    assert not any(" - " in label for label in labels), labels
    text = LabState().report() + readout_html(LabState())
    assert not re.search(r"\([^()]*\) \(", text), "a label with two brackets in a row"


def test_lab_bundle_carries_the_static_figure_beside_the_widget():
    lab = Lab()
    lab.buttons["damped"].click()
    bundle, metadata = lab._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle     # live front ends draw this
    assert base64.b64decode(bundle["image/png"]) == lab.figure().png()   # GitHub/nbviewer: this
    assert metadata == {"image/png": {"alt": lab.state.description()}}
    assert bundle["text/html"] == png_html(bundle["image/png"], lab.state.description())
    assert bundle["text/plain"] == repr(lab) == (
        "Lab(k=8, c=0.2, twist=0.1, u=0, load=0, theta_dot0=0, q_dot0=0, time=0.1)")


def test_static_view_is_the_report_in_a_block_the_live_lab_hides():
    state = LabState()
    bundle = state.static_view()._repr_mimebundle_()
    assert bundle["text/plain"] == f"{STATIC_NOTE}\n{state.description()}\n{state.report()}"
    html_text = bundle["text/html"]
    # it names the lab's builder and its values: the static site mounts the live lab there
    assert html_text.startswith(f'<div class="{STATIC_CLASS}" data-fj-panel="flexjoint.lessons.lab:Lab"'
                                ' data-fj-values="{&quot;c&quot;: 0.0, &quot;k&quot;: 8.0,')
    assert "Twist (rad)" in html_text and SEED_DEFAULT["twist"] in html_text
    assert not re.search(r"kernel|GitHub|cell", STATIC_NOTE, re.I)
    # The live view's CSS reaches the page only with a live view, and it hides the block.
    assert re.search(rf"\.{STATIC_CLASS}\s*{{\s*display:\s*none;\s*}}", LiveView._css)


def test_saved_lab_notebook_reads_without_a_kernel():
    from pathlib import Path

    import nbformat

    nb = nbformat.read(Path(__file__).resolve().parents[1] / "notebooks" / "07_lab.ipynb", 4)
    outputs = [out for cell in nb.cells if cell.cell_type == "code" for out in cell.outputs]
    lab_out = next(o for o in outputs if "application/vnd.jupyter.widget-view+json"
                   in o.get("data", {}))
    assert "image/png" in lab_out.data                   # what GitHub and nbviewer show
    assert lab_out.metadata["image/png"]["alt"] == LabState().description()
    assert lab_out.data["text/plain"] == repr(Lab())
    static = outputs[outputs.index(lab_out) + 1]
    assert static.data["text/html"].startswith(f'<div class="{STATIC_CLASS}"')
    assert static.data["text/plain"] == repr(LabState().static_view())
