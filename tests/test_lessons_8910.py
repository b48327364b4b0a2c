"""Figures and live panels of lessons 08-10 (encoder, ring-down, input shaping).

What a chart draws or a panel reads out is compared with the core's own functions
(``frequency_response``, ``identify_ringdown``, ``shaper``, ``residual_vibration``,
``shaper_sensitivity``, ``solve_piecewise``), with closed-form formulas written out
here, with scipy's ``solve_ivp`` on equations written out here, and with the figures
the issue states for the course joint (k = 8 N m/rad, c = 0.2 N m s/rad) -- never
with the chart code under test.
"""

import json
import math

import numpy as np
import pytest
from chart_checks import convention_problems, curve, drawn_spec

import flexjoint as fj
from flexjoint.lessons import encoder, ringdown, shaping
from flexjoint.view import chart as view_chart
from flexjoint.view import panel

JOINT = fj.Joint(k=8.0, c=0.2)
MU = 0.02 * 0.08 / 0.10          # reduced inertia of the course joint, kg m^2


def _tap_trace(noise=0.0005, duration=1.0, joint=JOINT):
    """Lesson 9's tap test as its cell writes it."""
    t = np.linspace(0.0, duration, int(round(duration * 1000)) + 1)
    true = fj.solve(joint, t, q_dot0=2.0)
    n = noise * np.random.default_rng(9).standard_normal((2, t.size))
    return t, (true.theta + n[0]) - (true.q + n[1])


def _charts():
    t, twist = _tap_trace()
    fit = fj.identify_ringdown(t, twist, Jm=0.02, Jl=0.08)
    true = fj.solve(JOINT, t, q_dot0=2.0)
    yield encoder.bode_figure(JOINT)
    yield encoder.load_per_motor_figure()
    yield encoder.servo_move_figure(fj.servo_move(JOINT))
    yield ringdown.ringdown_traces_figure(t, true.theta, true.q)
    yield ringdown.ringdown_fit_figure(t, twist, fit)
    yield shaping.shaped_steps_figure(JOINT)
    yield shaping.shaped_steps_figure(JOINT, kinds=("none",))
    yield shaping.sensitivity_figure(JOINT)
    for view in (encoder.panel_view(), ringdown.panel_view(), ringdown.panel_view(noise=5.0),
                 shaping.panel_view(), shaping.panel_view(k_true=10.0, kind=2.0)):
        yield view_chart.chart(view.plots, view.description)


@pytest.fixture(scope="module")
def charts():
    return list(_charts())


def test_every_chart_has_units_legend_colours_and_one_line_description(charts):
    for chart in charts:
        assert convention_problems(chart) == [], chart.description


def test_nothing_is_clipped_and_legends_fit(charts, layout_problems):
    for chart in charts:
        assert layout_problems(chart) == [], chart.description


def test_no_pyplot_state_left_behind(charts):
    import matplotlib.pyplot as plt

    assert plt.get_fignums() == []


# -- lesson 08 --------------------------------------------------------------------------
def test_bode_curves_are_the_frequency_response():
    magnitude, phase = encoder.bode_plots(JOINT)
    w, theta_db = curve([magnitude], "theta_mag")
    fr = fj.frequency_response(JOINT, w)
    np.testing.assert_array_equal(theta_db, fr.magnitude_db("theta"))
    np.testing.assert_array_equal(curve([magnitude], "q_mag")[1], fr.magnitude_db("q"))
    np.testing.assert_array_equal(curve([phase], "theta_phase")[1], fr.phase_deg("theta"))
    np.testing.assert_array_equal(curve([phase], "q_phase")[1], fr.phase_deg("q"))
    # ...which are the transfer functions written out: (Jl s^2 + c s + k)/(s^2 D), (c s + k)/(s^2 D)
    s = 1j * w
    D = 0.02 * 0.08 * s**2 + 0.2 * 0.1 * s + 8.0 * 0.1
    np.testing.assert_allclose(theta_db, 20 * np.log10(abs((0.08 * s**2 + 0.2 * s + 8) / (s**2 * D))),
                               rtol=0, atol=1e-9)
    np.testing.assert_allclose(curve([magnitude], "q_mag")[1],
                               20 * np.log10(abs((0.2 * s + 8) / (s**2 * D))), rtol=0, atol=1e-9)
    # the grid samples the dip and the peak where they are, and the markers sit on them
    assert 10.0 in w and JOINT.natural_frequency in w
    x, y = curve([magnitude], "antiresonance")
    assert x[0] == 10.0 and y[0] == pytest.approx(theta_db[w == 10.0][0], abs=0)
    x, y = curve([magnitude], "resonance")
    assert x[0] == pytest.approx(22.360680, abs=5e-7)
    assert y[0] == theta_db[w == JOINT.natural_frequency][0]
    assert magnitude.xscale == phase.xscale == "log"
    lo, hi = magnitude.ylim
    assert lo <= theta_db.min() - 20 + 1e-9 and hi >= max(theta_db.max(), 0) and hi - lo <= 200
    with pytest.raises(ValueError, match=r"c \(N m s/rad\)"):
        encoder.bode_plots(fj.Joint(k=8.0))


