"""The one timing rule of ``prr-bench``."""

from __future__ import annotations

import time


def best_time(function, repeat: int = 5) -> float:
    """Smallest wall time of ``repeat`` calls of ``function()`` (s): the least disturbed
    measurement."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)
