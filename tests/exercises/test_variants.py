"""Every variant is answerable from what its sheet shows: a reference student scores full marks.

For 301 variants of every sheet (variant 0 and 300 students' seeds), the
reference student reads only the numbers its setup cell shows (the cell is
executed here) and answers every question with plain formulas written in
this file -- never the flexjoint package: exact states come from
``scipy.linalg.expm`` of the augmented system (tests/conftest.py), RK4 and
Simpson are written out here. Then :class:`flexjoint.exercises.checks.Checker` for
that variant must mark every answer correct. So a question can neither
state a number the setup cell does not show nor be keyed to one it does not.

Choice answers must differ across the class wherever the question's point
allows it (all four damping regimes appear), so copying a neighbour's
answer does not work.
"""

from __future__ import annotations

import math
from collections import Counter
from types import SimpleNamespace

import numpy as np
import pytest

from flexjoint.exercises.checks import Checker
from flexjoint.exercises.questions import SHEETS, seed_for
from flexjoint.exercises.sheets import setup_source

pytestmark = pytest.mark.slow

SEEDS = [0] + [seed_for(f"student{i:03d}") for i in range(300)]


def shown(sid, seed):
    """The setup cell's numbers, as the student sees them (the cell is run)."""
    ns = {}
    exec(setup_source(SHEETS[sid], seed), ns)
    return SimpleNamespace(**{k: v for k, v in ns.items() if isinstance(v, (float, list))})


def exact(expm_state, s, t, theta0=0.0, u=0.0, load=0.0, c=0.0, k=None, Jm=None, Jl=None):
    """[theta, q, theta_dot, q_dot] at time t by the matrix exponential (independent of flexjoint)."""
    joint = SimpleNamespace(k=s.k if k is None else k, c=c, Jm=s.Jm if Jm is None else Jm,
                            Jl=s.Jl if Jl is None else Jl)
    return expm_state(joint, t, [theta0, 0.0, 0.0, 0.0], u, load)


def exact_steps(expm_state, s, h, n, theta0=0.0, c=0.0):
    """[theta, q, theta_dot, q_dot] at the times h, 2h, ..., nh, shape (4, n), with no torque.

    The state after one step h is linear in the state before it: its matrix E has for
    columns the matrix-exponential states at h from each unit state, and its powers give
    the states at every step (a matrix product a step, where the matrix exponential costs
    half a millisecond at each time). They agree with :func:`exact` at each time to n
    roundings, far below the RK4 and Simpson errors the sheets ask about.
    """
    joint = SimpleNamespace(k=s.k, c=c, Jm=s.Jm, Jl=s.Jl)
    E = np.column_stack([expm_state(joint, h, unit) for unit in np.eye(4)])
    x, out = np.array([theta0, 0.0, 0.0, 0.0]), np.empty((4, n))
    for i in range(n):
        x = E @ x
        out[:, i] = x
    return out


# -- the reference student, one function per sheet --------------------------------------
def answers_01(s, expm_state):
    Jm = s.N ** 2 * s.J_rotor
    tau = s.k * s.twist + s.c * s.twist_rate
    return {
        "Jm_reflected": Jm, "rotor_angle": s.N * s.theta, "rotor_torque": s.u / s.N,
        "tau_spring": s.k * s.twist, "tau_total": tau, "theta_ddot": -tau / Jm,
        "q_ddot": tau / s.Jl, "load_start": "forward" if tau > 0 else "backward",
        "common_rotation_torque": 0.0,
        "coupling_torque": lambda k, c, twist, twist_rate: k * twist + c * twist_rate,
    }


def answers_02(s, expm_state):
    return {
        "hold_u": s.load, "hold_twist": s.load / s.k, "hold_energy": s.load ** 2 / (2 * s.k),
        "stiff_twist": s.load / s.k2, "stiff_energy": s.load ** 2 / (2 * s.k2),
        "stiff_effect": "both halve", "balanced_peak": 2 * s.load / s.k,
        "balanced_first": "backward" if s.load > 0 else "forward",
        "imposed_twist": abs(s.twist0),
        "hold": lambda load, k: (load, load / k, load * load / (2 * k)),
    }


