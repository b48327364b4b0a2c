"""The core: the two-inertia joint and every physics result the course computes.

The model and its parameters (:mod:`.model`), its exact response to constant
torques from any initial state (:mod:`.exact`, with the damper-loss
quadrature in :mod:`.quadrature`), the RK4 cross-check (:mod:`.numeric`),
energy accounting (:mod:`.energy`), stepped torques (:mod:`.piecewise`), the
frequency response (:mod:`.frequency`), identification from a ring-down
(:mod:`.identify`), input shaping (:mod:`.shaping`), the servo move
(:mod:`.servo`), PD position control with either encoder (:mod:`.control`, its
stability in :mod:`.stability`, its step and frequency responses in
:mod:`.loop_response` over the matrix exponential :mod:`.expm`), flat feedforward of a
planned move (:mod:`.feedforward`), the lab's presets (:mod:`.presets`) and its readouts
(:mod:`.readouts`). Input checks shared by all of them: :mod:`.validate`.

May import: numpy, and scipy lazily inside the functions that need it -- never
anything else of ``flexjoint``. ``import flexjoint`` loads this layer only.
Conventions (signs, units, state order, shapes): ``docs/conventions.md``.
"""
