"""The lab's named experiments, with the seed lesson's values.

Every preset starts the load at angle 0 and the motor coordinate at the
preset's twist, both at rest, with constant torques ``u`` and ``load``.
The inertias are the course defaults, ``Jm = 0.02`` and ``Jl = 0.08`` kg m^2.
"""

from __future__ import annotations

from dataclasses import dataclass

from .exact import Response, solve
from .model import Joint

__all__ = ["Preset", "PRESETS", "DEFAULT_PRESET", "RESET_TIME", "preset"]


@dataclass(frozen=True)
class Preset:
    """A named experiment of the lab.

    Attributes
    ----------
    name : str
        Short identifier (``free``, ``damped``, ...), used by the CLI.
    title : str
        The button label shown in the lab.
    k : float
        Stiffness, N m/rad.
    c : float
        Coupling damping, N m s/rad.
    twist : float
        Initial twist, rad (``theta0 = twist``, ``q0 = 0``).
    u : float
        Reflected motor torque, N m.
    load : float
        Signed load torque, N m.
    time : float
        The instant the seed lesson reads this experiment at, s.
    """

    name: str
    title: str
    k: float = 8.0
    c: float = 0.0
    twist: float = 0.1
    u: float = 0.0
    load: float = 0.0
    time: float = 0.1

    @property
    def joint(self) -> Joint:
        """The preset's joint with the course's default inertias."""
        return Joint(k=self.k, c=self.c)

    def solve(self, t=None) -> Response:
        """Exact response of this experiment.

        Parameters
        ----------
        t : float or array_like, optional
            Times, s; defaults to :attr:`time`.

        Returns
        -------
        Response
        """
        return solve(self.joint, self.time if t is None else t, theta0=self.twist,
                     u=self.u, load=self.load)


PRESETS: dict[str, Preset] = {p.name: p for p in (
    Preset("free", "Free elastic oscillation"),
    Preset("damped", "Damped elastic oscillation", c=0.2),
    Preset("balanced", "Apply balanced torques", c=0.2, twist=0.0, u=0.5, load=0.5),
    Preset("held", "Hold a loaded spring", c=0.2, twist=0.0625, u=0.5, load=0.5),
    Preset("accelerate", "Accelerate both inertias", c=0.2, twist=0.0, u=0.5, time=1.0),
)}

#: The lab's default experiment (also what Reset restores).
DEFAULT_PRESET = PRESETS["free"]
#: The replay time Reset restores, s.
RESET_TIME = 0.1


def preset(name: str) -> Preset:
    """Look up a preset by name.

    Parameters
    ----------
    name : str
        One of ``free``, ``damped``, ``balanced``, ``held``, ``accelerate``.

    Returns
    -------
    Preset

    Raises
    ------
    ValueError
        An unknown name; the message lists the known ones.
    """
    try:
        return PRESETS[name]
    except (KeyError, TypeError):
        raise ValueError(
            f"preset must be one of {', '.join(PRESETS)}; got {name!r}") from None