def answers_03(s, expm_state):
    J, mu = s.Jm + s.Jl, s.Jm * s.Jl / (s.Jm + s.Jl)
    wn = math.sqrt(s.k / mu)
    alpha = s.Jm * s.theta0 / J
    return {
        "release_theta_ddot": -s.k * s.theta0 / s.Jm, "release_q_ddot": s.k * s.theta0 / s.Jl,
        "release_energy": 0.5 * s.k * s.theta0 ** 2, "omega_n": wn, "period": 2 * math.pi / wn,
        "half_theta": alpha - s.Jl / J * s.theta0, "half_q": alpha + s.Jm / J * s.theta0,
        "fixed_quantity": "mean angle" if s.u2 == s.load2 else "none",
        "twist_eq": s.Jl * s.u / (J * s.k), "common_acc": s.u / J,
        "twist_eq_both": (s.Jl * s.u + s.Jm * s.load) / (J * s.k),
        "modal_angles": lambda a, d, Jm, Jl: [a + Jl / (Jm + Jl) * d, a - Jm / (Jm + Jl) * d],
        # marked by hand: any text, any figure is left to the marker
        "why_lag": "The spring must push the load along; that torque needs a twist, less for a "
                   "stiffer spring.",
        "release_plot": _figure(),
    }


def _figure():
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4, 2))
    fig.add_subplot().plot([0.0, 1.0], [0.0, 1.0])
    return fig


def answers_04(s, expm_state):
    mu = s.Jm * s.Jl / (s.Jm + s.Jl)
    crit = 2 * math.sqrt(s.k * mu)

    def regime(c):
        z = c / crit
        return ("undamped" if c == 0 else "critical" if abs(z - 1) < 1e-9
                else "underdamped" if z < 1 else "overdamped")

    return {
        "zeta": s.c / crit, "c_critical": crit, "regime": regime(s.c), "regime_c2": regime(s.c2),
        "damping_ratio": lambda k, c, Jm, Jl: c / (2 * math.sqrt(k * Jm * Jl / (Jm + Jl))),
        "slow_rate": (s.c3 - math.sqrt(s.c3 ** 2 - 4 * s.k * mu)) / (2 * mu),
        "spin_speed": s.spin,
        "kept_energy": 0.5 * s.Jm ** 2 * s.spin ** 2 / (s.Jm + s.Jl),
    }


def answers_05(s, expm_state):
    def energy(x):
        th, q, w, v = x
        return 0.5 * (s.Jm * w * w + s.Jl * v * v + s.k * (th - q) ** 2)

    e0 = 0.5 * s.k * s.theta0 ** 2
    loss = e0 - energy(exact(expm_state, s, s.time, s.theta0, c=s.c))

    def simpson(n):
        x = np.column_stack([[s.theta0, 0.0, 0.0, 0.0],
                             exact_steps(expm_state, s, s.time / n, n, s.theta0, c=s.c)])
        f = s.c * (x[2] - x[3]) ** 2
        return s.time / n / 3 * (f[0] + 4 * f[1:-1:2].sum() + 2 * f[2:-1:2].sum() + f[-1])

    n1 = round(s.time / s.h1)
    acc = exact(expm_state, s, s.time2, u=s.u, c=s.c)
    dragged = exact(expm_state, s, s.time2, u=s.drag, load=s.load, c=s.c)
    return {
        "initial_energy": e0, "stored_at_t": e0 - loss, "loss_at_t": loss,
        "simpson_ratio": (simpson(n1) - loss) / (simpson(2 * n1) - loss),
        "stored_energy": lambda Jm, Jl, k, a, b, d: 0.5 * (Jm * a * a + Jl * b * b + k * d * d),
        "accel_motor_work": s.u * acc[0],
        "load_work_sign": "positive" if s.load * dragged[1] > 0 else "negative",
        "load_work": s.load * dragged[1],
    }