def test_bode_description_quotes_the_course_figures():
    desc = encoder.bode_figure(JOINT).description
    assert "10.000 rad/s" in desc and "22.361 rad/s" in desc
    dip = fj.frequency_response(JOINT, 10.0).magnitude_db("theta")
    assert f"{dip:.1f} dB" in desc


def test_load_per_motor_is_the_ratio_of_the_two_responses():
    w = np.geomspace(1, 300, 50)
    s = 1j * w
    np.testing.assert_allclose(fj.load_per_motor(JOINT, w),
                               abs((0.2 * s + 8) / (0.08 * s**2 + 0.2 * s + 8)), rtol=1e-12)
    at = fj.load_per_motor(JOINT, 10.0)          # sqrt(k^2 + c^2 wa^2) / (c wa)
    assert at == pytest.approx(math.sqrt(64 + 4) / 2, rel=1e-12)
    c = encoder.load_per_motor_figure()
    assert "4.12" in c.description and c.axes[0].get_yscale() == "log"


def test_encoder_panel_reads_out_the_course_figures_and_follows_its_sliders():
    p = encoder.panel()
    got = p.readout_values()
    assert got["Resonance ωn = √(k/μ) (rad/s)"] == "22.360680"
    assert got["Resonance fn (Hz)"] == "3.558813"
    assert got["Antiresonance ωa = √(k/Jl) (rad/s)"] == "10.000000"
    assert got["Antiresonance fa (Hz)"] == "1.591549"
    assert got["ωn/ωa = √(1 + Jl/Jm)"] == "2.2361"
    assert got["Damping ratio ζ"] == "0.279508"
    assert got["Motor inertia Jm (kg m²)"] == "0.020000"
    assert got["Load per motor motion |q/θ| at ωa"] == "4.123"
    p.set(k=16.0, ratio=1.0)                          # Jm = Jl = 0.08: mu = 0.04
    got = p.readout_values()
    assert got["Antiresonance ωa = √(k/Jl) (rad/s)"] == fj.fmt(math.sqrt(16 / 0.08))
    assert got["Resonance ωn = √(k/μ) (rad/s)"] == "20.000000"
    assert got["ωn/ωa = √(1 + Jl/Jm)"] == fj.fmt(math.sqrt(2), 4)
    joint = fj.Joint(k=16.0, c=0.2, Jm=0.08, Jl=0.08)
    w, y = curve(p.current.plots, "theta_mag")
    np.testing.assert_array_equal(y, fj.frequency_response(joint, w).magnitude_db("theta"))
    w, y = curve(p.current.plots, "q_phase")
    np.testing.assert_array_equal(y, fj.frequency_response(joint, w).phase_deg("q"))
    assert "14.142 rad/s" in p.current.description


def test_servo_move_follows_its_path_and_the_load_equation():
    from scipy.integrate import solve_ivp

    move = fj.servo_move(JOINT, distance=0.5, duration=0.3)
    t = move.t
    a = 4 * 0.5 / 0.3**2
    path = np.where(t < 0.15, a * t**2 / 2, np.where(t < 0.3, 0.5 - a * (0.3 - t)**2 / 2, 0.5))
    np.testing.assert_allclose(move.theta, path, rtol=0, atol=1e-15)
    assert np.all(move.theta[t >= 0.3] == 0.5)

    def theta(s):
        return a * s**2 / 2 if s < 0.15 else 0.5 - a * (0.3 - s)**2 / 2 if s < 0.3 else 0.5

    def theta_dot(s):
        return a * s if s < 0.15 else a * (0.3 - s) if s < 0.3 else 0.0

    def load(s, y):     # Jl q'' = k (theta - q) + c (theta' - q'), theta given
        return [y[1], (8.0 * (theta(s) - y[0]) + 0.2 * (theta_dot(s) - y[1])) / 0.08]

    ref = solve_ivp(load, (0, t[-1]), [0.0, 0.0], t_eval=t, rtol=1e-12, atol=1e-14,
                    max_step=1e-3)
    np.testing.assert_allclose(move.q, ref.y[0], rtol=0, atol=1e-9)
    # the servo's torque: Jm theta'' + k twist + c twist'
    rate = np.gradient(move.twist, t)
    later = t > 0.31
    np.testing.assert_allclose(move.torque[later], (8.0 * move.twist + 0.2 * rate)[later],
                               rtol=0, atol=2e-3)
    swing = np.abs(move.q[t >= 0.3] - 0.5).max()
    assert f"{np.degrees(swing):.1f}°" in encoder.servo_move_figure(move).description
    with pytest.raises(ValueError, match=r"duration \(s\)"):
        fj.servo_move(JOINT, duration=0.0)


