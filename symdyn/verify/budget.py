"""A time budget for a block of pure-Python work (sympy), for ``symdyn check``'s symbolic stages.

``with time_limit(30): ...`` raises :class:`OverBudget` in the running thread once the block
has run for 30 s. The exception is sent by a timer thread (``PyThreadState_SetAsyncExc``), so it
arrives at the next Python instruction of the block, also in threads other than the main one
(where ``signal.alarm`` cannot be used). It derives from BaseException, as KeyboardInterrupt
does, so that code which catches ``Exception`` (sympy has such places) lets it through.
"""

from __future__ import annotations

import ctypes
import threading
from contextlib import contextmanager
from typing import Iterator

__all__ = ["OverBudget", "time_limit"]


class OverBudget(BaseException):
    """A block ran longer than its :func:`time_limit`."""


def _send(thread: int, exc: type[BaseException] | None) -> None:
    ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(thread), ctypes.py_object(exc) if exc is not None else None)


@contextmanager
def time_limit(seconds: float | None) -> Iterator[None]:
    """Raise :class:`OverBudget` in this thread when the block runs past ``seconds`` (None: no
    limit). A block that ends before the exception arrives ends normally."""
    if seconds is None:
        yield
        return
    thread = threading.get_ident()
    lock = threading.Lock()
    state = {"done": False, "fired": False}

    def fire() -> None:
        with lock:
            if not state["done"]:
                state["fired"] = True
                _send(thread, OverBudget)

    timer = threading.Timer(max(0.0, float(seconds)), fire)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        with lock:
            state["done"] = True
        timer.cancel()
        if state["fired"]:  # sent but perhaps not yet raised: withdraw it
            _send(thread, None)
