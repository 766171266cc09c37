"""Shared timing helper of the benchmark scripts."""

from __future__ import annotations

import math
import time


def best_per_call_us(fn, cases, repeat):
    """Per case, the best of ``repeat`` timed calls ``fn(*case)`` after one warm-up, in µs; sorted."""
    per_call = []
    for case in cases:
        fn(*case)  # warm-up
        best = math.inf
        for _ in range(repeat):
            t0 = time.perf_counter_ns()
            fn(*case)
            best = min(best, time.perf_counter_ns() - t0)
        per_call.append(best / 1000.0)
    return sorted(per_call)
