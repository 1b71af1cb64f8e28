"""A time budget for a block of pure-Python work (sympy), for ``symdyn check``'s symbolic stages.

``with time_limit(30): ...`` raises :class:`OverBudget` in the running thread once the block
has run for 30 s. The exception is sent by a timer thread (``PyThreadState_SetAsyncExc``), so it
arrives at the next Python instruction of the block, also in threads other than the main one
(where ``signal.alarm`` cannot be used). It derives from BaseException, as KeyboardInterrupt
does, so that code which catches ``Exception`` (sympy has such places) lets it through. An
exception that lands where Python only reports it (a garbage-collector callback or a ``__del__``:
"Exception ignored in ...") is lost, so it is sent again every RESEND seconds until the block ends.
"""

from __future__ import annotations

import ctypes
import threading
from contextlib import contextmanager
from typing import Iterator

__all__ = ["OverBudget", "time_limit"]

#: seconds between sends of the exception once the budget is spent (until the block has ended)
RESEND = 0.25


class OverBudget(BaseException):
    """A block ran longer than its :func:`time_limit`."""


def _send(thread: int, exc: type[BaseException] | None) -> None:
    ctypes.pythonapi.PyThreadState_SetAsyncExc(
        ctypes.c_ulong(thread), ctypes.py_object(exc) if exc is not None else None
    )


@contextmanager
def time_limit(seconds: float | None) -> Iterator[None]:
    """Raise :class:`OverBudget` in this thread when the block runs past ``seconds`` (None: no
    limit). A block that ends before the exception arrives ends normally."""
    if seconds is None:
        yield
        return
    thread = threading.get_ident()
    lock = threading.Lock()
    state: dict = {"done": False, "fired": False, "timer": None}

    def arm(delay: float) -> None:
        timer = threading.Timer(delay, fire)
        timer.daemon = True
        state["timer"] = timer
        timer.start()

    def fire() -> None:
        with lock:
            if state["done"]:
                return
            state["fired"] = True
            _send(thread, OverBudget)
            arm(RESEND)  # again, in case this one lands where it is only reported

    with lock:
        arm(max(0.0, float(seconds)))
    try:
        yield
    finally:
        with lock:
            state["done"] = True
            state["timer"].cancel()
        if state["fired"]:  # sent but perhaps not yet raised: withdraw it
            _send(thread, None)
