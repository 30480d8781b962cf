"""Closed-form theory of Meier & Raider (1976): the time-optimal move of a linear speed-torque motor.

All functions are pure, take SI floats or numpy arrays and broadcast them; they return float64 arrays
(0-d for scalar input).  Equation numbers refer to the paper (``../shared/paper/``; see ``docs/paper.md``
for the symbol table and the errata found while checking it).

Symbols (paper -> code):

* ``N_ls`` load move distance [rad] -> ``distance``; ``T_s`` move time [s] -> ``move_time``;
  ``I_l`` load inertia [kg m^2] -> ``load_inertia``; ``I_m`` motor inertia [kg m^2] -> ``motor_inertia``;
* ``Q_mo`` stall torque [N m]; ``N_m_inf`` (dot) ultimate no-load speed [rad/s]; ``G`` gear ratio
  (motor angle / load angle);
* ``eta = G^2 I_m / (I_l + G^2 I_m)`` inertia ratio (Eq. 7); ``T_m`` motor time constant (Eq. 28);
  ``tau_s = T_s / T_m`` (Eq. 30); ``Gamma = eta tau_s / 2`` (Eq. 33); ``P_l`` load power (Eq. 31);
  ``P_m`` rated power (Eq. 29); ``psi_* = P_* / P_l`` normalised powers.

Every ``psi`` function accepts an optional ``one_minus_eta``: pass it when ``eta`` is close to 1 and
``1 - eta`` is known more accurately than by subtraction (e.g. ``I_l / (I_l + G^2 I_m)`` from
:func:`one_minus_eta_from_gear`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from motorsel.core.numerics import (
    FloatArray,
    arccosh_exp,
    expm1_minus_x_over_sq,
    expm1_over_x,
    ln_cosh_over_sq,
    tanh_over_x,
)


def _arr(x: ArrayLike) -> FloatArray:
    return np.asarray(x, dtype=np.float64)


def _ome(eta: FloatArray, one_minus_eta: ArrayLike | None) -> FloatArray:
    return 1.0 - eta if one_minus_eta is None else _arr(one_minus_eta)


# --------------------------------------------------------------------------------------------------
# Motor and load parameters (Eqs. 7, 28-31, 53)
# --------------------------------------------------------------------------------------------------


def load_power(distance: ArrayLike, load_inertia: ArrayLike, move_time: ArrayLike) -> FloatArray:
    """Load power ``P_l = 8 N_ls^2 I_l / T_s^3`` (Eq. 31).

    The peak power a constant-torque drive delivers to the load to make the move.

    Parameters
    ----------
    distance : float or array_like
        Move distance of the load ``N_ls`` [rad].
    load_inertia : float or array_like
        Load inertia ``I_l`` [kg m^2].
    move_time : float or array_like
        Move time ``T_s`` [s].

    Returns
    -------
    ndarray
        ``P_l`` [W].
    """
    t = _arr(move_time)
    return 8.0 * _arr(distance) ** 2 * _arr(load_inertia) / (t * t * t)


def motor_time_constant(motor_inertia: ArrayLike, no_load_speed: ArrayLike, stall_torque: ArrayLike) -> FloatArray:
    """Motor time constant ``T_m = I_m N_m_inf / Q_mo`` (Eq. 28).

    Parameters
    ----------
    motor_inertia : float or array_like
        Rotor inertia ``I_m`` [kg m^2] (plus anything rigidly on the motor shaft).
    no_load_speed : float or array_like
        Ultimate no-load speed ``N_m_inf`` [rad/s].
    stall_torque : float or array_like
        Stall torque ``Q_mo`` [N m].

    Returns
    -------
    ndarray
        ``T_m`` [s].
    """
    return _arr(motor_inertia) * _arr(no_load_speed) / _arr(stall_torque)


def rated_power(stall_torque: ArrayLike, no_load_speed: ArrayLike) -> FloatArray:
    """Rated (peak mechanical) power ``P_m = Q_mo N_m_inf / 4`` (Eq. 29).

    Parameters
    ----------
    stall_torque : float or array_like
        ``Q_mo`` [N m].
    no_load_speed : float or array_like
        ``N_m_inf`` [rad/s].

    Returns
    -------
    ndarray
        ``P_m`` [W].
    """
    return 0.25 * _arr(stall_torque) * _arr(no_load_speed)


def normalised_move_time(move_time: ArrayLike, time_constant: ArrayLike) -> FloatArray:
    """``tau_s = T_s / T_m`` (Eq. 30).

    Parameters
    ----------
    move_time : float or array_like
        ``T_s`` [s].
    time_constant : float or array_like
        ``T_m`` [s].

    Returns
    -------
    ndarray
        ``tau_s`` (dimensionless).
    """
    return _arr(move_time) / _arr(time_constant)


def eta_from_gear(gear_ratio: ArrayLike, motor_inertia: ArrayLike, load_inertia: ArrayLike) -> FloatArray:
    """Inertia ratio ``eta = G^2 I_m / (I_l + G^2 I_m)`` (Eq. 7).

    Parameters
    ----------
    gear_ratio : float or array_like
        ``G`` = motor angle / load angle (dimensionless, > 0).
    motor_inertia : float or array_like
        ``I_m`` [kg m^2].
    load_inertia : float or array_like
        ``I_l`` [kg m^2].

    Returns
    -------
    ndarray
        ``eta`` in (0, 1).
    """
    r = _arr(gear_ratio) ** 2 * _arr(motor_inertia)
    return r / (_arr(load_inertia) + r)


def one_minus_eta_from_gear(gear_ratio: ArrayLike, motor_inertia: ArrayLike, load_inertia: ArrayLike) -> FloatArray:
    """``1 - eta = I_l / (I_l + G^2 I_m)``, computed without the cancellation of ``1 - eta``.

    Parameters
    ----------
    gear_ratio : float or array_like
        ``G`` = motor angle / load angle (dimensionless, > 0).
    motor_inertia, load_inertia : float or array_like
        ``I_m`` and ``I_l`` [kg m^2].

    Returns
    -------
    ndarray
        ``1 - eta`` in (0, 1).
    """
    il = _arr(load_inertia)
    return il / (il + _arr(gear_ratio) ** 2 * _arr(motor_inertia))


def gear_from_eta(
    eta: ArrayLike, motor_inertia: ArrayLike, load_inertia: ArrayLike, one_minus_eta: ArrayLike | None = None
) -> FloatArray:
    """Gear ratio ``G = sqrt(eta / (1 - eta)) sqrt(I_l / I_m)`` that gives inertia ratio ``eta`` (Eq. 7).

    Parameters
    ----------
    eta : float or array_like
        Inertia ratio in (0, 1).
    motor_inertia, load_inertia : float or array_like
        ``I_m`` and ``I_l`` [kg m^2].
    one_minus_eta : float or array_like, optional
        ``1 - eta`` when known more accurately than by subtraction.

    Returns
    -------
    ndarray
        ``G`` (dimensionless).
    """
    e = _arr(eta)
    return np.sqrt(e / _ome(e, one_minus_eta)) * np.sqrt(_arr(load_inertia) / _arr(motor_inertia))


def load_no_load_speed(
    eta: ArrayLike,
    motor_inertia: ArrayLike,
    load_inertia: ArrayLike,
    motor_no_load_speed: ArrayLike,
    one_minus_eta: ArrayLike | None = None,
) -> FloatArray:
    """Ultimate no-load speed seen at the load, ``N_l_inf = N_m_inf / G`` (Eq. 53).

    ``N_l_inf = (1 - eta)^{1/2} eta^{-1/2} I_m^{1/2} I_l^{-1/2} N_m_inf``.

    Parameters
    ----------
    eta : float or array_like
        Inertia ratio in (0, 1).
    motor_inertia, load_inertia : float or array_like
        ``I_m`` and ``I_l`` [kg m^2].
    motor_no_load_speed : float or array_like
        ``N_m_inf`` [rad/s].
    one_minus_eta : float or array_like, optional
        ``1 - eta`` if known more accurately than by subtraction.

    Returns
    -------
    ndarray
        [rad/s] at the load shaft.
    """
    return _arr(motor_no_load_speed) / gear_from_eta(eta, motor_inertia, load_inertia, one_minus_eta)


def optimum_motor_inertia(
    load_inertia: ArrayLike, eta_op: ArrayLike, one_minus_eta: ArrayLike | None = None
) -> FloatArray:
    """Motor inertia that makes direct coupling (``G = 1``) optimal: ``I_m = I_l eta / (1 - eta)`` (Eq. 54).

    Parameters
    ----------
    load_inertia : float or array_like
        ``I_l`` [kg m^2].
    eta_op : float or array_like
        The optimum inertia ratio for the move's ``tau_s`` (see :mod:`motorsel.core.optimum`).

    Returns
    -------
    ndarray
        ``I_m_op`` [kg m^2].
    """
    e = _arr(eta_op)
    return _arr(load_inertia) * e / _ome(e, one_minus_eta)


# --------------------------------------------------------------------------------------------------
# The normalised move (Eqs. 10-27, 33-35)
# --------------------------------------------------------------------------------------------------


def gamma(eta: ArrayLike, tau_s: ArrayLike) -> FloatArray:
    """``Gamma = eta tau_s / 2`` (Eq. 33): the motor's damping of the move (dimensionless).

    Parameters
    ----------
    eta : float or array_like
        Inertia ratio in (0, 1).
    tau_s : float or array_like
        Normalised move time ``T_s / T_m`` (> 0).

    Returns
    -------
    ndarray
        ``Gamma`` (dimensionless).
    """
    return 0.5 * _arr(eta) * _arr(tau_s)


def delta_from_gamma(gamma_: ArrayLike) -> FloatArray:
    """``Delta = Gamma^2 / ln cosh Gamma`` (Eq. 26), the normalised drive; tends to 2 as ``Gamma -> 0``.

    Parameters
    ----------
    gamma_ : float or array_like
        ``Gamma = eta tau_s / 2`` (dimensionless, > 0).

    Returns
    -------
    ndarray
        Dimensionless, same shape as ``gamma_``.
    """
    return 1.0 / ln_cosh_over_sq(gamma_)


def delta(eta: ArrayLike, tau_s: ArrayLike) -> FloatArray:
    """``Delta`` as a function of ``eta`` and ``tau_s`` (Eq. 35).

    Parameters
    ----------
    eta : float or array_like
        Inertia ratio in (0, 1).
    tau_s : float or array_like
        Normalised move time ``T_s / T_m`` (> 0).

    Returns
    -------
    ndarray
        ``Delta`` (dimensionless).
    """
    return delta_from_gamma(gamma(eta, tau_s))


def speed_ratio_ultimate_to_average(gamma_: ArrayLike) -> FloatArray:
    """``Delta / Gamma = Gamma / ln cosh Gamma`` (Eqs. 23, 25, 34).

    The ratio of the ultimate (no-load) load speed to the average speed of the move, ``N_l_inf T_s / N_ls``.
    Tends to ``2 / Gamma`` for small ``Gamma`` and to 1 for large ``Gamma``.

    Parameters
    ----------
    gamma_ : float or array_like
        ``Gamma = eta tau_s / 2`` (dimensionless, > 0).

    Returns
    -------
    ndarray
        Dimensionless, same shape as ``gamma_``.
    """
    g = _arr(gamma_)
    return 1.0 / (g * ln_cosh_over_sq(g))


def reversal_time(gamma_: ArrayLike) -> FloatArray:
    """Normalised instant of torque reversal ``alpha_r = 1/2 + ln cosh(Gamma) / (2 Gamma)`` (Eq. 21).

    Lies in [1/2, 1): 1/2 for a constant-torque (triangular) move, approaching 1 for large ``Gamma``.

    Parameters
    ----------
    gamma_ : float or array_like
        ``Gamma = eta tau_s / 2`` (dimensionless, > 0).

    Returns
    -------
    ndarray
        Dimensionless, same shape as ``gamma_``.
    """
    g = _arr(gamma_)
    return 0.5 + 0.5 * g * ln_cosh_over_sq(g)


def reversal_velocity(gamma_: ArrayLike) -> FloatArray:
    """Normalised velocity at torque reversal ``nu_r' = Gamma tanh Gamma / ln cosh Gamma`` (Eq. 27).

    This is the peak of ``d nu / d alpha``; 2 for a triangular move, 1 for a rectangular one.

    Parameters
    ----------
    gamma_ : float or array_like
        ``Gamma = eta tau_s / 2`` (dimensionless, > 0).

    Returns
    -------
    ndarray
        Dimensionless, same shape as ``gamma_``.
    """
    g = _arr(gamma_)
    return tanh_over_x(g) / ln_cosh_over_sq(g)


def reversal_speed_ratio(gamma_: ArrayLike) -> FloatArray:
    """Motor speed at reversal over ultimate speed, ``N_mr / N_m_inf = tanh Gamma`` (Eq. 41).

    Parameters
    ----------
    gamma_ : float or array_like
        ``Gamma = eta tau_s / 2`` (dimensionless, > 0).

    Returns
    -------
    ndarray
        Dimensionless, same shape as ``gamma_``.
    """
    return np.tanh(_arr(gamma_))


def velocity_profile(alpha: ArrayLike, gamma_: ArrayLike) -> FloatArray:
    """Normalised velocity ``nu' = d nu / d alpha`` over the whole move (Eqs. 12 and 17/18).

    Parameters
    ----------
    alpha : float or array_like
        Normalised time ``T / T_s`` in [0, 1].
    gamma_ : float or array_like
        ``Gamma`` (broadcast against ``alpha``).

    Returns
    -------
    ndarray
        ``nu'`` (dimensionless): ``(Delta/Gamma)(1 - e^{-2 Gamma alpha})`` before reversal and
        ``(Delta/Gamma)(e^{2 Gamma (1 - alpha)} - 1)`` after it; written with ``expm1`` so that it stays
        exact for tiny ``Gamma`` (where it becomes the triangle ``4 alpha``, ``4 (1 - alpha)``).
    """
    a, g = np.broadcast_arrays(_arr(alpha), _arr(gamma_))
    q = ln_cosh_over_sq(g)
    ar = reversal_time(g)
    acc = 2.0 * a * expm1_over_x(-2.0 * g * a) / q
    b = np.maximum(1.0 - a, 0.0)
    dec = 2.0 * b * expm1_over_x(2.0 * g * np.minimum(b, 1.0 - ar)) / q
    return np.where(a <= ar, acc, dec)


def position_profile(alpha: ArrayLike, gamma_: ArrayLike) -> FloatArray:
    """Normalised position ``nu = N_l / N_ls`` over the whole move (Eqs. 14 and 19/20).

    Parameters
    ----------
    alpha : float or array_like
        Normalised time in [0, 1].
    gamma_ : float or array_like
        ``Gamma``.

    Returns
    -------
    ndarray
        ``nu``: 0 at ``alpha = 0``, exactly 1 at ``alpha = 1``.  Before reversal
        ``nu = (Delta/Gamma)(alpha - (1 - e^{-2 Gamma alpha}) / (2 Gamma))``; after it, one minus the distance
        still to go, ``(Delta/Gamma)((e^{2 Gamma beta} - 1) / (2 Gamma) - beta)`` with ``beta = 1 - alpha``.
    """
    a, g = np.broadcast_arrays(_arr(alpha), _arr(gamma_))
    q = ln_cosh_over_sq(g)
    ar = reversal_time(g)
    acc = 2.0 * a * a * expm1_minus_x_over_sq(-2.0 * g * a) / q
    b = np.maximum(1.0 - a, 0.0)
    bb = np.minimum(b, 1.0 - ar)
    dec = 1.0 - 2.0 * b * b * expm1_minus_x_over_sq(2.0 * g * bb) / q
    return np.where(a <= ar, acc, dec)


# --------------------------------------------------------------------------------------------------
# Normalised powers (Eqs. 32, 36, 39, 42, 46)
# --------------------------------------------------------------------------------------------------


def psi_m(eta: ArrayLike, tau_s: ArrayLike, one_minus_eta: ArrayLike | None = None) -> FloatArray:
    """Normalised rated motor power ``psi_m = P_m / P_l`` (Eq. 36).

    ``psi_m = Gamma^3 / (16 (1 - eta) ln^2 cosh Gamma)`` with ``Gamma = eta tau_s / 2``, evaluated as
    ``1 / (16 (1 - eta) Gamma q^2)`` with ``q = ln cosh Gamma / Gamma^2`` so that it neither overflows nor
    cancels.

    Parameters
    ----------
    eta : float or array_like
        Inertia ratio in (0, 1).
    tau_s : float or array_like
        Normalised move time ``T_s / T_m`` (> 0).
    one_minus_eta : float or array_like, optional
        ``1 - eta`` if known more accurately than by subtraction.

    Returns
    -------
    ndarray
        ``psi_m`` (dimensionless).
    """
    e = _arr(eta)
    g = gamma(e, tau_s)
    q = ln_cosh_over_sq(g)
    return 1.0 / (16.0 * _ome(e, one_minus_eta) * g * q * q)


def psi_io(eta: ArrayLike, tau_s: ArrayLike, one_minus_eta: ArrayLike | None = None) -> FloatArray:
    """Normalised input power at stall ``psi_io = 4 psi_m = P_io / P_l`` (Eqs. 38, 39).

    Parameters
    ----------
    eta : float or array_like
        Inertia ratio in (0, 1).
    tau_s : float or array_like
        Normalised move time ``T_s / T_m`` (> 0).
    one_minus_eta : float or array_like, optional
        ``1 - eta`` if known more accurately than by subtraction.

    Returns
    -------
    ndarray
        The normalised power (power / ``P_l``, dimensionless), broadcast shape of the inputs.
    """
    return 4.0 * psi_m(eta, tau_s, one_minus_eta)


def psi_ir(eta: ArrayLike, tau_s: ArrayLike, one_minus_eta: ArrayLike | None = None) -> FloatArray:
    """Normalised peak input power, drawn just after torque reversal (Eq. 42).

    ``psi_ir = psi_io (1 + tanh Gamma)``: between ``psi_io`` and ``2 psi_io``.

    Parameters
    ----------
    eta : float or array_like
        Inertia ratio in (0, 1).
    tau_s : float or array_like
        Normalised move time ``T_s / T_m`` (> 0).
    one_minus_eta : float or array_like, optional
        ``1 - eta`` if known more accurately than by subtraction.

    Returns
    -------
    ndarray
        The normalised power (power / ``P_l``, dimensionless), broadcast shape of the inputs.
    """
    g = gamma(eta, tau_s)
    return psi_io(eta, tau_s, one_minus_eta) * (1.0 + np.tanh(g))


def psi_iav(eta: ArrayLike, tau_s: ArrayLike, one_minus_eta: ArrayLike | None = None) -> FloatArray:
    """Normalised average input power over the move (Eqs. 45, 46).

    ``psi_iav = psi_io tanh(Gamma) / Gamma = Gamma^2 tanh Gamma / (4 (1 - eta) ln^2 cosh Gamma)``.
    With no losses but ``i^2 R`` this is also the motor's average dissipation (the kinetic energy is
    returned to zero at the end of the move).

    Parameters
    ----------
    eta : float or array_like
        Inertia ratio in (0, 1).
    tau_s : float or array_like
        Normalised move time ``T_s / T_m`` (> 0).
    one_minus_eta : float or array_like, optional
        ``1 - eta`` if known more accurately than by subtraction.

    Returns
    -------
    ndarray
        The normalised power (power / ``P_l``, dimensionless), broadcast shape of the inputs.
    """
    g = gamma(eta, tau_s)
    return psi_io(eta, tau_s, one_minus_eta) * tanh_over_x(g)


PSI_FUNCTIONS = {"rated": psi_io, "peak": psi_ir, "average": psi_iav}
"""The power each optimisation minimises: ``rated`` -> ``psi_io`` (hence ``psi_m``), ``peak`` ->
``psi_ir``, ``average`` -> ``psi_iav``."""


def psi(objective: str, eta: ArrayLike, tau_s: ArrayLike, one_minus_eta: ArrayLike | None = None) -> FloatArray:
    """The normalised power minimised by ``objective`` (``"rated"``, ``"peak"`` or ``"average"``).

    Parameters
    ----------
    objective : {"rated", "peak", "average"}
        ``rated`` -> ``psi_io``, ``peak`` -> ``psi_ir``, ``average`` -> ``psi_iav``.
    eta, tau_s, one_minus_eta
        As for :func:`psi_m`.

    Returns
    -------
    ndarray
        The normalised power (dimensionless).
    """
    try:
        fn = PSI_FUNCTIONS[objective]
    except KeyError:
        raise ValueError(f"unknown objective {objective!r}; expected one of {sorted(PSI_FUNCTIONS)}") from None
    return fn(eta, tau_s, one_minus_eta)


# --------------------------------------------------------------------------------------------------
# Moves in general (Eqs. 50-53)
# --------------------------------------------------------------------------------------------------


def distance_in_time(
    move_time: ArrayLike, eta: ArrayLike, time_constant: ArrayLike, load_no_load_speed_: ArrayLike
) -> FloatArray:
    """Distance a bang-bang move covers in ``T_s``: ``N_ls = N_l_inf (2 T_m / eta) ln cosh(eta T_s / 2 T_m)``.

    Eq. 51.  Parameters: ``move_time`` ``T_s`` [s]; ``eta`` the system's inertia ratio; ``time_constant``
    ``T_m`` [s]; ``load_no_load_speed_`` ``N_l_inf = N_m_inf / G`` [rad/s].

    Returns
    -------
    ndarray
        ``N_ls`` [rad] at the load.
    """
    e = _arr(eta)
    tm = _arr(time_constant)
    g = 0.5 * e * _arr(move_time) / tm
    # (2 T_m / eta) ln cosh(G) = T_s * G * q(G)  with q = ln cosh G / G^2: stable for tiny G.
    return _arr(load_no_load_speed_) * _arr(move_time) * g * ln_cosh_over_sq(g)


def time_for_distance(
    distance: ArrayLike, eta: ArrayLike, time_constant: ArrayLike, load_no_load_speed_: ArrayLike
) -> FloatArray:
    """Shortest move time for a distance: ``T_s = (2 T_m / eta) arccosh exp(eta N_ls / (2 T_m N_l_inf))``.

    Eq. 52 (the inverse of :func:`distance_in_time`).  ``distance`` ``N_ls`` [rad]; other parameters as
    for :func:`distance_in_time`.

    Parameters
    ----------
    distance : float or array_like
        Load distance ``N_ls`` [rad].
    eta : float or array_like
        Inertia ratio in (0, 1).
    time_constant : float or array_like
        ``T_m`` [s].
    load_no_load_speed_ : float or array_like
        ``N_l_inf = N_m_inf / G`` [rad/s].

    Returns
    -------
    ndarray
        ``T_s`` [s].
    """
    e = _arr(eta)
    tm = _arr(time_constant)
    x = 0.5 * e * _arr(distance) / (tm * _arr(load_no_load_speed_))
    return 2.0 * tm / e * arccosh_exp(x)


# --------------------------------------------------------------------------------------------------
# Series resistance (Table 2, Eq. 55)
# --------------------------------------------------------------------------------------------------


def with_series_resistance(
    rho: ArrayLike, time_constant: ArrayLike, tau_s: ArrayLike, rated_power_: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Starred parameters of a motor with series resistance ``R_e = rho R_m`` (Table 2).

    The supply voltage is raised by ``(1 + rho)`` so that the stall current (and torque) is unchanged;
    the no-load speed rises by ``(1 + rho)``.

    Parameters
    ----------
    rho : float or array_like
        ``R_e / R_m`` (>= 0).
    time_constant : float or array_like
        ``T_m`` [s].
    tau_s : float or array_like
        ``T_s / T_m``.
    rated_power_ : float or array_like
        ``P_m`` [W].

    Returns
    -------
    (T_m_star, tau_s_star, P_m_star) : tuple of ndarray
        ``T_m (1 + rho)`` [s], ``tau_s / (1 + rho)``, ``P_m (1 + rho)`` [W].
    """
    k = 1.0 + _arr(rho)
    return _arr(time_constant) * k, _arr(tau_s) / k, _arr(rated_power_) * k


