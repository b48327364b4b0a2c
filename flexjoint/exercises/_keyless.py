"""The question bank as the grading kernel sees it: what each question asks for, not its answer.

The grader writes the package its kernels import (:meth:`flexjoint.grading.freeze.Frozen.write`)
with this in place of :mod:`flexjoint.exercises.questions`: each sheet's questions
with their id, kind, points, unit, options and signature (read from
``bank.json`` beside it) -- no expected value, no hint, no parameter of any
variant. A :class:`~flexjoint.exercises.checks.Checker` made from it only
says whether an answer is well formed (``"form"`` feedback), and the notebook
it runs in cannot compute an answer or read a hidden parameter: the key stays
with the grader.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

__all__ = ["FIELDS", "describe_bank", "Question", "Sheet", "keyless", "load"]

#: What a keyless question keeps of a :class:`flexjoint.exercises.questions.Question`.
FIELDS = ("id", "kind", "points", "unit", "choices", "synonyms", "signature", "returns",
          "frequency", "manual")


def describe_bank(sheets) -> str:
    """The JSON of ``bank.json``: every sheet's id and title and its questions' :data:`FIELDS`.

    Parameters
    ----------
    sheets : iterable of flexjoint.exercises.questions.Sheet

    Returns
    -------
    str
    """
    return json.dumps([{"id": s.id, "title": s.title,
                        "questions": [{f: getattr(q, f) for f in FIELDS} for q in s.questions]}
                       for s in sheets], ensure_ascii=False, indent=1)


@dataclass(frozen=True)
class Question:
    """A question without its answer."""

    id: str
    kind: str
    points: int
    unit: str = ""
    choices: tuple = ()
    synonyms: tuple = ()
    signature: str = ""
    returns: str = ""
    frequency: bool = False
    manual: str = ""


@dataclass(frozen=True)
class Sheet:
    """A sheet without its parameters or answers (``keyless``)."""

    id: str
    title: str
    questions: tuple
    keyless = True

    def question(self, qid: str) -> Question:
        for q in self.questions:
            if q.id == qid:
                return q
        raise KeyError(f"{qid!r} is not a question of sheet {self.id}")

    @property
    def max_score(self) -> int:
        return sum(q.points for q in self.questions)

    def params(self, variant: int = 0) -> dict:
        """Nothing: the grader alone knows a variant's numbers beyond those the sheet shows."""
        return {}

    public = params


def load(path) -> dict:
    """The keyless sheets of a ``bank.json``, by id."""
    out = {}
    for s in json.loads(Path(path).read_text(encoding="utf-8")):
        qs = tuple(Question(**{**q, "choices": tuple(q["choices"]),
                               "synonyms": tuple(tuple(x) for x in q["synonyms"])})
                   for q in s["questions"])
        out[s["id"]] = Sheet(s["id"], s["title"], qs)
    return out


def keyless(sheet) -> Sheet:
    """A sheet of the bank without its answers or parameters (a ``--feedback form`` checker's).

    Parameters
    ----------
    sheet : flexjoint.exercises.questions.Sheet

    Returns
    -------
    Sheet
    """
    return Sheet(sheet.id, sheet.title,
                 tuple(Question(**{f: getattr(q, f) for f in FIELDS}) for q in sheet.questions))
