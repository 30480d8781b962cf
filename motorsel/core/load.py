"""The load at the load: process force, gravity on an incline, Coulomb and viscous friction, holding.

Pure: numpy only; SI floats or arrays in, float64 arrays out (broadcast).  For a linear mechanism the
quantities are forces [N] and the coordinate a travel [m]; for a rotary load torques [N m] and an angle.

Sign convention: positive = against the motion of the move (which goes forwards, speed >= 0).

* ``up`` = the move goes up the incline: gravity ``m g sin(incline)`` opposes it; ``down``: it aids it
  (negative).  ``incline`` = 0 is horizontal, ``pi/2`` vertical.
* Coulomb friction ``mu m g cos(incline)`` (or a given friction force) always opposes the motion.
* A process force (e.g. a cutting or pressing force) opposes the motion while the load moves; it is not
  assumed to act at rest.
* Viscous damping ``c v`` opposes the motion.

At rest after the move the load pushes back with gravity alone (``hold`` = ``+m g sin`` after an ``up`` move,
``-m g sin`` after a ``down`` move: toward the start / further on) and static friction (taken equal to the
Coulomb value) resists up to ``static_friction``; see :func:`holding_torque` for the motor side.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from motorsel.core.numerics import FloatArray

STANDARD_GRAVITY = 9.80665
"""[m/s^2]."""

DIRECTIONS: tuple[str, ...] = ("up", "down")


def _arr(x: ArrayLike) -> FloatArray:
    return np.asarray(x, dtype=np.float64)


def gravity_force(mass: ArrayLike, incline: ArrayLike, g: float = STANDARD_GRAVITY) -> FloatArray:
    """Gravity along the motion ``m g sin(incline)`` [N] (magnitude; positive for an upward move).

    Parameters
    ----------
    mass : float or array_like
        [kg].
    incline : float or array_like
        [rad], 0 = horizontal.
    g : float, optional
        [m/s^2].
    """
    return _arr(mass) * g * np.sin(_arr(incline))


def normal_force(mass: ArrayLike, incline: ArrayLike, g: float = STANDARD_GRAVITY) -> FloatArray:
    """Normal force on the guide ``m g |cos(incline)|`` [N]; exactly 0 on a vertical axis (``cos`` of the nearest
    float to ``pi / 2`` is 6e-17: "friction 5.40e-16 N" on a vertical lift)."""
    c = np.abs(np.cos(_arr(incline)))
    return _arr(mass) * g * np.where(c < 1e-15, 0.0, c)


def coulomb_friction(
    friction_coefficient: ArrayLike, mass: ArrayLike, incline: ArrayLike, g: float = STANDARD_GRAVITY
) -> FloatArray:
    """Coulomb friction force ``mu m g cos(incline)`` [N] (>= 0)."""
    return _arr(friction_coefficient) * normal_force(mass, incline, g)


@dataclass(frozen=True)
class LoadForces:
    """The load of one move direction, at the load (arrays of one shape; N or N m; positive opposes motion).

    Parameters
    ----------
    constant : ndarray
        Constant force while moving forwards: process + gravity along the motion + Coulomb friction.
    viscous : ndarray
        Viscous coefficient [N s/m or N m s/rad].
    hold : ndarray
        Force at rest after the move (gravity only), positive pushing back toward the start.
    static_friction : ndarray
        The friction available at rest to help holding (>= 0).
    """

    constant: FloatArray
    viscous: FloatArray
    hold: FloatArray
    static_friction: FloatArray


def load_forces(
    direction: str,
    gravity: ArrayLike = 0.0,
    friction: ArrayLike = 0.0,
    process: ArrayLike = 0.0,
    viscous: ArrayLike = 0.0,
) -> LoadForces:
    """The load of a move going ``direction`` (``"up"`` or ``"down"`` the incline).

    Parameters
    ----------
    direction : {"up", "down"}
        ``up``: gravity opposes the move; ``down``: it aids it.  (On a horizontal axis both are the same.)
    gravity : float or array_like
        Gravity along the incline, ``m g sin(incline)`` [N] (:func:`gravity_force`) or the gravity torque of an
        arm [N m]; >= 0.
    friction : float or array_like
        Coulomb friction force (:func:`coulomb_friction`) or torque; >= 0.
    process : float or array_like
        Process force or torque against the motion while moving.
    viscous : float or array_like
        Viscous coefficient [N s/m or N m s/rad], >= 0.

    Returns
    -------
    LoadForces
    """
    if direction not in DIRECTIONS:
        raise ValueError(f"unknown direction {direction!r}; expected one of {list(DIRECTIONS)}")
    sgn = 1.0 if direction == "up" else -1.0
    gr, fr, pr, vi = np.broadcast_arrays(*(_arr(a) for a in (gravity, friction, process, viscous)))
    return LoadForces(
        constant=pr + sgn * gr + fr,
        viscous=vi.astype(np.float64, copy=True),
        hold=sgn * gr,
        static_friction=fr.astype(np.float64, copy=True),
    )


def holding_torque(
    hold: ArrayLike,
    static_friction: ArrayLike,
    cumulative_ratio: ArrayLike,
    back_efficiency_product: ArrayLike,
    motor_friction: ArrayLike = 0.0,
) -> FloatArray:
    """Motor torque needed at rest to hold against the load's static force [N m] (>= 0).

    The net static force ``max(|hold| - static_friction, 0)`` back-drives the chain; holding it needs at the
    motor the back-driving torque ``F e_b,1 ... e_b,S / N`` (the least input torque that keeps a Coulomb stage
    at rest), less the motor's own friction; zero if any stage is self-locking (``e_b <= 0``).

    Parameters
    ----------
    hold : float or array_like
        Static load force at the load [N or N m] (sign irrelevant).
    static_friction : float or array_like
        Friction available at rest at the load [N or N m].
    cumulative_ratio : float or array_like
        Motor speed / load speed ``N`` [1 or rad/m].
    back_efficiency_product : float or array_like
        Product of the stages' back efficiencies, each clipped at 0 (``prod max(e_b, 0)``: any self-locking
        stage makes it 0).
    motor_friction : float or array_like, optional
        Motor Coulomb friction torque [N m].

    Returns
    -------
    ndarray
        [N m].
    """
    net = np.maximum(np.abs(_arr(hold)) - _arr(static_friction), 0.0)
    eb = _arr(back_efficiency_product)
    t = net * np.maximum(eb, 0.0) / _arr(cumulative_ratio)
    return np.maximum(t - _arr(motor_friction), 0.0)


def holding_stage_torque(hold: ArrayLike, static_friction: ArrayLike, cumulative_ratio: ArrayLike,
                         back_efficiency: ArrayLike) -> FloatArray:  # fmt: skip
    """The torque each stage transmits at its output while the motor holds the load at rest, ``(S, n)``
    [N m, or N at a linear last stage] (>= 0).

    The net static force ``F = max(|hold| - static_friction, 0)`` back-drives the stages downstream of stage
    ``j``, each passing back its back efficiency (as in :func:`holding_torque`): ``F prod_{i > j} max(e_b,i, 0)
    N_j / N_S`` (``cumulative_ratio`` ``N_j``: motor speed over stage ``j``'s output speed, ``(S, n)``;
    ``back_efficiency`` ``(S, n)``).  Zero downstream of nothing: a self-locking stage after ``j`` holds it.
    """
    nn = _arr(cumulative_ratio)
    eb = np.maximum(np.broadcast_to(_arr(back_efficiency), nn.shape), 0.0)
    net = np.maximum(np.abs(_arr(hold)) - _arr(static_friction), 0.0)
    after = np.ones(nn.shape)  # prod_{i > j} e_b,i
    for j in range(nn.shape[0] - 2, -1, -1):
        after[j] = after[j + 1] * eb[j + 1]
    return net * after * nn / nn[-1]


__all__ = [
    "DIRECTIONS",
    "STANDARD_GRAVITY",
    "LoadForces",
    "coulomb_friction",
    "gravity_force",
    "holding_stage_torque",
    "holding_torque",
    "load_forces",
    "normal_force",
]
