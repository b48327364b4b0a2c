"""Readouts of one experiment at one instant: the numbers the lab shows.

:func:`readouts` returns a flat dict (the CLI's ``--json`` object);
:func:`format_readouts` lays it out as the lab's table; :func:`status`
writes the plain-language sentence under it.
"""

from __future__ import annotations

import math

import numpy as np

from .exact import Response

__all__ = ["READOUT_KEYS", "NO_VALUE", "readouts", "status", "format_readouts", "fmt",
           "order_bound"]

#: How text shows a readout that has no value (``None``, or ``nan`` from a
#: property such as :attr:`flexjoint.Joint.damped_frequency_hz` when the
#: twist does not oscillate): an em dash, never ``"nan"``.
NO_VALUE = "\N{EM DASH}"

#: Keys of :func:`readouts`, in display order, with (label, unit).
READOUT_KEYS: dict[str, tuple[str, str]] = {
    "theta": ("Motor coordinate \N{GREEK SMALL LETTER THETA}, joint side", "rad"),
    "q": ("Load angle", "rad"),
    "theta_dot": ("Motor speed, joint side", "rad/s"),
    "q_dot": ("Load speed", "rad/s"),
    "twist": ("Twist", "rad"),
    "twist_rate": ("Twist rate", "rad/s"),
    "transmitted_torque": ("Transmitted torque", "N m"),
    "spring_torque": ("Spring torque", "N m"),
    "damper_torque": ("Damper torque", "N m"),
    "relative_equilibrium_twist": ("Relative equilibrium twist", "rad"),
    "common_acceleration": ("Common acceleration", "rad/s\N{SUPERSCRIPT TWO}"),
    "mean_angle": ("Inertia-weighted mean angle", "rad"),
    "natural_frequency_rad_s": ("Natural frequency", "rad/s"),
    "natural_frequency_hz": ("Natural frequency", "Hz"),
    "damped_frequency_hz": ("Damped frequency", "Hz"),
    "damping_ratio": ("Damping ratio", ""),
    "critical_damping": ("Critical damping", "N m s/rad"),
    "regime": ("Regime", ""),
    "kinetic_energy": ("Kinetic energy", "J"),
    "spring_energy": ("Spring energy", "J"),
    "stored_energy": ("Stored energy", "J"),
    "initial_energy": ("Initial energy", "J"),
    "motor_work": ("Motor input work", "J"),
    "load_work": ("Signed load work", "J"),
    "damper_loss": ("Damper loss, Simpson", "J"),
    "damper_loss_exact": ("Damper loss, exact", "J"),
    "energy_residual": ("Energy balance residual", "J"),
    "status": ("Status", ""),
}

_GROUPS = (
    ("State", ("theta", "q", "theta_dot", "q_dot", "twist", "twist_rate", "mean_angle")),
    ("Torque", ("transmitted_torque", "spring_torque", "damper_torque",
                "relative_equilibrium_twist", "common_acceleration")),
    ("Joint", ("natural_frequency_rad_s", "natural_frequency_hz", "damped_frequency_hz",
               "damping_ratio", "critical_damping", "regime")),
    ("Energy and work", ("kinetic_energy", "spring_energy", "stored_energy",
                         "initial_energy", "motor_work", "load_work", "damper_loss",
                         "damper_loss_exact", "energy_residual")),
)


def fmt(value, digits: int = 6) -> str:
    """Format a number with fixed decimals, never showing ``-0.000000`` or ``nan``.

    Parameters
    ----------
    value : float or None
        The number. ``None`` or ``nan`` (a readout without a value, such as
        the damped frequency of a twist that does not oscillate) gives
        :data:`NO_VALUE`, an em dash.
    digits : int, default 6
        Decimals.

    Returns
    -------
    str

    Examples
    --------
    >>> fmt(-0.0), fmt(3.4169699), fmt(None), fmt(float("nan"))
    ('0.000000', '3.416970', '—', '—')
    """
    if value is None or math.isnan(value := float(value)):
        return NO_VALUE
    text = f"{value:.{digits}f}"
    return text[1:] if text.startswith("-") and not text.strip("-0.") else text


def order_bound(value) -> str:
    """``"< 1e-13"``: the smallest power of ten above ``|value|`` (``"= 0"`` for zero).

    Differences at rounding level change in their last digits from one
    machine to another; the power of ten above them is what a lesson can
    print and compare.

    Parameters
    ----------
    value : float
        A finite difference (any unit).

    Returns
    -------
    str

    Examples
    --------
    >>> order_bound(2.8e-14), order_bound(0.0)
    ('< 1e-13', '= 0')
    """
    magnitude = abs(float(value))
    if magnitude == 0.0:
        return "= 0"
    return f"< 1e{int(np.floor(np.log10(magnitude))) + 1}"


