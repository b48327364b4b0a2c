"""Look-ups do not score: the package calls that would hand a question its answer.

A sheet asks the student to work a quantity out from the model; the package
can compute most of them in one call (``fj.static_hold(...).twist``,
``joint.damping_ratio``, ``fj.identify_ringdown(...)``, ...). :data:`BANS` names,
per sheet, those calls and the questions each one answers.

Two things enforce it:

* :func:`install` (run by the sheet's :class:`~flexjoint.exercises.checks.Checker`
  in a Jupyter kernel, that is once its setup cell has run) replaces each
  banned function of the ``flexjoint`` namespace and each banned attribute of
  :class:`~flexjoint.Joint` (and of :class:`~flexjoint.Response`) by one that
  raises :class:`LookupNotAllowed`, naming it and what to compute instead --
  when it is used from the notebook. The package's own code (a lesson, a plot,
  :func:`flexjoint.solve` itself) still uses them: only a caller outside the
  ``flexjoint`` folder is refused. In the student's kernel nobody is surprised
  at hand-in; in the grading kernel it counts.
* :func:`audit` reads the student's cells (as Python, so comments and strings do not
  count) for the banned names *reached from the package* -- ``fj.static_hold``,
  ``from flexjoint import static_hold``, ``j.damping_ratio`` where ``j`` came from
  ``fj.Joint`` (:func:`flexjoint.exercises._reach.reached`); a student's own object
  with an attribute of the same name is never flagged -- and the grader
  (:mod:`flexjoint.grading.scoring`) scores every question a used name answers 0,
  quoting the name and the cell -- whatever the notebook undid at run time.

Lessons and the rest of the package are untouched: nothing is replaced until
a sheet's checker runs in a kernel, and then only for calls from the notebook.
"""

from __future__ import annotations

import functools
import os
import re
import sys

from ._reach import reached

__all__ = ["BANS", "LookupNotAllowed", "banned", "install", "uninstall", "audit", "used_in_errors"]

#: The folder of the ``flexjoint`` package: callers inside it are never refused.
_PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

_ODE = "it solves the motion for you; write the formula from the model"

#: The questions of sheet 11 that the closed loop's object answers (all of them).
_LOOP = ("Kp", "Kd", "loop_polynomial", "held_frequency", "held_damping", "motor_loop_high",
         "where_poles_go", "load_loop_high", "critical_bw")
#: The questions of sheet 12 that a planned move answers (all of them).
_PLAN = ("load_lead", "twist_quarter", "torque_quarter", "rigid_peak", "better_plan",
         "residual_ratio", "flat_torque")