def answers_06(s, expm_state):
    def step(k, c, y, h):
        def f(z):
            tau = k * (z[0] - z[1]) + c * (z[2] - z[3])
            return np.array([z[2], z[3], -tau / s.Jm, tau / s.Jl])

        y = np.asarray(y, dtype=float)
        a = f(y)
        b = f(y + h / 2 * a)
        cc = f(y + h / 2 * b)
        d = f(y + h * cc)
        return list(y + h / 6 * (a + 2 * b + 2 * cc + d))

    def worst(h):
        # The joint is linear, so one RK4 step of size h is the matrix M below (the exponential's
        # Taylor series to h**4, which is what the four stages of step() add up to); its powers
        # give the same states as stepping, to rounding, at a matrix product a step.
        n = round(s.duration / h)
        ref = exact_steps(expm_state, s, h, n, s.theta0)
        A = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0],
                      [-s.k / s.Jm, s.k / s.Jm, 0.0, 0.0], [s.k / s.Jl, -s.k / s.Jl, 0.0, 0.0]])
        hA, eye = h * A, np.eye(4)
        M = eye + hA @ (eye + hA / 2 @ (eye + hA / 3 @ (eye + hA / 4)))
        y, twist = np.array([s.theta0, 0.0, 0.0, 0.0]), np.empty(n)
        for i in range(n):
            y = M @ y
            twist[i] = y[0] - y[1]
        return float(np.max(np.abs(twist - (ref[0] - ref[1]))))

    e = worst(s.h)
    return {
        "steps_needed": round(s.duration / s.h_fine), "rk4_step": step, "rk4_error": e,
        "order": math.log2(e / worst(s.h / 2)),
        "fine_enough": next((h for h in ("0.01", "0.005", "0.0025", "0.001")
                             if worst(float(h)) < s.tolerance), "none"),
        "halving_factor": "16",
    }


def answers_08(s, expm_state):
    mu, J = s.Jm * s.Jl / (s.Jm + s.Jl), s.Jm + s.Jl
    wa, wr = math.sqrt(s.k / s.Jl), math.sqrt(s.k / mu)

    def gain(w, num):
        z = 1j * w
        return abs(num(z) / (z * z * (s.Jm * s.Jl * z * z + s.c * J * z + s.k * J)))

    return {
        "hidden_error": -s.load / s.k, "antiresonance": wa, "antiresonance_hz": wa / (2 * math.pi),
        "resonance": wr, "load_gain": gain(s.omega_probe, lambda z: s.c * z + s.k),
        "motor_gain": lambda w, k, c, Jm, Jl: abs(
            (Jl * (1j * w) ** 2 + c * 1j * w + k)
            / ((1j * w) ** 2 * (Jm * Jl * (1j * w) ** 2 + c * (Jm + Jl) * 1j * w + k * (Jm + Jl)))),
        "bandwidth_side": ("below the antiresonance" if s.bw < wa else
                           "between the antiresonance and the resonance" if s.bw < wr
                           else "above the resonance"),
        "antiresonant_sensor": "the motor encoder (θ)",
    }


def answers_09(s, expm_state):
    """Period from interpolated zero crossings; peaks: the release, then one per period."""
    x = np.asarray(s.twist)
    clear = max(i for i in range(x.size) if abs(x[i]) > 0.1 * np.abs(x).max())
    cross = [(i + x[i] / (x[i] - x[i + 1])) * s.dt for i in range(clear)
             if (x[i] < 0) != (x[i + 1] < 0)]
    period = 2 * (cross[-1] - cross[0]) / (len(cross) - 1)
    peaks = [x[0]]  # released from rest at its largest twist
    for n in range(1, 20):  # then the largest sample within a quarter period of each n·Td
        lo, hi = round((n - 0.25) * period / s.dt), round((n + 0.25) * period / s.dt)
        if hi < x.size and x[lo:hi].max() > 0.1 * x[0]:
            peaks.append(x[lo:hi].max())
    delta = math.log(peaks[0] / peaks[-1]) / (len(peaks) - 1)
    zeta = delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)
    wn = 2 * math.pi / period / math.sqrt(1 - zeta ** 2)
    mu = s.Jm * s.Jl / (s.Jm + s.Jl)
    k = mu * wn * wn
    return {
        "damped_period": period, "log_decrement": delta, "zeta_id": zeta, "omega_n_id": wn,
        "k_id": k, "c_id": 2 * zeta * math.sqrt(k * mu),
        "which_signal": "θ also holds the common motion",
        "log_decrement_of": lambda peaks: math.log(peaks[0] / peaks[-1]) / (len(peaks) - 1),
    }