def motor_dissipation_share(rho: ArrayLike) -> FloatArray:
    """Share of the supply's input power dissipated in the motor with series resistance: ``1 / (1 + rho)``.

    Parameters
    ----------
    rho : float or array_like
        ``R_e / R_m`` (>= 0).

    Returns
    -------
    ndarray
        Dimensionless share in (0, 1].
    """
    return 1.0 / (1.0 + _arr(rho))


def rated_power_with_series(psi_io_star: ArrayLike, load_power_: ArrayLike, rho: ArrayLike) -> FloatArray:
    """Rated power the motor itself needs (without its resistor): ``psi_io* P_l / (4 (1 + rho))``.

    Parameters
    ----------
    psi_io_star : float or array_like
        ``psi_io`` evaluated at ``tau_s* = tau_s / (1 + rho)``.
    load_power_ : float or array_like
        ``P_l`` [W].
    rho : float or array_like
        ``R_e / R_m``.

    Returns
    -------
    ndarray
        [W].
    """
    return _arr(psi_io_star) * _arr(load_power_) / (4.0 * (1.0 + _arr(rho)))


__all__ = [
    "PSI_FUNCTIONS",
    "delta",
    "delta_from_gamma",
    "distance_in_time",
    "eta_from_gear",
    "gamma",
    "gear_from_eta",
    "load_no_load_speed",
    "load_power",
    "motor_dissipation_share",
    "motor_time_constant",
    "normalised_move_time",
    "one_minus_eta_from_gear",
    "optimum_motor_inertia",
    "position_profile",
    "psi",
    "psi_iav",
    "psi_io",
    "psi_ir",
    "psi_m",
    "rated_power",
    "rated_power_with_series",
    "reversal_speed_ratio",
    "reversal_time",
    "reversal_velocity",
    "speed_ratio_ultimate_to_average",
    "time_for_distance",
    "velocity_profile",
    "with_series_resistance",
]