#: sheet id -> {banned name: (question ids it answers, what to do instead)}.
#: ``fj.name`` is a function of the ``flexjoint`` namespace; ``Joint.name`` and
#: ``Response.name`` are attributes (properties or methods) of those classes.
BANS: dict[str, dict[str, tuple[tuple[str, ...], str]]] = {
    "01_coupling": {
        "fj.reflect_rotor_inertia": (("Jm_reflected",), "reflect the inertia yourself: N² Jr"),
        "fj.rotor_angle": (("rotor_angle",), "the rotor turns N times the joint-side angle"),
        "fj.reflected_angle": (("rotor_angle",), "the rotor turns N times the joint-side angle"),
        "fj.motor_torque": (("rotor_torque",), "a gear of ratio N multiplies the torque by N"),
        "fj.reflect_motor_torque": (("rotor_torque",),
                                    "a gear of ratio N multiplies the torque by N"),
        "fj.coupling_torque": (("tau_spring", "tau_total", "coupling_torque"),
                               "the coupling torque is k·δ + c·δ̇"),
        "Joint.coupling_torque": (("tau_spring", "tau_total", "coupling_torque"),
                                  "the coupling torque is k·δ + c·δ̇"),
        "Joint.spring_torque": (("tau_spring",), "the spring torque is k·δ"),
        "Joint.damper_torque": (("tau_total",), "the damper torque is c·δ̇"),
        "fj.rates": (("theta_ddot", "q_ddot"), "write the two equations of motion"),
        "fj.initial_accelerations": (("theta_ddot", "q_ddot"),
                                     "write the two equations of motion"),
    },
    "02_twist_under_load": {
        "fj.static_hold": (("hold_u", "hold_twist", "hold_energy", "stiff_twist",
                            "stiff_energy", "hold"),
                           "in a hold the spring carries the load: δ = τl / k, E = k δ²/2"),
        "fj.solve": (("balanced_peak", "imposed_twist"), _ODE),
        "fj.simulate": (("balanced_peak", "imposed_twist"), _ODE),
        "fj.solve_piecewise": (("balanced_peak", "imposed_twist"), _ODE),
        "fj.solve_ivp_state": (("balanced_peak", "imposed_twist"), _ODE),
    },
    "03_modal": {
        "fj.initial_accelerations": (("release_theta_ddot", "release_q_ddot"),
                                     "write the two equations of motion at the release"),
        "fj.rates": (("release_theta_ddot", "release_q_ddot"),
                     "write the two equations of motion at the release"),
        "Joint.natural_frequency": (("omega_n", "period"), "ωn = √(k/μ), μ = Jm Jl/(Jm + Jl)"),
        "Joint.natural_frequency_hz": (("omega_n", "period"), "ωn = √(k/μ)"),
        "Joint.period": (("period",), "the period is 2π/ωn"),
        "Joint.reduced_inertia": (("omega_n", "period"), "μ = Jm Jl/(Jm + Jl)"),
        "fj.solve": (("release_energy", "half_theta", "half_q", "twist_eq", "common_acc",
                      "twist_eq_both", "modal_angles"), _ODE),
        "fj.simulate": (("release_energy", "half_theta", "half_q", "twist_eq", "common_acc",
                         "twist_eq_both", "modal_angles"), _ODE),
        "fj.solve_piecewise": (("half_theta", "half_q", "twist_eq", "common_acc",
                                "twist_eq_both"), _ODE),
        "fj.solve_ivp_state": (("half_theta", "half_q", "twist_eq", "common_acc",
                                "twist_eq_both"), _ODE),
    },
    "04_damping": {
        "Joint.damping_ratio": (("zeta", "regime", "regime_c2", "damping_ratio"),
                                "ζ = c / (2√(k μ))"),
        "Joint.critical_damping": (("c_critical", "regime", "regime_c2"),
                                   "the critical damping is c = 2√(k μ)"),
        "Joint.regime": (("regime", "regime_c2"), "compare ζ with 1"),
        "Joint.damped_frequency": (("slow_rate",), "find the roots of μ s² + c s + k"),
        "fj.solve": (("slow_rate", "spin_speed", "kept_energy"), _ODE),
        "fj.simulate": (("slow_rate", "spin_speed", "kept_energy"), _ODE),
        "fj.solve_piecewise": (("slow_rate", "spin_speed", "kept_energy"), _ODE),
        "fj.solve_ivp_state": (("slow_rate", "spin_speed", "kept_energy"), _ODE),
    },
    "05_energy": {
        "Response.initial_energy": (("initial_energy",),
                                    "the energy at the release is k δ0²/2 (and the kinetic terms)"),
        "Response.stored_energy": (("stored_at_t", "stored_energy"),
                                   "add the kinetic energies and the spring energy"),
        "Response.damper_loss_exact": (("loss_at_t", "simpson_ratio"),
                                       "integrate c·δ̇² over time yourself"),
        "Response.damper_loss": (("loss_at_t", "simpson_ratio"),
                                 "integrate c·δ̇² over time yourself"),
        "Response.motor_work": (("accel_motor_work",), "integrate u·θ̇ over time yourself"),
        "Response.load_work": (("load_work_sign", "load_work"),
                               "integrate the load torque times q̇ over time yourself"),
        "fj.energy_ledger": (("initial_energy", "stored_at_t", "loss_at_t", "accel_motor_work",
                              "load_work_sign", "load_work"), "compute each term yourself"),
        "fj.damper_loss_study": (("simpson_ratio", "loss_at_t"),
                                 "apply composite Simpson yourself"),
    },
    "06_numerical_check": {
        "fj.simulate": (("steps_needed", "rk4_step", "rk4_error", "order", "fine_enough"),
                        "write and run your own RK4 step"),
        "fj.rk4_study": (("rk4_error", "order", "fine_enough"), "measure the errors yourself"),
        "fj.fitted_order": (("order",), "p = log2(error at h / error at h/2)"),
        "fj.solve_ivp_state": (("rk4_step", "rk4_error", "order", "fine_enough"),
                               "write and run your own RK4 step"),
    },
    "08_encoder": {
        "fj.frequency_response": (("antiresonance", "antiresonance_hz", "resonance",
                                   "load_gain", "motor_gain", "bandwidth_side"),
                                  "write θ/u and q/u from the equations of motion"),
        "fj.load_per_motor": (("load_gain", "antiresonant_sensor"),
                              "write q/θ from the load's equation"),
        "fj.static_hold": (("hidden_error",), "in a hold the spring carries the load: δ = τl/k"),
        "Joint.antiresonance": (("antiresonance", "antiresonance_hz"),
                                "ωa is the zero of θ/u: √(k/Jl)"),
        "Joint.antiresonance_hz": (("antiresonance", "antiresonance_hz"),
                                   "ωa is the zero of θ/u: √(k/Jl)"),
        "Joint.natural_frequency": (("resonance",), "ωr is the pole of θ/u: √(k/μ)"),
        "Joint.natural_frequency_hz": (("resonance",), "ωr is the pole of θ/u: √(k/μ)"),
    },
    "09_ringdown": {
        "fj.identify_ringdown": (("damped_period", "log_decrement", "zeta_id", "omega_n_id",
                                  "k_id", "c_id"), "read the peaks of your trace yourself"),
        "fj.decrement_estimate": (("log_decrement", "zeta_id", "log_decrement_of"),
                                  "δ_log = ln(x0/xn)/n from your peaks"),
        "fj.ringdown_measurement": (("damped_period", "log_decrement", "zeta_id", "omega_n_id",
                                     "k_id", "c_id"), "read the peaks of your trace yourself"),
        "fj.ringdown_noise_study": (("log_decrement", "zeta_id"),
                                    "read the peaks of your trace yourself"),
    },
    "10_shaping": {
        "fj.shaper": (("zv_delay", "zv_first", "first_torque", "zvd_delay", "zv_shaper"),
                      "build the impulses from ζ and ωd: K = exp(−ζπ/√(1 − ζ²)), delay π/ωd"),
        "fj.shaped_step": (("zv_first", "first_torque"), "build the impulses from ζ and ωd"),
        "fj.shaper_sensitivity": (("wrong_stiffness",),
                                  "add up the rings the impulses leave on the true joint's mode"),
        "Joint.damping_ratio": (("zv_first", "first_torque", "zv_shaper"), "ζ = c / (2√(k μ))"),
        "Joint.damped_frequency": (("zv_delay", "zvd_delay", "zv_shaper"),
                                   "ωd = ωn √(1 − ζ²), ωn = √(k/μ)"),
    },
    "11_close_the_loop": {
        "fj.pd_gains": (("Kp", "Kd"), "tune as for one rigid body: Kp = J ωb², Kd = 2 ζc J ωb"),
        "fj.pd_loop": (_LOOP, "write the loop's polynomial s² D + (Kd s + Kp) N_y and study its "
                              "roots"),
        "fj.PDLoop": (_LOOP, "write the loop's polynomial s² D + (Kd s + Kp) N_y and study its "
                             "roots"),
        "fj.held_load": (("held_frequency", "held_damping", "where_poles_go"),
                         "the held load is the oscillator Jl s² + c s + k"),
        "Joint.antiresonance": (("held_frequency",), "the held load swings at √(k/Jl)"),
        "fj.critical_bandwidth": (("motor_loop_high", "load_loop_high", "critical_bw"),
                                  "find where a root of the loop's polynomial crosses into the "
                                  "right half-plane"),
        "fj.root_locus": (("motor_loop_high", "where_poles_go", "load_loop_high", "critical_bw"),
                          "find the roots of the loop's polynomial yourself"),
        "fj.characteristic_polynomial": (("loop_polynomial",),
                                         "multiply out s² D + (Kd s + Kp) N_y"),
    },
    "12_plan_the_move": {
        "fj.flat_feedforward": (_PLAN, "follow the flat output: q = y + (c/k) ẏ, δ = (Jl/k) ÿ, "
                                       "and the torque from the two equations of motion"),
        "fj.rigid_feedforward": (_PLAN, "the rigid plan is u = J ÿ; follow the flat output for "
                                        "the rest"),
        "fj.Feedforward": (_PLAN, "follow the flat output: q = y + (c/k) ẏ, δ = (Jl/k) ÿ"),
    },
}


