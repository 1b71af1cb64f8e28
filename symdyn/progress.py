"""Progress of long commands on stderr: stages, steps within a stage, and a heartbeat.

The pipeline reports to the *current* reporter, which is silent unless a command installs one
with :func:`reporting`, so library calls (``symdyn.derive``) print nothing::

    with reporting(Progress("panda")):
        generate(robot, out)          # stages and functions are reported as they end

Stages are announced as they begin and end (:func:`stage`); a stage made of parts (the
functions of ``optimize``, the comparisons of ``check``) reports each with :func:`step`. On a
terminal one status line is redrawn in place, with a bar for stages with steps; otherwise each
event is a plain line, and a heartbeat line is written when nothing else was for
``heartbeat`` seconds, so the output never goes quiet for longer while a long step runs.
"""

from __future__ import annotations

import shutil
import sys
import threading
import time
from contextlib import contextmanager
from typing import Iterator, TextIO

__all__ = ["Progress", "reporting", "stage", "step", "silence"]


class _Silent:
    def begin(self, name: str, total: int | None = None) -> None: ...
    def end(self, name: str, seconds: float) -> None: ...
    def abort(self, name: str) -> None: ...
    def step(self, what: str) -> None: ...

    def note(self, text: str, err: bool = True) -> None:
        print(text, file=sys.stderr if err else sys.stdout, flush=True)

    def close(self) -> None: ...


_SILENT = _Silent()
_current: "Progress | _Silent" = _SILENT


class Progress:
    """Stage and step progress of one robot on ``stream`` (default stderr).

    label: the prefix of every line (the robot's name). tty: redraw one line in place
    (default: whether ``stream`` is a terminal). heartbeat: the longest quiet gap in seconds
    of plain output while a stage runs.
    """

    def __init__(self, label: str, stream: TextIO | None = None, *, tty: bool | None = None, heartbeat: float = 5.0):
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)()) if tty is None else tty
        self.heartbeat = heartbeat
        self.started = time.perf_counter()
        self._lock = threading.RLock()
        self._stack: list[list] = []  # [name, started, total, done, last step]
        self._last_write = time.perf_counter()
        self._drawn = 0
        self._stop = threading.Event()
        self._width = max(20, shutil.get_terminal_size((100, 24)).columns) if self.tty else 160
        self._thread = threading.Thread(target=self._beat, name="symdyn-progress", daemon=True)
        self._thread.start()

    # -- events ------------------------------------------------------------------------------
    def begin(self, name: str, total: int | None = None) -> None:
        with self._lock:
            self._stack.append([name, time.perf_counter(), total, 0, ""])
            if self.tty:
                self._draw()

    def end(self, name: str, seconds: float) -> None:
        with self._lock:
            self._pop(name)
            self._line(f"{self.label}: {name} {seconds:.2f} s (elapsed {self.elapsed():.2f} s)")

    def abort(self, name: str) -> None:
        """The stage ended by an exception: no line."""
        with self._lock:
            self._pop(name)
            self._clear()

    def _pop(self, name: str) -> None:
        for k in range(len(self._stack) - 1, -1, -1):
            if self._stack[k][0] == name:
                del self._stack[k]
                return

    def step(self, what: str) -> None:
        with self._lock:
            if not self._stack:
                return
            top = self._stack[-1]
            top[3] += 1
            top[4] = what
            if self.tty:
                self._draw()
            else:
                total = f"/{top[2]}" if top[2] else ""
                self._line(f"{self.label}: {top[0]} {top[3]}{total} {what} (elapsed {self.elapsed():.2f} s)")

    def note(self, text: str, err: bool = True) -> None:
        """A line of its own on stderr (or stdout with ``err=False``), kept above the status line
        on a terminal."""
        with self._lock:
            if err:
                self._line(text)
                return
            self._clear()
            print(text, flush=True)
            if self.tty:
                self._draw()

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)
        with self._lock:
            self._clear()
            self._stack.clear()

    def elapsed(self) -> float:
        return time.perf_counter() - self.started

    # -- output --------------------------------------------------------------------------------
    def _status(self) -> str:
        name, started, total, done, last = self._stack[-1]
        now = time.perf_counter()
        if total:
            width = 20
            filled = min(width, round(width * done / total))
            bar = f" [{'#' * filled}{'.' * (width - filled)}] {done}/{total}"
        else:
            bar = ""
        after = f" after {last}" if last else ""
        return f"{self.label}: {name}{bar}{after} {now - started:.0f} s (elapsed {self.elapsed():.0f} s)"

    def _write(self, text: str) -> None:
        try:
            self.stream.write(text)
            self.stream.flush()
        except (OSError, ValueError):  # a closed pipe must not end the derivation
            pass
        self._last_write = time.perf_counter()

    def _clear(self) -> None:
        if self.tty and self._drawn:
            self._write("\r" + " " * self._drawn + "\r")
            self._drawn = 0

    def _draw(self) -> None:
        if not self._stack:
            return
        text = self._status()[: self._width - 1]  # one terminal row: a wrapped line could not be redrawn
        pad = max(0, self._drawn - len(text))
        self._write("\r" + text + " " * pad)
        self._drawn = len(text)

    def _line(self, text: str) -> None:
        self._clear()
        self._write(text + "\n")
        if self.tty:
            self._draw()

    def _beat(self) -> None:
        period = 1.0 if self.tty else min(1.0, self.heartbeat / 4)
        while not self._stop.wait(period):
            with self._lock:
                if not self._stack:
                    continue
                if self.tty:
                    self._draw()
                elif time.perf_counter() - self._last_write >= self.heartbeat:
                    self._write(f"{self._status().replace(' s (elapsed', ' s so far (elapsed', 1)}\n")


@contextmanager
def reporting(progress: "Progress | None") -> Iterator["Progress | _Silent"]:
    """Make ``progress`` the current reporter for the block (None: stay silent); closed at the end."""
    global _current
    if progress is None:
        yield _current
        return
    previous, _current = _current, progress
    try:
        yield progress
    finally:
        _current = previous
        progress.close()


def silence() -> None:
    """Make the current reporter silent (forked workers: the parent reports their steps)."""
    global _current
    _current = _SILENT


@contextmanager
def stage(name: str, total: int | None = None, times: dict | None = None, key: str | None = None) -> Iterator[None]:
    """Report stage ``name`` (with ``total`` steps, if known) as it begins and ends; its seconds
    are added to ``times[key or name]`` when given (stages of one kind, told apart in their
    names, share a key)."""
    reporter = _current
    start = time.perf_counter()
    reporter.begin(name, total)
    try:
        yield
    except BaseException:
        reporter.abort(name)
        raise
    seconds = time.perf_counter() - start
    if times is not None:
        key = key or name
        times[key] = times.get(key, 0.0) + seconds
    reporter.end(name, seconds)


def step(what: str) -> None:
    """One part of the current stage is done."""
    _current.step(what)
