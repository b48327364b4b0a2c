"""The question bank of the graded exercise sheets: every question defined once, one module per sheet.

==================  =========================================================
module              sheet
==================  =========================================================
``coupling``        ``01_coupling`` -- the gear, the coupling torque, the equations
``twist``           ``02_twist_under_load`` -- holding a load, the balanced start
``modal``           ``03_modal`` -- mean angle, twist, ωn, relative equilibrium
``damping``         ``04_damping`` -- ζ, critical damping, regimes, common motion
``energy``          ``05_energy`` -- the ledger, Simpson's rule, motor and load work
``numerical``       ``06_numerical_check`` -- RK4, its error and its order
``encoder``         ``08_encoder`` -- what the motor encoder misses, ωa and ωr
``ringdown``        ``09_ringdown`` -- k and c from the student's own free decay
``shaping``         ``10_shaping`` -- ZV and ZVD shapers, a wrong stiffness
``control``         ``11_close_the_loop`` -- PD gains, the loop's polynomial, ζa, ωc
``feedforward``     ``12_plan_the_move`` -- the flat output, flexible feedforward, a wrong k
==================  =========================================================

A sheet (:class:`Sheet`, defined in :mod:`flexjoint.exercises.questions.base` with
:class:`Question` and :class:`Hint`) holds its parameters (variant 0 is the
standard numbers), how a per-student variant draws them, and its questions.
Nothing here stores an answer: ``question.expected(params)`` computes it
from the model for any variant. To add a question or a sheet, see
``docs/writing-questions.md``.

>>> sheet = SHEETS["02_twist_under_load"]
>>> p = sheet.params()              # the standard numbers
>>> sheet.question("hold_twist").expected(p)
0.0625
"""

from __future__ import annotations

from . import (
    control,
    coupling,
    damping,
    encoder,
    energy,
    feedforward,
    modal,
    numerical,
    ringdown,
    shaping,
    twist,
)
from .base import KINDS, PER_CALL, Hint, Part, Question, Sheet, seed_for

__all__ = ["Hint", "Part", "Question", "Sheet", "SHEETS", "sheet", "seed_for", "KINDS", "PER_CALL"]

#: Every sheet, by id, in lesson order.
SHEETS: dict[str, Sheet] = {m.SHEET.id: m.SHEET
                            for m in (coupling, twist, modal, damping, energy, numerical,
                                      encoder, ringdown, shaping, control, feedforward)}


def _check_bank():
    seen = {}
    for s in SHEETS.values():
        for q in s.questions:
            if q.id in seen:
                raise ValueError(f"question id {q.id} is used by {seen[q.id]} and {s.id}")
            seen[q.id] = s.id


_check_bank()


def sheet(sheet_id: str) -> Sheet:
    """The sheet with this id.

    Parameters
    ----------
    sheet_id : str
        A key of :data:`SHEETS`, e.g. ``"01_coupling"``.

    Returns
    -------
    Sheet

    Raises
    ------
    ValueError
        An unknown id; the message lists the known ones.
    """
    try:
        return SHEETS[sheet_id]
    except (KeyError, TypeError):
        raise ValueError(f"unknown sheet {sheet_id!r}; known sheets: {', '.join(SHEETS)}") from None
