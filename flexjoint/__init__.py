"""flexjoint: the two-inertia flexible joint, exactly.

A motor inertia ``Jm`` and a load inertia ``Jl`` joined by a torsional spring
``k`` and damper ``c``. Conventions (signs, units, state order, shapes) are
in ``docs/conventions.md``; every docstring follows them.

Importing :mod:`flexjoint` loads numpy only: these names are the core
(:mod:`flexjoint.core`). The lessons' figures and panels
(:mod:`flexjoint.lessons`), the view machinery (:mod:`flexjoint.view`), the
exercises and grading live in sub-packages that import their heavy
dependencies when used (``docs/architecture.md``).

>>> import flexjoint as fj
>>> r = fj.solve(fj.Joint(k=8), 0.1, theta0=0.1)
>>> print(fj.fmt(r.twist), fj.fmt(r.transmitted_torque))
-0.061727 -0.493818
"""

from .core.control import (
    PDGains,
    PDLoop,
    characteristic_polynomial,
    pd_gains,
    pd_loop,
    root_locus,
)
from .core.energy import damper_loss_study, energy_ledger
from .core.exact import DEFAULT_QUADRATURE_STEP, Response, solve
from .core.feedforward import (
    Feedforward,
    MoveOutcome,
    MoveResponse,
    flat_feedforward,
    rigid_feedforward,
)
from .core.frequency import FrequencyResponse, frequency_response, load_per_motor
from .core.identify import (
    RingdownFit,
    decrement_estimate,
    identify_ringdown,
    ringdown_measurement,
    ringdown_noise_study,
)
from .core.loop_response import LoopFrequencyResponse, StepResponse
from .core.model import (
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
from .core.numeric import Trajectory, fitted_order, rk4_study, simulate, solve_ivp_state
from .core.piecewise import PiecewiseResponse, solve_piecewise
from .core.presets import DEFAULT_PRESET, PRESETS, Preset, preset
from .core.readouts import fmt, format_readouts, readouts, status
from .core.servo import ServoMove, servo_move
from .core.shaping import (
    Shaper,
    residual_vibration,
    settling_time,
    shaped_step,
    shaper,
    shaper_sensitivity,
    tolerance_band,
)
from .core.stability import HeldLoad, critical_bandwidth, held_load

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
    "shaper_sensitivity", "shaped_step", "settling_time", "tolerance_band",
    "damper_loss_study", "rk4_study", "fitted_order", "solve_ivp_state", "load_per_motor",
    "servo_move", "ServoMove", "decrement_estimate", "ringdown_measurement",
    "ringdown_noise_study", "pd_loop", "PDLoop", "pd_gains", "PDGains",
    "characteristic_polynomial", "critical_bandwidth", "held_load", "HeldLoad", "root_locus",
    "StepResponse", "LoopFrequencyResponse",
    "flat_feedforward", "rigid_feedforward", "Feedforward",
    "MoveResponse", "MoveOutcome",
]
