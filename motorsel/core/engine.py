"""The selection engine: every motor, motor + gearhead and direct-coupled motor of a catalogue, evaluated for
one move in a single vectorised pass (no Python loop per candidate).

Pure: numpy/scipy and :mod:`motorsel.core` only; SI floats and arrays in and out, no I/O.

The model (Meier & Raider 1976 plus the limits a real drive has)
----------------------------------------------------------------
Each *candidate* is a motor with one coupling:

* ``"gear"`` (code 0): an ideal gear whose ratio the engine chooses in ``[ratio_min, ratio_max]``;
* ``"gearhead"`` (code 1): a compatible catalogue gearhead (fixed ratio; its input inertia is added to the
  rotor inertia);
* ``"direct"`` (code 2): the load on the motor shaft, ``G = 1``.

Datasheet values used (from :class:`~motorsel.core.catalog_arrays.MotorArrays`): stall torque ``Q_mo``,
no-load speed ``N_m_inf``, rotor inertia ``I_m``, terminal resistance ``R_m`` and nominal voltage ``V_n``, as
given (the ideal linear motor the paper assumes: torque constant ``Q_mo R_m / V_n``, back-emf constant
``V_n / N_m_inf``, stall current ``V_n / R_m``).  The datasheet torque constant, stall current and mechanical
time constant are *not* used.  ``max_speed``, the thermal resistances, ``max_winding_temperature``, ``mass``
and ``price`` are used for limits and ranking only; gearhead ``ratio`` and ``inertia`` enter the physics,
``max_intermittent_torque`` a limit, ``mass`` the ranking.  The gear is lossless, as in the paper: the
gearhead ``efficiency`` is carried by the catalogue but not used (a real gearhead needs somewhat more motor
torque; the margin is there to absorb that).

For each candidate, with motor inertia seen ``I_m`` (rotor + gearhead input inertia):

* ``T_m = I_m N_m_inf / Q_mo``, ``P_m = Q_mo N_m_inf / 4``, ``tau_s = T_s / T_m``, ``P_l = 8 N_ls^2 I_l / T_s^3``,
  ``eta = G^2 I_m / (I_l + G^2 I_m)``.
* Series resistance ``R_e = rho R_m`` (Table 2): ``tau_s* = tau_s / (1 + rho)``, ``P_m* = (1 + rho) P_m``; the
  supply is raised by ``(1 + rho)``; the motor dissipates ``1 / (1 + rho)`` of the input power.
* Voltage: the motor makes the move *exactly* in ``T_s`` at a voltage scaled by ``k`` (stall torque and
  no-load speed scale by ``k``, ``T_m`` does not, ``P_m`` by ``k^2``):
  ``k^2 = psi_m(eta, tau_s*) P_l / P_m*``.  Supply voltage ``U = k (1 + rho) V_n``.
* Free gear: ``eta`` is the optimum of the objective's power at ``tau_s*`` (``psi_io`` for ``"rated"``, and
  also for ``"mass"`` and ``"price"``, where it is the ratio needing the least voltage; ``"time"``: the ratio
  of the shortest move within every limit, see ``min_move_time``;
  ``psi_ir`` for ``"peak"``; ``psi_iav`` for ``"average"``), clipped to the eta range the allowed ratios
  reach; for ``"peak"`` and ``"average"`` also clipped to the interval where ``k`` stays within the voltage
  limit (the constrained optimum, found by a safeguarded Newton iteration on
  ``psi_m(eta, tau_s*) = k_max^2 P_m* / P_l`` between the rated and the objective's optimum).
  Gearhead and direct: ``eta`` follows from the fixed ratio.
* ``eta_opt`` is the unconstrained optimum of the objective's power and ``fit = psi(eta) / psi(eta_opt) >= 1``
  (``psi_io`` for rated/time/mass/price, ``psi_ir`` for peak, ``psi_iav`` for average).

Limits (each failure sets a bit of ``reasons``; missing catalogue data sets the bit in ``unchecked``
instead: the check is reported as not made, never as passed.  ``feasible`` means "no failed check", so a
feasible candidate can carry ``unchecked`` bits, which a caller must show next to it):

* supply voltage ``U`` vs ``voltage_max``; without ``voltage_max``: ``k <= 1`` (the motor at most at its nominal
  voltage, i.e. ``U <= (1 + rho) V_n``);
* peak current, just after torque reversal, ``k (V_n / R_m) (1 + tanh Gamma*)`` vs ``current_max``;
* peak motor speed, at reversal, ``k (1 + rho) N_m_inf tanh Gamma*`` vs the motor's ``max_speed``;
* gearhead peak output torque ``G k Q_mo (1 + tanh Gamma*) (1 - eta)`` vs its ``max_intermittent_torque``: the
  motor's electromagnetic torque at reversal times ``G``, less what accelerates the motor's own inertia (the
  torque the gear transmits, the real-axis engine's ``peak_stage_torque[0]``);
* with ``dwell``: the motor's average dissipation over the cycle ``P_iav T_s / ((1 + rho)(T_s + dwell))`` vs
  ``I_cont^2 R_m``, ``I_cont`` the continuous current at the ambient with the hot winding
  (:mod:`motorsel.core.ratings`, ``docs/drives.md``); where the datasheet gives no max winding temperature
  (the MGDB rows), the continuous rating ``I_n^2 R_m`` instead (i.e. RMS current <= nominal current);
* always (bit ``WINDING``), the winding temperature during one move: a first-order winding with the
  datasheet's thermal time constant ``tau_w`` rises by ``P_move R_th,wh (1 - exp(-T_s / tau_w))`` -- from
  the ambient for a single move, from the cycle's mean ``T_amb + P_avg (R_th,wh + R_th,ha)`` (by the excess
  ``P_move - P_avg``) with a ``dwell`` -- vs ``T_max_winding - T_ambient``.  It is what stops a small motor
  overdriven far above its nominal voltage for one short move; unchecked without ``tau_w``;
* a motor driven above its nominal voltage (``k > 1``, allowed once ``voltage_max`` is given) whose winding
  check cannot be made (bit ``OVERDRIVE``): nothing in the datasheet vouches for it there, so it is
  rejected rather than ranked on an unchecked limit.  At or below its nominal voltage a motor stays within
  its own rating and only carries the ``unchecked`` bit.

Winding inductance (:mod:`motorsel.core.inductance`): where the datasheet gives ``L`` and ``L / R`` exceeds 0.1 %
of the move time or of the motor's ``T_m``, the move above is replaced by the time-optimal move with ``L``
(``+U, -U, +U``) at the same ratio and ``rho``: every physical quantity and limit, the free gear's ratio,
``"auto"`` and ``min_move_time`` are those of the move with ``L``; ``T_m``, ``tau_s``, the psi's and ``fit`` stay
the paper's normalised quantities (``docs/drives.md``, "Inductance").

Input powers are electrical (``U i``).  The paper's ``P_io = 4 P_m`` holds for an ideal motor, whose data
satisfy ``V_n^2 = R_m Q_mo N_m_inf``; real datasheets satisfy it only to their rounding (0.3 % for the
maxon RE 40 148867), so ``input_power_* = psi_*(eta, tau_s*) P_l c`` with ``c = V_n^2 / (R_m Q_mo N_m_inf)``:
then ``input_power_peak = voltage * peak_current`` and the dissipation is the ``i^2 R`` of the actual current.

``margin`` is the smallest relative headroom ``(limit - value) / limit`` over the limits that were checked
(the voltage limit is always checked): ``>= 0`` for feasible candidates, negative for infeasible ones.

``min_move_time`` is the shortest move over the distance within *every* limit above (supply voltage or
``k <= 1``, peak current, peak speed, gearhead torque, dissipation over the cycle, winding rise, overdrive),
with the chosen ratio and ``rho`` (:mod:`motorsel.core.shortest`): each limit's value falls as the move gets
slower, so it is the root of the largest value/limit ratio in ``T``, bracketed from the voltage-limited
time of Eq. 52 (``T = (2 T_m* / eta) arccosh exp(eta N_ls / (2 T_m* N_l_inf*))``, ``T_m* = (1 + rho) T_m``,
``N_l_inf* = k_max (1 + rho) N_m_inf / G``), which it equals when only the voltage binds.  It is ``<= T_s``
for a feasible candidate and the time it would need for an infeasible one.  Under the ``"time"`` objective
the free gear's ratio is the one in ``[ratio_min, ratio_max]`` that minimises ``min_move_time`` (with
``"auto"`` series resistance: chosen at ``rho = 0``, then ``rho`` makes that ratio feasible if needed).

Series resistance ``"auto"``: the smallest ``rho >= 0`` that makes the candidate feasible.  The voltage
scale ``k`` (so the overdrive rule, and the supply limit ``k <= 1`` without ``voltage_max``), the peak
current, the gearhead torque and the motor's share of the dissipation (thermal and winding checks) fall as
``rho`` grows: they give a lower bound on ``rho``, found by vectorised bisection in ``log(1 + rho)`` with the
free gear at the objective's ratio for each trial ``rho``.  The supply voltage (with ``voltage_max``) and
the peak speed rise with ``rho``: if the candidate fails one of them at that lower bound, no ``rho`` works
(reason ``NO_SERIES_RESISTANCE``).  ``0`` for a candidate feasible without resistance.  Verified against a
brute-force scan of ``rho`` on the bundled catalogue (``tests/test_engine_auto_rho.py``).

Ranking (feasible candidates only, ``order``): rated -> smallest ``P_m``; peak -> lowest
``input_power_peak``; average -> lowest ``motor_dissipation_avg``; time -> shortest ``min_move_time``;
mass -> lightest motor (+ gearhead), unknown last; price -> cheapest motor where known (a gearhead
candidate's price is unknown: the catalogue has no gearhead prices), unknown last.  Ties: larger
``margin`` first, then candidate index.

Flagged motors are excluded (reason ``FLAGGED``) unless ``include_flagged``.  Catalogue rows whose physics
data is missing or non-positive are rejected with reason ``BAD_DATA``; their numeric outputs are 0, never
NaN.
"""


