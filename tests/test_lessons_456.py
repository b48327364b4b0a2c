"""Figures and live panels of lessons 04-06 (damping, energy, numerical check).

Reference values come from the seed lesson, from closed-form formulas written
out here, from scipy's matrix exponential (``expm_reference`` in conftest) or
from scipy's own quadrature -- never from the chart code under test.
"""

import math
import re

import numpy as np
import pytest
from chart_checks import convention_problems, drawn_spec

import flexjoint as fj
from flexjoint.lessons import common, damping, energy, numerical
from flexjoint.view import chart as view_chart

MU = 0.02 * 0.08 / 0.10          # reduced inertia of the course joint, kg m^2


def _l2_charts():
    damped_at = fj.preset("damped").solve()
    yield damping.damping_regimes_figure()
    yield damping.common_rotation_figure(fj.Joint(k=8, c=0.2))
    yield damping.stiffness_figure()
    yield energy.energy_ledger_figure(fj.preset("damped").solve(common.LESSON_TIMES), cursor=0.1)
    yield energy.damper_loss_convergence_figure(damped_at)
    yield numerical.rk4_convergence_figure(fj.Joint(k=8), 0.1, theta0=0.1)
    yield numerical.agreement_figure("damped", duration=0.2)
    for view in (damping.panel_view(), energy.panel_view(), numerical.panel_view()):
        yield view_chart.chart(view.plots, view.description)


@pytest.fixture(scope="module")
def charts():
    return list(_l2_charts())


def test_every_chart_has_units_legend_colours_and_one_line_description(charts):
    for chart in charts:
        assert convention_problems(chart) == [], chart.description


def test_nothing_is_clipped_and_legends_fit(charts, layout_problems):
    for chart in charts:
        assert layout_problems(chart) == [], chart.description


def test_no_pyplot_state_left_behind(charts):
    import matplotlib.pyplot as plt

    assert plt.get_fignums() == []


# -- lesson 04 ------------------------------------------------------------------------
def test_damping_cases_cover_the_four_regimes_with_the_seed_values():
    joints = damping.damping_cases(fj.Joint(k=8))
    assert [j.regime for j in joints] == ["undamped", "underdamped", "critical", "overdamped"]
    assert joints[1].c == 0.2
    assert round(joints[1].damping_ratio, 6) == 0.279508            # seed
    assert round(joints[2].c, 6) == 0.715542                        # seed
    # a stiffness so low that 0.2 is no longer underdamped still gets an underdamped case
    soft = damping.damping_cases(fj.Joint(k=0.1))
    assert [j.regime for j in soft] == ["undamped", "underdamped", "critical", "overdamped"]


def test_regime_curves_match_closed_forms():
    c = damping.damping_regimes_figure(k=8.0, twist=0.1)
    wn = math.sqrt(8.0 / MU)
    t, free = c.lines["undamped"].get_data()
    np.testing.assert_allclose(free, 0.1 * np.cos(wn * t), rtol=0, atol=1e-12)
    t, crit = c.lines["critical"].get_data()
    np.testing.assert_allclose(crit, 0.1 * (1 + wn * t) * np.exp(-wn * t), rtol=0, atol=1e-9)
    sigma = 0.2 / (2 * MU)
    wd = math.sqrt(wn ** 2 - sigma ** 2)
    t, under = c.lines["underdamped"].get_data()
    np.testing.assert_allclose(
        under, 0.1 * np.exp(-sigma * t) * (np.cos(wd * t) + sigma / wd * np.sin(wd * t)),
        rtol=0, atol=1e-12)
    assert {"0.715542", "0.200"} <= set(re.findall(r"\d+\.\d+", c.description))
    assert c.axes[0].get_ylabel() == "Twist (rad)"


def test_common_rotation_keeps_the_shared_speed(expm_reference):
    joint = fj.Joint(k=8, c=0.2)
    c = damping.common_rotation_figure(joint, spin=1.0, twist=0.1)
    t, mean_speed = c.lines["mean_speed"].get_data()
    np.testing.assert_allclose(mean_speed, 1.0, rtol=0, atol=1e-12)
    ref = expm_reference(joint, t[::100], [0.1, 0.0, 1.0, 1.0])
    np.testing.assert_allclose(c.lines["theta_dot"].get_ydata()[::100], ref[2], atol=1e-9)
    np.testing.assert_allclose(c.lines["q_dot"].get_ydata()[::100], ref[3], atol=1e-9)
    # free release: both angles settle at the mean angle 0.02 rad (seed)
    assert c.lines["theta"].get_ydata()[-1] == pytest.approx(0.02, abs=2e-4)
    assert c.lines["q"].get_ydata()[-1] == pytest.approx(0.02, abs=2e-4)
    np.testing.assert_allclose(c.lines["mean_angle"].get_ydata(), 0.02, atol=1e-15)
    assert "0.020000" in c.description and "1.000 rad/s" in c.description


