"""Explain one candidate: its move, its operating path, what other ratios, series resistors and moves would do.

:func:`explain` takes a move, a catalogue and one motor (with a catalogue gearhead, a fixed ideal ratio, direct
coupling, or the free ideal gear the engine would choose), evaluates that candidate **with the engine**
(:func:`motorsel.core.engine.evaluate` on a one-candidate catalogue, so ``explain`` and ``rank`` never
disagree) and returns an :class:`Explanation`: every number of the report and the sampled curves behind each
picture, all SI.  The profiles come from :mod:`motorsel.core.theory` (``velocity_profile``,
``position_profile``, ``reversal_time``, ...); the currents and powers from the ideal motor's circuit
(``k_e = V_n / N_m_inf``, ``k_t = Q_mo R_m / V_n``, resistance ``(1 + rho) R_m``, supply ``+U`` then ``-U``).

For a real axis (``MoveSpec.axis``: a mechanism, a mass or load forces) the explanation is the candidate's
loaded move instead (:mod:`motorsel.explain.axis`): the move the engine solved, re-solved at its ratio and
sampled exactly, in the axis's own units and at the motor; the paper's unloaded tables and sweeps are left out.

Presentation lives elsewhere: :mod:`motorsel.plots.explain_figs` draws the pictures,
:mod:`motorsel.cli.explain` prints the report.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from motorsel.core import engine as eng
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.errors import InputError
from motorsel.explain import plane
from motorsel.explain.axis import AXIS_ASSUMPTIONS, PROFILE_ASSUMPTION, axis_parts
from motorsel.explain.compare import compare
from motorsel.explain.curves import (
    fig3_position,
    inductive_move,
    min_time_at_ratio,
    move_curves,
    ratio_sweep,
    series_sweep,
    speed_torque_curves,
)
from motorsel.explain.cycle import CYCLE_ASSUMPTION
from motorsel.explain.datasheet import (
    AXIS_MOTOR_FIELDS,
    AXIS_USED_FOR,
    USED_FOR,
    _derived,
    _motor_values,
    _one_candidate,
)
from motorsel.explain.lookup import _original_row, find_motor, find_pair
from motorsel.explain.ranking import (
    Coupling,
    free_gear_rated_power,
    place_in_ranking,
    ranked_coupling,
    ranking,
)
from motorsel.explain.tables import _limits, _phases, direct_drive, general_moves
from motorsel.move import MoveRequest, override
from motorsel.rank_screen import engine_spec, screen
from motorsel.selection import RankResult, as_request

F = np.ndarray

ASSUMPTIONS: tuple[str, ...] = (
    "The motor has a linear speed-torque line: torque = stall torque x (1 - speed / no-load speed) at the "
    "applied voltage (ideal DC motor built from the datasheet's stall torque, no-load speed, terminal "
    "resistance and nominal voltage; k_e = V_n / N_m_inf, k_t = Q_mo R_m / V_n).",
    "The gear is lossless and stiff (a real gearhead's efficiency, backlash and compliance are ignored; the "
    "margin has to absorb them).",
    "There is no friction and no load torque: the motor only accelerates and decelerates inertia.",
    "The winding inductance is neglected (the current follows the voltage instantly; valid when the "
    "electrical time constant is much shorter than the move).",
    "The drive applies full voltage +U until torque reversal and -U after it (the paper's bang-bang move), "
    "so the load ends at rest exactly at the target distance.",
    "With a dwell the move is solved at the winding resistance of the temperature the cycle's own heat gives it "
    "(the steady mean, at most the max winding temperature); a single move at R_25. Thermal limits are steady-state "
    "averages.",
)
INDUCTANCE_SOLVED = ("The winding inductance is in the move (its L / R is a visible share of the move): the "
                     "time-optimal +U, -U, +U move of docs/inductance.md, the current continuous at each reversal.")


@dataclass(frozen=True, repr=False)
class Explanation:
    """Everything :func:`explain` computed (SI); in a notebook, a few lines or HTML tables
    (:mod:`motorsel.notebook`).

    Attributes
    ----------
    request : MoveRequest
        The move as evaluated (after ``distance`` / ``time`` overrides).
    motor : dict
        The motor's datasheet values used (SI) and, when read from a database, their original text.
    candidate : dict
        The engine's result for the candidate: the ``rank --json`` keys plus margin, required rated power,
        unchecked checks, mass and price.
    derived : dict
        ``T_m``, ``P_m``, ``tau_s``, ``P_l``, ``tau_s*``, ``Gamma*``, ``eta_opt`` per objective, the
        inertia-match ratio, the constants ``k_e``, ``k_t``.
    phases : dict
        Acceleration and deceleration phases, reversal time and speeds.
    limits : list of dict
        Each limit: name, value, limit, margin, status (``"ok"``, ``"exceeded"``, ``"unchecked"``, ``"none"``,
        ``"no move"``).
    general : dict
        Time for other distances and distance in other times (Eqs. 51, 52), at the operating supply and at
        the voltage limit.
    direct : dict
        Optimum motor inertia for direct coupling per objective and the catalogue motors closest to it.
    curves : dict
        The sampled arrays behind each picture: ``move``, ``speed_torque``, ``ratio_sweep``,
        ``series_sweep``, ``fig3``.
    assumptions : tuple of str
        The assumptions this result rests on (the paper's; for a real axis, the loaded model's).
    notes : list of str
        What the reader should know besides (a flagged motor; what is not shown for a real axis).
    axis : dict
        A real axis only (``MoveSpec.axis``): the mechanism, the load and the engine's axis quantities in the
        axis's own units (travel [m], speed [m/s], force [N]; a rotary load's in rad, rad/s, N m).  Then
        ``phases`` holds each direction's move (``up``, ``down``), ``curves`` the ``move`` and
        ``speed_torque`` of each direction, ``derived`` the motor's constants and the paper's unloaded optimum,
        and ``general`` and ``direct`` are empty (see :mod:`motorsel.explain.axis`).
    """

    request: MoveRequest
    coupling: Coupling
    motor: dict[str, Any]
    candidate: dict[str, Any]
    derived: dict[str, Any]
    phases: dict[str, Any]
    limits: list[dict[str, Any]]
    general: dict[str, Any]
    direct: dict[str, Any]
    curves: dict[str, dict[str, Any]]
    assumptions: tuple[str, ...] = ASSUMPTIONS
    notes: list[str] = field(default_factory=list)
    axis: dict[str, Any] = field(default_factory=dict)
    profiles: dict[str, Any] = field(default_factory=dict)
    """The optimal move beside a trapezoid and a triangle (:func:`motorsel.explain.compare.compare`)."""
    operating_points: list[dict[str, Any]] = field(default_factory=list)
    """The table under picture 2: peak torque, RMS torque, peak speed, holding torque and the continuous torque
    at the ambient, each with its limit and utilisation (:func:`motorsel.explain.plane.operating_points`)."""
    cycle: dict[str, Any] = field(default_factory=dict)
    """A duty cycle only (``MoveSpec.cycle``): each move's numbers (the engine's, with its headroom against the
    limits of its own), the totals per cycle, the bus, the binding move and the winding's periodic steady
    state (:func:`motorsel.explain.cycle.cycle_parts`); its curves are ``curves["cycle"]``."""

    @property
    def move(self) -> eng.MoveSpec:
        """The move (SI) as evaluated."""
        return self.request.spec

    def __repr__(self) -> str:
        from motorsel.notebook import explanation_repr

        return explanation_repr(self)

    def _repr_html_(self) -> str:
        from motorsel.notebook import explanation_html

        return explanation_html(self)

    def to_json_dict(self) -> dict[str, Any]:
        """All numbers and curves as plain JSON-able data (arrays as lists; non-finite floats kept)."""
        move = dataclasses.asdict(self.move)
        move["kinds"] = list(move["kinds"])
        move["load_power"] = self.derived["P_l"]
        move["source"] = self.request.source
        axis = {"axis": self.axis} if self.axis else {}
        cycle = {"cycle": self.cycle} if self.cycle else {}
        return _plain(
            {
                "move": move,
                "coupling": dataclasses.asdict(self.coupling),
                "motor": self.motor,
                "candidate": self.candidate,
                "derived": self.derived,
                "phases": self.phases,
                "limits": self.limits,
                "general": self.general,
                "direct": self.direct,
                "assumptions": list(self.assumptions),
                "notes": list(self.notes),
                **axis,
                **cycle,
                "profiles": self.profiles,
                "operating_points": self.operating_points,
                "curves": self.curves,
            }
        )


def _plain(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return [_plain(v) for v in obj.tolist()]
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, Mapping):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_plain(v) for v in obj]
    return obj


# --------------------------------------------------------------------------------------------------
# The call
# --------------------------------------------------------------------------------------------------


def explain(
    move: MoveRequest | eng.MoveSpec | Mapping[str, Any] | str | Path,
    vendor: str,
    part_number: str,
    catalog: CatalogArrays | str | None = None,
    *,
    coupling: Coupling | None = None,
    distance: float | None = None,
    move_time: float | None = None,
    original: Mapping[str, Any] | None = None,
    samples: int = 401,
    closest: int = 8,
) -> Explanation:
    """Explain motor ``vendor part_number`` with one coupling for a move.

    Parameters
    ----------
    move : MoveRequest, MoveSpec, dict, str or Path
        The move (as for :func:`motorsel.selection.rank`).
    vendor, part_number : str
        The motor.
    catalog : CatalogArrays, str or None
        The catalogue (arrays, a database URL, or None for the default database).
    coupling : Coupling, optional
        Default: the motor's best coupling in ``motorsel rank``'s ranking of the move (its row there); where
        none of its couplings is ranked, the free ideal gear the engine chooses for the move's objective and
        ratio range.
    distance : float, optional
        Override of the move distance ``N_ls`` [rad].
    move_time : float, optional
        Override of the move time ``T_s`` [s].
    original : mapping, optional
        The motor's database row as :func:`motorsel.catalog.browse.show_row` returns it (original text and
        units); read from the database when ``catalog`` is a URL or None.
    samples : int
        Points per sampled curve.
    closest : int
        How many catalogue motors to list as closest to the direct-drive optimum inertia.

    Returns
    -------
    Explanation

    Raises
    ------
    CatalogError
        Unknown motor, or a gearhead not compatible with it.
    InputError
        A non-positive ratio, distance or time.
    """
    request = as_request(move)
    for value, where, key in ((distance, "--distance", "distance"), (move_time, "--time", "move_time")):
        if value is not None and not (math.isfinite(value) and value > 0):
            raise InputError(f"{where} {value!r}: expected a positive finite value")
        accepted = None if value is None else eng.check_range(key, value)
        if accepted:
            raise InputError(f"{where} {value:g}: outside the supported range {accepted}")
    request = override(request, distance=distance, move_time=move_time)
    chosen = coupling is not None
    coupling = coupling or Coupling()
    if coupling.kind not in eng.COUPLINGS:
        raise InputError(f"coupling {coupling.kind!r}: expected one of {', '.join(eng.COUPLINGS)}")
    if coupling.ratio is not None:
        if not (math.isfinite(coupling.ratio) and coupling.ratio > 0):
            raise InputError(f"--ratio {coupling.ratio!r}: expected a gear ratio > 0 (motor turns per load turn)")
        accepted = eng.check_range("ratio", coupling.ratio)
        if accepted:
            raise InputError(f"--ratio {coupling.ratio:g}: outside the supported gear ratios {accepted}")

    if isinstance(catalog, CatalogArrays):
        arrays = catalog
    else:
        from motorsel.selection import load_catalog

        arrays = load_catalog(catalog)
        if original is None:
            original = _original_row(catalog, vendor, part_number)
    mi = find_motor(arrays, vendor, part_number)
    ranked = ranking(request, arrays)
    if not chosen:
        coupling = ranked_coupling(request, ranked, arrays, mi) or coupling
    pi = -1
    if coupling.kind == "gearhead":
        if not (coupling.gearhead_vendor and coupling.gearhead_part_number):
            raise InputError("--gearhead needs a vendor and a part number, e.g. --gearhead maxon 203115")
        pi = find_pair(arrays, mi, coupling.gearhead_vendor, coupling.gearhead_part_number)

    if request.spec.drive_mode == "servo" or request.spec.profile != "optimal":
        # the servo move and a prescribed profile are the loaded engine's (the paper's move as a plain axis)
        request = dataclasses.replace(request, spec=eng.as_axis(request.spec))
    spec = engine_spec(request)  # ("auto" sized for the margin)
    request = dataclasses.replace(request, spec=spec)
    base = dataclasses.replace(spec, include_flagged=True)
    if coupling.kind == "gear" and coupling.ratio is not None:
        base = dataclasses.replace(base, ratio_min=float(coupling.ratio), ratio_max=float(coupling.ratio))
    one = _one_candidate(arrays, mi, pi)
    cspec = dataclasses.replace(base, kinds=(coupling.kind,))
    creq = dataclasses.replace(request, spec=cspec)
    res = screen(creq, eng.evaluate(cspec, one))  # the margin of [rank] margin / --margin, as rank applies it
    rr = RankResult(creq, one, res, include_infeasible=True)
    cand = rr.candidate(0)
    cand["reasons"] = rr.reason_texts(0)
    # its place in `motorsel rank` for the same move file, among the candidates and the motors (ranking.py)
    cand.update(place_in_ranking(request, ranked, arrays, mi, pi, coupling))
    cand["required_ratio"] = _required_ratio(spec, one) if coupling.kind != "gear" or coupling.ratio is not None else (
        cand["gear_ratio"])  # fmt: skip
    ref = free_gear_rated_power(ranked, arrays, mi) if spec.axis is not None else None
    if ref is not None:  # a real axis's fit: against the motor's free gear, which rank evaluated (one has none)
        cand["fit"] = cand["required_rated_power"] / ref
    if bool(arrays.motors.flagged[mi]):
        cand["flagged"] = True

    axis = spec.axis is not None
    motor = _motor_values(arrays, mi, original, *((AXIS_MOTOR_FIELDS, AXIS_USED_FOR) if axis else ()))
    gh = None
    if pi >= 0:
        p = arrays.pairs
        gh = {
            "vendor": str(p.vendor[pi]),
            "part_number": str(p.part_number[pi]),
            "kind": str(p.kind[pi]),
            "ratio": float(p.ratio[pi]),
            "inertia": float(p.inertia[pi]),
            "efficiency": float(p.efficiency[pi]),
            "max_intermittent_torque": float(p.max_intermittent_torque[pi]),
            "mass": float(p.mass[pi]),
        }
    motor["gearhead"] = gh

    if axis:
        return _explain_axis(request, cspec, coupling, one, res, cand, motor, samples, bool(arrays.motors.flagged[mi]))
    d = _derived(cspec, motor, cand, gh)
    warm = _at_winding(motor, float(eng.resistance_factor(res, one)[0]))  # the motor the move was solved for
    curves = {
        "move": move_curves(cspec, warm, cand, samples, with_l := inductive_move(cspec, one, res)),
    }
    curves["speed_torque"] = speed_torque_curves(cspec, warm, cand, curves["move"])
    curves["ratio_sweep"] = ratio_sweep(cspec, arrays, mi, cand, warm, samples)
    curves["series_sweep"] = series_sweep(cspec, one, coupling.kind, cand)
    curves["fig3"] = fig3_position(cand)
    phases = _phases(cspec, cand, d, curves["move"])
    limits = _limits(cand, res)
    points = plane.add(curves["speed_torque"], limits, spec=cspec, motors=one.motors, cand=cand, k_t=d["k_t"],
                       k_e=d["k_e"], travel=cand["gear_ratio"] * cspec.distance, holding_torque=0.0)  # fmt: skip
    general = general_moves(cspec, cand, motor, one, inductive_move=with_l)
    direct = direct_drive(request, arrays, mi, closest)
    notes = []
    if bool(arrays.motors.flagged[mi]):
        notes.append("This motor is flagged by a catalogue consistency check; rank leaves it out by default.")
    return Explanation(
        request=dataclasses.replace(request, spec=cspec),
        coupling=coupling,
        motor=motor,
        candidate=cand,
        derived=d,
        phases=phases,
        limits=limits,
        general=general,
        direct=direct,
        curves=curves,
        assumptions=ASSUMPTIONS if with_l is None else tuple(
            INDUCTANCE_SOLVED if a.startswith("The winding inductance") else a for a in ASSUMPTIONS),
        notes=notes,
        profiles=compare(cspec, one, res),
        operating_points=points,
    )


def _at_winding(motor: dict[str, Any], factor: float) -> dict[str, Any]:
    """``motor`` with the winding at ``factor`` times its ``R_25`` (the warm winding the engine solved the move
    at: the same ``k_t``, ``k_e`` and no-load speed, the stall torque ``k_t V_n / R``), for the curves."""
    v = dict(motor["values"])
    v["terminal_resistance"] = v["terminal_resistance"] * factor
    v["stall_torque"] = v["stall_torque"] / factor
    return {**motor, "values": v}


def _explain_axis(
    request: MoveRequest,
    cspec: eng.MoveSpec,
    coupling: Coupling,
    one: CatalogArrays,
    res: eng.EngineResult,
    cand: dict[str, Any],
    motor: dict[str, Any],
    samples: int,
    flagged: bool,
) -> Explanation:
    """The explanation of a real axis: the loaded move (see :mod:`motorsel.explain.axis`) and the limits."""
    parts = axis_parts(cspec, one, res, cand, motor, samples)
    parts["axis"]["ratio_range"] = [request.spec.ratio_min, request.spec.ratio_max]  # the move file's, not --ratio
    notes = list(parts["notes"])
    limits = _limits(cand, res)
    points = []
    if parts["curves"]:  # the motor's travel per move, and the largest holding torque over the directions
        d, ph = parts["derived"], parts["phases"]
        n = parts["axis"]["motor_per_load"]
        hold = max(abs(p["holding_torque"]) for p in ph.values())
        if cspec.cycle:  # the RMS point's mean speed: every move's travel over the period
            travel = n * sum(m.distance for m in cspec.cycle)
            period = sum(m.move_time + m.dwell for m in cspec.cycle)
        else:
            travel, period = n * cspec.distance, None
        points = plane.add(parts["curves"]["speed_torque"], limits, spec=cspec, motors=one.motors, cand=cand,
                           k_t=d["k_t"], k_e=d["k_e"], travel=travel, holding_torque=hold,
                           period=period)  # fmt: skip
    if flagged:
        notes.append("This motor is flagged by a catalogue consistency check; rank leaves it out by default.")
    return Explanation(
        request=dataclasses.replace(request, spec=cspec),
        coupling=coupling,
        motor=motor,
        candidate=cand,
        derived=parts["derived"],
        phases=parts["phases"],
        limits=limits,
        general={},
        direct={},
        curves=parts["curves"],
        assumptions=_axis_assumptions(cspec),
        notes=notes,
        axis=parts["axis"],
        profiles=compare(cspec, one, res),
        operating_points=points,
        cycle=parts["cycle"],
    )


def _axis_assumptions(spec: eng.MoveSpec) -> tuple[str, ...]:
    """:data:`AXIS_ASSUMPTIONS` for ``spec``: a cycle's thermal wording; a prescribed profile's drive."""
    out = [*AXIS_ASSUMPTIONS[:-1], CYCLE_ASSUMPTION if spec.cycle else AXIS_ASSUMPTIONS[-1]]
    if spec.profile != "optimal":  # the drive sentence (the bang-bang move's) is the profile's
        i = next(i for i, a in enumerate(out) if a.startswith("The drive applies full voltage"))
        out[i] = PROFILE_ASSUMPTION.format(kind=spec.profile)
    return tuple(out)


def _required_ratio(spec: eng.MoveSpec, one: CatalogArrays) -> float:
    """The ratio of the motor's ideal gear for the move (its ``required_ratio`` in ``rank``), NaN for bad data."""
    g = eng.evaluate(dataclasses.replace(spec, include_flagged=True, kinds=("gear",)), one)
    return math.nan if int(g.reasons[0]) & eng.BAD_DATA else float(g.gear_ratio[0])


__all__ = [
    "ASSUMPTIONS",
    "USED_FOR",
    "Coupling",
    "Explanation",
    "direct_drive",
    "explain",
    "find_motor",
    "find_pair",
    "general_moves",
    "min_time_at_ratio",
    "move_curves",
    "ratio_sweep",
    "series_sweep",
    "speed_torque_curves",
]
