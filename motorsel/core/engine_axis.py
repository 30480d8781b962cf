"""The real-axis engine: every candidate's time-optimal move through its gear and the axis's mechanism.

Where :class:`~motorsel.core.spec.MoveSpec` has an ``axis``, each candidate is the linear motor of its
datasheet (:class:`~motorsel.core.motor.LinearMotor`, with its Coulomb friction ``k_t I_0`` from the
no-load current) driving a two-stage chain (:func:`~motorsel.core.transmission.axis_chain`): the coupling
(free ideal gear, catalogue gearhead with its efficiency in both directions of power flow, or direct), then
the mechanism (screw, belt, rack, ... with its efficiencies and own inertia), against the load's mass or
inertia, gravity, friction, process force and viscous damping.  The move is still the time-optimal
bang-bang move on the motor's own speed-torque line, solved exactly (:func:`motorsel.core.moves.bangbang.
solve`) for every candidate at once; the voltage scale ``k`` that makes it in exactly ``T_s`` is the
operating point, as in the paper's engine.

* Free gear: the ratio in ``[ratio_min, ratio_max]`` minimising the objective (rated, time, mass, price:
  the least voltage; peak: the lowest supply power just after the reversal; average: the least motor
  dissipation), by a log-spaced scan and safeguarded parabolic interpolation in ``ln G`` (vectorised).
  With no load and no loss it is the paper's optimum (tested to 1e-9).
* ``direction = "both"``: the move up and the move down are both solved with the same ratio (chosen for the
  worse of the two); every limit must hold in both; the cycle for the thermal check is up, dwell, down,
  dwell, with the holding current's ``I^2 R`` during each dwell.
* Limits: as in :mod:`motorsel.core.engine` (supply voltage or ``k <= 1``, peak current, peak speed, gearhead
  torque -- the torque the gearhead actually transmits --, dissipation over the cycle, winding rise,
  overdrive), plus ``LOAD`` (the load needs more than the motor's stall torque at the voltage limit),
  ``HOLDING`` and ``JAM`` (a self-locking mechanism overrun while braking).
* ``min_move_time``: the shortest move within every limit, by a bracketed search in ``ln T`` on the
  smallest headroom of the limits (the bracket kept by feasibility itself), for the feasible candidates
  (``inf``, "not computed", for the rest).
* The paper's quantities: ``eta`` is the reflected (lossless) load inertia's share, ``psi_m = k^2 P_m* /
  P_l`` and the input powers are normalised by ``P_l`` the same way, so the paper's reading carries over.

Pure: numpy and :mod:`motorsel.core` only; SI.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from motorsel.core import axis_profile, cycle, optimum, theory
from motorsel.core.axis_checks import Setup, checks, directions, headroom_at, shortest
from motorsel.core.axis_fastest import fastest_ratio
from motorsel.core.axis_free import free_ratio
from motorsel.core.axis_rho import auto_rho
from motorsel.core.candidates import GEAR, Built, build
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.core.limits import tightened
from motorsel.core.load import LoadForces
from motorsel.core.motor import LinearMotor
from motorsel.core.moves import bangbang
from motorsel.core.numerics import FloatArray
from motorsel.core.spec import (
    BAD_DATA,
    FLAGGED,
    GEAR_EFFICIENCY,
    HOUSING_TAU,
    MOTOR_FRICTION,
    NO_SERIES_RESISTANCE,
    AxisResult,
    EngineResult,
    MoveSpec,
)
from motorsel.core.transmission import Chain, stage_input_torque


def _fit(built: Built, valid: np.ndarray, rated: FloatArray, eta: FloatArray, tau: FloatArray,
         eta_un: FloatArray) -> FloatArray:  # fmt: skip
    """``fit`` of a real axis: the rated power the candidate needs over the one its motor needs on the free gear
    (the loaded optimum, 1 for the free gear itself); where the move leaves the free gear out, the paper's
    unloaded ``psi_io(eta) / psi_io(eta_opt)`` at the candidate's inertia ratio."""
    n = len(valid)
    free = np.flatnonzero(valid & (built.coupling == GEAR))
    best = np.full(int(built.motor_index.max(initial=-1)) + 1, np.nan)
    best[built.motor_index[free]] = rated[free]
    ref = best[built.motor_index] if n else np.zeros(0)
    with np.errstate(divide="ignore", invalid="ignore"):
        loaded = rated / ref
        unloaded = theory.psi("rated", eta, tau, 1.0 - eta) / theory.psi("rated", eta_un, tau, 1.0 - eta_un)
    out = np.where(np.isfinite(loaded) & (loaded > 0), loaded, unloaded)
    return np.where(valid & np.isfinite(out), out, 1.0)


