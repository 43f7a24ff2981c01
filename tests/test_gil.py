"""Long calls release the GIL: while one runs, another Python thread keeps running.

A spinner thread increments a counter. Its rate while the main thread sleeps (which releases
the GIL) is the reference; during a busdyn call it must keep a good part of that rate. A call
that held the GIL would stall the spinner for its whole duration, as the control shows.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterator

import pytest

import busdyn


class Spinner:
    """A thread that increments ``count`` as fast as it can until stopped."""

    def __init__(self) -> None:
        self.count = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, daemon=True)

    def _spin(self) -> None:
        while not self._stop.is_set():
            self.count += 1

    def __enter__(self) -> Spinner:
        self._thread.start()
        time.sleep(0.05)
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()

    def rate_during(self, call: Callable[[], object]) -> float:
        """Increments per second while ``call()`` runs in this (the main) thread."""
        c0, t0 = self.count, time.perf_counter()
        call()
        return (self.count - c0) / (time.perf_counter() - t0)


@pytest.fixture
def spinner() -> Iterator[Spinner]:
    with Spinner() as s:
        yield s


def free_rate(s: Spinner) -> float:
    return s.rate_during(lambda: time.sleep(0.3))


def test_sweep_releases_the_gil(spinner: Spinner) -> None:
    free = free_rate(spinner)
    during = spinner.rate_during(lambda: busdyn.sweep("stiffness=-50:50:150", threads=1))
    assert during > 0.1 * free, (during, free)


def test_simulate_releases_the_gil(spinner: Spinner) -> None:
    road = busdyn.Road.iso8608("A", length=6000.0)
    free = free_rate(spinner)
    during = spinner.rate_during(lambda: busdyn.simulate(road=road, duration=250.0))
    assert during > 0.1 * free, (during, free)


def test_control_a_call_holding_the_gil_stalls_the_spinner(spinner: Spinner) -> None:
    # sum() over a range runs in C without ever releasing the GIL.
    free = free_rate(spinner)
    during = spinner.rate_during(lambda: sum(range(30_000_000)))
    assert during < 0.05 * free, (during, free)