# -- lesson 09 --------------------------------------------------------------------------
def test_ringdown_measurement_is_the_lessons_tap_test():
    t, twist = fj.ringdown_measurement(JOINT, 0.0005)
    t_ref, twist_ref = _tap_trace()
    np.testing.assert_array_equal(t, t_ref)
    np.testing.assert_array_equal(twist, twist_ref)


def test_ringdown_panel_reads_out_the_fit_of_identify_ringdown():
    p = ringdown.panel()
    got = p.readout_values()
    t, twist = _tap_trace()
    fit = fj.identify_ringdown(t, twist, Jm=0.02, Jl=0.08)
    assert got["δ_log of the true joint"] == "1.829106"                    # issue 11's figure
    assert got["Turning points used"] == str(fit.n_peaks)
    assert got["Stiffness k, fit (N m/rad)"] == fj.fmt(fit.k, 4)
    assert got["Damping c, fit (N m s/rad)"] == fj.fmt(fit.c, 4)
    assert got["Log decrement δ_log, fit"] == fj.fmt(fit.log_decrement, 4)
    assert got["Error of k (%)"] == fj.fmt(100 * (fit.k / 8 - 1), 2)
    assert abs(fit.k / 8 - 1) < 0.01 and abs(fit.c / 0.2 - 1) < 0.01
    x, y = curve(p.current.plots, "fit")
    np.testing.assert_array_equal(y, fit.decay(t))
    sigma = fit.zeta * fit.natural_frequency
    np.testing.assert_allclose(curve(p.current.plots, "upper")[1],
                               fit.offset + fit.amplitude * np.exp(-sigma * t), rtol=1e-12)
    tx, ty = curve(p.current.plots, "turns")
    np.testing.assert_array_equal(tx, t[fit.peaks])
    # a trace the fit refuses: the fit's curves are empty, the readouts dashes, the note says why
    p.set(noise=5.0)
    got = p.readout_values()
    assert got["Stiffness k, fit (N m/rad)"] == fj.fmt(None) == "—"
    assert p.current.note.startswith("The fit refused the trace: found")
    assert curve(p.current.plots, "fit")[0].size == 0
    assert curve(p.current.plots, "measured")[0].size == 1001
    with pytest.raises(ValueError, match="turning point"):
        fj.identify_ringdown(*_tap_trace(0.005), Jm=0.02, Jl=0.08)
    p.set(noise=0.0, duration=2.0, c=0.05)
    got = p.readout_values()
    assert got["Stiffness k, fit (N m/rad)"] == "8.0000"
    assert got["Damping c, fit (N m s/rad)"] == "0.0500"


