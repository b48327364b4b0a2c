"""The seed lesson's printed figures, typed in once for the tests that check them.

Every value is copied as the seed prints it (six decimals, as a string to be
compared with ``flexjoint.fmt``); the comment names its line in
``/work/shared/seed/000_606ec1a3742efd23.txt``. Nothing here is computed.
"""

#: The lab's default readouts: the free release (k = 8 N m/rad, 0.1 rad twist,
#: at rest) read at 0.10 s, from the seed's readout table.
DEFAULT_READOUTS = {
    "theta": "-0.029382",                      # line 136, motor coordinate (rad)
    "q": "0.032345",                           # line 138, load angle (rad)
    "twist": "-0.061727",                      # line 140 (rad)
    "transmitted_torque": "-0.493818",         # line 142 (N m)
    "spring_torque": "-0.493818",              # line 144 (N m)
    "damper_torque": "0.000000",               # line 146 (N m)
    "relative_equilibrium_twist": "0.000000",  # line 148 (rad)
    "common_acceleration": "0.000000",         # line 150 (rad/s^2)
    "natural_frequency_hz": "3.558813",        # line 152 (Hz)
    "damping_ratio": "0.000000",               # line 154
    "stored_energy": "0.040000",               # line 156 (J)
    "damper_loss": "0.000000",                 # line 158 (J)
    "energy_residual": "0.000000",             # line 160 (J)
    "kinetic_energy": "0.024759",              # line 166 (J)
    "spring_energy": "0.015241",               # line 167 (J)
    "initial_energy": "0.040000",              # line 168 (J)
    "motor_work": "0.000000",                  # line 169 (J)
    "load_work": "0.000000",                   # line 170 (J)
}

#: What the seed prints for the other presets, at 0.10 s (accelerate: at 1 s).
PRESET_READOUTS = {
    "damped": {
        "twist": "-0.016094",                  # lines 182 and 264
        "transmitted_torque": "-0.337821",     # lines 182 and 264
        "stored_energy": "0.009778",           # lines 204 and 264
        "damper_loss": "0.030222",             # line 204
        "damping_ratio": "0.279508",           # line 96
    },
    "balanced": {
        "twist": "0.072559",                   # line 265
        "transmitted_torque": "0.711138",      # line 265
        "stored_energy": "0.024474",           # line 265
    },
    "held": {
        "twist": "0.062500",                   # line 266
        "transmitted_torque": "0.500000",      # line 266
        "stored_energy": "0.015625",           # line 266
    },
    "accelerate": {
        "theta": "2.540056",                   # line 185
        "q": "2.489986",                       # line 185
        "twist": "0.050070",                   # line 267
        "transmitted_torque": "0.400781",      # line 267
        "stored_energy": "1.260028",           # line 267
        "relative_equilibrium_twist": "0.050000",  # line 92 prints "0.05 rad"
        "common_acceleration": "5.000000",     # line 92 prints "5 rad/s²"
    },
}
