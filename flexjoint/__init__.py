"""flexjoint: the two-inertia flexible joint, exactly.

A motor inertia ``Jm`` and a load inertia ``Jl`` joined by a torsional spring
``k`` and damper ``c``. Conventions (signs, units, state order, shapes) are
in ``docs/conventions.md``; every docstring follows them.

Importing :mod:`flexjoint` loads numpy only. Plotting, widgets, the RK4
check's scipy comparisons, exercises and grading live in submodules that
import their heavy dependencies when used.

>>> import flexjoint as fj
>>> r = fj.solve(fj.Joint(k=8), 0.1, theta0=0.1)
>>> print(fj.fmt(r.twist), fj.fmt(r.transmitted_torque))
-0.061727 -0.493818
"""

from .energy import energy_ledger
from .exact import DEFAULT_QUADRATURE_STEP, Response, solve
from .frequency import FrequencyResponse, frequency_response
from .identify import RingdownFit, identify_ringdown
from .model import (
    CouplingTorque,
    Joint,
    StaticHold,
    coupling_torque,
    initial_accelerations,
    motor_torque,
    rates,
    reflect_motor_torque,
    reflect_rotor_inertia,
    reflected_angle,
    rotor_angle,
    static_hold,
)
from .numeric import Trajectory, simulate
from .piecewise import PiecewiseResponse, solve_piecewise
from .presets import DEFAULT_PRESET, PRESETS, Preset, preset
from .readouts import fmt, format_readouts, readouts, status
from .shaping import Shaper, residual_vibration, shaper, shaper_sensitivity

__version__ = "0.1.0"

__all__ = [
    "Joint", "CouplingTorque", "StaticHold", "coupling_torque", "rates",
    "initial_accelerations", "static_hold", "reflect_rotor_inertia",
    "reflect_motor_torque", "reflected_angle", "rotor_angle", "motor_torque",
    "solve", "Response", "DEFAULT_QUADRATURE_STEP", "energy_ledger",
    "simulate", "Trajectory", "Preset", "PRESETS", "DEFAULT_PRESET", "preset",
    "readouts", "status", "format_readouts", "fmt",
    "frequency_response", "FrequencyResponse", "identify_ringdown", "RingdownFit",
    "solve_piecewise", "PiecewiseResponse", "shaper", "Shaper", "residual_vibration",
    "shaper_sensitivity",
]
