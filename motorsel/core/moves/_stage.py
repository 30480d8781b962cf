"""The square integral of each stage's output torque over a phase (private helper of
:mod:`motorsel.core.moves.bangbang`): what the RMS torque a gearhead transmits over a cycle is made of.

In a segment of :mod:`._phase` the torque stage ``j`` delivers is ``N_j (p_j + q_j w)``, affine in the motor
speed (``Phase.p``, ``Phase.q``), so ``int T_j^2 dt = N_j^2 (p_j^2 t + 2 p_j q_j int w dt + q_j^2 int w^2 dt)``
with the segment's closed-form moments (:func:`._moments.seg_txw2`).  Pure numpy; SI.
"""

from __future__ import annotations

import numpy as np

from motorsel.core.moves import _phase as ph
from motorsel.core.moves._moments import seg_txw2
from motorsel.core.numerics import FloatArray


def stage_square_to(phase: ph.Phase, w: FloatArray, nn: FloatArray, lgap: FloatArray | None = None) -> FloatArray:
    """``(S, n)``: ``int T_j^2 dt`` [N^2 m^2 s, or N^2 s] of each stage's output torque over the phase from speed
    0 to ``w`` (``nn``: ``(S, n)`` the stages' cumulative ratios; ``lgap`` as for :func:`._phase.eval_tx`)."""
    out = np.zeros(nn.shape)
    for i in range(phase.alpha.shape[0]):
        wa, wb, lo = ph._span(phase, i, w, lgap)
        t, x, w2, _, _, _ = seg_txw2(phase.s, phase.alpha[i], phase.beta[i], wa, wb, lo)
        p, q = phase.p[i], phase.q[i]
        with np.errstate(invalid="ignore", over="ignore"):
            out += p * p * t + 2.0 * p * q * x + q * q * w2
    return out * nn * nn


__all__ = ["stage_square_to"]