from __future__ import annotations

import dataclasses
from typing import TypeVar

import numpy as np
from numpy.typing import ArrayLike

from motorsel.core import ratings, thermal, warm_time
from motorsel.core.candidates import build
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.core.engine_kernel import evaluate_catalog
from motorsel.core.engine_kernel import other_moves as _other_moves
from motorsel.core.numerics import FloatArray
from motorsel.core.spec import (
    AMBIENT_DERATING,
    BAD_DATA,
    COUPLINGS,
    CURRENT,
    CURRENT_LIMITED,
    DIRECTIONS,
    DRIVE_MODES,
    FLAGGED,
    GEAR_EFFICIENCY,
    GEARHEAD_CONTINUOUS,
    GEARHEAD_INERTIA,
    GEARHEAD_SPEED,
    GEARHEAD_TORQUE,
    HOLDING,
    HOUSING_TAU,
    INDUCTANCE,
    INDUCTANCE_NEGLECTED,
    JAM,
    LOAD,
    MECHANISMS,
    MOTOR_FRICTION,
    NO_SERIES_RESISTANCE,
    NO_SOLUTION,
    OBJECTIVES,
    OVERDRIVE,
    PROFILE_KINDS,
    REASON_ARRAYS,
    REASON_TEXT,
    SERIES_MODES,
    SPEED,
    THERMAL,
    VALID_RANGES,
    VOLTAGE,
    WINDING,
    AxisResult,
    AxisSpec,
    EngineResult,
    MoveSpec,
    check_range,
    uses_paper_engine,
)