def refit(built: Built, res: EngineResult) -> FloatArray:
    """``res.fit`` again from ``res``'s own numbers (``built`` its candidates): after rows were solved apart
    (:func:`motorsel.core.engine._warm`), each against its motor's free gear as it is in ``res``."""
    ok = built.valid
    eta, eta_un = np.where(ok, res.eta, 0.5), np.where(ok, res.eta_opt, 0.5)
    tau = np.where(ok, res.tau_s / (1.0 + res.rho), 1.0)
    return _fit(built, ok, res.required_rated_power, eta, tau, eta_un)


def _load_torque(move: MoveSpec, s: Setup, ratio: FloatArray, f: LoadForces) -> FloatArray:
    """The load's constant force (or torque) at the motor shaft through the mechanism and the gear, each stage
    by its loss law (:func:`~motorsel.core.transmission.stage_input_torque`): divided by the forward
    efficiency where the motor drives it, times the back efficiency where it drives the motor (a weight
    being lowered; a self-locking stage still needs the motor to push)."""
    ax = move.axis
    assert ax is not None
    t = np.asarray(f.constant, dtype=np.float64)
    if ax.linear:
        t = stage_input_torque(t, 1.0 / ax.r_eff, ax.mechanism_efficiency, ax.mechanism_back_efficiency)
    return stage_input_torque(t, ratio, s.gear_eff, s.gear_eff)


