"""What the grader fixes before any student code runs: a copy of the package, and the keys.

:func:`freeze` reads every file of the installed ``flexjoint`` package into
memory (kernels import that frozen copy, written read-only); :func:`key_of`
computes and caches the expected answers of a sheet variant. Without the
sandbox, :func:`changed_files` tells whether the installed package changed.

The copy the kernels import holds no key: its question bank
(``exercises/questions/``) is replaced by :data:`KEYLESS_BANK`, which reads only
what each question asks for (:mod:`flexjoint.exercises._keyless`), so a
notebook graded there can neither compute an expected answer nor read a
variant's hidden parameters; its checker gives ``"form"`` feedback only.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path

from ..exercises._keyless import describe_bank
from ..exercises.checks import make_key

__all__ = ["Frozen", "KernelPackage", "freeze", "key_of", "package_files", "changed_files", "KEYLESS_BANK",
           "BANK_FOLDER"]

#: The question bank's folder in the package: the kernels' copy has only :data:`KEYLESS_BANK`
#: and ``bank.json`` there.
BANK_FOLDER = "exercises/questions/"

#: Source of the kernels' ``exercises/questions/__init__.py``.
KEYLESS_BANK = '"""The question bank of the grading kernel: what each question asks for, not its answer\n(see :mod:`flexjoint.exercises._keyless`; the grader keeps the real bank)."""\n\nfrom pathlib import Path\n\nfrom .._keyless import Question, Sheet, load\n\n__all__ = ["Question", "Sheet", "SHEETS", "sheet"]\n\nSHEETS = load(Path(__file__).with_name("bank.json"))\n\n\ndef sheet(sheet_id: str) -> Sheet:\n    """The keyless sheet with this id."""\n    try:\n        return SHEETS[sheet_id]\n    except KeyError:\n        raise ValueError(f"unknown sheet {sheet_id!r}; known: {\', \'.join(SHEETS)}") from None\n'


def package_files(folder: Path) -> dict:
    """Every source and data file of a package folder, by relative path.

    Parameters
    ----------
    folder : Path
        The package folder.

    Returns
    -------
    dict of str to bytes
        Relative path -> contents (``__pycache__`` and compiled files left out).
    """
    out = {}
    for p in sorted(folder.rglob("*")):
        if p.is_file() and "__pycache__" not in p.parts and p.suffix not in (".pyc", ".pyo"):
            out[str(p.relative_to(folder))] = p.read_bytes()
    return out


def _digest(files: dict) -> str:
    h = hashlib.sha256()
    for name in sorted(files):
        h.update(name.encode() + b"\0" + hashlib.sha256(files[name]).digest())
    return h.hexdigest()


def changed_files(frozen: dict, folder: Path) -> list[str]:
    """Files of `folder` that differ from the frozen copy (added, changed or removed).

    Parameters
    ----------
    frozen : dict of str to bytes
        :func:`package_files` as read at the start.
    folder : Path
        The package folder now.

    Returns
    -------
    list of str
        Sorted relative paths (one explanatory entry when the folder cannot be read).
    """
    try:
        now = package_files(folder)
    except OSError as exc:
        return [f"(cannot read the package: {exc.strerror})"]
    names = set(frozen) | set(now)
    return sorted(n for n in names if frozen.get(n) != now.get(n))


@dataclass
class Frozen:
    """Everything the grader fixed before running any student code.

    Attributes
    ----------
    source : Path
        The installed package folder.
    files : dict of str to bytes
        Its files, as read at the start.
    digest : str
        SHA-256 over the files' names and contents.
    encoder : str
        Source text of :mod:`flexjoint.exercises._encode`.
    keys : dict
        ``(sheet id, seed) -> {question id: Key}``, filled by :func:`key_of`.
    bank : str
        ``bank.json`` of the kernels' keyless question bank (what each question
        asks for; :func:`flexjoint.exercises._keyless.describe_bank`).
    """
    source: Path  # the installed package folder
    files: dict  # its files, as read at the start
    digest: str
    encoder: str  # source text of flexjoint.exercises._encode
    keys: dict = field(default_factory=dict)  # (sheet id, seed) -> {qid: Key}
    bank: str = ""  # bank.json of the kernels' keyless question bank

    def kernel_package(self) -> "KernelPackage":
        """The package the kernels import: every file but the question bank, which is the
        keyless one (:data:`KEYLESS_BANK`).

        Returns
        -------
        KernelPackage
        """
        files = {n: d for n, d in self.files.items() if not n.startswith(BANK_FOLDER)}
        files[BANK_FOLDER + "__init__.py"] = KEYLESS_BANK.encode("utf-8")
        files[BANK_FOLDER + "bank.json"] = self.bank.encode("utf-8")
        return KernelPackage(files)

    def write(self, folder: Path) -> Path:
        """Write the frozen package the kernels import into ``folder/flexjoint``, read-only
        (:meth:`kernel_package`).

        Parameters
        ----------
        folder : Path
            Where the copy goes (created as needed).

        Returns
        -------
        Path
            `folder`.
        """
        return self.kernel_package().write(folder)


@dataclass
class KernelPackage:
    """The keyless package copy the kernels import (no answer, no variant's hidden numbers):
    what a machine that only runs jobs is given (``grade --cluster``).

    Attributes
    ----------
    files : dict of str to bytes
        Relative path inside ``flexjoint/`` -> contents.
    """
    files: dict

    def write(self, folder: Path) -> Path:
        """Write the package into ``folder/flexjoint``, read-only.

        Parameters
        ----------
        folder : Path
            Where the copy goes (created as needed).

        Returns
        -------
        Path
            `folder`.
        """
        root = folder / "flexjoint"
        for name, data in self.files.items():
            target = root / name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
            target.chmod(0o444)
        for d in sorted({root, *(p for p in root.rglob("*") if p.is_dir())}, reverse=True):
            d.chmod(0o555)
        return folder


def freeze() -> Frozen:
    """Read the installed package into memory: the frozen copy every kernel imports.

    Returns
    -------
    Frozen
        With no keys yet (:func:`key_of` adds them).
    """
    from ..exercises.questions import SHEETS

    source = Path(__file__).resolve().parents[1]  # the flexjoint folder
    files = package_files(source)
    encoder = files["exercises/_encode.py"].decode("utf-8")
    return Frozen(source, files, _digest(files), encoder, bank=describe_bank(SHEETS.values()))


def key_of(frozen: Frozen, sheet, seed: int) -> dict:
    """The keys of a sheet variant, computed once and kept in `frozen`.

    Parameters
    ----------
    frozen : Frozen
    sheet : flexjoint.exercises.questions.Sheet
    seed : int
        The variant.

    Returns
    -------
    dict
        Question id -> :class:`flexjoint.exercises.checks.Key`.
    """
    k = (sheet.id, seed)
    if k not in frozen.keys:
        params = sheet.params(seed)
        frozen.keys[k] = {q.id: make_key(q, params) for q in sheet.questions}
    return frozen.keys[k]