def test_stiffer_spring_is_faster_not_smaller():
    c = damping.stiffness_figure(stiffnesses=(8.0, 32.0), twist=0.1)
    t, soft = c.lines["soft"].get_data()
    _, stiff = c.lines["stiff"].get_data()

    def first_crossing(y):
        i = int(np.flatnonzero(np.diff(np.sign(y)) != 0)[0])
        return t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])

    assert first_crossing(soft) / first_crossing(stiff) == pytest.approx(2.0, rel=1e-3)
    assert soft.min() == pytest.approx(-0.1, abs=1e-4)
    assert stiff.min() == pytest.approx(-0.1, abs=1e-4)
    assert c.lines["soft_energy"].get_ydata()[0] == pytest.approx(0.5 * 8 * 0.01)     # 0.04 J
    assert c.lines["stiff_energy"].get_ydata()[0] == pytest.approx(0.5 * 32 * 0.01)   # 0.16 J
    assert "0.160 J" in c.description and "0.040 J" in c.description
    with pytest.raises(ValueError, match="N m/rad"):
        damping.stiffness_figure(stiffnesses=(8.0,))


def test_damping_panel_names_the_regime_live(expm_reference):
    p = damping.panel()
    got = p.readout_values()
    assert got["Damping ratio ζ"] == "0.279508"                     # seed
    assert got["Critical damping c_crit (N m s/rad)"] == "0.715542"  # seed
    assert got["Regime"] == "underdamped"
    assert got["Twist δ at 0.1 s (rad)"] == "-0.016094"              # seed
    p.set(c=1.0)
    assert p.readout_values()["Regime"] == "overdamped"
    assert p.current.note == fj.status(fj.solve(fj.Joint(k=8, c=1.0), 0.1, theta0=0.1))
    twist = _curve(p, "twist")
    ref = expm_reference(fj.Joint(k=8, c=1.0), common.LESSON_TIMES[::50], [0.1, 0, 0, 0])
    np.testing.assert_allclose(twist.y[::50], ref[0] - ref[1], atol=1e-10)
    # the twist takes its regime's colour and line style, as in the four-regime figure
    from flexjoint.view.style import COLORS, REGIME_LINESTYLES
    assert (twist.color, twist.linestyle) == ("overdamped", REGIME_LINESTYLES["overdamped"])
    series = drawn_spec(p)["series"]
    assert series[0]["color"] == COLORS["overdamped"] and series[0]["label"] == "twist, overdamped"
    assert series[1]["color"] == COLORS["undamped"] != COLORS["critical"]
    p.set(k=32.0, c=0.0)
    got = p.readout_values()
    assert got["Regime"] == "undamped"
    assert float(got["Critical damping c_crit (N m s/rad)"]) == pytest.approx(
        2 * math.sqrt(32 * MU), abs=5e-7)
    assert "undamped" in p.current.description


def _curve(panel, key):
    return next(c for plot in panel.current.plots for c in plot.curves if c.key == key)


def test_damping_view_reaches_critical_exactly():
    crit = 2 * math.sqrt(8 * MU)
    view = damping.panel_view(k=8.0, c=crit)
    assert dict(view.readouts)["Regime"] == "critical"
    assert view.note.startswith("Critically damped")


# -- lesson 05 ------------------------------------------------------------------------
def test_energy_ledger_figure_balances_and_shows_the_seed_values():
    r = fj.preset("damped").solve(common.LESSON_TIMES)
    c = energy.energy_ledger_figure(r, cursor=0.1)
    t = c.lines["balance"].get_xdata()
    np.testing.assert_allclose(c.lines["balance"].get_ydata(), 0.04, rtol=0, atol=1e-8)
    i = int(np.argmin(np.abs(t - 0.1)))
    stored = c.lines["kinetic_energy"].get_ydata()[i] + c.lines["spring_energy"].get_ydata()[i]
    assert stored == pytest.approx(0.009778, abs=5e-7)                         # seed
    assert c.lines["damper_loss"].get_ydata()[i] == pytest.approx(0.030222, abs=5e-7)  # seed


def test_positive_load_driving_the_load_backward_supplies_energy(expm_reference):
    joint = fj.Joint(k=8, c=0.2)
    c = energy.energy_ledger_figure(fj.solve(joint, common.LESSON_TIMES, load=0.5))
    work = c.lines["load_work"].get_ydata()
    q_ref = expm_reference(joint, [1.0], [0, 0, 0, 0], load=0.5)[1, 0]
    assert q_ref < 0
    assert work[-1] == pytest.approx(0.5 * q_ref, rel=1e-9)
    assert np.all(work[1:] < 0)
    kinetic = c.lines["kinetic_energy"].get_ydata()
    assert kinetic[-1] == pytest.approx(-work[-1], rel=2e-3)
    assert "signed load work is -" in c.description


