"""Piecewise-constant torques, solved exactly segment by segment.

References: ``scipy.linalg.expm`` of each segment's augmented 5x5 system,
chained from one segment's end to the next (``expm_chain`` below), and
``solve_ivp`` (DOP853) restarted at every segment start. Errors are measured
per state relative to that state's largest magnitude, as in test_exact.py.
"""

import numpy as np
import pytest

import flexjoint as fj

HISTORY = [(0.0, 0.4), (0.13, -0.2, 0.3), (0.31, 0.0, -0.1), (0.5, 0.25, 0.25)]
X0 = {"theta0": 0.05, "q0": -0.02, "theta_dot0": 0.8, "q_dot0": -0.3}
COURSE = fj.Joint(k=8.0, c=0.2)


def joint_at(zeta, Jm=0.03, Jl=0.05, k=8.0):
    j = fj.Joint(k=k, Jm=Jm, Jl=Jl)
    return j.replace(c=zeta * j.critical_damping)


def rows(history):
    return [(s[0], s[1], s[2] if len(s) == 3 else 0.0) for s in history]


def expm_chain(augmented, joint, t, history, x0):
    """Reference state at times `t` (1-d), shape (4, n): expm segment after segment.

    `augmented` is the conftest fixture: ``augmented(joint, u, load)``, the 5x5 matrix.
    """
    from scipy.linalg import expm

    table = rows(history)
    matrices = [augmented(joint, u, load) for _, u, load in table]
    # the state at each segment's start, chained once: x(start_i+1) = expm(A_i dt_i) x(start_i)
    starts = [np.asarray(x0, dtype=float)]
    for i in range(len(table) - 1):
        dt = table[i + 1][0] - table[i][0]
        starts.append((expm(matrices[i] * dt) @ np.append(starts[-1], 1.0))[:4])
    out = []
    for ti in np.asarray(t, dtype=float):
        i = max([j for j, (start, _, _) in enumerate(table) if start <= ti], default=None)
        if i is None:  # before the first segment
            out.append(np.asarray(x0, dtype=float))
            continue
        x = (expm(matrices[i] * (ti - table[i][0])) @ np.append(starts[i], 1.0))[:4]
        out.append(x)
    return np.array(out).T


def relative_errors(state, ref):
    scale = np.abs(ref).reshape(4, -1).max(axis=1)
    return np.abs(state - ref).reshape(4, -1).max(axis=1) / scale


GRID = np.unique(np.concatenate([np.linspace(0.0, 1.5, 61), [0.13, 0.31, 0.5]]))


@pytest.mark.parametrize("zeta", [0.0, 0.28, 1.0, 3.0])
def test_matches_chained_expm(augmented, zeta):
    j = joint_at(zeta)
    r = fj.solve_piecewise(j, GRID, HISTORY, **X0)
    ref = expm_chain(augmented, j, GRID, HISTORY, list(X0.values()))
    assert relative_errors(r.state, ref).max() < 1e-10


def test_matches_solve_ivp_restarted_at_each_segment():
    from scipy.integrate import solve_ivp

    j = COURSE
    table = rows(HISTORY)
    t_end = 1.5
    x = list(X0.values())
    ts, ys = [], []
    for i, (start, u, load) in enumerate(table):
        end = table[i + 1][0] if i + 1 < len(table) else t_end
        t_eval = GRID[(GRID >= start) & (GRID < end)] if end < t_end else GRID[GRID >= start]
        sol = solve_ivp(lambda _, s, u=u, load=load: fj.rates(j, s, u, load), (start, end), x,
                        method="DOP853", t_eval=t_eval, rtol=1e-13, atol=1e-15)
        assert sol.success
        ts.append(sol.t)
        ys.append(sol.y)
        x = solve_ivp(lambda _, s, u=u, load=load: fj.rates(j, s, u, load), (start, end), x,
                      method="DOP853", rtol=1e-13, atol=1e-15).y[:, -1]
    t = np.concatenate(ts)
    r = fj.solve_piecewise(j, t, HISTORY, **X0)
    assert relative_errors(r.state, np.hstack(ys)).max() < 1e-9


def test_derived_fields_follow_from_the_reference_state(augmented):
    j = COURSE
    r = fj.solve_piecewise(j, GRID, HISTORY, **X0)
    th, q, thd, qd = expm_chain(augmented, j, GRID, HISTORY, list(X0.values()))
    u = np.select([GRID >= 0.5, GRID >= 0.31, GRID >= 0.13], [0.25, 0.0, -0.2], 0.4)
    load = np.select([GRID >= 0.5, GRID >= 0.31, GRID >= 0.13], [0.25, -0.1, 0.3], 0.0)
    tau = j.k * (th - q) + j.c * (thd - qd)
    expected = {
        "twist": th - q, "twist_rate": thd - qd, "transmitted_torque": tau,
        "stored_energy": 0.5 * (j.Jm * thd ** 2 + j.Jl * qd ** 2 + j.k * (th - q) ** 2),
        "theta_ddot": (u - tau) / j.Jm, "q_ddot": (tau - load) / j.Jl,
        "mean_angle": (j.Jm * th + j.Jl * q) / (j.Jm + j.Jl),
    }
    for name, value in expected.items():
        np.testing.assert_allclose(getattr(r, name), value, rtol=0,
                                   atol=1e-10 * np.abs(value).max(), err_msg=name)
    np.testing.assert_array_equal(r.u, u)
    np.testing.assert_array_equal(r.load, load)
    assert np.array_equal(r.segment, np.searchsorted([0.0, 0.13, 0.31, 0.5], GRID, "right") - 1)