def test_ringdown_panel_table_holds_identify_ringdowns_fits():
    """What the browser looks up: the fits of the tap test written out here, field by field."""
    table = ringdown.panel_table()
    sizes = [len(table[name]) for name in ("noise", "duration", "c")]
    assert table["k"] == 8.0 and len(table["fits"]) == math.prod(sizes) == 11 * 9 * 8

    def entry(noise, duration, c):
        i = ((table["noise"].index(noise) * sizes[1] + table["duration"].index(duration))
             * sizes[2] + table["c"].index(c))
        return table["fits"][i]

    for noise, duration, c in [(0.5, 1.0, 0.2), (0.0, 2.0, 0.05), (2.0, 1.5, 0.02),
                               (0.1, 0.4, 0.3), (5.0, 0.75, 0.1)]:
        t, twist = _tap_trace(1e-3 * noise, duration, JOINT.replace(c=c))
        fit = fj.identify_ringdown(t, twist, Jm=0.02, Jl=0.08)
        got = dict(zip(table["fields"], entry(noise, duration, c)["fit"]))
        assert got == {"k": fit.k, "c": fit.c, "zeta": fit.zeta,
                       "natural_frequency": fit.natural_frequency,
                       "damped_frequency": fit.damped_frequency,
                       "log_decrement": fit.log_decrement,
                       "log_decrement_initial": fit.log_decrement_initial,
                       "damped_frequency_initial": fit.damped_frequency_initial,
                       "offset": fit.offset, "amplitude": fit.amplitude, "phase": fit.phase,
                       "t0": 0.0}
        assert entry(noise, duration, c)["peaks"] == fit.peaks.tolist()
    for noise, duration, c in [(5.0, 1.0, 0.2), (0.0, 0.35, 0.2), (0.0, 1.0, 0.5),
                               (0.0, 2.0, 0.6)]:
        with pytest.raises(ValueError) as refusal:
            fj.identify_ringdown(*_tap_trace(1e-3 * noise, duration, JOINT.replace(c=c)),
                                 Jm=0.02, Jl=0.08)
        assert table["reasons"][entry(noise, duration, c)["refused"]] == str(refusal.value)
    # the noise the browser scales: numpy's (2, n) draw is the first 2 n numbers, row by row
    normal = np.array(table["normal"])
    for duration in table["duration"]:
        n = int(round(duration * 1000)) + 1
        np.testing.assert_array_equal(normal[:2 * n].reshape(2, n),
                                      np.random.default_rng(9).standard_normal((2, n)))
    text = json.dumps(table, allow_nan=False)
    assert len(text) < 250_000 and json.loads(text) == table     # small, and exact in JSON
    p = ringdown.panel()
    assert p.widget.spec["table"] == table and p.widget.spec["view"] == "ringdown"
    assert [[v for _, v in p.sliders[name].options] for name in ("noise", "duration", "c")] \
        == [table["noise"], table["duration"], table["c"]]
    assert p.values == {"noise": 0.5, "duration": 1.0, "c": 0.2}
    with pytest.raises(ValueError, match="must be one of"):
        p.set(noise=0.7)


def test_decrement_estimate_inverts_the_log_decrement():
    for c in (0.02, 0.2, 0.6):
        j = JOINT.replace(c=c)
        z = j.damping_ratio
        k, cc = fj.decrement_estimate(2 * math.pi * z / math.sqrt(1 - z * z),
                                         j.damped_frequency, MU)
        assert k == pytest.approx(8.0, rel=1e-12) and cc == pytest.approx(c, rel=1e-12)


def test_noise_study_is_exact_without_noise_and_refuses_heavy_noise():
    study = fj.ringdown_noise_study(JOINT, [0.0, 0.0005, 0.01], draws=3)
    assert list(study["refused"]) == [0, 0, 3]
    assert study["k_fit"][0] < 1e-9 and study["c_fit"][0] < 1e-9
    assert 0 < study["k_fit"][1] < 0.01 and 0 < study["c_fit"][1] < 0.01
    assert study["k_hand"][1] > study["k_fit"][1]           # the fit beats the turning points
    assert all(math.isnan(study[key][2]) for key in ("k_hand", "c_hand", "k_fit", "c_fit"))
    again = fj.ringdown_noise_study(JOINT, [0.0005], draws=3)
    assert again["k_fit"][0] == study["k_fit"][1]          # the same noise, the same numbers


# -- lesson 10 --------------------------------------------------------------------------
def test_shaped_steps_are_the_cores_shapers():
    assert fj.shaped_step(JOINT, "none", 2.0) == [(0.0, 2.0)]
    assert fj.shaped_step(JOINT, "zv") == fj.shaper(JOINT, "zv").shape_step(1.0)
    c = shaping.shaped_steps_figure(JOINT)
    for kind in ("none", "zv", "zvd"):
        t, y = c.lines[f"twist_{kind}"].get_data()
        r = fj.solve_piecewise(JOINT, t, fj.shaped_step(JOINT, kind))
        np.testing.assert_array_equal(y, r.twist)
        np.testing.assert_array_equal(c.lines[f"torque_{kind}"].get_ydata(), r.u)
    # the plain step leaves delta_eq / sqrt(1 - zeta^2) = 0.104151 rad (Jl u/(J k) = 0.1 rad)
    z = JOINT.damping_ratio
    assert fj.fmt(0.1 / math.sqrt(1 - z * z)) == "0.104151"
    assert "0.1042 rad of ringing" in c.description and "ZV, complete at 0.1463 s" in c.description