_T = TypeVar("_T")

MERGE_PASSES = True
"""The warm winding's passes merged into one result, then (real axes) the last one on the feasible candidates
alone, (the paper's engine) the shortest moves of every candidate alone; False: the last pass on every candidate
(the reference of ``tests/test_warm_winding.py``, bit-identical)."""
TIME_RATIO_SETTLED = 0.1
"""[K] A real axis under the ``"time"`` objective: its free gear's fastest ratio is searched again at each warm pass
until the winding moves less than this from one pass to the next (or for ``TIME_RATIO_PASSES`` passes after the
first), then kept while the temperature converges at it."""
TIME_RATIO_PASSES = 5


def evaluate(move: MoveSpec, catalog: CatalogArrays, *, series_ratio: FloatArray | None = None,
             shortest: bool = True) -> EngineResult:
    """Evaluate every candidate of ``catalog`` for ``move`` and rank the feasible ones.

    Parameters
    ----------
    move : MoveSpec
        The move, the drive limits and the objective (SI).
    catalog : CatalogArrays
        Motors and compatible motor-gearhead pairs (SI, nan = not given).
    series_ratio : array, optional
        The paper's engine with ``series_resistance = "rho"``: each candidate's own ``rho = R_e / R_m`` (one
        per candidate of :func:`motorsel.core.candidates.build`'s layout) instead of ``series_value``: a sweep
        over ``rho`` in one evaluation (``explain``'s picture 4).
    shortest : bool
        False: without the shortest move (``min_move_time`` 0 throughout), every other array as with it: for a
        caller that needs the verdicts and the order alone (``explain``'s place in the ranking; the shortest
        move is most of the paper engine's time with a dwell).  Refused under the ``"time"`` objective, whose
        order it is.

    Returns
    -------
    EngineResult
        Arrays over all candidates built (see :class:`EngineResult` for the layout) and ``order``, the
        feasible candidates best first.
    """
    if series_ratio is not None and not uses_paper_engine(move):
        raise ValueError("evaluate: series_ratio is the paper engine's (a real axis takes series_value alone)")
    if not shortest and move.objective == "time":
        raise ValueError("evaluate: shortest=False under the time objective (its order is the shortest move)")
    res, _ = _warm(move, catalog, series_ratio, shortest=shortest)
    if not shortest:
        res = dataclasses.replace(res, min_move_time=np.zeros(len(res)))
    return res