def evaluate_axis(move: MoveSpec, catalog: CatalogArrays, resistance_factor: FloatArray | None = None,
                  subset: np.ndarray | None = None, light: bool = False,
                  free_ratios: FloatArray | None = None,
                  ratio_start: FloatArray | None = None) -> EngineResult:  # fmt: skip
    """:func:`motorsel.core.engine.evaluate` for a move with an ``axis`` (see the module docstring); the winding
    at ``resistance_factor`` times ``R_25``, the candidates ``subset`` alone (:func:`motorsel.core.candidates.
    build`); ``light``: without ``min_move_time`` (``inf``), for the warm winding's iteration; ``free_ratios``
    (one per candidate built; nan: searched): the free gears' ratios already found at these resistance factors
    (the warm winding's last light pass), or kept from an earlier pass, taken instead of searching again (the
    search is elementwise: the same bits); ``ratio_start`` (likewise): the ratios found at a nearby resistance
    (the warm winding's previous pass), each free gear's search started from its own
    (:func:`motorsel.core.axis_free.free_ratio`; not for the ``time`` objective, whose ratio is not the
    search's)."""
    ax = move.axis
    assert ax is not None
    built = build(move, catalog, resistance_factor, subset)
    p, n = built.params, len(built.params)
    s = Setup(move, built)
    unchecked = built.unchecked.copy()
    if ax.gear_losses:
        unchecked |= np.where(s.eff_known, np.uint32(0), np.uint32(GEAR_EFFICIENCY))
        unchecked |= np.where(s.friction_known, np.uint32(0), np.uint32(MOTOR_FRICTION))
    if move.cycle:  # the winding's peak over the cycle: the two-node network needs the motor's time constant
        no_tau = (p.winding_rth > 0.0) & ~np.isfinite(p.housing_tau)
        unchecked |= np.where(no_tau, np.uint32(HOUSING_TAU), np.uint32(0))
    valid = built.valid
    ok = np.flatnonzero(valid)
    ratio = p.ratio.copy()
    free = np.flatnonzero(p.free & valid)
    if free_ratios is not None:  # the ratios given; the free gears given nan are searched
        ratio[free] = np.asarray(free_ratios, dtype=np.float64)[free]
        free = free[np.isnan(ratio[free])]
    if free.size and s.profile is not None:  # a prescribed profile: the least RMS torque (the first direction)
        sub = s.take(free)
        ratio[free] = axis_profile.free_ratio(s.profile, sub.motor, sub.chain(np.ones(free.size), directions(move)[0]),
                                              move.distance, move.move_time, move.ratio_min, move.ratio_max)
    elif free.size:
        start = None if ratio_start is None or move.objective == "time" else np.asarray(ratio_start)[free]
        ratio[free] = free_ratio(s, free, move.objective, start)
        if move.objective == "time":  # the ratio of the shortest move within every limit
            ratio[free] = fastest_ratio(s, free, ratio[free])
    c = checks(s, s.take(ok), ratio[ok], move.move_time)
    no_rho = np.zeros(n, dtype=bool)
    if move.series_resistance == "auto":  # the smallest resistor that makes each candidate feasible
        # with the headroom asked (move.series_margin): on the limits scaled by 1 - margin
        p_a, move_a = tightened(built.params, move, move.series_margin)
        built_a = built if move_a is move else dataclasses.replace(built, params=p_a)
        reasons_a = c["reasons"]
        if move_a is not move:
            s_a = Setup(move_a, built_a)
            reasons_a = checks(s_a, s_a.take(ok), ratio[ok], move.move_time)["reasons"]
        rho_ok, fails = auto_rho(move_a, built_a, ok, ratio[ok], reasons_a)
        fails &= c["reasons"] != 0  # (feasible without one, but short of the headroom: the ranking says so)
        if np.any(rho_ok > 0.0):
            rho = np.zeros(n)
            rho[ok] = rho_ok
            s = Setup(move, built, rho)
            c = checks(s, s.take(ok), ratio[ok], move.move_time)
        no_rho[ok] = fails

    def full(values: FloatArray, fill: float = 0.0) -> FloatArray:
        out = np.full(n, fill)
        out[ok] = values
        return out

    reasons = np.full(n, np.uint32(BAD_DATA))
    reasons[ok] = c["reasons"]
    reasons |= np.where(no_rho, np.uint32(NO_SERIES_RESISTANCE), np.uint32(0))
    if not move.include_flagged:
        reasons |= np.where(built.flagged, np.uint32(FLAGGED), np.uint32(0))
    feasible = reasons == 0
    min_time = np.full(n, np.inf)
    fe = np.flatnonzero(feasible)
    if fe.size and not light:
        # the checks at T_s just made (fe within ok): the passing end of the search's bracket
        min_time[fe] = shortest(s, s.take(fe), ratio[fe], at_ts=headroom_at(c, np.searchsorted(ok, fe)))
        if move.cycle:  # every move of the cycle scaled alike: the shortest cycle's time in motion
            min_time[fe] *= sum(m.move_time for m in move.cycle) / move.move_time

    # the paper's reading: inertia ratio, psi's normalised by the load power
    il_eff = (ax.mass * ax.r_eff**2 if ax.linear else move.load_inertia) + ax.mechanism_inertia + (
        move.load_inertia if ax.linear else 0.0
    )
    load_mass = ax.mass if ax.linear else move.load_inertia
    p_l = float(theory.load_power(move.distance, load_mass, move.move_time)) if load_mass > 0 else 0.0
    refl = il_eff / (ratio * ratio)
    eta = p.inertia / (refl + p.inertia)  # the paper's eta: the motor's share of the inertia
    q0, n0 = p.stall_torque, p.no_load_speed
    t_m = p.inertia * n0 / q0
    tau = move.move_time / t_m
    p_m = 0.25 * q0 * n0
    onep = 1.0 + s.rho
    k = full(c["k"])
    kf = k / onep  # the paper's k (voltage fraction of (1 + rho) V_n)
    psi_scale = 1.0 / p_l if p_l > 0 else 0.0
    e_in = full(c["energy_in"])
    u = full(c["voltage"])
    i_pk = full(c["peak_current"])
    eta_un = optimum.optimal_eta(tau, "rated")
    g_un = theory.gear_from_eta(eta_un, p.inertia, il_eff) if il_eff > 0 else np.ones(n)
    f_up = s.forces[directions(move)[0]]
    load_torque = _load_torque(move, s, ratio, f_up)
    t_peak_motor = q0 * kf * onep  # stall torque at the operating voltage, an upper bound of the motor torque
    per_dir = {}
    if len(directions(move)) > 1 or move.cycle:
        for d, r in c["results"].items():
            per_dir[d] = {name: full(getattr(r, name)) for name in (
                "k", "peak_current", "peak_speed", "energy_in", "energy_returned", "copper_loss", "holding_current")}
            per_dir[d]["voltage"] = per_dir[d].pop("k") * p.nominal_voltage
            per_dir[d]["load_torque"] = np.where(valid, _load_torque(move, s, ratio, s.forces[d]), 0.0)
    cyc = _cycle_result(move, s, c, full, per_dir) if move.cycle else None
    axis = AxisResult(
        load_torque=np.where(valid, load_torque, 0.0),
        reflected_inertia=np.where(valid, refl, 0.0),
        inertia_ratio=np.where(valid, refl / p.inertia, 0.0),
        gear_efficiency=s.gear_eff,
        mechanism_efficiency=np.full(n, ax.mechanism_efficiency),
        peak_force=full(c["peak_force"]),
        peak_linear_speed=full(c["peak_speed"]) / (ratio / (ax.r_eff if ax.linear else 1.0)),
        holding_current=full(c["holding_current"]),
        energy_returned=full(c["energy_returned"]),
        energy_in=e_in,
        eta_opt_unloaded=np.where(valid, eta_un, 0.0),
        gear_ratio_unloaded=np.where(valid, g_un, 0.0),
        load_share=np.where(valid, np.abs(load_torque) / np.where(t_peak_motor > 0, t_peak_motor, 1.0), 0.0),
        directions=per_dir,
        current_limited_time=None if s.i_max is None else full(c["clamped_time"]),
        cycle=cyc,
    )
    mass, price = built.mass, built.price
    key = {
        # the smallest motor first, as the paper's engine (the ratio: its least voltage), by its datasheet size
        # (a warm winding's P_m is smaller: no candidate gains by running hot)
        "rated": built.rated_power,
        "peak": u * i_pk,
        "average": full(c["dissipation"]),
        "time": min_time,
        "mass": np.where(np.isfinite(mass), mass, np.inf),
        "price": np.where(np.isfinite(price), price, np.inf),
    }[move.objective]
    margin = full(c["margin"], np.inf)
    cand = np.flatnonzero(feasible)
    order = cand[np.lexsort((cand, -np.round(margin[cand], 12), key[cand]))]  # (margin ties to 12 digits)
    zero = np.where(valid, 1.0, 0.0)
    psi_m = kf * kf * p_m * onep * psi_scale
    return EngineResult(
        motor_index=built.motor_index,
        pair_index=built.pair_index,
        coupling=built.coupling,
        gear_ratio=np.where(valid, ratio, 0.0),
        eta=np.where(valid, eta, 0.0),
        eta_opt=np.where(valid, eta_un, 0.0),
        fit=_fit(built, valid, kf * kf * p_m, eta, tau / onep, eta_un),
        T_m=t_m * zero,
        tau_s=tau * zero,
        P_m=built.rated_power * zero,  # the datasheet's (25 degC); T_m, tau_s, psi: the winding the move saw
        P_l=np.full(n, p_l),
        psi_m=psi_m * zero,
        psi_io=4.0 * psi_m * zero,
        psi_ir=u * i_pk * psi_scale,
        psi_iav=e_in / move.move_time * psi_scale,
        rho=s.rho * zero,
        series_resistance=s.rho * p.resistance * zero,
        voltage=u,
        voltage_fraction=kf,
        stall_current=k * p.nominal_voltage / (p.resistance * onep) * zero,
        peak_current=i_pk,
        peak_speed=full(c["peak_speed"]),
        peak_torque=full(c["peak_torque"]),
        input_power_stall=k * p.nominal_voltage * k * p.nominal_voltage / (p.resistance * onep) * zero,
        input_power_peak=u * i_pk,
        input_power_avg=e_in / move.move_time,
        motor_dissipation_avg=full(c["dissipation"]),
        min_move_time=np.where(valid, min_time, 0.0),
        margin=np.where(valid, margin, 0.0),
        feasible=feasible,
        reasons=reasons,
        unchecked=np.where(valid, unchecked, np.uint32(0)).astype(np.uint32),
        order=order.astype(np.int64),
        required_rated_power=kf * kf * p_m,
        voltage_limit=full(c["voltage_limit"], np.inf),
        current_limit=full(c["current_limit"], np.inf),
        speed_limit=np.where(valid, p.max_speed, np.inf),
        torque_limit=np.where(valid, p.max_torque, np.inf),
        dissipation_limit=np.where(valid, p.dissipation_limit, np.inf),
        mass=mass,
        price=price,
        winding_temperature_rise=full(c["rise"]),
        winding_rise_limit=np.where(valid, p.winding_limit, np.inf),
        gearhead_rms_torque=full(c["gearhead_rms_torque"]),
        gearhead_continuous_limit=np.where(valid, p.max_continuous_torque, np.inf),
        axis=axis,
    )


