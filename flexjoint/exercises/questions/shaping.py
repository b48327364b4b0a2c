"""Sheet 10, *Move without ringing*: the ZV and ZVD shapers, their price, a wrong stiffness."""

from __future__ import annotations

import math

from ...core.model import Joint
from ...core.shaping import shaper, shaper_sensitivity
from .base import PER_CALL, Hint, Question, Sheet


def _joint(p):
    return Joint(k=p["k"], c=p["c"], Jm=p["Jm"], Jl=p["Jl"])


def _zv(p):
    return shaper(_joint(p), "zv")


def _zvd(p):
    return shaper(_joint(p), "zvd")


def _K(zeta):
    return math.exp(-zeta * math.pi / math.sqrt(1.0 - zeta * zeta))


def _zv_shaper(zeta, omega_d):
    """[A1, A2, t2] of the ZV shaper for a mode of damping ratio zeta and frequency omega_d."""
    K = _K(zeta)
    return [1.0 / (1.0 + K), K / (1.0 + K), math.pi / omega_d]


def _rings(p):
    ratio = float(shaper_sensitivity(_joint(p), "zv", [p["ratio"]])[0])
    return "no" if ratio < 1e-9 else "yes, a little" if ratio < 0.5 else "yes, as much as unshaped"


def _wrong_k(p, rng):
    """A fifth of the class gets the stiffness the shaper was designed for exactly."""
    return {"ratio": 1.0} if rng.random() < 0.2 else {}


SHEET = Sheet(
    id="10_shaping",
    title="Move without ringing",
    lesson="notebooks/10_move_without_ringing.ipynb",
    defaults=dict(k=8.0, c=0.2, Jm=0.02, Jl=0.08, u=0.5, ratio=1.2),
    ranges=dict(k=(5.0, 16.0, 0.1), c=(0.05, 0.3, 0.005), u=(0.2, 1.0, 0.01),
                ratio=(0.7, 1.3, 0.05)),
    info=dict(k=("N m/rad", "stiffness"), c=("N m s/rad", "coupling damping"),
              Jm=("kg m²", "motor inertia, joint side"), Jl=("kg m²", "load inertia"),
              u=("N m", "the torque step to shape"),
              ratio=("", "true stiffness over the stiffness a shaper was designed for")),
    variant=_wrong_k,
    questions=(
        Question(
            "zv_delay", 1, "number",
            "A ZV shaper splits the step u = {u:g} N m into two steps. When does the second one "
            "come (the time half a damped period after the first)?",
            lambda p: float(_zv(p).delay), unit="s",
            hints=(Hint(lambda p: math.pi / _joint(p).natural_frequency,
                        "You used ωn; the twist rings at the damped frequency "
                        "ωd = ωn√(1 − ζ²), so the delay is π/ωd."),
                   Hint(lambda p: 2 * float(_zv(p).delay),
                        "That is a whole damped period; the ZV shaper's second impulse comes "
                        "after half of one."))),
        Question(
            "zv_first", 1, "number",
            "What share A1 of the step comes first?",
            lambda p: float(_zv(p).amplitudes[0]),
            hints=(Hint(lambda p: float(_zv(p).amplitudes[1]),
                        "That is the second share, A2 = K/(1 + K); the first is 1/(1 + K) with "
                        "K = exp(−ζπ/√(1 − ζ²))."),
                   Hint(lambda p: 0.5, "Equal halves cancel only an undamped mode; the first "
                                       "share is 1/(1 + K)."))),
        Question(
            "first_torque", 1, "number",
            "So which torque does the shaped command apply between the two impulses?",
            lambda p: p["u"] * float(_zv(p).amplitudes[0]), unit="N m",
            hints=(Hint(lambda p: p["u"] * float(_zv(p).amplitudes[1]),
                        "That uses A2; the first stair is A1·u."),)),
        Question(
            "zvd_delay", 1, "number",
            "A ZVD shaper (three impulses) is more robust. How long does it delay the command?",
            lambda p: float(_zvd(p).delay), unit="s",
            hints=(Hint(lambda p: float(_zv(p).delay),
                        "That is the ZV shaper's delay; ZVD's last impulse comes a whole damped "
                        "period after the first."),)),
        Question(
            "wrong_stiffness", 1, "choice",
            "Predict: a ZV shaper designed for k = {k:g} N m/rad drives a joint whose true "
            "stiffness is {ratio:g} times that. Does the twist still ring after the command?",
            _rings, choices=("no", "yes, a little", "yes, as much as unshaped"),
            hints=(Hint(lambda p: "no" if _rings(p) != "no" else "yes, a little",
                        "A shaper cancels the vibration only at the frequency it was designed "
                        "for; a different stiffness moves ωd (ωn ∝ √k)."),)),
        Question(
            "zv_shaper", 2, "function",
            "Write the ZV shaper as a function of the mode's damping ratio and damped frequency.",
            lambda p: _zv_shaper, signature="zv_shaper(zeta, omega_d)",
            unit="1, 1, s", returns="[A1, A2, t2]: the two shares and the second time, s",
            inputs=lambda p: [(_joint(p).damping_ratio, _joint(p).damped_frequency),
                              (0.279508, 21.469455), (0.0, 10.0), (0.05, 30.0), (0.5, 5.0)],
            partial=PER_CALL,
            hints=(Hint(lambda p: (lambda z, w: [0.5, 0.5, math.pi / w]),
                        "Equal halves cancel an undamped mode only: A1 = 1/(1 + K), "
                        "A2 = K/(1 + K), K = exp(−ζπ/√(1 − ζ²))."),
                   Hint(lambda p: (lambda z, w: [1 / (1 + _K(z)), _K(z) / (1 + _K(z)),
                                                 2 * math.pi / w]),
                        "The second impulse comes half a damped period after the first: "
                        "π/ωd."),
                   Hint(lambda p: (lambda z, w: [_K(z) / (1 + _K(z)), 1 / (1 + _K(z)),
                                                 math.pi / w]),
                        "The shares are swapped: the larger one, 1/(1 + K), comes first."))),
    ),
)