def _solve(move: MoveSpec, catalog: CatalogArrays, factor: FloatArray | None, subset: np.ndarray | None = None,
           light: bool = False, time_ratio: FloatArray | None = None,
           free_ratios: FloatArray | None = None, ratio_start: FloatArray | None = None,
           extras: dict[str, np.ndarray] | None = None,
           series_ratio: FloatArray | None = None) -> EngineResult:  # fmt: skip
    """One evaluation with the winding at ``factor`` times ``R_25`` (None: cold), of the candidates ``subset``
    (None: all), without ``min_move_time`` if ``light``; the paper engine's free gears at ``time_ratio`` if given
    (the ``"time"`` objective's ratios already found at these factors, see
    :func:`motorsel.core.engine_kernel.evaluate_catalog`); a real axis's free gears at ``free_ratios`` if given
    and its free gears' searches started from ``ratio_start`` (:func:`motorsel.core.engine_axis.evaluate_axis`);
    the paper engine's ``extras`` filled and its candidates' own ``series_ratio`` (:func:`motorsel.core.
    engine_kernel.evaluate_catalog`)."""
    if not uses_paper_engine(move):
        from motorsel.core.engine_axis import evaluate_axis

        # the servo move and the prescribed profiles are the loaded engine's; without an axis on the paper's
        # lossless bare inertia
        return evaluate_axis(as_axis(move), catalog, factor, subset, light, free_ratios, ratio_start)
    return evaluate_catalog(move, catalog, factor, subset, light, time_ratio, extras, series_ratio)