def answers_10(s, expm_state):
    mu = s.Jm * s.Jl / (s.Jm + s.Jl)
    zeta = s.c / (2 * math.sqrt(s.k * mu))
    wd = math.sqrt(s.k / mu) * math.sqrt(1 - zeta ** 2)

    def zv(z, w):
        K = math.exp(-z * math.pi / math.sqrt(1 - z * z))
        return [1 / (1 + K), K / (1 + K), math.pi / w]

    a1 = zv(zeta, wd)[0]
    return {
        "zv_delay": math.pi / wd, "zv_first": a1, "first_torque": a1 * s.u,
        "zvd_delay": 2 * math.pi / wd, "wrong_stiffness": "no" if s.ratio == 1 else "yes, a little",
        "zv_shaper": zv,
    }


def answers_11(s, expm_state):
    """Gains, the quartic by polynomial products, roots by numpy, the crossing by bisection."""
    J = s.Jm + s.Jl

    def poly(k, c, Jm, Jl, Kp, Kd, on_load):
        D = [Jm * Jl, c * (Jm + Jl), k * (Jm + Jl)]
        N = [c, k] if on_load else [Jl, c, k]
        motion, control = np.convolve([1.0, 0.0, 0.0], D), np.convolve([Kd, Kp], N)
        motion[len(motion) - len(control):] += control  # highest power first: align the ends
        return list(motion)

    def unstable(wb):
        a = poly(s.k, s.c, s.Jm, s.Jl, J * wb * wb, 2 * s.zeta_c * J * wb, 1)
        return np.roots(a).real.max() >= 0

    lo, hi = 1e-3, 1e-3
    while not unstable(hi):
        lo, hi = hi, 2 * hi
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break  # adjacent floats: halving again changes nothing
        lo, hi = (lo, mid) if unstable(mid) else (mid, hi)
    return {
        "Kp": J * s.wb ** 2, "Kd": 2 * s.zeta_c * J * s.wb, "loop_polynomial": poly,
        "held_frequency": math.sqrt(s.k / s.Jl), "held_damping": s.c / (2 * math.sqrt(s.k * s.Jl)),
        "motor_loop_high": "stable at every bandwidth",
        "where_poles_go": "at the roots of Jl s² + c s + k",
        "load_loop_high": "unstable" if unstable(s.wb_high) else "stable",
        "critical_bw": hi,
    }


def answers_12(s, expm_state):
    path = [0, 0, 0, 0, 0, 126, -420, 540, -315, 70]  # the lesson's s(tau), lowest power first
    P = np.polynomial.polynomial
    J = s.Jm + s.Jl

    def y(m, t, D=s.D, T=s.T):
        return D * P.polyval(t / T, P.polyder(path, m)) / T ** m

    def flat_torque(t, D, T, k, c, Jm, Jl):
        return ((Jm + Jl) * y(2, t, D, T) + c * (Jm + Jl) / k * y(3, t, D, T)
                + Jm * Jl / k * y(4, t, D, T))

    tau = np.linspace(0.0, 1.0, 200001)  # the rigid torque's peak, by brute force
    return {
        "load_lead": s.c / s.k * y(1, s.T / 2), "twist_quarter": s.Jl / s.k * y(2, s.T / 4),
        "torque_quarter": flat_torque(s.T / 4, s.D, s.T, s.k, s.c, s.Jm, s.Jl),
        "rigid_peak": float(np.abs(J * y(2, tau * s.T)).max()),
        "better_plan": "the flexible plan" if abs(s.ratio - 1) < 1 else "the rigid plan",
        "residual_ratio": abs(s.ratio - 1), "flat_torque": flat_torque,
    }


