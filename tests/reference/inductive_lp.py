"""Independent reference for the least voltage of the move with winding inductance: a direct optimisation.

The voltage is taken piecewise constant on ``N`` equal intervals of the move (any values in ``[-U, U]``, no
switch structure assumed) and the least ``U`` that brings the state from rest to ``i = w = 0``, ``x = D`` at ``T``
is a linear programme.  The discretisation is exact (the zero-order-hold transition matrices of the linear ODE
``L di/dt = u - R i - k_e w``, ``J dw/dt = k_t i``, ``dx/dt = w``, by ``scipy.linalg.expm``), so every control the
programme considers is admissible: its optimum lies at or above the true least voltage and tends to it as ``N``
grows.  A solver's voltage below it would not reach the target; one above it by more than the discretisation
error is not the least.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm
from scipy.optimize import linprog


def least_voltage(res: float, ind: float, kt: float, ke: float, inertia: float, distance: float, t_end: float,
                  n: int = 2000, widths: np.ndarray | None = None) -> tuple[float, np.ndarray]:  # fmt: skip
    """``(U, u)``: the least voltage and the optimal control (``n`` interval values) of the discretised move.

    ``widths``: optional interval lengths (summing to ``t_end``; ``n`` is then their number), e.g. fine where a long
    move's switches are, within a few time constants of its end."""
    a = np.array([[-res / ind, -ke / ind, 0.0], [kt / inertia, 0.0, 0.0], [0.0, 1.0, 0.0]])
    aug = np.zeros((4, 4))
    aug[:3, :3] = a
    aug[0, 3] = 1.0 / ind
    if widths is None:
        widths = np.full(n, t_end / n)
    n = len(widths)
    cols = np.empty((3, n))
    carry = np.eye(3)  # the transition from the end of interval j to the end of the move
    for j in range(n - 1, -1, -1):  # the final state's response to u_j
        m = expm(aug * widths[j])
        cols[:, j] = carry @ m[:3, 3]
        carry = carry @ m[:3, :3]
    target = np.array([0.0, 0.0, distance])
    scale = np.max(np.abs(cols), axis=1)
    a_eq = np.hstack([cols / scale[:, None], np.zeros((3, 1))])
    b_eq = target / scale
    # variables u_0..u_{n-1}, U: minimise U subject to -U <= u_j <= U
    eye = np.eye(n)
    a_ub = np.vstack([np.hstack([eye, -np.ones((n, 1))]), np.hstack([-eye, -np.ones((n, 1))])])
    c = np.zeros(n + 1)
    c[-1] = 1.0
    tol = {"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10}
    sol = linprog(c, A_ub=a_ub, b_ub=np.zeros(2 * n), A_eq=a_eq, b_eq=b_eq, bounds=[(None, None)] * (n + 1),
                  method="highs", options=tol)  # fmt: skip
    if sol.status != 0:
        raise RuntimeError(sol.message)
    return float(sol.x[-1]), sol.x[:-1]