def _warm(move: MoveSpec, catalog: CatalogArrays, series_ratio: FloatArray | None = None,
          fixed_free: FloatArray | None = None,
          shortest: bool = True) -> tuple[EngineResult, FloatArray | None]:  # fmt: skip
    """The evaluation at the warm winding and the resistance factor it was solved at (None: cold, ``R_25``).

    With a dwell every candidate's move is solved again at ``R(T) / R_25`` of the temperature its own cycle
    reaches (:func:`motorsel.core.ratings.winding_factor`) until no candidate's temperature moves more than
    ``WINDING_XTOL``: a fixed point of temperature -> resistance -> move -> RMS current -> temperature, by
    Wegstein's secant acceleration, each pass on the candidates still moving and without the shortest move
    (``light``), then once in full.  With a fixed ``winding_temperature``, every candidate at it.

    Under the ``"time"`` objective with a dwell, the free gears' ratios are then searched again for the shortest
    move at its own cycle's winding (:func:`motorsel.core.warm_ratio.fastest_ratio`) and, where one moves, the free
    gears evaluated again at them (``fixed_free``: one ratio per candidate, each free gear's, not searched); under
    the other objectives, at the ratio of the least objective value at its own cycle's winding
    (:func:`motorsel.core.engine_free.least_free`).  Not ``shortest``: every pass light (no shortest move), see
    :func:`evaluate`."""
    fixed = move.winding_temperature
    light = not shortest
    if fixed is not None:  # every candidate at that temperature
        factor = np.asarray(thermal.resistance_at(1.0, fixed), dtype=np.float64)
        res = _solve(move, catalog, factor, light=light, series_ratio=series_ratio)
        return dataclasses.replace(res, ratings=_ratings(move, catalog, res, factor)), factor
    if not move.repeats:  # a single move: the datasheet's R_25
        res = _solve(move, catalog, None, light=light, series_ratio=series_ratio)
        return dataclasses.replace(res, ratings=_ratings(move, catalog, res, None)), None
    built = build(move, catalog)
    r25, rth, t_max = _thermal_columns(catalog, built.motor_index)
    # from the hottest winding: a candidate whose cycle is at least that hot (most of those that fail on heat)
    # is done at once (the clipped map's fixed point is unique: the currents depend little on R)
    f = ratings.hottest_factor(rth, t_max)
    axis = not uses_paper_engine(move)
    merge = MERGE_PASSES  # each pass into ``res``
    extras: dict[str, np.ndarray] | None = None if axis or not merge else {}  # (the paper engine's, merged too)
    def given(sub: np.ndarray | None) -> dict[str, FloatArray]:  # the free gears' ratios given, of ``sub``
        if fixed_free is None:
            return {}
        r = fixed_free if sub is None else fixed_free[sub]
        return {"free_ratios": r} if axis else {"time_ratio": r}

    res = _solve(move, catalog, f, light=True, extras=extras, series_ratio=series_ratio, **given(None))
    # the paper engine under the "time" objective: the fastest ratios at each candidate's last factor, which the
    # final pass (at the same factors) takes rather than searching again
    fast = res.gear_ratio.copy() if move.objective == "time" and not merge else None
    g = ratings.winding_factor(_ratings(move, catalog, res, f), r25, t_max)  # the resistance its heat gives
    f_old, g_old = f.copy(), g.copy()
    last = res.gear_ratio.copy()  # real axes: each candidate's ratio at its last pass, the next search's start
    tol = thermal.ALPHA_CU * ratings.WINDING_XTOL
    for step in range(ratings.WINDING_ITER):
        act = np.flatnonzero(np.abs(g - f) > tol)
        if act.size == 0:
            break
        fa, ga = f[act], g[act]
        nxt = ratings.wegstein(fa, ga, f_old[act] if step else None, g_old[act] if step else None)
        f_old[act], g_old[act] = fa, ga
        f[act] = nxt
        ex: dict[str, np.ndarray] | None = None if extras is None else {}
        # (the fastest ratio's search places it to ~3e-3 in ln G: searched at every pass, the heat followed its
        # steps, the iteration ran to its cap and reported a winding up to 30 K from its own heat's)
        frozen = None
        if axis and move.objective == "time":
            keep = (np.abs(ga - fa) <= thermal.ALPHA_CU * TIME_RATIO_SETTLED) | (step >= TIME_RATIO_PASSES)
            frozen = np.where(keep, last[act], np.nan)
        kw = given(act) if fixed_free is not None else {"free_ratios": frozen}
        sub = _solve(move, catalog, f, act, light=True, ratio_start=last[act] if axis else None, extras=ex,
                     series_ratio=series_ratio, **kw)  # fmt: skip
        last[act] = sub.gear_ratio
        g[act] = ratings.winding_factor(_ratings(move, catalog, sub, f[act]), r25[act], t_max[act])
        if merge:
            res = _put(res, sub, act)
        if extras is not None and ex is not None:
            extras = _put_rows(extras, ex, act, len(res))
        if fast is not None:
            fast[act] = sub.gear_ratio
    if merge and extras is not None:  # the paper's: every candidate as last solved, its shortest move added
        from motorsel.core.engine_kernel import with_min_move_time

        res = with_min_move_time(move, catalog, f, res, extras, series_ratio, inductance_too=False, times=shortest)
    elif merge:  # every candidate as last solved, at its final factor; the shortest move of the feasible ones
        fe = np.flatnonzero(res.feasible)
        # each at the factor of its last light pass: the free gears' ratios of that pass, not searched again
        top = _solve(move, catalog, f, fe, light=light, free_ratios=last[fe])
        res = _put(res, top, fe)
        from motorsel.core.engine_axis import refit

        res = dataclasses.replace(res, order=fe[top.order], fit=refit(built, res))  # (fit: the motor's free gear)
    else:
        kw = {"time_ratio": fast, "free_ratios": last if axis else None, **given(None)}  # (the given ratios)
        res = _solve(move, catalog, f, light=light, series_ratio=series_ratio, **kw)
    if not light:  # the shortest move at its own cycle's winding temperature (solved above at the T_s cycle's)
        res = warm_time.refine(as_axis(move) if axis else move, catalog, f, res, r25, rth, t_max, series_ratio)
    if fixed_free is None and "gear" in move.kinds and (move.objective == "time" or series_ratio is None):
        from motorsel.core import engine_free  # (the free gears' ratios at their own winding: it calls back _warm)

        if move.objective == "time":
            searched = as_axis(move) if axis else move
            res = engine_free.fastest_free(move, searched, catalog, res, f, built, (r25, rth, t_max), series_ratio,
                                           _warm, _put)  # fmt: skip
        else:
            res = engine_free.least_free(move, catalog, res, f, built, _warm, _put, shortest)
    return dataclasses.replace(res, ratings=_ratings(move, catalog, res, f)), f