STUDENT = {"01_coupling": answers_01, "02_twist_under_load": answers_02, "03_modal": answers_03,
           "04_damping": answers_04, "05_energy": answers_05, "06_numerical_check": answers_06,
           "08_encoder": answers_08, "09_ringdown": answers_09, "10_shaping": answers_10,
           "11_close_the_loop": answers_11,
           "12_plan_the_move": answers_12}

#: Choice questions whose right answer is the same for everyone by the nature of the question.
SAME_FOR_ALL = {"stiff_effect", "halving_factor", "antiresonant_sensor", "which_signal",
                "motor_loop_high", "where_poles_go"}


@pytest.fixture(scope="module")
def class_answers(expm_reference):
    """Per sheet, ``(seed, answers, verdicts)`` for every seed of :data:`SEEDS`.

    Seeds that draw the same numbers are the same variant: it is answered and checked
    once (the grid is finite, so 301 seeds hold fewer variants on some sheets), and every
    seed of it keeps its row, so counts over the class stay counts over students.
    """
    out = {}
    for sid in SHEETS:
        rows, done = [], {}
        for seed in SEEDS:
            numbers = repr(sorted(SHEETS[sid].params(seed).items()))
            if numbers not in done:
                answers = STUDENT[sid](shown(sid, seed), expm_reference)
                check = Checker(sid, variant=seed)
                done[numbers] = (answers, {qid: check.verdict(qid, value)
                                           for qid, value in answers.items()})
            rows.append((seed, *done[numbers]))
        out[sid] = rows
    return out


@pytest.mark.parametrize("sid", list(SHEETS))
def test_the_reference_student_scores_full_marks_in_every_variant(class_answers, sid):
    assert set(class_answers[sid][0][1]) == {q.id for q in SHEETS[sid].questions}, \
        "the reference student answers every question"
    kind = {q.id: q.kind for q in SHEETS[sid].questions}
    wrong = [(seed, qid, v.message) for seed, _, verdicts in class_answers[sid]
             for qid, v in verdicts.items()
             if v.state != ("manual" if kind[qid] == "manual" else "correct")]
    assert not wrong, wrong[:5]


@pytest.mark.parametrize("sid", list(SHEETS))
def test_choice_answers_differ_across_the_class(class_answers, sid):
    for q in SHEETS[sid].questions:
        if q.kind != "choice" or q.id in SAME_FOR_ALL:
            continue
        seen = Counter(answers[q.id] for _, answers, _ in class_answers[sid])
        assert len(seen) >= 2, (q.id, seen)


def test_the_damping_regimes_cover_all_four(class_answers):
    seen = Counter(answers["regime"] for _, answers, _ in class_answers["04_damping"])
    assert set(seen) == {"undamped", "underdamped", "critical", "overdamped"}, seen
    assert min(seen.values()) >= 20, seen


def test_numbers_in_question_texts_come_from_the_setup_cell():
    """A question's text states no number the setup cell does not show."""
    import re

    for sid, sheet in SHEETS.items():
        for seed in SEEDS[:40]:
            s = vars(shown(sid, seed))
            values = {f"{v:g}" for v in s.values() if isinstance(v, float)}
            for q in sheet.questions:
                body = q.body(sheet.params(seed))
                for number in re.findall(r"(?<![\w.])-?\d+(?:\.\d+)?(?:e-?\d+)?(?![\w.])", body):
                    if number in {"0", "1", "2", "4", "6"} or number in q.choices:
                        continue  # structural (q = 0, h/2, weights 1, 2, 2, 1 / 6) or an option
                    assert number in values, (sid, seed, q.id, number, body)
