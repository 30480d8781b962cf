"""The candidates of a catalogue for a move: every motor with each coupling, as per-candidate arrays.

:func:`build` lays out the candidates (the free ``"gear"`` one per motor, one ``"gearhead"`` per compatible
pair, one ``"direct"`` per motor, each block present only if its kind is in ``MoveSpec.kinds``), picks the
datasheet values each needs, marks the checks whose data the catalogue lacks (``unchecked`` bits) and the
rows whose physics data is unusable (``valid``), and computes the move-independent limits.  Both engines
(the paper's closed forms in :mod:`motorsel.core.engine_kernel` and the real-axis one in
:mod:`motorsel.core.engine_axis`) start from it.

Pure: numpy and :mod:`motorsel.core` only; SI.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from motorsel.core import ratings
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.core.limits import Candidates
from motorsel.core.numerics import FloatArray
from motorsel.core.spec import (
    AMBIENT_DERATING,
    COUPLINGS,
    GEARHEAD_CONTINUOUS,
    GEARHEAD_INERTIA,
    GEARHEAD_SPEED,
    GEARHEAD_TORQUE,
    INDUCTANCE,
    INDUCTANCE_NEGLECTED,
    INDUCTANCE_SHARE,
    INDUCTANCE_SOLVE_SHARE,
    SPEED,
    THERMAL,
    WINDING,
    MoveSpec,
    uses_paper_engine,
)

GEAR, GEARHEAD, DIRECT = (COUPLINGS.index(k) for k in ("gear", "gearhead", "direct"))


@dataclass(frozen=True)
class Built:
    """The candidates of :func:`build` (arrays of length ``N``)."""

    motor_index: np.ndarray  # int64, into CatalogArrays.motors
    pair_index: np.ndarray  # int64, into CatalogArrays.pairs; -1 unless a gearhead
    coupling: np.ndarray  # int8, index into COUPLINGS
    valid: np.ndarray  # bool: usable physics data
    unchecked: np.ndarray  # uint32 bits
    params: Candidates  # harmless values (1.0) where not valid
    mass: FloatArray  # motor (+ gearhead) [kg], nan unknown
    price: FloatArray  # motor price, nan unknown and for gearhead candidates
    flagged: np.ndarray  # bool
    no_load_current: FloatArray  # [A], nan unknown
    gear_efficiency: FloatArray  # catalogue gearhead efficiency, nan unknown; 1 for gear / direct
    rated_power: FloatArray  # the datasheet's P_m = Q_25 N_0 / 4 [W] at 25 degC (the "rated" objective's key)

    def take(self, idx: np.ndarray) -> Built:
        """The candidates ``idx`` alone."""
        return Built(**{k: (v.take(idx) if k == "params" else v[idx]) for k, v in self.__dict__.items()})


def _positive(x: FloatArray) -> np.ndarray:
    return np.isfinite(x) & (x > 0.0)


def rescaled(built: Built, scale: FloatArray, move: MoveSpec) -> Built:
    """``built`` (made by :func:`build` at some resistance factors) with every winding's resistance ``scale``
    times its own, as :func:`build` at the factors times ``scale`` makes them: ``R`` and the continuous limit
    on the dissipation ``I_cont^2 R`` grow by ``scale``, the stall torque ``k_t V_n / R`` falls by it, an
    absolute series resistance keeps its ohms (``rho = R_e / R``); which candidates are solved with the
    inductance stays as ``built`` has it (the selection is made once, for the move)."""
    p = built.params
    s = np.asarray(scale, dtype=np.float64)
    rho_in = p.rho_input / s if move.series_resistance == "ohm" else p.rho_input
    params = dataclasses.replace(p, resistance=p.resistance * s, stall_torque=p.stall_torque / s,
                                 dissipation_limit=p.dissipation_limit * s, rho_input=rho_in)  # fmt: skip
    return dataclasses.replace(built, params=params)


def build(move: MoveSpec, catalog: CatalogArrays, resistance_factor: FloatArray | None = None,
          subset: np.ndarray | None = None, series_ratio: FloatArray | None = None) -> Built:  # fmt: skip
    """Every candidate of ``catalog`` for ``move`` (see the module docstring); with ``subset`` (indices into
    that layout) those alone.  ``series_ratio`` (one per candidate of the layout, with ``series_resistance =
    "rho"``): each candidate's own ``rho = R_e / R_m`` instead of the move's ``series_value`` (a sweep over
    ``rho`` in one evaluation).

    ``resistance_factor`` (one per candidate, default 1): the winding resistance the move is solved at over
    ``R_25`` (a warm winding, :func:`motorsel.core.ratings.winding_factor`).  The candidate's motor is then
    the datasheet's with ``R = f R_25`` and the stall torque ``k_t V_n / R`` (the same ``k_t``, ``k_e`` and
    no-load speed), an absolute series resistance is that many ohms (``rho = R_e / R``), and the continuous
    limit on the dissipation is ``I_cont^2 R`` (still ``I_rms <= I_cont``)."""
    m, pr = catalog.motors, catalog.pairs
    n_m, n_p = len(m), len(pr)
    mi_parts, pi_parts, code_parts = [], [], []
    for code, kind in enumerate(COUPLINGS):
        if kind not in move.kinds:
            continue
        if kind == "gearhead":
            mi_parts.append(np.asarray(pr.motor_index, dtype=np.int64))
            pi_parts.append(np.arange(n_p, dtype=np.int64))
            code_parts.append(np.full(n_p, code, dtype=np.int8))
        else:
            mi_parts.append(np.arange(n_m, dtype=np.int64))
            pi_parts.append(np.full(n_m, -1, dtype=np.int64))
            code_parts.append(np.full(n_m, code, dtype=np.int8))
    mi = np.concatenate(mi_parts)
    pi = np.concatenate(pi_parts)
    code = np.concatenate(code_parts)
    n = mi.shape[0]
    is_gh = code == GEARHEAD
    gh = np.where(is_gh, pi, 0)
    f64 = np.float64

    def motor(a: np.ndarray) -> FloatArray:
        return np.asarray(a, dtype=f64)[mi] if n_m else np.zeros(n)

    def pair(a: np.ndarray, default: float) -> FloatArray:
        if n_p == 0:
            return np.full(n, default)
        return np.where(is_gh, np.asarray(a, dtype=f64)[gh], default)

    q0, n0, i_rotor = motor(m.stall_torque), motor(m.no_load_speed), motor(m.rotor_inertia)
    r_m, v_n = motor(m.terminal_resistance), motor(m.nominal_voltage)
    r_25, p_m_25 = r_m, 0.25 * q0 * n0
    if resistance_factor is not None:  # the warm winding: R = f R_25, the stall torque k_t V_n / R
        f = np.asarray(resistance_factor, dtype=f64)
        r_m, q0 = r_25 * f, q0 / f
    gh_inertia = pair(pr.inertia, 0.0)
    # A gearhead whose input inertia the datasheet does not give (most FAULHABER rows) is evaluated with
    # zero gear inertia -- the paper's assumption 2 -- and marked, instead of being thrown away.
    gh_inertia_known = np.isfinite(gh_inertia)
    gh_inertia = np.where(gh_inertia_known, gh_inertia, 0.0)
    gh_ratio = pair(pr.ratio, 1.0)
    valid = _positive(q0) & _positive(n0) & _positive(i_rotor) & _positive(r_m) & _positive(v_n)
    valid &= (gh_inertia >= 0.0) & _positive(gh_ratio)

    all_valid = bool(np.all(valid))

    def clean(x: FloatArray) -> FloatArray:
        """``x`` where the row is valid, a harmless 1.0 elsewhere (those rows are zeroed at the end)."""
        return x if all_valid else np.where(valid, x, 1.0)

    max_speed = motor(m.max_speed)
    speed_known = _positive(max_speed)
    # a gearhead's max input speed (the motor's speed): the intermittent one (the move's peak is short), else
    # the continuous one (stricter); the speed limit is the lower of the motor's and the gearhead's
    gh_int = pair(pr.max_intermittent_input_speed, np.nan)
    gh_speed = np.where(np.isfinite(gh_int), gh_int, pair(pr.max_continuous_input_speed, np.nan))
    gh_speed_known = _positive(gh_speed)
    max_speed = np.where(is_gh & gh_speed_known, np.fmin(np.where(speed_known, max_speed, np.nan), gh_speed),
                         max_speed)  # fmt: skip
    unchecked_gh_speed = is_gh & ~gh_speed_known
    speed_known = speed_known | (is_gh & gh_speed_known)
    max_torque = pair(pr.max_intermittent_torque, np.inf)
    torque_known = ~is_gh | _positive(max_torque)
    # the RMS output torque over the cycle against the max continuous torque: with a dwell (a duty cycle)
    cont_torque = pair(pr.max_continuous_torque, np.inf)
    cont_known = _positive(cont_torque)
    max_cont = np.where(is_gh & cont_known & (move.repeats), cont_torque, np.inf)
    unchecked = np.zeros(n, dtype=np.uint32)
    unchecked |= np.where(speed_known, np.uint32(0), np.uint32(SPEED))
    unchecked |= np.where(unchecked_gh_speed, np.uint32(GEARHEAD_SPEED), np.uint32(0))
    # the model neglects the winding inductance: say so where it is not given, flag it where L / R is a visible
    # share of the move time
    ind = motor(m.terminal_inductance)
    with np.errstate(invalid="ignore", divide="ignore"):
        tau_e = ind / r_m
    unchecked |= np.where(np.isfinite(ind), np.uint32(0), np.uint32(INDUCTANCE))
    # the paper engine solves the move with L where L / R is above INDUCTANCE_SOLVE_SHARE of the move time or of
    # the motor's own mechanical time constant (rotor + gearhead inertia, the smallest the axis can have: the peak
    # current after the reversal follows L / R over it), and clears the flag where it did; the loaded engine (servo
    # drive, real axes) does not yet
    with np.errstate(invalid="ignore", divide="ignore"):
        tau_m = (i_rotor + gh_inertia) * n0 / q0  # R J / (k_e k_t): the paper's T_m
    scale = np.fmin(move.move_time, np.where(np.isfinite(tau_m) & (tau_m > 0.0), tau_m, np.inf))
    solve_l = np.isfinite(tau_e) & (tau_e > INDUCTANCE_SOLVE_SHARE * scale) & uses_paper_engine(move)
    unchecked |= np.where(np.isfinite(tau_e) & (tau_e > INDUCTANCE_SHARE * move.move_time),
                          np.uint32(INDUCTANCE_NEGLECTED), np.uint32(0))  # fmt: skip
    unchecked |= np.where(torque_known, np.uint32(0), np.uint32(GEARHEAD_TORQUE))
    unchecked |= np.where(is_gh & ~cont_known & (move.repeats), np.uint32(GEARHEAD_CONTINUOUS),
                          np.uint32(0))  # fmt: skip
    unchecked |= np.where(gh_inertia_known, np.uint32(0), np.uint32(GEARHEAD_INERTIA))
    if move.repeats:
        # Allowed average dissipation at the move's winding resistance R: I_cont^2 R, I_cont the continuous
        # current at the move's ambient (the printed nominal current and the copper balance at the hot
        # resistance R(T_max), derated; the printed value alone where no max winding temperature is given):
        # RMS current <= I_cont (motorsel.core.ratings).
        i_cont = ratings.continuous_current(
            motor(m.nominal_current), r_25, motor(m.thermal_resistance_winding_housing),
            motor(m.thermal_resistance_housing_ambient), motor(m.max_winding_temperature), move.ambient,
        )  # fmt: skip
        thermal_known = np.isfinite(i_cont) & _positive(r_m)
        # at the move's winding resistance
        diss_limit = np.where(thermal_known, ratings.dissipation_limit(i_cont, r_m), np.inf)
        unchecked |= np.where(thermal_known, np.uint32(0), np.uint32(THERMAL))
        if abs(move.ambient - ratings.RATED_AMBIENT) > 1e-9:  # the printed rating alone cannot be derated
            undereated = thermal_known & ~np.isfinite(motor(m.max_winding_temperature))
            unchecked |= np.where(undereated, np.uint32(AMBIENT_DERATING), np.uint32(0))
    else:
        diss_limit = np.full(n, np.inf)

    # single-move winding check: needs the winding's time constant, R_wh and T_max (and R_ha with a dwell)
    tau_w = motor(m.thermal_time_constant_winding)
    tau_h = motor(m.thermal_time_constant_motor)  # (the cycle's two-node network; nan: the one-node model)
    r_wh = motor(m.thermal_resistance_winding_housing)
    r_ha = motor(m.thermal_resistance_housing_ambient)
    t_max_w = motor(m.max_winding_temperature)
    winding_known = _positive(tau_w) & _positive(r_wh) & np.isfinite(t_max_w)
    if move.repeats:
        winding_known &= _positive(r_ha)
    unchecked |= np.where(winding_known, np.uint32(0), np.uint32(WINDING))
    winding_limit = np.where(winding_known, t_max_w - move.ambient, np.inf)

    r_clean = clean(r_m)
    if series_ratio is not None:
        if move.series_resistance != "rho":
            raise ValueError(f"build: series_ratio needs series_resistance = 'rho', not {move.series_resistance!r}")
        rho_in = np.array(np.broadcast_to(np.asarray(series_ratio, dtype=np.float64), (n,)))
        if not np.all(np.isfinite(rho_in) & (rho_in >= 0.0)):
            raise ValueError("build: series_ratio must be finite and >= 0")
    elif move.series_resistance == "rho":
        rho_in = np.full(n, float(move.series_value))
    elif move.series_resistance == "ohm":
        rho_in = float(move.series_value) / r_clean
    else:
        rho_in = np.zeros(n)
    params = Candidates(
        stall_torque=clean(q0),
        no_load_speed=clean(n0),
        inertia=clean(i_rotor + gh_inertia),
        resistance=r_clean,
        nominal_voltage=clean(v_n),
        ratio=np.where(code == GEARHEAD, clean(gh_ratio), 1.0),
        free=code == GEAR,
        gearhead=is_gh,
        max_speed=np.where(speed_known, max_speed, np.inf),
        max_torque=np.where(is_gh & torque_known, max_torque, np.inf),
        dissipation_limit=diss_limit,
        winding_rth=np.where(winding_known, r_wh, 0.0),
        winding_rth_total=np.where(winding_known & (move.repeats), r_wh + r_ha, 0.0),
        winding_tau=np.where(winding_known, tau_w, 1.0),
        housing_tau=np.where(_positive(tau_h), tau_h, np.nan),
        winding_limit=winding_limit,
        rho_input=rho_in,
        max_continuous_torque=max_cont,
        inductance=np.where(solve_l, clean(ind), 0.0),
    )


    flagged = np.asarray(m.flagged, dtype=bool)[mi] if n_m else np.zeros(n, dtype=bool)
    out = Built(
        motor_index=mi,
        pair_index=pi,
        coupling=code,
        valid=valid,
        unchecked=unchecked,
        params=params,
        mass=motor(m.mass) + pair(pr.mass, 0.0),
        price=np.where(is_gh, np.nan, motor(m.price)),
        flagged=flagged,
        no_load_current=motor(m.no_load_current),
        gear_efficiency=pair(pr.efficiency, 1.0),
        rated_power=clean(p_m_25),
    )
    return out if subset is None else out.take(subset)
