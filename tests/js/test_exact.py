"""exact.js against flexjoint.solve: every field of 2,080 random experiments within 1e-12.

The experiments (numpy ``default_rng`` with fixed seeds, so the batch is the same every run)
span the four regimes: undamped (c = 0, and c = -0.0), underdamped (zeta from 1e-4 to 0.999),
critical (c equal to the critical damping, one to a few ulps either side, and zeta = 1 +- 1e-16
... 1e-9, the edge of the band the regime calls critical) and overdamped (zeta from 1.001 to
1e3), with random inertias, stiffness, initial angles and speeds, and torques u and load
(zero, balanced, one of them, or both). Each is solved on one of five time grids, all
starting at t = 0: the lab's second (linspace, the default Simpson step), a few time
constants of the mode, long times (up to 1e3 of the slow time constant), tiny times (1e-15 to
1e-6 of the fast one), and every seventh experiment also at single times (Response.at).

Tolerance: ``max |js - py| <= 1e-12 * scale`` per field. The scale is the size of what Python
adds up to make the field, the largest over the grid (so a difference of js and py at the
level of Python's own rounding passes, and anything larger fails):

* theta, q, theta_dot, q_dot, the twist, the twist rate and the transmitted torque are each
  a short dot product ``sum_k C_k row_k(t)`` of the experiment's coefficients with the rows
  ``[1, t, (t**2), *basis]``, and each coefficient is the dot product ``C_k = sum_i M_ki in_i``
  of the joint's response map with the nine inputs (exact.py). Their scale is
  ``sum_k (sum_i |M_ki in_i|) |row_k(t)|``, from the Python response's own map, inputs and
  rows. Two kinds of cancellation make Python's own rounding error far larger than
  ``1e-16 max |field|`` there: at times far below the mode's time constants (or under heavy
  damping) ``x0 P`` and ``(v0 + sigma x0) Q`` cancel to first order -- at ``t = 1e-12/s2`` of
  an overdamped joint Python's ``q`` is -8.2e-30 rad where the exact value is -2.1e-29 rad;
  and under balanced torques (u == load) numpy's BLAS matrix-vector product (fused
  multiply-adds) leaves ``(1/J) u - (1/J) load`` at about 1e-14 instead of 0, so Python's
  theta_dot and q_dot drift by that times t (its mean_speed stays 0);
* fields made from those carry their scale along: ``k S(twist)`` and ``c S(twist_rate)``
  for the spring and damper torques; ``(|u| + S(tau_s))/Jm`` and ``(S(tau_s) + |load|)/Jl``
  for the accelerations; ``|u| (S(theta) + |theta0|)`` and ``|load| (S(q) + |q0|)`` for the
  work; ``|E| + sum 2 |x| S(x)`` for an energy that sums squares ``x**2``; the sum of its
  operands' scales for the energy residual; ``|alpha0| + |alpha_dot0 t| + |a t**2/2|`` and
  ``|alpha_dot0| + |a t|`` for the mean angle and speed;
* the damper losses (integrals of ``c twist_rate**2 >= 0``) and the scalar fields
  (relative-equilibrium twist, common acceleration, initial energy): ``max |field|``;
* the absolute floor is 1e-300, so no absolute tolerance: a field that Python gives as exactly
  zero (a damper loss at c = 0, a twist that a common rotation leaves at zero) must be zero
  in JavaScript too.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import flexjoint as fj
from jsrun import Batch

ARRAY_FIELDS = ("theta", "q", "theta_dot", "q_dot", "theta_ddot", "q_ddot", "twist",
                "twist_rate", "mean_angle", "mean_speed", "spring_torque", "damper_torque",
                "transmitted_torque", "kinetic_energy", "spring_energy", "stored_energy",
                "motor_work", "load_work", "damper_loss", "damper_loss_exact",
                "energy_residual")
SCALAR_FIELDS = ("relative_equilibrium_twist", "common_acceleration", "initial_energy")
FIELDS = ARRAY_FIELDS + SCALAR_FIELDS
REGIMES = ("undamped", "underdamped", "critical", "overdamped")
GRIDS = ("lab", "mode", "long", "tiny", "mode")
TOLERANCE = 1e-12
FLOOR = 1e-300
PER_REGIME = 520  # 4 x 520 = 2,080 experiments


def _joint(rng, regime, i):
    if i % 7 == 0:  # the lab's inertias and ranges
        Jm, Jl, k = 0.02, 0.08, float(rng.choice(np.arange(1.0, 32.5, 0.5)))
    else:
        Jm, Jl, k = (float(10 ** rng.uniform(*r)) for r in ((-3, 0.5), (-3, 0.5), (-1, 4)))
    crit = fj.Joint(k=k, Jm=Jm, Jl=Jl).critical_damping
    if regime == "undamped":
        c = -0.0 if i % 50 == 0 else 0.0
    elif regime == "underdamped":
        c = float(10 ** rng.uniform(-4, math.log10(0.999))) * crit
    elif regime == "overdamped":
        c = 1e3 * crit if i % 40 == 0 else float(10 ** rng.uniform(math.log10(1.001), 3)) * crit
    else:
        kind = i % 4
        if kind == 0:
            c = crit
        elif kind == 1:  # a few ulps either side
            c = crit
            for _ in range(int(rng.integers(1, 6))):
                c = float(np.nextafter(c, rng.choice([-np.inf, np.inf])))
        else:
            d = float(rng.choice([1e-16, 1e-14, 1e-12, 1e-11, 1e-10, 3e-10, 9.99e-10, 1e-9]))
            c = crit * (1.0 + d * rng.choice([-1.0, 1.0]))
    return {"k": k, "c": c, "Jm": Jm, "Jl": Jl}


def _inputs(rng, joint, i):
    j = fj.Joint(**joint)
    wn = j.natural_frequency
    angle = float(rng.choice([0.1, 1.0, 10.0]))
    theta0, q0 = (float(v) for v in rng.uniform(-angle, angle, 2))
    if i % 9 == 0:
        q0 = 0.0
    speeds = rng.uniform(-1, 1, 2) * angle * wn * float(rng.choice([0.0, 0.1, 1.0, 3.0]))
    torque = float(rng.choice([0.01, 0.1, 1.0])) * j.k * angle
    u, load = (float(v) for v in rng.uniform(-torque, torque, 2))
    pattern = i % 5
    if pattern == 0:
        u = load = 0.0
    elif pattern == 1:
        load = u  # balanced: no net torque
    elif pattern == 2:
        load = 0.0
    elif pattern == 3:
        u = 0.0
    return {"theta0": theta0, "q0": q0, "theta_dot0": float(speeds[0]),
            "q_dot0": float(speeds[1]), "u": u, "load": load}


def _grid(rng, mode, kind):
    """Times (s) from 0 and the Simpson step (s) to use with them."""
    slow, fast = sorted(mode.rates)
    if kind == "lab":
        return np.linspace(0.0, 1.0, 11), fj.DEFAULT_QUADRATURE_STEP
    if kind == "mode":
        t = np.concatenate([[0.0], np.sort(rng.uniform(0.0, 8.0 / slow, 9))])
    elif kind == "long":
        t = np.concatenate([[0.0], np.sort(10 ** rng.uniform(-1, 3, 7)) / slow])
    else:
        t = np.array([0.0, 1e-15, 1e-12, 1e-9, 1e-7, 1e-6]) / fast
    return t, float(t[-1]) / float(rng.integers(16, 80))


def _experiments():
    out = []
    for r, regime in enumerate(REGIMES):
        rng = np.random.default_rng([2026, 12, 21, r])
        for i in range(PER_REGIME):
            joint = _joint(rng, regime, i)
            inputs = _inputs(rng, joint, i)
            kind = GRIDS[i % len(GRIDS)]
            j = fj.Joint(**joint)
            start = fj.solve(j, 0.0)  # the twist mode Python solves it with (branch, rates)
            mode = start._x.mode
            t, h = _grid(rng, mode, kind)
            inputs["quadrature_step"] = h
            singles = [0.0, float(t[-1]), float(rng.choice(t))] if i % 7 == 0 else []
            out.append({"regime": regime, "grid": kind, "joint": joint, "inputs": inputs,
                        "t": t, "singles": singles, "zeta": j.damping_ratio,
                        "named": j.regime, "oscillatory": mode.oscillatory,
                        "slow": min(mode.rates),
                        # the reference, fields computed later (keeps the mode computed here)
                        "python": start.replace(t=t, **inputs)})
    return out


def _scales(r, names=FIELDS):
    """The scale of each of `names` for Python's response `r` (module docstring).

    Computes only the fields those scales need (a damper loss only for itself and the
    energy residual).
    """
    x = r._x
    r._products  # fills the rows [1, t, (t**2), *basis]
    # each coefficient is itself a dot product, response_map @ inputs: its operands' size
    inputs = np.array((x.theta0, x.q0, x.theta_dot0, x.q_dot0, x.twist0, x.twist_rate0, x.x0,
                       x.u, x.load))
    sizes = (np.abs(x.mode.response_map[x.poly]) @ np.abs(inputs)).reshape(10, -1)
    S = sizes @ np.abs(r._rows)  # (10, n): theta q theta_dot q_dot twist tau r6 r7 r8 twist_rate
    j, t = r.joint, np.asarray(r.t, dtype=float).reshape(-1)
    a = x.common_acceleration

    def f(name):
        return np.abs(np.asarray(getattr(r, name), dtype=float)).reshape(-1)

    def stored():
        rows = np.abs(r(r.t)._products[6:9].reshape(3, -1))  # the root-weighted rows
        return f("stored_energy") + 2.0 * (rows * S[6:9]).sum(axis=0)

    rules = {
        "theta": lambda: S[0], "q": lambda: S[1], "theta_dot": lambda: S[2],
        "q_dot": lambda: S[3], "twist": lambda: S[4], "transmitted_torque": lambda: S[5],
        "twist_rate": lambda: S[9],
        "spring_torque": lambda: j.k * S[4], "damper_torque": lambda: j.c * S[9],
        "theta_ddot": lambda: (abs(x.u) + S[5]) / j.Jm,
        "q_ddot": lambda: (S[5] + abs(x.load)) / j.Jl,
        "motor_work": lambda: abs(x.u) * (S[0] + abs(x.theta0)),
        "load_work": lambda: abs(x.load) * (S[1] + abs(x.q0)),
        "kinetic_energy": lambda: f("kinetic_energy") + j.Jm * f("theta_dot") * S[2]
        + j.Jl * f("q_dot") * S[3],
        "spring_energy": lambda: f("spring_energy") + j.k * f("twist") * S[4],
        "stored_energy": stored,
        "mean_angle": lambda: abs(x.alpha0) + np.abs(t * x.alpha_dot0) + np.abs(0.5 * a * t * t),
        "mean_speed": lambda: abs(x.alpha_dot0) + np.abs(a * t),
        "energy_residual": lambda: (abs(x.u) * (S[0] + abs(x.theta0))
                                    + abs(x.load) * (S[1] + abs(x.q0)) + stored()
                                    + x.initial_energy + f("damper_loss")),
    }
    for name in ("damper_loss", "damper_loss_exact", *SCALAR_FIELDS):
        rules[name] = lambda name=name: f(name)
    return {name: max(float(np.max(rules[name](), initial=0.0)), FLOOR) for name in names}


def _fields(r):
    return r, {name: np.asarray(getattr(r, name), dtype=float) for name in FIELDS}


def _python(experiment, t):
    return _fields(experiment["python"](t))


@pytest.fixture(scope="module")
def experiments():
    """The 2,080 experiments (made once for the tests below)."""
    return _experiments()


@pytest.fixture(scope="module")
def compared(experiments):
    """Per experiment: the regime, grid and each field's relative error."""
    return _compare(experiments)


