"""Sheet 05, *Energy and work*: the ledger of a damped release, Simpson's rule, motor and load work.

Simpson's error ratio is checked to 4 significant figures: measured, it is 15.86 to 16.92 over
the class and never within 0.064 % of the textbook 16, which therefore gets the hint to
compute the ratio from the two measured errors.
"""

from __future__ import annotations

from ...core.exact import solve
from ...core.model import Joint
from .base import PER_CALL, Hint, Question, Sheet, doubled


def _joint(p):
    return Joint(k=p["k"], c=p["c"], Jm=p["Jm"], Jl=p["Jl"])


def _damped(p, t=None, h=0.002):
    return solve(_joint(p), p["time"] if t is None else t, theta0=p["theta0"], quadrature_step=h)


def _simpson_ratio(p):
    exact = float(_damped(p).damper_loss_exact)
    e1 = float(_damped(p, h=p["h1"]).damper_loss) - exact
    e2 = float(_damped(p, h=p["h1"] / 2).damper_loss) - exact
    return e1 / e2


def _accel(p):
    return solve(_joint(p), p["time2"], u=p["u"])


def _dragged(p):
    return solve(_joint(p), p["time2"], u=p["drag"], load=p["load"])


def _drag(p, rng):
    """Half of the class drags the load forward against τl (positive load work), half not."""
    return {"drag": 2.0 * p["load"] if rng.random() < 0.5 else 0.0}