def status(response: Response) -> str:
    """A plain-language sentence on the regime and what the mean angle does.

    Parameters
    ----------
    response : Response
        Any response; only the experiment (not the times) matters.

    Returns
    -------
    str
        Two short sentences, e.g. ``"Undamped twist: it oscillates ... "``.
        The first names the regime and what the twist does in it; the second
        what the mean angle does. A critically damped or overdamped twist is
        sure not to cross its equilibrium only when it starts with no twist
        rate (``theta_dot0 == q_dot0``): an initial twist rate can carry it
        across once, and the sentence says so.
    """
    joint = response.joint
    zeta = joint.damping_ratio
    regime = {
        "undamped": "Undamped twist: it oscillates forever and no energy is lost.",
        "underdamped": f"Underdamped twist (\N{GREEK SMALL LETTER ZETA} = {zeta:.3f}): it "
                       "oscillates inside a shrinking envelope.",
        "critical": "Critically damped twist (\N{GREEK SMALL LETTER ZETA} = 1): released with "
                    "no twist rate, it settles as fast as it can without overshooting its "
                    "equilibrium; an initial twist rate can carry it across once.",
        "overdamped": f"Overdamped twist (\N{GREEK SMALL LETTER ZETA} = {zeta:.3f}): two real "
                      "modes decay without oscillation, crossing the equilibrium at most once, "
                      "and never when released with no twist rate.",
    }[joint.regime]
    start = response(0.0)
    alpha0, speed0 = float(start.mean_angle), float(start.mean_speed)
    accel = response.common_acceleration
    if accel != 0.0:
        mean = (f"The net external torque u - load = {fmt(response.u - response.load, 3)} "
                f"N m accelerates the mean angle at {fmt(accel, 3)} rad/s\N{SUPERSCRIPT TWO}.")
    elif speed0 != 0.0:
        why = ("the damper acts only on the twist, so it cannot slow the shared rotation"
               if joint.c else "nothing acts on the shared rotation")
        mean = (f"The mean angle keeps turning at {fmt(speed0, 3)} rad/s: with no net "
                f"external torque, {why}.")
    elif response.u != 0.0:
        mean = (f"Motor torque and load cancel, so the inertia-weighted mean angle never "
                f"moves from {fmt(alpha0, 3)} rad.")
    else:
        mean = ("No external torque acts, so the inertia-weighted mean angle never moves "
                f"from {fmt(alpha0, 3)} rad.")
    return f"{regime} {mean}"


def readouts(response: Response) -> dict:
    """Every readout of the lab for a response at a single instant.

    Parameters
    ----------
    response : Response
        Evaluated at a scalar time (``solve(joint, 0.1, ...)``).

    Returns
    -------
    dict
        The keys of :data:`READOUT_KEYS`: floats in SI units (see their
        units there), plus ``regime`` and ``status`` strings. A readout that
        has no value is ``None`` (``null`` in the CLI's JSON, :data:`NO_VALUE`
        in text): only ``damped_frequency_hz``, when the twist does not
        oscillate (``zeta >= 1``).

    Raises
    ------
    ValueError
        The response holds more than one time.
    """
    if np.ndim(response.t) != 0:
        raise ValueError(f"readouts need a single time t (s), got shape {np.shape(response.t)}")
    j = response.joint
    out = {}
    for key in READOUT_KEYS:
        if key == "natural_frequency_rad_s":
            out[key] = j.natural_frequency
        elif key == "natural_frequency_hz":
            out[key] = j.natural_frequency_hz
        elif key == "damped_frequency_hz":
            f = j.damped_frequency_hz
            out[key] = None if math.isnan(f) else f
        elif key in ("damping_ratio", "critical_damping", "regime"):
            out[key] = getattr(j, key)
        elif key == "status":
            out[key] = status(response)
        else:
            out[key] = float(getattr(response, key)) + 0.0  # + 0.0 turns -0.0 into 0.0
    return out


def format_readouts(values: dict, time: float | None = None) -> str:
    """Lay out :func:`readouts` as an aligned plain-text table.

    Parameters
    ----------
    values : dict
        From :func:`readouts`.
    time : float, optional
        The instant, s, shown in the heading.

    Returns
    -------
    str
    """
    width = max(len(f"{READOUT_KEYS[k][0]} ({READOUT_KEYS[k][1]})") for k in READOUT_KEYS)
    lines = [] if time is None else [f"Readouts at t = {fmt(time, 3)} s", ""]
    for title, keys in _GROUPS:
        lines.append(title)
        for key in keys:
            label, unit = READOUT_KEYS[key]
            label = f"{label} ({unit})" if unit else label
            v = values[key]
            lines.append(f"  {label:<{width}}  {v if isinstance(v, str) else fmt(v):>12}")
        lines.append("")
    lines.append(values["status"])
    return "\n".join(lines)
