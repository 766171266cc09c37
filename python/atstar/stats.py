"""The statistics of runs and sweeps: the heading-change measures of a
commanded-heading series, and confidence intervals for sweep summaries
(Student-t for means, Wilson for rates; no SciPy needed at run time; tests
check them against SciPy)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from .frames import wrap

__all__ = ["heading_change_stats", "heading_changes_deg", "student_t_quantile", "student_t_interval",
           "wilson_interval"]


def heading_changes_deg(desired: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """|Δγ| per cycle in degrees: |wrap(diff)| of a commanded-heading series (radians, NaN where
    a cycle had none) over the cycles that have a heading."""
    g = np.asarray(desired, dtype=float)
    gv = g[np.isfinite(g)]
    out: npt.NDArray[np.float64] = np.degrees(np.abs(wrap(np.diff(gv)))) if len(gv) > 1 else np.zeros(0)
    return out


def heading_change_stats(desired: npt.ArrayLike, threshold_deg: float) -> dict[str, Any]:
    """The simulator's heading-change metrics of a commanded-heading series: max, mean and 95th
    percentile of [`heading_changes_deg()`][heading_changes_deg] (degrees, rounded to 1e-4) and the count above
    ``threshold_deg``; None where the series has fewer than two headings."""
    dg = heading_changes_deg(desired)

    def f(v: Any) -> float:
        return round(float(v), 4)

    return {
        "max_heading_change_deg": f(dg.max()) if len(dg) else None,
        "mean_heading_change_deg": f(dg.mean()) if len(dg) else None,
        "p95_heading_change_deg": f(np.percentile(dg, 95)) if len(dg) else None,
        "heading_changes_over_threshold": int((dg > threshold_deg).sum()) if len(dg) else None,
    }

# The 0.975 quantile of Student's t for 1..30 degrees of freedom.
_T975 = (12.706205, 4.302653, 3.182446, 2.776445, 2.570582, 2.446912, 2.364624, 2.306004, 2.262157, 2.228139,
         2.200985, 2.178813, 2.160369, 2.144787, 2.13145, 2.119905, 2.109816, 2.100922, 2.093024, 2.085963,
         2.079614, 2.073873, 2.068658, 2.063899, 2.059539, 2.055529, 2.051831, 2.048407, 2.04523, 2.042272)
_Z975 = 1.959963984540054


def student_t_quantile(df: int) -> float:
    """The 0.975 quantile of Student's t with ``df`` degrees of freedom (two-sided 95 %).

    Tabulated for df <= 30; beyond, the Cornish-Fisher expansion in 1/df
    (error below 1e-5 there).
    """
    if not isinstance(df, (int, np.integer)) or df < 1:
        raise ValueError(f"df: expected a whole number >= 1, got {df!r}")
    if df <= 30:
        return _T975[df - 1]
    z = _Z975
    return (z + (z**3 + z) / (4 * df) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * df**2)
            + (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / (384 * df**3))


def student_t_interval(values: Any) -> float:
    """Half-width of the 95 % confidence interval of the mean of ``values`` (at least two)."""
    v = np.asarray(values, dtype=float)
    if v.ndim != 1 or len(v) < 2:
        raise ValueError(f"values: expected at least two numbers, got {len(v)}")
    return float(student_t_quantile(len(v) - 1) * v.std(ddof=1) / math.sqrt(len(v)))


def wilson_interval(hits: int, n: int) -> tuple[float, float]:
    """The 95 % Wilson score interval ``(lo, hi)`` of a rate of ``hits`` in ``n`` trials."""
    if n < 1 or not 0 <= hits <= n:
        raise ValueError(f"hits, n: expected 0 <= hits <= n and n >= 1, got {hits}, {n}")
    z = _Z975
    p = hits / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))