def _compare(experiments):
    cases = []
    for e in experiments:
        cases.append({"op": "solve", "joint": e["joint"], "t": e["t"], "inputs": e["inputs"],
                      "fields": list(FIELDS)})
        if e["singles"]:
            cases.append({"op": "solveAt", "joint": e["joint"], "t": e["t"],
                          "times": e["singles"], "inputs": e["inputs"], "fields": list(FIELDS)})
    batch = Batch(cases)  # Node works while Python computes the reference
    reference = []
    for e in experiments:
        r, py = _python(e, e["t"])
        singles = [_fields(r(ti)) for ti in e["singles"]]  # Response.__call__, as JS's at()
        reference.append((py, _scales(r), [(py1, _scales(r1)) for r1, py1 in singles]))
    results, elapsed = batch.result()
    rows = []
    answers = iter(results)
    for e, (py, scales, singles) in zip(experiments, reference):
        got = next(answers)
        assert "ok" in got, (e, got)
        errors = {name: float(np.max(np.abs(np.asarray(got["ok"][name]) - py[name]), initial=0.0))
                  / scales[name] for name in FIELDS}
        rows.append({"regime": e["regime"], "grid": e["grid"], "experiment": e,
                     "errors": errors, "single": False})
        if e["singles"]:
            got = next(answers)
            assert "ok" in got, (e, got)
            for ti, fields, (py1, scales) in zip(e["singles"], got["ok"], singles):
                errors = {name: abs(float(fields[name]) - float(py1[name])) / scales[name]
                          for name in FIELDS}
                rows.append({"regime": e["regime"], "grid": "single", "experiment": e,
                             "errors": errors, "single": True, "time": ti})
    return experiments, rows, elapsed