class LookupNotAllowed(RuntimeError):
    """A sheet used a package call that would hand it the answer it asks for."""


def banned(sheet_id: str) -> dict:
    """The banned names of a sheet: name -> (question ids, what to do instead) (may be empty).

    Parameters
    ----------
    sheet_id : str

    Returns
    -------
    dict
    """
    return BANS.get(sheet_id, {})


def _message(name: str, qids, advice: str) -> str:
    return (f"{name} is not allowed in this sheet: it hands you the answer to "
            f"{', '.join(qids)}, and look-ups do not score. Work it out from the model: "
            f"{advice}.")


def _from_package(frame) -> bool:
    return frame is not None and os.path.abspath(frame.f_code.co_filename).startswith(
        _PACKAGE + os.sep)


class _Refused:
    """A class attribute that refuses callers outside the package (a data descriptor, so a
    value cached in the instance does not bypass it)."""

    def __init__(self, original, attr, message):
        self.original, self.attr, self.message = original, attr, message

    def __get__(self, instance, owner=None):
        if instance is not None and not _from_package(sys._getframe(1)):
            raise LookupNotAllowed(self.message)
        cached = getattr(instance, "__dict__", {}).get(self.attr, _MISSING) \
            if instance is not None else _MISSING
        if cached is not _MISSING:
            return cached
        if hasattr(self.original, "__get__"):
            return self.original.__get__(instance, owner)
        return self.original

    def __set__(self, instance, value):
        instance.__dict__[self.attr] = value

    def __delete__(self, instance):
        instance.__dict__.pop(self.attr, None)