def _cycle_result(move: MoveSpec, s: Setup, c: dict, full, per_dir: dict) -> cycle.CycleResult:
    """The cycle's per-move arrays (``per_dir`` gains each move's time, rest and energy flow), its totals and
    the bus, over every candidate (``full`` spreads the checked ones)."""
    energy = c["cycle_energy"]
    for d, e in energy.items():
        leg = s.legs[d]
        n = len(s.rho)
        per_dir[d].update(move_time=np.full(n, leg.move_time), dwell=np.full(n, leg.dwell), energy_in=full(e.drawn),
                          energy_returned=full(e.returned), energy_copper=full(e.copper), energy_series=full(e.series),
                          energy_load=full(e.load), energy_losses=full(e.losses))  # fmt: skip
        per_dir[d].pop("copper_loss", None)

    def total(key: str) -> FloatArray:
        return sum(per_dir[d][key] for d in energy)

    returned = np.stack([per_dir[d]["energy_returned"] for d in energy])
    period = full(c["period"])
    supply = move.voltage_max if move.voltage_max is not None else full(c["voltage"])
    b = cycle.bus(returned, period, supply, move.bus_capacitance, move.bus_voltage_max)
    return cycle.CycleResult(
        moves=per_dir, period=period, energy_in=total("energy_in"), energy_returned=total("energy_returned"),
        energy_copper=total("energy_copper"), energy_series=total("energy_series"), energy_load=total("energy_load"),
        energy_losses=total("energy_losses"), shunt_energy=b.shunt_energy, shunt_power=b.shunt_power,
        bus_voltage_peak=b.voltage_peak, bus_over_voltage=b.over_voltage,
        binding=full(c["binding"].astype(np.float64)).astype(np.int64),
    )


