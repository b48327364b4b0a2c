"""The lessons: one module per lesson, with its figures, its studies' plots and its panel.

Each module is named like the question-bank module of its exercise sheet
(``lessons/encoder.py`` beside ``exercises/questions/encoder.py``) and is what
its notebook imports (``from flexjoint.lessons import encoder``):

========  ==================  ============================================
lesson    module              notebook
========  ==================  ============================================
00        :mod:`.start`       ``00_start_here.ipynb``
01        :mod:`.coupling`    ``01_two_coordinates.ipynb``
02        :mod:`.twist`       ``02_twist_under_load.ipynb``
03        :mod:`.modal`       ``03_modal_decomposition.ipynb``
04        :mod:`.damping`     ``04_damping_regimes.ipynb``
05        :mod:`.energy`      ``05_energy_and_work.ipynb``
06        :mod:`.numerical`   ``06_numerical_check.ipynb``
07        :mod:`.lab`         ``07_lab.ipynb``
08        :mod:`.encoder`     ``08_what_the_encoder_sees.ipynb``
09        :mod:`.ringdown`    ``09_identify_from_a_ringdown.ipynb``
10        :mod:`.shaping`     ``10_move_without_ringing.ipynb``
========  ==================  ============================================

A lesson with a panel has ``panel()`` (the slider panel its notebook shows)
and ``panel_view(**values)`` (what the panel draws for those values).
:mod:`.common` holds what several lessons share. Physics a lesson draws is
computed in :mod:`flexjoint.core`, never here. A new lesson is a new module
here, its notebook, and (for its sheet) a module in
:mod:`flexjoint.exercises.questions`.

May import: :mod:`flexjoint.core` and :mod:`flexjoint.view` -- not the
exercises or grading.
"""