def _put(base: _T, sub: _T, idx: np.ndarray) -> _T:
    """``base`` (a result over every candidate: arrays of its length, or dataclasses and dicts of them) with the
    rows ``idx`` taken from ``sub``, the same result over those candidates alone (the solves are elementwise: a
    candidate's numbers do not depend on what it is solved with).  ``order`` stays ``base``'s (the caller's)."""
    n = len(base.motor_index) if isinstance(base, EngineResult) else None
    return _put_rows(base, sub, idx, n)


def _put_rows(base, sub, idx: np.ndarray, n: int | None):  # type: ignore[no-untyped-def]
    if isinstance(base, np.ndarray):
        if base.ndim == 0 or base.shape[0] != n or sub.shape[0] != idx.size:
            raise ValueError(f"not a per-candidate array: {base.shape} / {sub.shape}")
        out = base.copy()
        out[idx] = sub
        return out
    if isinstance(base, dict):
        return {k: _put_rows(v, sub[k], idx, n) for k, v in base.items()}
    if dataclasses.is_dataclass(base) and not isinstance(base, type):
        changes = {}
        for fld in dataclasses.fields(base):
            v = getattr(base, fld.name)
            if fld.name != "order" and (isinstance(v, np.ndarray | dict) or dataclasses.is_dataclass(v)):
                changes[fld.name] = _put_rows(v, getattr(sub, fld.name), idx, n)
        return dataclasses.replace(base, **changes)
    return base


def resistance_factor(res: EngineResult, catalog: CatalogArrays) -> FloatArray:
    """Per candidate of ``res = evaluate(move, catalog)``: the winding resistance its move was solved at over the
    datasheet's ``R_25`` (1 cold, or where the candidate has no move), to solve it again the same way
    (:func:`motorsel.core.engine_axis.solved_moves`)."""
    r25 = _motor_column(catalog, res.motor_index, "terminal_resistance")
    r_w = res.ratings.winding_resistance if res.ratings is not None else np.zeros(len(res))
    ok = (r_w > 0.0) & np.isfinite(r25) & (r25 > 0.0)
    return np.where(ok, r_w / np.where(ok, r25, 1.0), 1.0)


