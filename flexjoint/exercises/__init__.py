"""The exercises: the question bank, how an answer is read and checked, and building sheets.

The question bank, one module per sheet (:mod:`.questions`); how an answer
is read, in the notebook and by the grader alike (:mod:`.answers`, with the
self-contained encoder :mod:`._encode` that runs inside a student's kernel);
the in-notebook check and the verdicts (:mod:`.checks`); the class roster
every command reads (:mod:`.roster`); and the student sheets built from
``solutions/`` (:mod:`.sheets`, ``python -m flexjoint build-exercises``).

May import: :mod:`flexjoint.core` and :mod:`flexjoint.view` (the coloured
check line) -- not the lessons or grading. :mod:`._encode` imports nothing of
``flexjoint`` at all: its source is run outside the package.
"""
