"""The import path of every issued exercise sheet: ``from flexjoint.checks import Checker``.

Sheets issued before the package had sub-folders -- already in students' hands,
and handed back in -- open with that line in their setup cell (as do the sheets
``build-exercises`` writes now, so a sheet reads the same in every term). The
checker itself lives in :mod:`flexjoint.exercises.checks`; this module only
keeps the old name working.
"""

from .exercises.checks import Checker

__all__ = ["Checker"]
