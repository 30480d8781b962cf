"""The closed forms against a numerical integration of the motor's differential equation (scipy solve_ivp).

A permanent-magnet DC motor with a linear speed-torque line: voltage ``u = +-V``, resistance ``R``,
torque constant ``k_t`` (= back-emf constant, SI), rotor inertia ``I_m``; so stall torque
``Q_mo = k_t V / R`` and no-load speed ``N_m_inf = V / k_t``.  Through a gear ``G`` (motor angle / load
angle) it drives a load inertia ``I_l``.  Referred to the load shaft, with the motor speed ``G w``:

    (I_l + G^2 I_m) dw/dt = G k_t (u - k_t G w) / R,        supply power = u (u - k_t G w) / R.

The move: ``+V`` from rest until the reversal instant ``t_r``, then ``-V`` until the load stops (a terminal
event on ``w = 0``).  ``t_r`` is found by root finding (brentq) on the simulated stopping point so that the
load stops exactly at the target ``N_ls``.  Nothing from ``motorsel`` is used to simulate; the closed forms
are then compared with what the simulation measured: the move time (Eq. 52), the reversal instant
(Eq. 21), the peak speed (Eq. 41), the average input power (Eq. 46), the supply power just after reversal
(Eq. 42), the stall input (Eq. 39) and the normalised profiles (Eqs. 12-19).

This is also the check of the paper's Eq. 3: as printed it has ``Q_mo`` without the gear factor ``G``; the
simulation with ``G Q_mo`` (torque multiplied by the gear) reproduces Eqs. 9-11 and everything after them,
the literal Eq. 3 does not (``test_printed_eq3_without_gear_factor_is_wrong``).

Integrator: DOP853 with rtol 1e-12 (absolute tolerances scaled to each state); agreement achieved is
recorded in ``docs/validation.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from motorsel.core import theory

RTOL = 1e-12
CHECK_TOL = 1e-9  # what the comparisons assert (the integration agrees to ~1e-11 and better)

# The motor: 24 V, 2 ohm, k_t = 0.05 N m / A, rotor 2e-5 kg m^2; gear 10 onto a 3e-3 kg m^2 load.
V, R, KT, IM = 24.0, 2.0, 0.05, 2.0e-5
QMO, NMINF = KT * V / R, V / KT  # 0.6 N m, 480 rad/s
TM = IM * NMINF / QMO  # 0.016 s
GEAR, IL = 10.0, 3.0e-3
ETA = GEAR**2 * IM / (IL + GEAR**2 * IM)  # 0.4
NLINF = NMINF / GEAR  # ultimate speed at the load, rad/s


@dataclass
class Move:
    distance: float  # N_ls [rad]
    t_r: float  # reversal instant [s]
    t_s: float  # move time [s]
    w_r: float  # load speed at reversal [rad/s]
    energy: float  # supply energy over the move [J]


def _rhs(u: float, gear: float, with_gear_on_torque: bool = True):
    inertia = IL + gear**2 * IM
    tq_gear = gear if with_gear_on_torque else 1.0

    def f(_t: float, y: np.ndarray) -> list[float]:
        i = (u - KT * gear * y[1]) / R  # armature current
        return [y[1], tq_gear * KT * i / inertia, u * i]

    return f


def _stopped(_t: float, y: np.ndarray) -> float:
    return y[1]


_stopped.terminal = True  # type: ignore[attr-defined]
_stopped.direction = -1  # type: ignore[attr-defined]


def _simulate(t_r: float, scale: tuple[float, float, float], gear: float, with_gear: bool):
    atol = [RTOL * s for s in scale]
    acc = solve_ivp(
        _rhs(V, gear, with_gear),
        (0.0, t_r),
        [0.0, 0.0, 0.0],
        method="DOP853",
        rtol=RTOL,
        atol=atol,
    )
    assert acc.success
    y_r = acc.y[:, -1]
    # deceleration can never last longer than the acceleration time scale allows; 10 t_r + 10 T_m is ample
    dec = solve_ivp(
        _rhs(-V, gear, with_gear),
        (t_r, 10.0 * t_r + 20.0 * TM),
        y_r,
        method="DOP853",
        rtol=RTOL,
        atol=atol,
        events=_stopped,
    )
    assert dec.success and dec.t_events[0].size == 1, "the load did not stop"
    return acc, dec, y_r


def simulate_move(distance: float, gear: float = GEAR, with_gear: bool = True) -> Move:
    """Bang-bang move of ``distance`` [rad]; the reversal instant found by brentq on the stopping point."""
    inertia = IL + gear**2 * IM
    # scales of the states for the absolute tolerances (order-of-magnitude only)
    w_scale = max(NMINF / gear * 1e-3, distance / TM)
    scale = (distance, w_scale, 0.5 * inertia * w_scale**2 + V * V / R * TM)

    def miss(t_r: float) -> float:
        _acc, dec, _ = _simulate(t_r, scale, gear, with_gear)
        return float(dec.y_events[0][0][0]) - distance

    hi = 1e-9
    while miss(hi) < 0.0:
        hi *= 2.0
    t_r = brentq(miss, 0.5 * hi, hi, xtol=1e-300, rtol=1e-15, maxiter=200)
    _acc, dec, y_r = _simulate(t_r, scale, gear, with_gear)
    return Move(
        distance=distance,
        t_r=t_r,
        t_s=float(dec.t_events[0][0]),
        w_r=float(y_r[1]),
        energy=float(dec.y_events[0][0][2]),
    )


TARGET_GAMMAS = [1e-3, 0.05, 0.5, 1.8122, 5.0, 50.0]


def _distance_for(gamma_target: float) -> float:
    """A distance whose move has roughly the target Gamma (Eq. 51 by hand; exactness is not needed)."""
    return NLINF * 2.0 * TM / ETA * (math.log(math.cosh(gamma_target)) if gamma_target < 300 else gamma_target)


@pytest.fixture(scope="module", params=TARGET_GAMMAS, ids=[f"Gamma~{g:g}" for g in TARGET_GAMMAS])
def move(request: pytest.FixtureRequest) -> Move:
    return simulate_move(_distance_for(request.param))


def comparisons(m: Move) -> dict[str, tuple[float, float]]:
    """(simulated, closed form) pairs for one move."""
    tau_s = m.t_s / TM
    gam = float(theory.gamma(ETA, tau_s))
    p_l = float(theory.load_power(m.distance, IL, m.t_s))
    return {
        "move time T_s (Eq. 52)": (m.t_s, float(theory.time_for_distance(m.distance, ETA, TM, NLINF))),
        "distance N_ls (Eq. 51)": (m.distance, float(theory.distance_in_time(m.t_s, ETA, TM, NLINF))),
        "reversal alpha_r (Eq. 21)": (m.t_r / m.t_s, float(theory.reversal_time(gam))),
        "peak speed / N_l_inf (Eq. 41)": (m.w_r / NLINF, float(theory.reversal_speed_ratio(gam))),
        "peak velocity nu_r' (Eq. 27)": (m.w_r * m.t_s / m.distance, float(theory.reversal_velocity(gam))),
        "psi_iav = E / T_s / P_l (Eq. 46)": (m.energy / m.t_s / p_l, float(theory.psi_iav(ETA, tau_s))),
        "psi_ir = P(t_r+) / P_l (Eq. 42)": (V * (V + KT * GEAR * m.w_r) / R / p_l, float(theory.psi_ir(ETA, tau_s))),
        "psi_io = V^2 / R / P_l (Eq. 39)": (V * V / R / p_l, float(theory.psi_io(ETA, tau_s))),
        "psi_m = P_m / P_l (Eq. 36)": (float(theory.rated_power(QMO, NMINF)) / p_l, float(theory.psi_m(ETA, tau_s))),
        # Eqs. 10 and 11 from the physical parameters, against Gamma (Eq. 33) and Delta (Eq. 26/35)
        "Gamma (Eq. 10)": (0.5 * QMO / IM * ETA * m.t_s / NMINF, gam),
        "Delta (Eq. 11)": (
            0.5 * QMO / math.sqrt(IM) * math.sqrt(ETA * (1 - ETA)) * m.t_s**2 / math.sqrt(IL) / m.distance,
            float(theory.delta(ETA, tau_s)),
        ),
    }


def test_closed_forms_match_the_integrated_motor(move: Move) -> None:
    bad = {}
    for what, (sim, closed) in comparisons(move).items():
        err = abs(sim - closed) / abs(closed)
        if not err < CHECK_TOL:
            bad[what] = (sim, closed, err)
    assert not bad, bad


def state_at(m: Move, t: float) -> np.ndarray:
    """``[angle, speed, energy]`` at time ``t`` by integrating up to ``t`` (an end point, not an interpolant)."""
    w_scale = max(NLINF * 1e-3, m.distance / TM)
    atol = [RTOL * m.distance, RTOL * w_scale, RTOL * V * V / R * m.t_s]
    kw = {"method": "DOP853", "rtol": RTOL, "atol": atol}
    if t <= m.t_r:
        return solve_ivp(_rhs(V, GEAR), (0.0, t), [0.0, 0.0, 0.0], **kw).y[:, -1]
    y_r = solve_ivp(_rhs(V, GEAR), (0.0, m.t_r), [0.0, 0.0, 0.0], **kw).y[:, -1]
    return solve_ivp(_rhs(-V, GEAR), (m.t_r, t), y_r, **kw).y[:, -1]


PROFILE_ALPHAS = [0.01, 0.1, 0.25, 0.4, 0.5, 0.6, 0.75, 0.9, 0.97, 0.999]


def profile_errors(m: Move) -> tuple[float, float]:
    tau_s = m.t_s / TM
    gam = float(theory.gamma(ETA, tau_s))
    worst_nu = worst_nup = 0.0
    for a in PROFILE_ALPHAS:
        y = state_at(m, a * m.t_s)
        nu_sim, nup_sim = y[0] / m.distance, y[1] * m.t_s / m.distance
        nu, nup = float(theory.position_profile(a, gam)), float(theory.velocity_profile(a, gam))
        # absolute, on the scale of each profile (position 1, velocity nu_r' >= 1)
        worst_nu = max(worst_nu, abs(nu_sim - nu))
        worst_nup = max(worst_nup, abs(nup_sim - nup) / max(1.0, abs(nup)))
    return worst_nu, worst_nup


def test_profiles_match_the_integrated_motor(move: Move) -> None:
    worst_nu, worst_nup = profile_errors(move)
    assert worst_nu < CHECK_TOL
    assert worst_nup < CHECK_TOL


def test_gamma_range_is_covered() -> None:
    gams = [float(theory.gamma(ETA, simulate_move(_distance_for(g)).t_s / TM)) for g in (1e-3, 50.0)]
    assert gams[0] == pytest.approx(1e-3, rel=1e-6)
    assert gams[1] == pytest.approx(50.0, rel=1e-3)


def test_printed_eq3_without_gear_factor_is_wrong() -> None:
    """Eq. 3 as printed, ``(I_l + G^2 I_m) N_l'' = Q_mo (1 - N_l' G / N_m_inf)``, lacks the factor G on the torque.

    Simulated literally (torque not multiplied by G) the move takes far longer than Eq. 52 says; with the
    factor the two agree to 1e-9 (the test above).  For G = 1 the two readings coincide.
    """
    d = _distance_for(1.0)
    literal = simulate_move(d, with_gear=False)
    closed = float(theory.time_for_distance(d, ETA, TM, NLINF))
    assert literal.t_s / closed > 1.5  # G = 10: a different move altogether
    unit_gear = simulate_move(d, gear=1.0, with_gear=False)
    eta1 = IM / (IL + IM)
    closed1 = float(theory.time_for_distance(d, eta1, TM, NMINF))
    assert unit_gear.t_s == pytest.approx(closed1, rel=CHECK_TOL)


if __name__ == "__main__":
    for g in TARGET_GAMMAS:
        m = simulate_move(_distance_for(g))
        worst = max(abs(s - c) / abs(c) for s, c in comparisons(m).values())
        gam = float(theory.gamma(ETA, m.t_s / TM))
        print(f"Gamma = {gam:10.5g}: worst relative difference simulation vs closed forms {worst:.1e}")
        for what, (s, c) in comparisons(m).items():
            print(f"    {what:34s} sim {s:.15g}  closed {c:.15g}  rel {abs(s - c) / abs(c):.1e}")
        print(
            "    profiles: max |nu_sim - nu| = {:.1e}, max |nu'_sim - nu'| / max(1, nu') = {:.1e}".format(
                *profile_errors(m)
            )
        )
