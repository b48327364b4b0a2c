"""Grading a class: ``python -m flexjoint grade``, ``key`` and ``export``.

One room per job: reading the submissions (:mod:`.submission`), freezing the
package and the keys (:mod:`.freeze`), the grader's own cells (:mod:`.cells`),
running a submission in its worker (:mod:`.runner`, with the stand-alone
worker ``_worker.py`` and the sandbox :mod:`.sandbox`), scoring
(:mod:`.scoring`), the grades CSV (:mod:`.results`), feedback reports
(:mod:`.feedback`) and the batch that ties them together (:mod:`.batch`);
then the instructor's answer key (:mod:`.key`), the gradebook export
(:mod:`.export`) and the files they share (:mod:`.files`); under them all,
student text made safe for feedback, the terminal and CSV cells
(:mod:`.escape`).

May import: :mod:`flexjoint.core` and :mod:`flexjoint.exercises` -- not the
lessons or the views. :mod:`._worker` imports nothing of ``flexjoint``: the
grader runs its source, from a frozen copy, as its own process.
"""
