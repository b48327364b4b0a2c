"""How far a long command is: ``[n/N]``, the time elapsed and an estimate of the time left.

:class:`Progress` is what ``grade``, ``build-exercises --roster`` and the other
long commands show while they work. On a terminal (its `terminal` stream, by
default standard error, is a TTY) it draws a tqdm bar there; the command's
own lines go to `stream` (standard output) numbered ``[n/N]`` without
breaking the bar. In a log (no TTY) there is no bar: a status line such as
``grade: [12/60] 0:34 elapsed, about 2:16 left`` is written to `stream` at
most once every `every` seconds, so a log of a long batch stays short and a
quick run prints none.

Presentation only: it never prints text it was not given, and the lines it is
given must already be safe for a terminal (the grader escapes student file
names with :func:`flexjoint.grading.escape.terminal_text` first). tqdm is
imported only when a bar is drawn.

>>> import io
>>> log = io.StringIO()
>>> with Progress(2, "demo", stream=log, terminal=io.StringIO()) as p:
...     p.advance(line="first: ok")
...     p.advance(line="second: ok")
>>> print(log.getvalue(), end="")
[1/2] first: ok
[2/2] second: ok
"""

from __future__ import annotations

import sys
import time

__all__ = ["Progress", "clock_text", "STATUS_EVERY"]

#: Seconds between two status lines in a log (no terminal).
STATUS_EVERY = 30.0


def clock_text(seconds: float) -> str:
    """A duration as ``m:ss`` or ``h:mm:ss``, rounded to the second.

    Parameters
    ----------
    seconds : float
        Duration, s (>= 0).

    Returns
    -------
    str

    >>> clock_text(75.4), clock_text(3725)
    ('1:15', '1:02:05')
    """
    s = int(round(max(0.0, seconds)))
    h, rest = divmod(s, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    """Counts finished items of a long command and shows how far it is.

    Parameters
    ----------
    total : int
        Items the command will finish (>= 0), `done` included.
    label : str
        The command's name, shown before the count (e.g. ``"grade"``).
    stream : file, optional
        Where the command's lines and (without a terminal) the status lines
        go; default ``sys.stdout``.
    terminal : file, optional
        Where the bar goes when it is a TTY; default ``sys.stderr``.
    every : float, default :data:`STATUS_EVERY`
        Least seconds between two status lines in a log.
    done : int, default 0
        Items already finished before this run (a resumed batch): counted,
        but left out of the rate the estimate uses.
    clock : callable, optional
        Returns the time, s (default ``time.monotonic``).
    """

    def __init__(self, total: int, label: str, stream=None, terminal=None,
                 every: float = STATUS_EVERY, done: int = 0, clock=time.monotonic):
        self.total, self.label, self.every = int(total), label, float(every)
        self.stream = stream if stream is not None else sys.stdout
        self.clock = clock
        self.start = self.last = clock()
        self.done = self.first = self.shown = int(done)
        term = terminal if terminal is not None else sys.stderr
        self.bar = None
        if _isatty(term):
            try:
                from tqdm import tqdm
            except ImportError:  # no bar without tqdm: status lines as in a log
                tqdm = None
            if tqdm is not None:
                self.bar = tqdm(total=self.total, initial=self.done, desc=label, file=term,
                                unit="", mininterval=0.5, dynamic_ncols=True, leave=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def elapsed(self) -> float:
        """Seconds since the start.

        Returns
        -------
        float
        """
        return self.clock() - self.start

    def left(self) -> float | None:
        """Estimated seconds left: the mean time of the items finished in this run, times those
        still to do; None before the first.

        Returns
        -------
        float or None
        """
        measured = self.done - self.first
        if measured <= 0:
            return None
        return self.elapsed() / measured * max(0, self.total - self.done)

    def status(self) -> str:
        """One line: label, ``[n/N]``, time elapsed and the estimate of the time left.

        Returns
        -------
        str
        """
        left = self.left()
        tail = "" if left is None else f", about {clock_text(left)} left"
        return (f"{self.label}: [{self.done}/{self.total}] {clock_text(self.elapsed())} "
                f"elapsed{tail}")

    def write(self, line: str) -> None:
        """Print one line of the command's to `stream`, under the bar if there is one.

        Parameters
        ----------
        line : str
            Already safe for a terminal.
        """
        if self.bar is not None:
            self.bar.write(line, file=self.stream)
        else:
            print(line, file=self.stream, flush=True)

    def advance(self, n: int = 1, line: str | None = None) -> None:
        """Count `n` more finished items; print `line` numbered ``[n/N]``, if given.

        Parameters
        ----------
        n : int, default 1
        line : str, optional
            The command's line for the item (already safe for a terminal).
        """
        self.done += n
        if line is not None:
            self.write(f"[{self.done}/{self.total}] {line}")
        if self.bar is not None:
            self.bar.update(n)
        elif self.clock() - self.last >= self.every:
            self.last, self.shown = self.clock(), self.done
            print(self.status(), file=self.stream, flush=True)

    def close(self) -> None:
        """End the bar (once); in a log, a last status line if any was printed before."""
        if self.bar is not None:
            self.bar.close()
            self.bar = None
        elif self.last != self.start and self.shown != self.done:
            self.shown = self.done
            print(self.status(), file=self.stream, flush=True)


def _isatty(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False