def _thermal_columns(catalog: CatalogArrays, motor_index: np.ndarray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Per candidate: its motor's ``R_25``, ``R_th,wh + R_th,ha`` and max winding temperature (the warm winding's)."""
    rth = _motor_column(catalog, motor_index, "thermal_resistance_winding_housing")
    rth = rth + _motor_column(catalog, motor_index, "thermal_resistance_housing_ambient")
    return (_motor_column(catalog, motor_index, "terminal_resistance"), rth,
            _motor_column(catalog, motor_index, "max_winding_temperature"))  # fmt: skip


def _motor_column(catalog: CatalogArrays, motor_index: np.ndarray, name: str) -> FloatArray:
    m = catalog.motors
    return np.asarray(getattr(m, name), dtype=np.float64)[motor_index] if len(m) else np.zeros(len(motor_index))


def _ratings(move: MoveSpec, catalog: CatalogArrays, res: EngineResult, factor: FloatArray | None) -> ratings.Ratings:
    """The datasheet ratings of every candidate of ``res`` (:mod:`motorsel.core.ratings`), solved with the
    winding at ``factor`` times ``R_25``."""

    def col(name: str) -> FloatArray:
        return _motor_column(catalog, res.motor_index, name)

    r25 = col("terminal_resistance")
    rth_wh, rth_ha = col("thermal_resistance_winding_housing"), col("thermal_resistance_housing_ambient")
    with np.errstate(all="ignore"):
        kt = col("stall_torque") * r25 / col("nominal_voltage")
    i_cont = ratings.continuous_current(col("nominal_current"), r25, rth_wh, rth_ha, col("max_winding_temperature"),
                                        move.ambient)  # fmt: skip
    valid = (res.reasons & BAD_DATA) == 0
    clt = res.axis.current_limited_time if res.axis is not None else None
    r_move = None if factor is None else np.where(valid, r25 * factor, 1.0)
    return ratings.rate(res.motor_dissipation_avg, np.where(valid, r25, 1.0), np.where(valid, kt, 0.0),
                        res.peak_current, i_cont, rth_wh + rth_ha, move.ambient, move.current_max, clt, valid,
                        cycle=move.repeats, resistance_move=r_move)  # fmt: skip


def as_axis(move: MoveSpec) -> MoveSpec:
    """``move`` with an axis: its own, or for a servo drive the paper's bare inertia behind a lossless gear
    (rotary, no load, no losses), which the loaded solver reproduces exactly."""
    if move.axis is not None:
        return move
    return dataclasses.replace(move, axis=AxisSpec(gear_losses=False))


def other_moves(
    move: MoveSpec, catalog: CatalogArrays, distances: ArrayLike, times: ArrayLike
) -> tuple[EngineResult, np.ndarray, np.ndarray]:
    """Each candidate, as :func:`evaluate` sets it up for ``move`` (ratio, series resistance), on other moves.

    Parameters
    ----------
    move, catalog
        As for :func:`evaluate`.
    distances : array_like
        Load distances [rad].
    times : array_like
        Move times [s].

    Returns
    -------
    result : EngineResult
        ``evaluate(move, catalog)``.
    shortest : ndarray, shape (N, len(distances))
        The shortest time [s] of a move over each distance within every limit of ``move``.
    longest : ndarray, shape (N, len(times))
        The longest distance [rad] covered in each time within every limit of ``move``.
    """
    res, factor = _warm(move, catalog)
    d, t = np.atleast_1d(distances), np.atleast_1d(times)
    at_f, t_out, d_out = _other_moves(move, catalog, d, t, factor)
    if factor is not None and move.winding_temperature is None:  # each move at its own cycle's winding
        cols = _thermal_columns(catalog, res.motor_index)
        t_out, d_out = warm_time.other_moves(move, catalog, factor, at_f, d, t, t_out, d_out, *cols)
    return res, t_out, d_out


__all__ = [
    "AMBIENT_DERATING",
    "BAD_DATA",
    "COUPLINGS",
    "CURRENT",
    "CURRENT_LIMITED",
    "DIRECTIONS",
    "DRIVE_MODES",
    "FLAGGED",
    "GEARHEAD_CONTINUOUS",
    "GEARHEAD_INERTIA",
    "GEARHEAD_SPEED",
    "GEARHEAD_TORQUE",
    "GEAR_EFFICIENCY",
    "HOLDING",
    "HOUSING_TAU",
    "INDUCTANCE",
    "INDUCTANCE_NEGLECTED",
    "JAM",
    "LOAD",
    "MECHANISMS",
    "MOTOR_FRICTION",
    "NO_SERIES_RESISTANCE",
    "NO_SOLUTION",
    "OBJECTIVES",
    "OVERDRIVE",
    "PROFILE_KINDS",
    "REASON_ARRAYS",
    "REASON_TEXT",
    "SERIES_MODES",
    "SPEED",
    "THERMAL",
    "VALID_RANGES",
    "VOLTAGE",
    "WINDING",
    "AxisResult",
    "AxisSpec",
    "EngineResult",
    "MoveSpec",
    "check_range",
    "evaluate",
    "other_moves",
    "resistance_factor",
]
