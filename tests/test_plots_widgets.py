"""Charts and live panels: labels with units, legends, descriptions, in-place updates.

Reference values come from the seed lesson or from flexjoint's core
functions evaluated independently of the chart/panel code.
"""

import base64
import html
import re
import subprocess
import sys

import numpy as np
import pytest
from chart_checks import UNIT, curve

import flexjoint as fj
from flexjoint.lessons import common, coupling, damping, modal, numerical, start, twist
from flexjoint.view import chart as view_chart
from flexjoint.view import panel
from flexjoint.view.chart import png_html


def _charts():
    yield coupling.release_chart()
    yield coupling.torque_split_chart()
    yield twist.restart_chart()
    for view in (start.panel_view, coupling.panel_view, twist.panel_view,
                 modal.panel_view):
        v = view()
        yield view_chart.chart(v.plots, v.description)


@pytest.mark.parametrize("chart", list(_charts()), ids=lambda c: c.description[:30])
def test_every_chart_is_labelled_with_units_legend_and_description(chart):
    from matplotlib.figure import Figure

    assert isinstance(chart.figure, Figure)
    for ax in chart.axes:
        assert UNIT.search(ax.get_xlabel()), ax.get_xlabel()
        assert UNIT.search(ax.get_ylabel()), ax.get_ylabel()
        legend = ax.get_legend()
        assert legend is not None and len(legend.get_texts()) >= 1
        labels = {t.get_text() for t in legend.get_texts()}
        assert labels == {ln.get_label() for ln in ax.get_lines() if not
                          ln.get_label().startswith("_")}
    assert chart.description and "\n" not in chart.description
    png = chart.png()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    bundle, metadata = chart._repr_mimebundle_()
    assert set(bundle) == {"image/png", "text/html", "text/plain"}
    assert bundle["text/plain"] == chart.description
    assert metadata == {"image/png": {"alt": chart.description}}    # alt text of the stored PNG
    # JupyterLab, Voila and nbconvert show the text/html: the same PNG, with the alt text
    assert bundle["text/html"] == (f'<img src="data:image/png;base64,{bundle["image/png"]}" '
                                   f'alt="{html.escape(chart.description)}">')
    assert "0x" not in repr(chart)


def test_chart_colours_are_okabe_ito():
    from matplotlib.colors import to_hex

    from flexjoint.view.style import OKABE_ITO

    allowed = {v.lower() for v in OKABE_ITO.values()}
    for chart in _charts():
        for ax in chart.axes:
            for line in ax.get_lines():
                assert to_hex(line.get_color()) in allowed


def test_png_has_fixed_size_and_is_deterministic():
    a, b = coupling.release_chart(), coupling.release_chart()
    assert a.png() == b.png()
    w, h = a._canvas.get_width_height()
    assert (w, h) == (int(view_chart.WIDTH * view_chart.DPI), int(a.figure.get_figheight() * view_chart.DPI))


def test_chart_update_changes_line_data_in_place():
    t = common.time_grid()
    first = fj.solve(fj.Joint(k=8), t, theta0=0.1)
    c = view_chart.chart([common.twist_plot(first)], "twist")
    line = c.lines["twist"]
    n_artists = len(c.axes[0].get_children())
    second = fj.solve(fj.Joint(k=16), t, theta0=0.05)
    c.update([common.twist_plot(second)], "new description")
    assert c.lines["twist"] is line
    assert len(c.axes[0].get_children()) == n_artists
    np.testing.assert_allclose(line.get_ydata(), second.twist, rtol=0, atol=0)
    lo, hi = c.axes[0].get_ylim()
    assert lo <= second.twist.min() and hi >= second.twist.max() and hi < 0.1
    assert c.description == "new description"