_MISSING = object()

#: What :func:`install` replaced: (owner, attribute) -> the original.
_INSTALLED: dict = {}


def install(sheet_id: str) -> list[str]:
    """Refuse a sheet's banned calls from the notebook (callers outside the package).

    Parameters
    ----------
    sheet_id : str

    Returns
    -------
    list of str
        The names now refused.
    """
    import flexjoint
    from flexjoint.core import exact, model

    classes = {"Joint": model.Joint, "Response": exact.Response}
    done = []
    for name, (qids, advice) in banned(sheet_id).items():
        owner, attr = name.split(".", 1)
        message = _message(name, qids, advice)
        if owner == "fj":
            original = _INSTALLED.get((flexjoint, attr), getattr(flexjoint, attr, None))
            if original is None:
                continue
            if isinstance(original, type):  # a class: refuse making one (its methods answer)
                init = _INSTALLED.get((original, "__init__"), original.__dict__.get("__init__"))
                if init is None:
                    continue
                _INSTALLED.setdefault((original, "__init__"), init)
                original.__init__ = _refusing(init, message)
                done.append(name)
                continue
            wrapper = _refusing(original, message)
            module = sys.modules.get(getattr(original, "__module__", None) or "")
            for where in (flexjoint, module):
                current = getattr(where, attr, None) if where is not None else None
                if current is original or hasattr(current, "__fj_lookup__"):
                    _INSTALLED.setdefault((where, attr), original)
                    setattr(where, attr, wrapper)
        else:
            cls = classes[owner]
            if attr not in cls.__dict__:
                continue
            original = _INSTALLED.get((cls, attr), cls.__dict__[attr])
            _INSTALLED.setdefault((cls, attr), original)
            setattr(cls, attr, _Refused(original, attr, message))
        done.append(name)
    return done


def _refusing(original, message):
    @functools.wraps(original)
    def refused(*args, **kwargs):
        if not _from_package(sys._getframe(1)):
            raise LookupNotAllowed(message)
        return original(*args, **kwargs)

    refused.__fj_lookup__ = message
    return refused


def uninstall() -> None:
    """Put back everything :func:`install` replaced."""
    for (where, attr), original in list(_INSTALLED.items()):
        setattr(where, attr, original)
    _INSTALLED.clear()


def audit(sheet_id: str, cells) -> dict:
    """Which banned names a notebook's cells use, per question they answer.

    Parameters
    ----------
    sheet_id : str
    cells : iterable of (int, str)
        The student's code cells: (cell number, source).

    Returns
    -------
    dict
        Question id -> list of (name, cell number), in cell order.
    """
    bans = banned(sheet_id)
    out: dict = {}
    for kind, attr, number in sorted(reached(cells), key=lambda r: (r[2], r[1], r[0])):
        for name, (qids, _) in bans.items():
            owner, banned_attr = name.split(".", 1)
            if banned_attr == attr and (kind == "fj") == (owner == "fj"):
                for qid in qids:
                    if (name, number) not in out.setdefault(qid, []):
                        out[qid].append((name, number))
    return out


_REFUSED = re.compile(r"LookupNotAllowed: (\S+) is not allowed in this sheet")


def used_in_errors(sheet_id: str, cell_errors) -> dict:
    """Like :func:`audit`, from the refusals the kernel raised (a name reached by ``getattr``).

    Parameters
    ----------
    sheet_id : str
    cell_errors : iterable of dict
        ``{"cell": number, "error": "Name: message"}`` as the worker reports them.

    Returns
    -------
    dict
        Question id -> list of (name, cell number).
    """
    bans = banned(sheet_id)
    out: dict = {}
    for e in cell_errors:
        m = _REFUSED.search(e.get("error", ""))
        if m and m.group(1) in bans:
            for qid in bans[m.group(1)][0]:
                if (m.group(1), e["cell"]) not in out.setdefault(qid, []):
                    out[qid].append((m.group(1), e["cell"]))
    return out
