"""Independent reference for the voltage-mode move with winding inductance: the ODE integrated with ``solve_ivp``.

Written from the equations alone, not from the solver's closed forms (``motorsel.core.moves.inductive``):

    L di/dt = u - R i - k_e w,   J dw/dt = k_t i,   dx/dt = w,

plus the supply energy ``int u i dt`` and the copper loss ``int R i^2 dt`` as two more states.  The voltage is
``+U`` up to ``t_1``, ``-U`` up to ``t_2``, ``+U`` up to ``T``; each segment is integrated on its own (DOP853,
``rtol = 1e-12``, absolute tolerances ``1e-15`` of each state's scale), so the switches are integration end points.
Within a segment the zero crossings of ``i`` (the speed's extremes, the supply power's sign changes) and of
``di/dt`` (the current's extremes) are located as events; the supply energy between consecutive zeros of ``i``
keeps its sign and is booked as drawn or returned.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp


@dataclass
class Simulated:
    current: float  # i(T)
    speed: float  # w(T)
    distance: float  # x(T)
    peak_current: float
    peak_speed: float
    energy_drawn: float
    energy_returned: float
    copper_loss: float


def simulate(res: float, ind: float, kt: float, ke: float, inertia: float, volt: float, t1: float, t2: float,
             t_end: float, distance_scale: float = 1.0) -> Simulated:  # fmt: skip
    """Integrate the move (``ind > 0``); ``distance_scale`` sets the position's absolute tolerance."""
    i_scale, w_scale = volt / res, volt / ke
    e_scale = volt * volt / res * t_end
    atol = 1e-15 * np.array([i_scale, w_scale, distance_scale, e_scale, e_scale])
    y = np.zeros(5)
    peak_i, peak_w = 0.0, 0.0
    drawn, returned = 0.0, 0.0
    for u, ta, tb in ((volt, 0.0, t1), (-volt, t1, t2), (volt, t2, t_end)):
        if tb <= ta:
            continue

        def rhs(_t: float, s: np.ndarray, u: float = u) -> list[float]:
            i, w = s[0], s[1]
            return [(u - res * i - ke * w) / ind, kt * i / inertia, w, u * i, res * i * i]

        def zero_current(_t: float, s: np.ndarray) -> float:
            return s[0]

        def current_extreme(_t: float, s: np.ndarray, u: float = u) -> float:
            return u - res * s[0] - ke * s[1]

        sol = solve_ivp(rhs, (ta, tb), y, method="DOP853", rtol=1e-12, atol=atol,
                        events=(zero_current, current_extreme))  # fmt: skip
        if sol.status != 0:
            raise RuntimeError(sol.message)
        y_end = sol.y[:, -1]
        for s in sol.y_events[1]:
            peak_i = max(peak_i, abs(s[0]))
        crossings = [y, *sol.y_events[0], y_end]
        for s in crossings:
            peak_w = max(peak_w, s[1])
        for s0, s1 in itertools.pairwise(crossings):
            de = s1[3] - s0[3]
            if de >= 0.0:
                drawn += de
            else:
                returned -= de
        peak_i = max(peak_i, abs(y_end[0]))
        y = y_end
    return Simulated(current=y[0], speed=y[1], distance=y[2], peak_current=peak_i, peak_speed=peak_w,
                     energy_drawn=drawn, energy_returned=returned, copper_loss=y[4])  # fmt: skip