def test_the_batch_spans_what_it_says(compared):
    experiments, rows, _ = compared
    assert len(experiments) >= 2000
    assert {e["named"] for e in experiments} == set(REGIMES)
    zetas = np.array([e["zeta"] for e in experiments])
    assert np.any(zetas == 1.0)
    assert np.any((zetas < 1.0) & (zetas > 1.0 - 1e-9)) and np.any((zetas > 1.0) & (zetas < 1.0 + 1e-9))
    assert zetas.max() >= 999.0
    # both branches of the solver near zeta = 1: oscillating and not
    near = [e["oscillatory"] for e in experiments if abs(e["zeta"] - 1.0) <= 1e-9]
    assert any(near) and not all(near)
    inputs = [e["inputs"] for e in experiments]
    assert sum(i["u"] != 0.0 and i["load"] != 0.0 and i["u"] != i["load"] for i in inputs) > 300
    assert sum(i["theta_dot0"] != 0.0 for i in inputs) > 1000
    assert all(e["t"][0] == 0.0 for e in experiments)
    assert max(e["t"][-1] * e["slow"] for e in experiments) > 100  # long times
    assert sum(r["single"] for r in rows) >= 800


@pytest.mark.parametrize("regime", REGIMES)
def test_every_field_agrees(compared, regime):
    _, rows, elapsed = compared
    worst = {}
    for row in rows:
        if row["regime"] != regime:
            continue
        for name, err in row["errors"].items():
            if not err <= worst.get(name, (-1.0,))[0]:
                worst[name] = (err, row)
    summary = ", ".join(f"{name} {err:.1e}" for name, (err, _) in sorted(worst.items()))
    print(f"\n{regime}: worst relative error per field: {summary} (node {elapsed:.0f} ms)")
    bad = {name: (err, row["grid"], row["experiment"]["joint"], row["experiment"]["inputs"])
           for name, (err, row) in worst.items() if not err <= TOLERANCE}
    assert not bad, f"fields beyond {TOLERANCE:g} of their scale: {bad}"


