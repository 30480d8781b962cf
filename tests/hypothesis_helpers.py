"""Hypothesis strategies that spread examples over every decade of a wide range.

``st.floats(lo, hi)`` on a range spanning many decades puts most examples in its top decade (measured:
253 of 300 draws of ``st.floats(1e-6, 1e6)`` were above 1e5, and 7 were below 0.1), so a property stated
for ``tau_s`` from 1e-6 to 1e6 was in practice tested near 1e6 only.  These strategies draw the decimal
exponent instead, and always include both end points.
"""

from __future__ import annotations

import math

from hypothesis import strategies as st


def log_floats(lo: float, hi: float) -> st.SearchStrategy[float]:
    """Floats in ``[lo, hi]`` (``0 < lo < hi``), log-uniform in spirit: every decade is reached."""
    a, b = math.log10(lo), math.log10(hi)
    inner = st.floats(a, b).map(lambda x: min(max(10.0**x, lo), hi))
    return st.one_of(st.sampled_from([lo, hi]), inner)


def eta_near_zero_and_one(lo: float = 1e-300) -> st.SearchStrategy[float]:
    """Inertia ratios in ``(0, 1)``: log-spread near 0 (down to ``lo``) and near 1 (``1 - eta`` down to 2.3e-16)."""
    near_one = log_floats(2.3e-16, 0.5).map(lambda ome: 1.0 - ome)
    return st.one_of(log_floats(lo, 0.5), near_one)