SHEET = Sheet(
    id="05_energy",
    title="Energy and work",
    lesson="notebooks/05_energy_and_work.ipynb",
    defaults=dict(k=8.0, c=0.2, theta0=0.1, time=0.1, h1=0.01, u=0.5, time2=1.0, load=0.3,
                  drag=0.0, Jm=0.02, Jl=0.08),
    ranges=dict(k=(5.0, 16.0, 0.5), c=(0.1, 0.4, 0.05), theta0=(0.05, 0.15, 0.001),
                u=(0.3, 0.8, 0.01), load=(0.2, 0.5, 0.01)),
    info=dict(k=("N m/rad", "stiffness"), c=("N m s/rad", "coupling damping"),
              Jm=("kg m²", "motor inertia, joint side"), Jl=("kg m²", "load inertia"),
              theta0=("rad", "initial twist (q0 = 0, both at rest)"),
              time=("s", "reading time"), h1=("s", "coarse Simpson interval"),
              u=("N m", "motor torque of the 'accelerate' experiment"),
              time2=("s", "duration of the last experiments"),
              load=("N m", "signed load torque τl of the last experiment"),
              drag=("N m", "motor torque of the last experiment")),
    variant=_drag,
    questions=(
        Question(
            "initial_energy", 1, "number",
            "A damped release starts with θ = {theta0:g} rad, q = 0, both at rest, "
            "k = {k:g} N m/rad, c = {c:g} N m s/rad. What energy is stored at the start?",
            lambda p: float(_damped(p, 0.0).initial_energy), unit="J",
            hints=(doubled(lambda p: float(_damped(p, 0.0).initial_energy)),)),
        Question(
            "stored_at_t", 1, "number",
            "How much energy is still stored at t = {time:g} s (kinetic plus spring)?",
            lambda p: float(_damped(p).stored_energy), unit="J",
            hints=(Hint(lambda p: float(_damped(p).damper_loss_exact),
                        "That is the energy the damper has removed, not what is left."),
                   Hint(lambda p: float(_damped(p).initial_energy),
                        "That is the initial energy; the damper has removed some since."),
                   Hint(lambda p: float(_damped(p).spring_energy),
                        "That is the spring energy alone; add the kinetic energy of both "
                        "inertias."),
                   doubled(lambda p: float(_damped(p).stored_energy)))),
        Question(
            "loss_at_t", 1, "number",
            "How much energy has the damper removed by t = {time:g} s? (No external torque does "
            "work here.)",
            lambda p: float(_damped(p).damper_loss_exact), unit="J",
            hints=(Hint(lambda p: float(_damped(p).stored_energy),
                        "That is the energy still stored, not the loss: the balance says "
                        "loss = E(0) − E(t) here."),)),
        Question(
            "simpson_ratio", 1, "number",
            "Compute the damper loss at t = {time:g} s yourself with composite Simpson on "
            "c·δ̇², once with intervals h = {h1:g} s and once with h/2. Divide the first error "
            "(Simpson − exact) by the second. What ratio do you get?",
            _simpson_ratio, rtol=5e-4,
            hints=(Hint(lambda p: 1.0 / _simpson_ratio(p),
                        "That is the inverse: divide the error at h by the error at h/2."),
                   Hint(lambda p: 16.0,
                        "16 = 2⁴ is the ratio the theory predicts for Simpson's rule; compute "
                        "the ratio from your two measured errors."))),
        Question(
            "stored_energy", 2, "function",
            "Write the stored energy (kinetic plus spring) as a function of the inertias, the "
            "stiffness, both speeds and the twist.",
            lambda p: (lambda Jm, Jl, k, theta_dot, q_dot, twist:
                       0.5 * (Jm * theta_dot ** 2 + Jl * q_dot ** 2 + k * twist ** 2)),
            unit="J", signature="stored_energy(Jm, Jl, k, theta_dot, q_dot, twist)",
            returns="the stored energy, in J",
            inputs=lambda p: [(p["Jm"], p["Jl"], p["k"], 0.0, 0.0, p["theta0"]),
                              (0.02, 0.08, 8.0, 1.0, -0.5, 0.1),
                              (0.05, 0.01, 12.0, -2.0, 3.0, -0.04), (0.02, 0.08, 8.0, 2.0, 2.0, 0.0)],
            partial=PER_CALL,
            hints=(Hint(lambda p: (lambda Jm, Jl, k, a, b, d: Jm * a ** 2 + Jl * b ** 2 + k * d ** 2),
                        "Each term is missing its factor ½."),
                   Hint(lambda p: (lambda Jm, Jl, k, a, b, d: 0.5 * (Jm * a ** 2 + Jl * b ** 2)),
                        "The spring energy ½ k δ² is missing."))),
        Question(
            "accel_motor_work", 1, "number",
            "The 'accelerate' experiment, with this sheet's k = {k:g} N m/rad and c = {c:g} "
            "N m s/rad: start untwisted at rest, motor torque u = {u:g} N m, no load. How much "
            "work has the motor done after {time2:g} s?",
            lambda p: float(_accel(p).motor_work), unit="J", partial=0.5,
            hints=(Hint(lambda p: p["u"] * float(_accel(p).q),
                        "You used the load angle; motor work is u times the motor "
                        "coordinate's travel θ − θ0."),
                   Hint(lambda p: float(_accel(p).stored_energy),
                        "That is the stored energy; the motor also paid for the damper loss."))),
        Question(
            "load_work_sign", 1, "choice",
            "Predict before you compute: a load τl = {load:g} N m holds the load back and the "
            "motor applies u = {drag:g} N m, from rest, untwisted. After {time2:g} s, is the "
            "signed load work τl·(q − q0) positive or negative?",
            lambda p: "positive" if float(_dragged(p).load_work) > 0 else "negative",
            choices=("positive", "negative", "zero"),
            hints=(Hint(lambda p: "zero",
                        "The load moves, so τl·(q − q0) is not zero: which way does the load go?"),
                   Hint(lambda p: "negative" if float(_dragged(p).load_work) > 0 else "positive",
                        "Which way does the load end up moving? The mean angle accelerates at "
                        "(u − τl)/(Jm + Jl); the signed load work τl·(q − q0) is negative when "
                        "the load supplies energy (it moves the way −τl pushes it)."))),
        Question(
            "load_work", 1, "number",
            "And its value: the signed load work τl·(q − q0) after {time2:g} s?",
            lambda p: float(_dragged(p).load_work), unit="J",
            hints=(Hint(lambda p: -float(_dragged(p).load_work),
                        "The sign is flipped: signed load work is τl·(q − q0), negative when the "
                        "load supplies energy."),
                   Hint(lambda p: p["drag"] * float(_dragged(p).theta),
                        "That is the motor's work; the load's uses τl and the load angle q."))),
    ),
)
