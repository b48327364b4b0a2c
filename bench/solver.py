"""Benchmark of the exact solver against its numerical peers (a script, not a test).

Run: ``.venv/bin/python bench/solver.py [--quick]``

On one case -- the damped preset (k = 8 N m/rad, c = 0.2 N m s/rad) released
from a 0.1 rad twist with nonzero initial speeds, 1001 points over 1 s -- it
times the full state response ``[theta, q, theta_dot, q_dot]`` from

* ``flexjoint.solve`` (closed form),
* ``scipy.integrate.solve_ivp`` (DOP853, rtol 1e-10, atol 1e-12, dense ``t_eval``),
* ``scipy.signal.lsim`` (zero-order-hold state transition),

and the twist at 10**6 points against a bare ``np.exp(a*t)*np.cos(b*t)`` of
the same length (the least any damped-oscillation formula can cost). It also
times the response the lab asks for -- the four states, the transmitted torque
``k*twist + c*twist_rate`` and the stored energy -- against the same two peers
computing those quantities from their states, in the same interleaved rounds. Every
timing is the best of several repeats measured in this run; errors are the
largest absolute difference from ``scipy.linalg.expm`` of the augmented
system, evaluated independently at every point. Prints PASS/FAIL per target
and exits 1 if any fails. BLAS runs on one thread (see below).
"""

from __future__ import annotations

import argparse
import os
import sys
import timeit

# One BLAS thread for every method: all of them then run single-threaded, and
# on the shared 2-core machine a busy neighbour does not stall a BLAS thread
# pool (which made lsim 4-8x slower and noisy in trials). Set before numpy loads.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402
from scipy.linalg import expm  # noqa: E402
from scipy.signal import lsim  # noqa: E402

import flexjoint as fj  # noqa: E402

JOINT = fj.Joint(k=8.0, c=0.2)
START = {"theta0": 0.1, "q0": 0.0, "theta_dot0": 1.0, "q_dot0": -0.5}
TORQUES = {"u": 0.0, "load": 0.0}
TARGETS = {"dop853": 80.0, "lsim": 40.0, "error": 1e-12, "twist": 3.0}


def system(joint, u, load):
    """State matrix ``A`` (4x4) and constant-torque term ``b`` of ``x' = A x + b``."""
    k, c, Jm, Jl = joint.k, joint.c, joint.Jm, joint.Jl
    A = np.array([[0.0, 0.0, 1.0, 0.0],
                  [0.0, 0.0, 0.0, 1.0],
                  [-k / Jm, k / Jm, -c / Jm, c / Jm],
                  [k / Jl, -k / Jl, c / Jl, -c / Jl]])
    b = np.array([0.0, 0.0, u / Jm, -load / Jl])
    return A, b


def lab_derived(state, joint=JOINT):
    """Transmitted torque and stored energy from states ``(4, n)``, shape (2, n)."""
    theta, q, theta_dot, q_dot = state
    twist = theta - q
    torque = joint.k * twist + joint.c * (theta_dot - q_dot)
    energy = 0.5 * (joint.Jm * theta_dot ** 2 + joint.Jl * q_dot ** 2 + joint.k * twist ** 2)
    return np.vstack([torque, energy])


def expm_reference(A, b, x0, t):
    """State at each time from ``expm`` of the 5x5 augmented matrix, shape (4, n)."""
    M = np.zeros((5, 5))
    M[:4, :4], M[:4, 4] = A, b
    z0 = np.append(x0, 1.0)
    return np.array([expm(M * ti) @ z0 for ti in t]).T[:4]