def test_every_field_agrees_on_linspace(experiments):
    """``Response.onLinspace`` (the lab's grid and its damper-loss curve) against Python.

    On a grid made by linspace the JavaScript evaluates the oscillation's half angle and the
    overdamped fast factor every 16th instant and the instants between from their anchor
    (exact.js, ``TwistMode.basisOnLinspace``); Python evaluates every instant. Over the 2,080
    experiments, on ``linspace(0, t[-1], n)`` with n from 2 to 4,001 (the lab's fine grid, every 20th),
    every field computed from the basis must agree within TOLERANCE of its scale, as on any
    other grid (the damper losses evaluate the twist rate at their own nodes, not the grid's).
    """
    fields = [name for name in ARRAY_FIELDS if "loss" not in name and name != "energy_residual"]
    sizes = (2, 17, 33, 130)  # and the lab's fine grid (4,001) every 20th experiment
    cases = [{"op": "solveOnLinspace", "joint": e["joint"], "inputs": e["inputs"],
              "stop": float(e["t"][-1]), "n": 4001 if i % 20 == 0 else sizes[i % len(sizes)],
              "fields": fields} for i, e in enumerate(experiments)]
    batch = Batch(cases)
    reference = []
    for e, case in zip(experiments, cases):
        r = e["python"](np.linspace(0.0, case["stop"], case["n"]))
        py = {name: np.asarray(getattr(r, name), dtype=float) for name in fields}
        reference.append((py, _scales(r, fields)))
    results, _ = batch.result()
    worst = {}
    for case, (want, scales), got in zip(cases, reference, results):
        assert "ok" in got, (case, got)
        assert np.array_equal(got["ok"]["twist_rate_into"], got["ok"]["twist_rate"]), case
        for name in fields:
            err = float(np.max(np.abs(np.asarray(got["ok"][name]) - want[name]))) / scales[name]
            worst[name] = max(worst.get(name, 0.0), err)
            assert err <= TOLERANCE, (case, name, err)
    print(f"\non linspace: {len(cases)} experiments, worst " +
          ", ".join(f"{name} {err:.1e}" for name, err in sorted(worst.items())))
