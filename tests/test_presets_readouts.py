"""The five presets and their readouts: every figure the seed lesson prints for them.

Figures are compared as the 6-decimal strings the seed shows (``fj.fmt``),
i.e. an absolute tolerance of 5e-7 in the seed's units. Values that are
exactly zero in the lab are also checked numerically.
"""

import numpy as np
import pytest
from seed_figures import DEFAULT_READOUTS, PRESET_READOUTS

import flexjoint as fj
from flexjoint.core.readouts import NO_VALUE, READOUT_KEYS

# (preset, readout key) -> the seed's printed value (tests/seed_figures.py cites the lines)
SEED_READOUTS = {"free": DEFAULT_READOUTS, **PRESET_READOUTS}

CASES = [(name, key, value) for name, figures in SEED_READOUTS.items()
         for key, value in figures.items()]


@pytest.fixture(scope="module")
def values():
    return {name: fj.readouts(fj.preset(name).solve()) for name in fj.PRESETS}


@pytest.mark.parametrize("name, key, expected", CASES, ids=[f"{n}-{k}" for n, k, _ in CASES])
def test_seed_readout(values, name, key, expected):
    assert fj.fmt(values[name][key]) == expected


def test_presets_are_the_seed_experiments():
    assert list(fj.PRESETS) == ["free", "damped", "balanced", "held", "accelerate"]
    assert fj.DEFAULT_PRESET is fj.PRESETS["free"]
    assert fj.core.presets.RESET_TIME == 0.1  # Reset: free release at 0.10 s
    times = {name: p.time for name, p in fj.PRESETS.items()}
    assert times == {"free": 0.1, "damped": 0.1, "balanced": 0.1, "held": 0.1, "accelerate": 1.0}
    for p in fj.PRESETS.values():
        assert (p.joint.Jm, p.joint.Jl) == (0.02, 0.08)


def test_preset_lookup_and_unknown_name():
    assert fj.preset("held").twist == 0.0625
    with pytest.raises(ValueError) as info:
        fj.preset("x")
    message = str(info.value)
    assert "preset" in message and "'x'" in message
    assert all(name in message for name in fj.PRESETS)
    with pytest.raises(ValueError, match="preset"):
        fj.preset(None)


def test_preset_solve_at_other_times():
    p = fj.preset("damped")
    t = np.linspace(0.0, 1.0, 11)
    r = p.solve(t)
    assert r.twist.shape == (11,)
    assert fj.fmt(r.twist[1]) == "-0.016094"


def test_damped_spring_and_damper_both_negative_at_0_1_s(values):
    assert values["damped"]["spring_torque"] < 0
    assert values["damped"]["damper_torque"] < 0


def test_balanced_overshoots_its_equilibrium_with_mean_fixed():
    r = fj.preset("balanced").solve(np.linspace(0.0, 1.0, 1001))
    assert r.relative_equilibrium_twist == pytest.approx(0.0625, abs=1e-15)
    assert r.twist.max() > 0.0625 + 0.005
    np.testing.assert_allclose(r.mean_angle, 0.0, rtol=0, atol=1e-15)


