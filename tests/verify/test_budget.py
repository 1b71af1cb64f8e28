"""symdyn.verify.budget.time_limit: a block of Python work past its seconds is interrupted, in the
main thread and in others; a block that ends in time is not touched afterwards."""

from __future__ import annotations

import threading
import time

import pytest

from symdyn.verify.budget import OverBudget, time_limit


def _spin(seconds: float) -> int:
    end, k = time.perf_counter() + seconds, 0
    while time.perf_counter() < end:
        k += 1
    return k


def test_a_block_past_its_budget_is_interrupted():
    start = time.perf_counter()
    with pytest.raises(OverBudget):
        with time_limit(0.2):
            _spin(30)
    assert time.perf_counter() - start < 10


def test_a_block_within_its_budget_ends_normally_and_nothing_arrives_later():
    with time_limit(0.5):
        _spin(0.01)
    _spin(0.8)  # past the old deadline: no late exception
    with time_limit(None):
        _spin(0.01)


def test_except_exception_does_not_swallow_it():
    with pytest.raises(OverBudget):
        with time_limit(0.2):
            for _ in range(300):
                try:
                    _spin(0.1)
                except Exception:  # noqa: BLE001 - what library code does
                    pass


def test_it_works_in_another_thread():
    seen = []

    def work():
        try:
            with time_limit(0.2):
                _spin(30)
        except OverBudget:
            seen.append("over")

    t = threading.Thread(target=work)
    t.start()
    t.join(20)
    assert seen == ["over"] and not t.is_alive()


def test_an_exception_lost_where_python_only_reports_it_is_sent_again():
    """A block whose first exception lands in a garbage-collector callback ("Exception ignored
    in ...", as hypothesis's gc timing callback did in CI): the next send interrupts the block."""
    import gc
    import warnings

    landed = []

    def callback(phase, info):  # spends time, so the first send lands here and is only reported
        if phase == "start" and not landed:
            landed.append(True)
            _spin(0.6)

    start = time.perf_counter()
    gc.callbacks.append(callback)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            with pytest.raises(OverBudget):
                with time_limit(0.3):
                    gc.collect()  # the callback runs past the budget: the exception is raised in it and lost
                    _spin(30)
    finally:
        gc.callbacks.remove(callback)
    assert landed and time.perf_counter() - start < 10