@dataclass(frozen=True)
class SolvedMove:
    """The loaded move of the valid candidates in one direction, as :func:`evaluate_axis` solves it: the motor
    and the chain it was solved for, the load's forces and the solver's result (arrays over those candidates)."""

    motor: LinearMotor
    chain: Chain
    forces: LoadForces
    result: bangbang.BangBangResult


def solved_moves(move: MoveSpec, catalog: CatalogArrays, ratio: FloatArray, rho: FloatArray | None = None,
                 resistance_factor: FloatArray | None = None) -> tuple[np.ndarray, dict[str, SolvedMove]]:  # fmt: skip
    """The moves :func:`evaluate_axis` solves for ``catalog`` at the ratios (and series resistance ratios) it
    chose (``EngineResult.gear_ratio``, ``EngineResult.rho``: one per candidate) and the winding resistance it
    solved them at (``resistance_factor``: ``Ratings.winding_resistance`` over ``R_25``), solved again for
    drawing.

    Returns
    -------
    valid : ndarray of int
        The candidates (engine indices) solved: those with physical data (the others have no move).
    moves : dict
        Direction (``"up"`` / ``"down"``) -> :class:`SolvedMove` over ``valid``, in that order.
    """
    assert move.axis is not None
    built = build(move, catalog, resistance_factor)
    s = Setup(move, built, None if rho is None else np.asarray(rho, dtype=np.float64))
    ok = np.flatnonzero(built.valid)
    sub = s.take(ok)
    r = np.asarray(ratio, dtype=np.float64)[ok]
    moves = {d: SolvedMove(sub.motor, sub.chain(r, d), s.forces[d], sub.solve(r, d, move.move_time, tables=True))
             for d in directions(move)}  # fmt: skip
    return ok, moves