def test_energy_balances_across_segments():
    r = fj.solve_piecewise(COURSE, np.linspace(0.0, 2.0, 81), HISTORY, **X0)
    scale = max(np.abs(r.stored_energy).max(), np.abs(r.motor_work).max())
    assert np.abs(r.energy_residual).max() < 1e-12 * scale
    assert r.motor_work[0] == 0.0 and r.damper_loss_exact[0] == 0.0
    assert np.all(np.diff(r.damper_loss_exact) >= 0)


def test_one_segment_is_solve():
    t = np.linspace(0.0, 1.0, 11)
    r = fj.solve_piecewise(COURSE, t, [(0.0, 0.3, -0.2)], **X0)
    ref = fj.solve(COURSE, t, **X0, u=0.3, load=-0.2)
    for name in ("theta", "q", "theta_dot", "q_dot", "twist", "twist_rate", "transmitted_torque",
                 "stored_energy", "theta_ddot", "motor_work", "load_work", "damper_loss_exact"):
        np.testing.assert_array_equal(getattr(r, name), getattr(ref, name), err_msg=name)
    np.testing.assert_array_equal(r.state, ref.state)


def test_state_is_continuous_and_accelerations_jump_at_each_start():
    r = fj.solve_piecewise(COURSE, [0.0], HISTORY, **X0)
    table = rows(HISTORY)
    for i in range(1, len(table)):
        s = table[i][0]
        before, at = r(s - 1e-9), r(s)
        np.testing.assert_allclose(before.state, at.state, rtol=0, atol=1e-7)
        np.testing.assert_array_equal(at.state, r.segment_states[:, i])
        du, dload = table[i][1] - table[i - 1][1], table[i][2] - table[i - 1][2]
        assert float(at.theta_ddot - before.theta_ddot) == pytest.approx(du / COURSE.Jm, abs=1e-5)
        assert float(at.q_ddot - before.q_ddot) == pytest.approx(-dload / COURSE.Jl, abs=1e-5)
    np.testing.assert_array_equal(r.segment_states[:, 0], list(X0.values()))
    np.testing.assert_array_equal(r.starts, [0.0, 0.13, 0.31, 0.5])


@pytest.mark.parametrize("shape", [(), (0,), (7,), (3, 4), (2, 1, 3)])
def test_shapes_are_kept(shape):
    t = np.linspace(0.0, 1.0, int(np.prod(shape))).reshape(shape)
    r = fj.solve_piecewise(COURSE, t, HISTORY)
    for name in ("theta", "twist", "transmitted_torque", "stored_energy", "u", "load", "segment",
                 "motor_work", "energy_residual"):
        assert np.shape(getattr(r, name)) == shape, name
    assert r.state.shape == (4,) + shape
    assert r([0.2, 0.9]).twist.shape == (2,)


@pytest.mark.parametrize("segments, kind, words", [
    ([], ValueError, r"segments must hold at least one"),
    (None, TypeError, r"segments must be a sequence"),
    ("0 1", TypeError, r"segments must be a sequence"),
    ([(0.1, 1.0)], ValueError, r"segments\[0\] start \(s\) must be 0"),
    ([(0.0, 1.0), (0.2, 0.5), (0.2, 0.0)], ValueError,
     r"segments\[2\] start \(s\) must be later than segments\[1\]'s 0.2"),
    ([(0.0, 1.0), (-0.1, 0.5)], ValueError, r"segments\[1\] start \(s\) must be 0 or greater"),
    ([(0.0, 1.0), (0.1,)], TypeError, r"segments\[1\] must be \(start s, u N m\)"),
    ([(0.0, 1.0, 0.0, 2.0)], TypeError, r"segments\[0\] must be"),
    ([(0.0, np.nan)], ValueError, r"segments\[0\] u \(N m\) must be finite"),
    ([(0.0, 1.0), (np.inf, 0.0)], ValueError, r"segments\[1\] start \(s\) must be finite"),
    ([(0.0, 1.0, "x")], TypeError, r"segments\[0\] load \(N m\) must be a real number"),
])
def test_bad_segments_are_named(segments, kind, words):
    with pytest.raises(kind, match=words):
        fj.solve_piecewise(COURSE, 0.1, segments)


@pytest.mark.parametrize("call, kind, words", [
    (lambda: fj.solve_piecewise(COURSE, -1.0, HISTORY), ValueError, r"t \(s\) must be 0 or"),
    (lambda: fj.solve_piecewise(COURSE, 0.1, HISTORY, theta0=np.nan), ValueError,
     r"theta0 \(rad\) must be finite"),
    (lambda: fj.solve_piecewise(None, 0.1, HISTORY), TypeError, r"joint must be a flexjoint"),
    (lambda: fj.solve_piecewise(COURSE, 1e300, [(0.0, 1.0)]), ValueError,
     r"floating-point range"),
])
def test_bad_inputs_are_named(call, kind, words):
    with pytest.raises(kind, match=words):
        call()