def test_damper_loss_convergence_figure_shows_the_fourth_order():
    damped = fj.preset("damped").solve()
    c = energy.damper_loss_convergence_figure(damped)
    ax = c.axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    x, y = c.lines["residual"].get_data()
    np.testing.assert_allclose(x, 0.1 / np.array(fj.core.energy.QUADRATURE_INTERVALS))
    # the slope-4 reference passes through the smallest-interval point
    _, ref = c.lines["slope4"].get_data()
    np.testing.assert_allclose(ref * (x[-1] / x) ** 4, y[-1], rtol=1e-12)
    assert "slope of 4.00" in c.description


def test_energy_panel_updates_the_ledger():
    p = energy.panel()
    got = p.readout_values()
    assert got["Stored energy (J)"] == "0.009778"               # seed
    assert got["Damper loss, Simpson (J)"] == "0.030222"        # seed
    p.set(c=0.0, time=0.5)
    got = p.readout_values()
    assert got["Stored energy (J)"] == "0.040000"               # seed: the free release keeps 0.04 J
    assert got["Damper loss, Simpson (J)"] == "0.000000"
    np.testing.assert_allclose(_curve(p, "total").y, 0.04, atol=1e-12)
    p.set(c=0.5, time=1.0)
    r = fj.solve(fj.Joint(k=8, c=0.5), 1.0, theta0=0.1)
    assert p.readout_values()["Damper loss, exact (J)"] == fj.fmt(r.damper_loss_exact)
    assert [plot.cursor for plot in p.current.plots] == [1.0]


def test_without_a_damper_the_residual_readout_is_a_bound_that_holds_over_the_replay():
    """At c = 0 the residual is rounding noise whose digits differ between maths libraries;
    the readout gives the bound instead, and the bound is true at every replay time."""
    times = np.round(np.arange(0.0, 1.0 + 1e-9, 0.01), 2)   # the time slider's grid
    shown = {energy.panel_view(c=0.0, time=t).readouts[-1][1] for t in times}
    assert shown == {"< 1e-15"}
    r = fj.solve(fj.Joint(k=8.0, c=0.0), times, theta0=0.1)
    assert np.max(np.abs([r(t).energy_residual for t in times])) < 1e-15
    damped = dict(energy.panel_view(c=0.01, time=0.1).readouts)["Energy balance residual (J)"]
    assert damped == f"{fj.solve(fj.Joint(k=8.0, c=0.01), 0.1, theta0=0.1).energy_residual:.2e}"


# -- lesson 06 ------------------------------------------------------------------------
def test_rk4_convergence_figure_shows_the_fourth_order():
    c = numerical.rk4_convergence_figure(fj.Joint(k=8), 0.1, theta0=0.1)
    x, _ = c.lines["twist_error"].get_data()
    np.testing.assert_allclose(x, 0.1 / np.array(fj.core.numeric.RK4_STEP_COUNTS))
    assert c.axes[0].get_xscale() == "log" and "slope 4" in [t.get_text() for t in
                                                             c.axes[0].get_legend().get_texts()]
    assert "slope of 4.0" in c.description


def test_agreement_figure_is_at_rounding_level():
    c = numerical.agreement_figure("damped", duration=0.2)
    for key in ("d_rk4", "d_ivp"):
        y = c.lines[key].get_ydata()
        assert np.all(np.diff(y) >= 0) and y[-1] < 1e-11
    assert c.axes[1].get_yscale() == "log"
    assert "< 1e-" in c.description


def test_rk4_step_panel_shows_the_error_live():
    p = numerical.panel()
    got = p.readout_values()
    assert got["Exact twist δ at 0.1 s (rad)"] == "-0.061727"              # seed
    assert float(got["Error shrinks when h is halved by"].rstrip("x")) == pytest.approx(16, abs=1)
    before = float(got["Largest error over 0.5 s (rad)"])
    p.controls["h"].value = 0.0025            # what dragging the slider in a browser does
    after = float(p.readout_values()["Largest error over 0.5 s (rad)"])
    assert before / after == pytest.approx(16, abs=1)
    run = fj.simulate(fj.Joint(k=8), 0.5, h=0.0025, theta0=0.1)
    wn = math.sqrt(8 / MU)
    error = _curve(p, "error")
    np.testing.assert_allclose(error.y, np.abs(run.twist - 0.1 * np.cos(wn * run.t))[1:],
                               rtol=1e-6, atol=1e-15)
    lo, hi = p.current.plots[0].ylim                 # whole decades around the data, no clip
    assert lo <= error.y.min() and error.y.max() <= hi and hi / lo < 1e12
    p.set(h=0.0001)
    assert p.readout_values()["RK4 twist δ at 0.1 s (rad)"] == "-0.061727"  # seed, at its step
    with pytest.raises(ValueError, match=r"h \(s\)"):
        numerical.panel(h=0.003)