def test_chart_rejects_bad_declarations():
    t = common.time_grid()
    with pytest.raises(ValueError, match="unit"):
        view_chart.chart([view_chart.Plot([view_chart.Curve("a", "a", t, t)], "Time", "Twist (rad)")], "d")
    with pytest.raises(ValueError, match="description"):
        view_chart.chart([view_chart.Plot([view_chart.Curve("a", "a", t, t)], "Time (s)", "Twist (rad)")], " ")
    with pytest.raises(ValueError, match="twice"):
        view_chart.chart([view_chart.Plot([view_chart.Curve("a", "a", t, t), view_chart.Curve("a", "b", t, t)],
                                "Time (s)", "Twist (rad)")], "d")
    with pytest.raises(ValueError, match="color"):
        view_chart.chart([view_chart.Plot([view_chart.Curve("a", "a", t, t, "red")],
                                "Time (s)", "Twist (rad)")], "d")
    c = coupling.release_chart()
    with pytest.raises(ValueError, match="not in this chart"):
        c.update([view_chart.Plot([view_chart.Curve("zzz", "z", t, t)], "Time (s)", "Twist (rad)"),
                  view_chart.Plot([], "Time (s)", "Angle (rad)")])


def test_chart_values_come_from_the_model():
    # seed: damped release at 0.10 s, transmitted torque -0.337821 N m
    c = coupling.torque_split_chart()
    t, y = c.lines["transmitted"].get_data()
    i = int(np.argmin(np.abs(t - 0.1)))
    assert t[i] == pytest.approx(0.1, abs=1e-12)
    assert y[i] == pytest.approx(-0.337821, abs=5e-7)
    # restart chart: new equilibrium is load / k_new = 0.03125 rad
    r = twist.restart_chart()
    assert np.all(r.lines["new_equilibrium"].get_ydata() == pytest.approx(0.5 / 16))
    assert "0.03125" in r.description


@pytest.mark.parametrize("chart", list(_charts()), ids=lambda c: c.description[:30])
def test_nothing_is_clipped_and_legends_fit(chart, layout_problems):
    assert layout_problems(chart) == []
    assert chart.figure.subplotpars.left >= 0.14      # room for labels such as -0.025