def test_held_stays_still_and_transmits_half_a_newton_metre():
    r = fj.preset("held").solve(np.linspace(0.0, 1.0, 101))
    np.testing.assert_allclose(r.theta, 0.0625, rtol=0, atol=1e-15)
    np.testing.assert_allclose(r.q, 0.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(r.transmitted_torque, 0.5, rtol=0, atol=1e-14)


def test_readouts_keys_types_and_single_time(values):
    for v in values.values():
        assert list(v) == list(READOUT_KEYS)
        for key, x in v.items():
            if key in ("regime", "status"):
                assert isinstance(x, str) and x
            else:
                assert type(x) is float and np.isfinite(x), key
    assert values["damped"]["regime"] == "underdamped"
    assert values["free"]["regime"] == "undamped"
    with pytest.raises(ValueError, match=r"single time t \(s\)"):
        fj.readouts(fj.preset("free").solve([0.1, 0.2]))


def test_damped_frequency_readout(values, augmented):
    # issue 11's figure for the damped preset (c = 0.2): 3.417 Hz; the independent
    # reference is the imaginary part of the state matrix's eigenvalues
    damped = fj.preset("damped").joint
    assert fj.fmt(values["damped"]["damped_frequency_hz"], 3) == "3.417"
    eig = np.linalg.eigvals(augmented(damped)[:4, :4])
    assert values["damped"]["damped_frequency_hz"] == pytest.approx(
        eig.imag.max() / (2 * np.pi), rel=1e-13, abs=0)
    # undamped presets ring at the natural frequency
    assert values["free"]["damped_frequency_hz"] == values["free"]["natural_frequency_hz"]
    assert READOUT_KEYS["damped_frequency_hz"] == ("Damped frequency", "Hz")


@pytest.mark.parametrize("zeta", [1.0, 1.0 + 1e-12, 3.0])
def test_no_damped_frequency_without_oscillation(zeta):
    j = fj.Joint(k=8.0)
    v = fj.readouts(fj.solve(j.replace(c=zeta * j.critical_damping), 0.1, theta0=0.1))
    assert v["damped_frequency_hz"] is None
    text = fj.format_readouts(v, 0.1)
    line = next(x for x in text.splitlines() if "Damped frequency (Hz)" in x)
    assert line.split()[-1] == NO_VALUE == "\N{EM DASH}"
    assert "nan" not in text.lower().split()
    assert fj.fmt(None) == fj.fmt(float("nan")) == "\N{EM DASH}"


def test_readouts_match_the_response_fields():
    r = fj.preset("accelerate").solve()
    v = fj.readouts(r)
    for key in ("theta", "q", "theta_dot", "q_dot", "mean_angle", "damper_loss_exact"):
        assert v[key] == float(getattr(r, key))
    assert v["natural_frequency_rad_s"] == r.joint.natural_frequency
    assert v["critical_damping"] == r.joint.critical_damping


@pytest.mark.parametrize("name, words", [
    ("free", ("Undamped", "No external torque", "mean angle never moves from 0.020 rad")),
    ("damped", ("Underdamped", "\N{GREEK SMALL LETTER ZETA} = 0.280", "never moves from 0.020 rad")),
    ("balanced", ("Underdamped", "Motor torque and load cancel", "never moves from 0.000 rad")),
    ("accelerate", ("accelerates the mean angle at 5.000 rad/s\N{SUPERSCRIPT TWO}",)),
])
def test_status_sentence(values, name, words):
    for w in words:
        assert w in values[name]["status"]


def test_status_for_other_regimes_and_common_rotation():
    crit = fj.Joint(k=8.0).critical_damping
    assert fj.status(fj.solve(fj.Joint(k=8.0, c=crit), 0.1)).startswith("Critically damped")
    assert fj.status(fj.solve(fj.Joint(k=8.0, c=3 * crit), 0.1)).startswith("Overdamped")
    spin = fj.status(fj.solve(fj.Joint(k=8.0, c=0.2), 0.1, theta_dot0=2.0, q_dot0=2.0))
    assert "keeps turning at 2.000 rad/s" in spin


def test_no_overshoot_is_claimed_only_for_a_start_without_twist_rate():
    # k = 10, c = 0.8 is exactly critical (2 sqrt(k mu) = 2 sqrt(0.16)) and on the lab's
    # slider grid; the lab's motor-speed slider reaches -5 rad/s.
    joint = fj.Joint(k=10.0, c=0.8)
    assert joint.regime == "critical"
    t = np.linspace(0.0, 0.2, 2001)
    at_rest = fj.solve(joint, t, theta0=0.1)
    pushed = fj.solve(joint, t, theta0=0.1, theta_dot0=-5.0)
    assert at_rest.twist.min() > 0.0                 # from rest: never crosses zero
    # (0.1 - 2.5 t) exp(-25 t): crosses at 0.04 s, least twist -0.1/e^2 at 0.08 s
    assert pushed.twist.min() == pytest.approx(-0.1 * np.exp(-2.0), rel=1e-6)
    critical = fj.status(pushed)
    assert "released with no twist rate" in critical and "across once" in critical
    overdamped = fj.status(fj.solve(fj.Joint(k=8.0, c=1.5), 0.1, theta0=0.1))
    assert "at most once" in overdamped and "released with no twist rate" in overdamped


def test_format_readouts_table(values):
    text = fj.format_readouts(values["free"], 0.1)
    assert text.splitlines()[0] == "Readouts at t = 0.100 s"
    for expected in SEED_READOUTS["free"].values():
        assert expected in text
    assert "-0.000000" not in text
    assert text.splitlines()[-1] == values["free"]["status"]


@pytest.mark.parametrize("value, digits, text", [
    (-0.0612, 6, "-0.061200"), (-1e-9, 6, "0.000000"), (-0.0, 6, "0.000000"),
    (-4e-4, 3, "0.000"), (-5e-3, 2, "-0.01"), (3.5588134, 6, "3.558813"), (2, 0, "2"),
])
def test_fmt(value, digits, text):
    assert fj.fmt(value, digits) == text


def test_order_bound():
    from flexjoint.core.readouts import order_bound

    assert order_bound(2.8e-14) == "< 1e-13"
    assert order_bound(-5e-13) == "< 1e-12"
    assert order_bound(1e-13) == "< 1e-12"
    assert order_bound(0.0) == "= 0"