def test_settling_time_and_tolerance_band():
    t = np.linspace(0, 1, 11)
    assert fj.settling_time(t, [0, 2, 0.5, 1.2, 1.02, 1, 1, 1, 1, 1, 1], 1.0) == pytest.approx(0.4)
    assert fj.settling_time(t, np.ones(11), 1.0) == 0.0
    assert fj.settling_time(t, np.zeros(11), 1.0) == math.inf
    r = np.linspace(0.5, 1.5, 11)
    v = np.abs(r - 1.0)
    assert fj.tolerance_band(r, v, 0.25) == pytest.approx((0.8, 1.2))
    with pytest.raises(ValueError, match="ratio nearest 1"):
        fj.tolerance_band(r, v + 1, 0.25)


def test_sensitivity_figure_is_shaper_sensitivity():
    c = shaping.sensitivity_figure(JOINT)
    for kind in ("zv", "zvd"):
        x, y = c.lines[kind].get_data()
        np.testing.assert_allclose(y, 100 * fj.shaper_sensitivity(JOINT, kind, x), rtol=0, atol=0)
    zv = fj.shaper_sensitivity(JOINT, "zv", [0.8, 1.2])
    np.testing.assert_allclose(fj.shaper_sensitivity(JOINT, "zvd", [0.8, 1.2]), zv**2, rtol=1e-9)
    assert "ZV stays below 5 % from 0.905 to 1.105, ZVD from 0.590 to 1.530" in c.description


def test_shaping_panel_reads_out_the_course_shaper_and_follows_its_sliders():
    p = shaping.panel()
    got = p.readout_values()
    assert got["Shaper"] == "ZV"
    assert got["Impulse amplitudes"] == "0.7139 / 0.2861"                 # issue 11's figures
    assert got["Impulse times (s)"] == "0.0000 / 0.1463"
    assert got["Command complete after (s)"] == "0.1463"
    assert got["Designed for fd (Hz)"] == got["True fd (Hz)"] == "3.4170"
    assert got["R relative to the plain step (%)"] == "0.00"
    spec = next(c for c in p.widget.spec["controls"] if c["name"] == "kind")
    assert spec["options"] == ["none", "ZV", "ZVD"] and spec["values"] == [0.0, 1.0, 2.0]
    p.set(k_true=10.0)                                   # the joint is 25 % stiffer
    got = p.readout_values()
    v = float(fj.shaper_sensitivity(JOINT, "zv", 1.25))
    assert got["R relative to the plain step (%)"] == fj.fmt(100 * v, 2)
    true = fj.Joint(k=10.0, c=0.2)
    steps = fj.shaper(JOINT, "zv").shape_step(1.0)
    assert got["Residual vibration R (rad)"] == fj.fmt(fj.residual_vibration(true, steps))
    t, y = curve(p.current.plots, "shaped")
    np.testing.assert_array_equal(y, fj.solve_piecewise(true, t, steps).twist)
    x, y = curve(p.current.plots, "now")
    assert x[0] == 10.0 and y[0] == pytest.approx(100 * v, rel=1e-12)
    x, y = curve(p.current.plots, "zv")             # over every true k the slider offers
    assert x[0] == pytest.approx(2.0) and x[-1] == pytest.approx(32.0)
    np.testing.assert_allclose(y, 100 * fj.shaper_sensitivity(JOINT, "zv", x / 8.0), rtol=1e-12)
    p.set(kind=2.0)
    got = p.readout_values()
    assert got["Impulse amplitudes"] == "0.5097 / 0.4085 / 0.0818"
    assert got["Impulse times (s)"] == "0.0000 / 0.1463 / 0.2927"
    assert got["R relative to the plain step (%)"] == fj.fmt(100 * v * v, 2)
    p.set(kind=0.0)
    assert p.readout_values()["R relative to the plain step (%)"] == "100.00"
    assert drawn_spec(p)["series"][1]["label"] == "plain step (no shaper)"
    with pytest.raises(ValueError, match=r"shaper slider value must be one of"):
        p.set(kind=0.5)
    with pytest.raises(ValueError, match="kind must be one of"):
        shaping.panel(kind="zvdd")


def test_choice_labels_must_match_the_options():
    s = panel.choice("shaper", 1.0, (0, 1, 2), labels=("none", "ZV", "ZVD"))
    assert s.options == (("none", 0.0), ("ZV", 1.0), ("ZVD", 2.0))
    with pytest.raises(ValueError, match="one label per option"):
        panel.choice("shaper", 1.0, (0, 1, 2), labels=("none", "ZV"))