def test_long_legends_wrap_into_rows_that_fit(layout_problems):
    t = common.time_grid()
    curves = [view_chart.Curve(f"c{i}", f"a rather long legend entry number {i}", t, i * t, "motor")
              for i in range(5)]
    c = view_chart.chart([view_chart.Plot(curves[:2], "Time (s)", "Angle (rad)"),
                     view_chart.Plot(curves[2:], "Time (s)", "Angle (rad)")], "Five long entries.")
    legend = c.axes[1].get_legend()
    assert -(-len(legend.get_texts()) // legend._ncols) > 1   # three long entries need rows
    assert layout_problems(c) == []                          # and the layout made room


def test_no_pyplot_figures_left_open():
    import matplotlib.pyplot as plt

    before = plt.get_fignums()
    list(_charts())
    twist.panel().set(k=16)
    assert plt.get_fignums() == before == []


def test_import_flexjoint_stays_light():
    code = ("import sys, flexjoint; "
            "print(any(m.startswith(('matplotlib', 'ipywidgets', 'flexjoint.plots', "
            "'flexjoint.widgets')) for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


# -- live panels -----------------------------------------------------------------------
def test_release_panel_matches_the_seed_default():
    p = start.panel()
    got = p.readout_values()
    assert got["Motor coordinate θ (rad)"] == "-0.029382"
    assert got["Load angle q (rad)"] == "0.032345"
    assert got["Twist δ (rad)"] == "-0.061727"
    assert got["Transmitted torque (N m)"] == "-0.493818"


def test_hold_panel_update_changes_readouts_and_lines():
    p = twist.panel()
    assert p.readout_values()["Static twist δ = τl/k (rad)"] == "0.062500"   # seed
    assert p.readout_values()["Static twist (degrees)"] == "3.581"             # seed: about 3.58
    assert p.readout_values()["Twist at 0.1 s from zero twist (rad)"] == "0.072559"  # seed
    p.set(k=16.0)
    expected = fj.solve(fj.Joint(k=16, c=0.2), common.time_grid(), u=0.5, load=0.5)
    np.testing.assert_allclose(curve(p, "twist")[1], expected.twist, rtol=0, atol=1e-15)
    np.testing.assert_allclose(curve(p, "equilibrium")[1], 0.03125)
    np.testing.assert_array_equal(curve(p, "twist")[0], common.time_grid())
    assert p.readout_values()["Static twist δ = τl/k (rad)"] == "0.031250"    # seed
    assert "0.031250" in panel.readout_html(p.current)
    assert p.controls["k"].value == 16.0


def test_moving_a_slider_updates_the_panel():
    p = modal.panel()
    p.widget.set_state({"values": {"k": 8.0, "u": 0.5, "load": 0.0}})  # a browser move
    got = p.readout_values()
    assert got["Relative equilibrium δ_eq (rad)"] == "0.050000"      # seed
    assert got["Common acceleration (rad/s²)"] == "5.000000"         # seed
    r = fj.solve(fj.Joint(k=8), common.time_grid(), theta0=0.1, u=0.5)
    np.testing.assert_allclose(curve(p, "mean")[1], r.mean_angle, atol=1e-15)
    assert "5.000" in p.current.description
    p.controls["u"].value = 0.0          # from code, the same path
    assert p.readout_values()["Common acceleration (rad/s²)"] == "0.000000"


def test_modal_panel_keeps_the_twist_on_its_own_axis():
    # alpha runs away under a net torque; the twist and its centre keep their own plot
    p = modal.panel()
    p.set(u=-1.0, load=0.0)
    top, bottom = p.current.plots
    assert {c.key for c in top.curves} == {"theta", "q", "mean"}
    assert {c.key for c in bottom.curves} == {"twist", "equilibrium"}
    assert np.ptp(curve(p, "twist")[1]) < 0.5 and abs(curve(p, "mean")[1][-1]) > 1.0
    assert curve(p, "equilibrium")[1][0] == pytest.approx(-0.08 / 0.8)   # Jl u / (J k), rad


def test_modal_panel_default_is_the_seed_release():
    got = modal.panel().readout_values()
    assert got["Reduced inertia μ (kg m²)"] == "0.016000"
    assert got["Natural frequency ωn (rad/s)"] == "22.360680"
    assert got["Natural frequency (Hz)"] == "3.558813"
    assert float(got["Period (s)"]) == pytest.approx(0.281, abs=5e-4)
    assert got["Initial mean angle α (rad)"] == "0.020000"
    assert got["θ after half a period (rad)"] == "-0.060000"
    assert got["q after half a period (rad)"] == "0.040000"


def test_gear_panel_preserves_energy_and_power():
    p = coupling.panel()
    got = p.readout_values()
    assert got["Reflected motor inertia Jm (kg m²)"] == "0.020000"   # the seed's Jm at N = 10
    p.set(N=25.0)
    got = p.readout_values()
    assert float(got["Reflected motor inertia Jm (kg m²)"]) == pytest.approx(
        fj.reflect_rotor_inertia(coupling.GEAR_ROTOR_INERTIA, 25.0), abs=5e-7)
    assert got["Rotor kinetic energy (J)"] == got["Joint-side kinetic energy (J)"]
    assert got["Rotor power (W)"] == got["Joint-side power (W)"]
    x, y = curve(p, "now")
    assert x[0] == 25.0 and y[0] == pytest.approx(25.0 ** 2 * coupling.GEAR_ROTOR_INERTIA)
    assert not any(re.search(r"\([^()]*\) \(", label) for label in got), "a doubled unit"


def test_panel_set_rejects_unknown_controls_and_a_view_error_names_the_parameter():
    p = twist.panel()
    with pytest.raises(ValueError, match="unknown control"):
        p.set(stiffness=3)

    def bad_view(k=1.0):
        return twist.panel_view(k=k) if k > 0 else fj.Joint(k=k)

    q = panel.LivePanel(bad_view, {"k": panel.slider("k", 8.0, -1.0, 10.0, 0.5, "N m/rad")})
    q.set(k=-1.0)                                  # the browser would say "Cannot compute"
    with pytest.raises(ValueError, match=r"k \(N m/rad\) must be greater than 0"):
        q.current


def test_every_readout_row_is_read_with_its_label():
    # In the live view's aria-live region a screen reader announces what
    # changed; an atomic row makes it say the label with the new value.
    html = panel.readout_html(modal.panel().current)
    rows = re.findall(r"<tr[^>]*>", html)
    assert rows and all('aria-atomic="true"' in row for row in rows), rows


def test_panel_and_snapshot_reprs_are_stable():
    p = twist.panel()
    assert repr(p) == "LivePanel(load = 0.5, k = 8)"
    bundle, metadata = p._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert bundle["text/plain"] == p.current.description               # stable, one line
    assert base64.b64decode(bundle["image/png"]) == p.figure().png()   # GitHub, nbviewer
    assert metadata == {"image/png": {"alt": p.current.description}}
    assert bundle["text/html"] == png_html(bundle["image/png"], p.current.description)
    static = p.static_view()._repr_mimebundle_()
    assert static["text/html"].startswith('<div class="fj-static-view"')
    assert panel.STATIC_NOTE in static["text/plain"] and "LivePanel" not in static["text/plain"]
    s = p.snapshot()
    assert "0x" not in repr(s) and "0x" not in repr(p.widget)
    assert repr(s).splitlines()[0] == p.current.description
    assert "Static twist δ = τl/k (rad)" in panel.readout_text(p.current)


def test_slider_validates_its_default():
    with pytest.raises(ValueError, match=r"k \(N m/rad\)"):
        panel.slider("k", 50.0, 1.0, 32.0, 0.5, "N m/rad")
    s = panel.slider("k", 8.0, 1.0, 32.0, 0.5, "N m/rad")
    assert s.label == "k (N m/rad)" and s.decimals == 1
    spec = s.spec()
    assert spec["unit"] == "N m/rad" and spec["step"] == 0.5 and not spec["box"]
    h = panel.choice("h", 0.005, numerical.RK4_PANEL_STEPS, "s")
    assert h.spec()["options"][2] == "0.005" and h.spec()["values"][2] == 0.005


def test_panel_set_refuses_values_the_slider_would_clamp():
    p = damping.panel()
    before = p.readout_values()
    with pytest.raises(ValueError, match=re.escape(
            "k (N m/rad) slider value must lie in [1.0, 32.0], got -1")):
        p.set(k=-1)
    with pytest.raises(ValueError, match=r"c \(N m s/rad\) slider value must lie in \[0\.0, 3\.0\]"):
        p.set(k=16.0, c=3.5)          # nothing moves when one value is bad
    with pytest.raises(ValueError, match=r"k \(N m/rad\) slider value must lie"):
        p.set(k=float("nan"))
    with pytest.raises(TypeError, match=r"k \(N m/rad\) slider value must be a real number"):
        p.set(k="8")
    assert p.values == {"k": 8.0, "c": 0.2} and p.readout_values() == before
    step = numerical.panel()
    with pytest.raises(ValueError, match=r"h \(s\) slider value must be one of"):
        step.set(h=0.003)
    p.set(k=32.0)                     # the ends of the range are allowed
    assert p.controls["k"].value == 32.0


def test_table_aligns_columns_and_leaves_nan_blank():
    t = panel.table([("experiment", ["free", "held"], ""),
                       ("h (s)", [0.025, 0.0125], ".8f"),
                       ("residual (J)", [-1.28e-4, -0.0], ".3e"),
                       ("shrink", [float("nan"), 18.17], ".1f"),
                       ("|error|", [3e-13, 0.0], "bound")])
    lines = repr(t).splitlines()
    assert lines[0].split() == ["experiment", "h", "(s)", "residual", "(J)", "shrink", "|error|"]
    assert lines[1].split() == ["free", "0.02500000", "-1.280e-04", "<", "1e-12"]
    assert lines[2].split() == ["held", "0.01250000", "-0.000e+00", "18.2", "=", "0"]
    assert len({len(line) for line in lines}) == 1          # right-aligned to one width
    assert panel.table([("x", [-0.0000001], ".3f")]).rows == [["0.000"]]   # never -0.000
    with pytest.raises(ValueError, match="same length"):
        panel.table([("a", [1, 2], ".1f"), ("b", [1], ".1f")])