def best_interleaved(funcs, rounds):
    """Best time per call, s, of each ``name -> (func, number)``.

    The methods take turns within every round, so a burst of load on a shared
    machine slows all of them alike instead of one; the best round counts.
    """
    times = {name: [] for name in funcs}
    for _ in range(rounds):
        for name, (func, number) in funcs.items():
            times[name].append(timeit.timeit(func, number=number) / number)
    return {name: min(v) for name, v in times.items()}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats (noisier)")
    quick = parser.parse_args(argv).quick
    rep = 5 if quick else 15

    t = np.linspace(0.0, 1.0, 1001)
    x0 = np.array([START["theta0"], START["q0"], START["theta_dot0"], START["q_dot0"]])
    A, b = system(JOINT, **TORQUES)
    ref = expm_reference(A, b, x0, t)

    def run_flexjoint():
        return fj.solve(JOINT, t, **START, **TORQUES).state

    def run_dop853():
        sol = solve_ivp(lambda _, x: A @ x + b, (0.0, 1.0), x0, method="DOP853",
                        t_eval=t, rtol=1e-10, atol=1e-12)
        return sol.y

    B = np.array([[0.0, 0.0], [0.0, 0.0], [1.0 / JOINT.Jm, 0.0], [0.0, -1.0 / JOINT.Jl]])
    lti = (A, B, np.eye(4), np.zeros((4, 2)))
    inputs = np.tile([TORQUES["u"], TORQUES["load"]], (t.size, 1))

    def run_lsim():
        return lsim(lti, inputs, t, X0=x0)[2].T

    # The lab's response: the four states, the transmitted torque and the stored
    # energy. The peers compute the two derived quantities from their states.
    def lab_quantities(state):
        return np.vstack([state, lab_derived(state)])

    def run_flexjoint_lab():
        r = fj.solve(JOINT, t, **START, **TORQUES)
        return r.state, r.transmitted_torque, r.stored_energy

    def run_dop853_lab():
        return lab_quantities(run_dop853())

    def run_lsim_lab():
        return lab_quantities(run_lsim())

    peers = {"flexjoint.solve": (run_flexjoint, 200 if quick else 1000),
             "solve_ivp DOP853": (run_dop853, 2 if quick else 3),
             "scipy.signal.lsim": (run_lsim, 10 if quick else 30),
             "lab flexjoint.solve": (run_flexjoint_lab, 200 if quick else 1000),
             "lab solve_ivp DOP853": (run_dop853_lab, 2 if quick else 3),
             "lab scipy.signal.lsim": (run_lsim_lab, 10 if quick else 30)}
    timings = best_interleaved(peers, rep)
    ref_lab = lab_quantities(ref)
    results = {name: (timings[name], np.abs(np.vstack(func()) - (
        ref_lab if name.startswith("lab ") else ref)).max()) for name, (func, _) in peers.items()}

    print(f"BLAS threads: {os.environ['OPENBLAS_NUM_THREADS']}; best of {rep} interleaved rounds")
    print(f"Full state [theta, q, theta_dot, q_dot] at {t.size} points over 1 s, damped preset "
          f"with speeds ({START['theta_dot0']}, {START['q_dot0']}) rad/s")
    print(f"  {'method':<20} {'time per call':>15} {'max |error| vs expm':>22}")
    for name, (sec, err) in results.items():
        if not name.startswith("lab "):
            print(f"  {name:<20} {sec * 1e6:>12.1f} us {err:>22.2e}")
    t_fj, err_fj = results["flexjoint.solve"]
    ratio_dop = results["solve_ivp DOP853"][0] / t_fj
    ratio_lsim = results["scipy.signal.lsim"][0] / t_fj
    print(f"\nThe lab's response (the four states, transmitted torque and stored energy) at "
          f"{t.size} points, same case")
    print(f"  {'method':<20} {'time per call':>15} {'max |error| vs expm':>22}")
    for name, (sec, err) in results.items():
        if name.startswith("lab "):
            print(f"  {name[4:]:<20} {sec * 1e6:>12.1f} us {err:>22.2e}")
    t_lab, err_lab = results["lab flexjoint.solve"]
    lab_dop = results["lab solve_ivp DOP853"][0] / t_lab
    lab_lsim = results["lab scipy.signal.lsim"][0] / t_lab

    # Twist at 10**6 points against the bare damped cosine.
    tt = np.linspace(0.0, 1.0, 10 ** 6)
    sigma = JOINT.c / (2.0 * JOINT.reduced_inertia)
    wd = np.sqrt(JOINT.natural_frequency ** 2 - sigma ** 2)
    a, w = -sigma, wd

    def run_twist():
        return fj.solve(JOINT, tt, **START, **TORQUES).twist

    def run_bare():
        return np.exp(a * tt) * np.cos(w * tt)

    n_big = 3 if quick else 10
    big = best_interleaved({"twist": (run_twist, n_big), "bare": (run_bare, n_big)}, rep)
    t_twist, t_bare = big["twist"], big["bare"]
    ratio_twist = t_twist / t_bare
    twist_err = np.abs(run_twist()[::1000] - (lambda r: r[0] - r[1])(
        expm_reference(A, b, x0, tt[::1000]))).max()
    print(f"\nTwist at {tt.size:,} points: flexjoint {t_twist * 1e3:.2f} ms, bare "
          f"np.exp(a*t)*np.cos(b*t) {t_bare * 1e3:.2f} ms (max |error| vs expm on every "
          f"1000th point {twist_err:.2e} rad)")

    def faster(name, ratio, peer, target):
        return (f"{name} >= {target:.0f}x faster than {peer}", ratio, ratio >= target,
                f"{ratio:.1f}x")

    def accurate(name, err):
        return (f"{name} max |error| <= {TARGETS['error']:.0e}", err, err <= TARGETS["error"],
                f"{err:.2e}")

    checks = [
        faster("flexjoint.solve", ratio_dop, "DOP853", TARGETS["dop853"]),
        faster("flexjoint.solve", ratio_lsim, "lsim", TARGETS["lsim"]),
        accurate("flexjoint.solve", err_fj),
        faster("lab response", lab_dop, "DOP853", TARGETS["dop853"]),
        faster("lab response", lab_lsim, "lsim", TARGETS["lsim"]),
        accurate("lab response", err_lab),
        (f"twist at 1e6 points <= {TARGETS['twist']:.0f}x bare exp*cos", ratio_twist,
         ratio_twist <= TARGETS["twist"], f"{ratio_twist:.2f}x"),
    ]
    print("\nTargets")
    for label, _, ok, shown in checks:
        print(f"  {'PASS' if ok else 'FAIL'}  {label}: {shown}")
    return 0 if all(ok for _, _, ok, _ in checks) else 1


if __name__ == "__main__":
    sys.exit(main())
