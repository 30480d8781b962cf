"""motorsel.explain: the explained candidate against the engine, the theory, an ODE integration of the motor,
and the sweeps' optima; the pictures and their data; exact error texts."""

from __future__ import annotations

import dataclasses
import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from selection_helpers import MOVE_TOML, bundled_catalog, bundled_db_url, small_catalog  # noqa: F401

from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.errors import CatalogError, InputError
from motorsel.explain import Coupling, explain
from motorsel.move import parse_move_text
from motorsel.selection import _subset, rank

COUPLINGS = {
    "gear": Coupling(),
    "gearhead": Coupling("gearhead", gearhead_vendor="maxon", gearhead_part_number="203115"),
    "direct": Coupling("direct"),
    "ratio": Coupling("gear", ratio=4.0),
}


@pytest.fixture(scope="module")
def catalog():
    return small_catalog()


@pytest.fixture(scope="module")
def request_():
    return parse_move_text(MOVE_TOML, source="move.toml")


@pytest.fixture(scope="module")
def explained(catalog, request_):
    return {k: explain(request_, "maxon", "148867", catalog, coupling=c) for k, c in COUPLINGS.items()}


def _rel(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


# ---- the engine's evaluation, not a second one ----------------------------------------------------------


def test_free_gear_candidate_is_ranks_candidate(catalog, request_, explained) -> None:
    rr = rank(request_, catalog, include_infeasible=True, top=0, kinds=("gear",))
    i = next(j for j in range(len(rr.engine)) if rr.catalog.motors.part_number[rr.engine.motor_index[j]] == "148867")
    theirs = rr.candidate(i)
    mine = explained["gear"].candidate
    for key in ("gear_ratio", "eta", "eta_opt", "fit", "voltage", "peak_current", "min_move_time", "margin"):
        assert mine[key] == theirs[key], key
    assert mine["reasons"] == rr.reason_texts(i)


def test_gearhead_candidate_is_ranks_candidate(catalog, request_, explained) -> None:
    rr = rank(request_, catalog, include_infeasible=True, top=0, kinds=("gearhead",))
    i = next(j for j in range(len(rr.engine)) if rr.catalog.pairs.part_number[rr.engine.pair_index[j]] == "203115")
    for key in ("gear_ratio", "eta", "voltage", "peak_torque", "min_move_time"):
        assert explained["gearhead"].candidate[key] == rr.candidate(i)[key], key
    assert explained["gearhead"].candidate["gear_ratio"] == 12.25
    assert explained["direct"].candidate["gear_ratio"] == 1.0
    assert explained["ratio"].candidate["gear_ratio"] == pytest.approx(4.0, rel=1e-14)


# ---- curves against the theory and the ODE ---------------------------------------------------------------


@pytest.mark.parametrize("kind", list(COUPLINGS))
def test_move_curves_end_at_target_at_rest(explained, request_, kind) -> None:
    ex = explained[kind]
    mv = ex.curves["move"]
    c = ex.candidate
    assert mv["position"][0] == 0.0 and _rel(mv["position"][-1], request_.spec.distance) < 1e-12
    assert abs(mv["load_speed"][-1]) < 1e-9 * np.max(mv["load_speed"])
    assert _rel(np.max(mv["motor_speed"]), c["peak_speed"]) < 1e-12
    assert _rel(np.max(np.abs(mv["current"])), c["peak_current"]) < 1e-12
    # the sampled supply power, integrated by the trapezoid rule, is the engine's average input power
    avg = np.trapezoid(mv["supply_power"], mv["time"]) / request_.spec.move_time
    assert _rel(avg, c["input_power_avg"]) < 1e-4
    # the position is the integral of the speed
    pos = np.concatenate([[0.0], np.cumsum(0.5 * (mv["load_speed"][1:] + mv["load_speed"][:-1]) * np.diff(mv["time"]))])
    assert np.max(np.abs(pos - mv["position"])) < 1e-4 * request_.spec.distance


@pytest.mark.parametrize("kind", list(COUPLINGS))
def test_move_curves_match_ode_integration(explained, catalog, request_, kind) -> None:
    """Integrate the motor from its equations: ``J dw/dt = k_t i`` with ``i = (u - k_e w) / (R_m (1 + rho))``,
    ``u = +U`` then ``-U`` (the paper's move); where the engine solved the move with the winding inductance (the RE 40's
    ``L / R`` is 0.46 % of this 60 ms move) also ``L di/dt = u - R i - k_e w`` and ``u = +U`` again from the second
    switch.  ``w`` is the motor speed."""
    ex = explained[kind]
    c = ex.candidate
    m = catalog.motors
    j = 1  # the RE 40 148867
    vn, n0, q0, rm = m.nominal_voltage[j], m.no_load_speed[j], m.stall_torque[j], m.terminal_resistance[j]
    ke, kt = vn / n0, q0 * rm / vn
    i_m = m.rotor_inertia[j] + (catalog.pairs.inertia[1] if kind == "gearhead" else 0.0)
    g = c["gear_ratio"]
    inertia = i_m + request_.spec.load_inertia / g**2  # reflected to the motor shaft
    r_tot = rm * (1.0 + c["rho"])
    u0 = c["voltage"]
    t_r = ex.phases["reversal_time"]
    t_2 = ex.phases.get("second_switch_time")
    ts = request_.spec.move_time
    ind = float(m.terminal_inductance[j])
    mv = ex.curves["move"]
    t = mv["time"]
    if t_2 is None:  # the paper's move (no inductance)

        def rhs(_t, y, u):
            w = y[1]
            return [w, kt * (u - ke * w) / r_tot / inertia]

        acc = solve_ivp(rhs, (0.0, t_r), [0.0, 0.0], args=(u0,), rtol=1e-12, atol=1e-14, dense_output=True)
        dec = solve_ivp(rhs, (t_r, ts), acc.y[:, -1], args=(-u0,), rtol=1e-12, atol=1e-14, dense_output=True)
        end = dec.y[:, -1]
        first = ~mv["decelerating"]
        w_ode = np.where(first, acc.sol(np.minimum(t, t_r))[1], dec.sol(np.maximum(t, t_r))[1])
        th_ode = np.where(first, acc.sol(np.minimum(t, t_r))[0], dec.sol(np.maximum(t, t_r))[0])
        i_ode = np.where(first, (u0 - ke * w_ode) / r_tot, (-u0 - ke * w_ode) / r_tot)
    else:  # with the winding inductance: +U, -U, +U

        def rhs_l(_t, y, u):
            return [y[1], kt * y[2] / inertia, (u - r_tot * y[2] - ke * y[1]) / ind]

        y, segs = [0.0, 0.0, 0.0], []
        for u, ta, tb in ((u0, 0.0, t_r), (-u0, t_r, t_2), (u0, t_2, ts)):
            atol = 1e-15 * np.array([1.0, c["peak_speed"], c["peak_current"]])
            sol = solve_ivp(rhs_l, (ta, tb), y, args=(u,), method="DOP853", rtol=1e-12, atol=atol, dense_output=True)
            segs.append((ta, tb, sol))
            y = sol.y[:, -1]
        end = y
        states = np.zeros((3, t.size))
        for ta, tb, sol in segs:
            inside = (t >= ta) & (t <= tb)
            states[:, inside] = sol.sol(t[inside])
        th_ode, w_ode, i_ode = states
        assert abs(end[2]) < 1e-6 * c["peak_current"]
    # ends at the target distance, at rest
    assert _rel(end[0] / g, request_.spec.distance) < 1e-6
    assert abs(end[1]) < 1e-6 * c["peak_speed"]
    assert np.max(np.abs(w_ode - mv["motor_speed"])) < 1e-6 * c["peak_speed"]
    assert np.max(np.abs(th_ode / g - mv["position"])) < 1e-6 * request_.spec.distance
    assert np.max(np.abs(i_ode - mv["current"])) < 1e-6 * c["peak_current"]


def test_the_explained_moves_are_the_ones_with_inductance(explained) -> None:
    """The RE 40's L / R (0.27 ms) is 0.46 % of this move: above the 0.1 % share, its move is solved with L."""
    assert all(ex.phases["second_switch_time"] is not None for ex in explained.values())


# ---- sweeps ----------------------------------------------------------------------------------------------


def test_ratio_sweep_minimum_at_computed_optimum(explained, request_, catalog) -> None:
    ex = explained["gear"]
    rs = ex.curves["ratio_sweep"]
    m = catalog.motors
    # the sampled curve's smallest point is next to the engine's fastest ratio (grid spacing)
    k = int(np.argmin(rs["min_move_time"]))
    step = math.log(rs["ratio"][1] / rs["ratio"][0])
    assert abs(math.log(rs["ratio"][k] / rs["optimum_ratio"])) <= step
    assert rs["optimum_time"] <= float(np.min(rs["min_move_time"])) * (1.0 + 1e-9)
    # the voltage-only curve is Eq. 52, written out here independently of motorsel.core.theory; the
    # limit-aware curve never beats it, and meets it where only the voltage binds
    t_ms = ex.candidate["T_m"] * (1.0 + ex.candidate["rho"])
    n_star = request_.spec.voltage_max / m.nominal_voltage[1] * m.no_load_speed[1]
    i_m, i_l, n_ls = m.rotor_inertia[1], request_.spec.load_inertia, request_.spec.distance

    def eq52(g: float) -> float:
        eta = g * g * i_m / (i_l + g * g * i_m)
        return 2.0 * t_ms / eta * math.acosh(math.exp(eta * n_ls * g / (2.0 * t_ms * n_star)))

    written = np.array([eq52(float(g)) for g in rs["ratio"]])
    assert np.max(np.abs(rs["voltage_only"] / written - 1.0)) < 1e-9  # acosh(exp(x)) above cancels at small x
    assert np.all(rs["min_move_time"] >= rs["voltage_only"] * (1.0 - 1e-12))
    # the curve at the candidate's own (free-gear) ratio is the engine's minimum move time
    own = explain(request_, "maxon", "148867", catalog, coupling=Coupling("gear", ratio=ex.candidate["gear_ratio"]))
    assert _rel(own.candidate["min_move_time"], ex.candidate["min_move_time"]) < 1e-9


def test_ratio_sweep_gearhead_points_are_engine_values(explained, catalog, request_) -> None:
    pts = explained["gear"].curves["ratio_sweep"]["gearheads"]
    assert pts["part_number"] == ["203113", "203115", "203120", "203130"]
    rr = rank(request_, catalog, include_infeasible=True, top=0, kinds=("gearhead",))
    gearheads = rr.engine.coupling == 1  # rank evaluates each motor's ideal gear too (its required ratio)
    assert np.array_equal(pts["min_move_time"], rr.engine.min_move_time[gearheads])
    assert explained["gearhead"].candidate["min_move_time"] == pts["min_move_time"][1]


def test_series_sweep_is_engine_and_never_raises_required_power(explained) -> None:
    ss = explained["gear"].curves["series_sweep"]
    assert ss["rho"][0] == 0.0
    assert ss["required_rated_power"][0] == explained["gear"].candidate["required_rated_power"]
    assert np.all(np.diff(ss["required_rated_power"]) <= 1e-12 * ss["required_rated_power"][0])


def test_general_moves_pass_through_the_design_move(explained, request_) -> None:
    for ex in explained.values():
        gm = ex.general
        one = list(gm["factors"]).index(1.0)
        assert _rel(gm["time_at_operating_voltage"][one], request_.spec.move_time) < 1e-9
        assert _rel(gm["distance_at_operating_voltage"][one], request_.spec.distance) < 1e-9
        assert _rel(gm["time_within_limits"][one], ex.candidate["min_move_time"]) < 1e-9
        assert np.all(np.diff(gm["time_within_limits"]) > 0)
        # the farthest move in the design time is the design distance for a candidate at its limit
        assert np.all(np.diff(gm["distance_within_limits"]) > 0)
        if ex.candidate["feasible"]:
            assert gm["distance_within_limits"][one] >= request_.spec.distance * (1 - 1e-9)


def test_direct_drive_optimum_inertia_gives_optimum_eta(explained, request_) -> None:
    from motorsel.core import optimum, theory

    dd = explained["gear"].direct
    tau = dd["this_motor"]["tau_s_star"]
    for obj, v in dd["this_motor"]["optimum"].items():
        # with I_m = I_m_op and G = 1 the inertia ratio is the optimum one
        assert _rel(float(theory.eta_from_gear(1.0, v["optimum_inertia"], request_.spec.load_inertia)),
                    float(optimum.optimal_eta(tau, obj))) < 1e-12  # fmt: skip
    gaps = [abs(math.log(r["inertia_ratio_to_optimum"])) for r in dd["closest"]]
    assert gaps == sorted(gaps)


# ---- pictures ---------------------------------------------------------------------------------------------


def test_every_picture_written_and_valid(explained, tmp_path: Path) -> None:
    from motorsel.plots.explain_figs import plot_explanation

    files = plot_explanation(explained["gearhead"], tmp_path / "figs")
    assert [f.name for f in files] == [
        f"explain_{n}_{s}.{x}"
        for n, s in enumerate(("move", "speed_torque", "ratio_sweep", "series_sweep", "fig3", "utilisation"), 1)
        for x in ("png", "svg")
    ]
    for f in files:
        data = f.read_bytes()
        assert len(data) > 10_000
        if f.suffix == ".png":
            assert data[:8] == b"\x89PNG\r\n\x1a\n"
        else:
            assert ET.fromstring(data).tag.endswith("svg")


def test_figure_lines_are_the_json_curves(explained) -> None:
    from motorsel.plots.explain_figs import FIGURES

    ex = explained["gear"]
    curves = json.loads(json.dumps(ex.to_json_dict()))["curves"]
    rpm = 60.0 / (2.0 * math.pi)
    expect = {
        "move": {"motor_speed": ("time", 1e3, "motor_speed", rpm), "current": ("time", 1e3, "current", 1.0),
                 "supply_power": ("time", 1e3, "supply_power", 1.0),
                 "position": ("time", 1e3, "position", 180.0 / math.pi)},
        "speed_torque": {"path": ("path_torque", 1e3, "path_speed", rpm)},
        "ratio_sweep": {"ideal_gear": ("ratio", 1.0, "min_move_time", 1e3)},
        "series_sweep": {"required_rated_power": ("rho", 1.0, "required_rated_power", 1.0),
                         "motor_dissipation_avg": ("rho", 1.0, "motor_dissipation_avg", 1.0)},
    }  # fmt: skip
    for name, lines in expect.items():
        fig = FIGURES[name](ex)
        drawn = {ln.get_gid(): ln for ax in fig.axes for ln in ax.get_lines() if ln.get_gid()}
        for gid, (xk, xs, yk, ys) in lines.items():
            np.testing.assert_allclose(drawn[gid].get_xdata(), np.asarray(curves[name][xk]) * xs, rtol=1e-15)
            np.testing.assert_allclose(drawn[gid].get_ydata(), np.asarray(curves[name][yk]) * ys, rtol=1e-15)
    fig = FIGURES["fig3"](ex)
    drawn = {ln.get_gid(): ln for ln in fig.axes[0].get_lines() if ln.get_gid()}
    for obj in ("rated", "peak", "average"):
        np.testing.assert_array_equal(drawn[f"eta_opt_{obj}"].get_ydata(), curves["fig3"]["eta_opt"][obj])


# ---- errors -----------------------------------------------------------------------------------------------


def test_unknown_motor(catalog, request_) -> None:
    with pytest.raises(CatalogError) as exc:
        explain(request_, "maxon", "148868", catalog)
    assert str(exc.value) == "no maxon motor with part number '148868' in the catalogue; did you mean 148867?"
    with pytest.raises(CatalogError) as exc:
        explain(request_, "acme", "1", catalog)
    assert str(exc.value) == (
        "no motor of vendor 'acme' in the catalogue; vendors: =HYPERLINK(\"x\"), maxon"
    )


def test_gearhead_not_compatible(catalog, request_) -> None:
    with pytest.raises(CatalogError) as exc:
        explain(request_, "maxon", "110045", catalog, coupling=COUPLINGS["gearhead"])
    assert str(exc.value) == (
        "gearhead maxon 203115 is not compatible with motor maxon 110045: the catalogue lists no compatible "
        "gearhead for this motor (use --ratio G for an ideal gear, or --direct)"
    )
    # 203130 fits another motor only (moved to motor 0 here): it exists, it does not fit
    p = catalog.pairs
    elsewhere = dataclasses.replace(
        catalog, pairs=dataclasses.replace(p, motor_index=np.where(p.part_number == "203130", 0, p.motor_index))
    )
    with pytest.raises(CatalogError) as exc:
        explain(request_, "maxon", "148867", elsewhere, coupling=Coupling("gearhead", None, "maxon", "203130"))
    assert str(exc.value) == (
        "gearhead maxon 203130 is not compatible with motor maxon 148867 (3 compatible gearheads in the "
        "catalogue; closest compatible: 203120, 203113, 203115; list them with `motorsel catalog gearheads maxon "
        "148867`)"
    )


def test_no_such_gearhead_is_told_from_not_compatible(catalog, request_) -> None:
    """A part number in no motor's list is "no such gearhead" (it said "not compatible", as if it existed)."""
    with pytest.raises(CatalogError) as exc:
        explain(request_, "maxon", "148867", catalog, coupling=Coupling("gearhead", None, "maxon", "203116"))
    assert str(exc.value) == (
        "no such gearhead: maxon 203116 is not in the catalogue; did you mean 203115, 203113, 203130? (the "
        "gearheads of motor maxon 148867: `motorsel catalog gearheads maxon 148867`)"
    )
    with pytest.raises(CatalogError) as exc:
        explain(request_, "maxon", "148867", catalog, coupling=Coupling("gearhead", None, "Maxxon", "203115"))
    assert str(exc.value) == (
        "no such gearhead: Maxxon 203115 is not in the catalogue; did you mean 'maxon'? gearhead vendors: maxon "
        "(the gearheads of motor maxon 148867: `motorsel catalog gearheads maxon 148867`)"
    )


def test_bad_ratio_and_overrides(catalog, request_) -> None:
    with pytest.raises(InputError) as exc:
        explain(request_, "maxon", "148867", catalog, coupling=Coupling("gear", ratio=0.0))
    assert str(exc.value) == "--ratio 0.0: expected a gear ratio > 0 (motor turns per load turn)"
    with pytest.raises(InputError) as exc:
        explain(request_, "maxon", "148867", catalog, move_time=-1.0)
    assert str(exc.value) == "--time -1.0: expected a positive finite value"


def test_distance_and_time_overrides(catalog, request_) -> None:
    ex = explain(request_, "maxon", "148867", catalog, distance=math.pi, move_time=0.1)
    assert ex.move.distance == math.pi and ex.move.move_time == 0.1
    assert _rel(ex.curves["move"]["position"][-1], math.pi) < 1e-12
    same = rank(dataclasses.replace(request_.spec, distance=math.pi, move_time=0.1, kinds=("gear",)), catalog,
                include_infeasible=True, top=0)  # fmt: skip
    assert ex.candidate["eta"] == same.candidate(1)["eta"]


def test_rank_is_the_place_in_motorsel_rank(explained, request_, catalog) -> None:
    """Issue 8.3: explain --json's "rank" was explain's own (1 of 1); it is now the candidate's place in the
    ranking of the same move file, with the number ranked."""
    rr = rank(request_, catalog, include_infeasible=True, top=0)
    for kind in ("gear", "gearhead", "direct"):
        c = explained[kind].candidate
        want = None
        for j in range(len(rr.engine)):
            o = rr.candidate(j)
            same = o["part_number"] == "148867" and o["coupling"] == kind
            if kind == "gearhead":
                same &= o["gearhead_part_number"] == "203115"
            if same:
                want = o["rank"]
        assert c["rank"] == want
        assert c["ranked_among"] == rr.feasible
    top = rr.candidate(int(rr.engine.order[0]))
    coupling = {"gear": Coupling(), "direct": Coupling("direct")}.get(top["coupling"]) or Coupling(
        "gearhead", gearhead_vendor=top["gearhead_vendor"], gearhead_part_number=top["gearhead_part_number"]
    )
    first = explain(request_, top["vendor"], top["part_number"], catalog, coupling=coupling)
    assert first.candidate["rank"] == 1
    assert explained["ratio"].candidate["rank"] is None  # a fixed --ratio is not a candidate of rank


# ---- the default coupling: the motor's row in motorsel rank ------------------------------------------------

BUYABLE_TOML = MOVE_TOML.replace('kinds = ["gear", "gearhead", "direct"]', 'kinds = ["gearhead", "direct"]')


def test_default_coupling_is_the_motors_row_in_rank(bundled_catalog) -> None:  # noqa: F811
    """Without a coupling, explain shows the motor's row in ``motorsel rank`` (its best listed coupling, a
    catalogue gearhead or direct here), with that row's numbers and its place among the motors; a motor with no
    feasible listed coupling gets the free ideal gear, not ranked.  (The bundled motors with 600 of their
    gearhead pairs.)"""
    keep = np.zeros(len(bundled_catalog.pairs), dtype=bool)
    keep[np.random.default_rng(2).choice(keep.size, 600, replace=False)] = True
    catalog = CatalogArrays(bundled_catalog.motors, _subset(bundled_catalog.pairs, keep))
    request = parse_move_text(BUYABLE_TOML, source="move.toml")
    rr = rank(request, catalog, top=0)
    assert len(rr.rows) >= 4 and {r["coupling"] for r in rr.rows} == {"gearhead", "direct"}
    for row in rr.rows[:2]:
        c = explain(request, row["vendor"], row["part_number"], catalog).candidate
        assert (c["coupling"], c.get("gearhead_part_number")) == (row["coupling"], row.get("gearhead_part_number"))
        for key in ("motor_rank", "more_couplings", "best_of_motor", "gear_ratio", "voltage", "margin"):
            assert c[key] == row[key], key
        assert c["motors_ranked"] == rr.motors_ranked and c["rank"] is not None
    ranked = {r["part_number"] for r in rr.rows}
    m = catalog.motors
    outside = next(str(p) for p, v in zip(m.part_number, m.vendor, strict=True) if v == "maxon" and p not in ranked)
    c = explain(request, "maxon", outside, catalog).candidate
    assert c["coupling"] == "gear" and c["motor_rank"] is None and c["rank"] is None


@pytest.mark.parametrize(
    ("cand", "text"),
    [
        ({"motor_rank": 1, "motors_ranked": 246, "rank": 1, "ranked_among": 1614, "best_of_motor": True,
          "more_couplings": 0},
         "Ranking: motor #1 of 246 in `motorsel rank` for this move file, this coupling its row (candidate 1 of "
         "1614; no other feasible coupling of this motor)."),
        ({"motor_rank": 3, "motors_ranked": 246, "rank": 9, "ranked_among": 1614, "best_of_motor": False,
          "more_couplings": 2},
         "Ranking: motor #3 of 246 in `motorsel rank` for this move file, its row another coupling; this one is "
         "candidate 9 of 1614 (2 other feasible couplings of this motor: --expand)."),
        ({"motor_rank": 1, "motors_ranked": 246, "rank": None, "ranked_among": 1614, "best_of_motor": False,
          "more_couplings": 1},
         "Ranking: motor #1 of 246 in `motorsel rank` for this move file with another coupling (1 feasible "
         "coupling of this motor: --expand); this coupling is not ranked."),
        ({"motor_rank": None, "motors_ranked": 246, "rank": None, "ranked_among": 1614, "best_of_motor": False,
          "more_couplings": 0},
         "Ranking: not in `motorsel rank` for this move file (no listed coupling of this motor is feasible)."),
    ],
    ids=["its-row", "another-row", "not-ranked-coupling", "not-ranked-motor"],
)  # fmt: skip
def test_ranking_text(cand: dict, text: str) -> None:
    from types import SimpleNamespace

    from motorsel.cli.explain import ranking_text

    assert ranking_text(SimpleNamespace(candidate=cand)) == text


@pytest.mark.parametrize("kind", ["gear", "gearhead", "direct"])
def test_series_sweep_in_one_evaluation_is_one_evaluation_per_rho(kind: str, bundled_catalog) -> None:  # noqa: F811
    """Picture 4's sweep solves one copy of the candidate per ``rho`` in a single evaluation
    (``evaluate(..., series_ratio=...)``); every number is the one an evaluation at that ``series_value`` gives,
    bit for bit: pick_and_place (winding inductance solved, warm winding iterated over the 200 ms cycle)."""
    from motorsel.core import engine as eng
    from motorsel.core.candidates import build
    from motorsel.explain.curves import copies
    from motorsel.explain.datasheet import _one_candidate
    from motorsel.selection import evaluated_spec

    path = Path(__file__).resolve().parents[1] / "data" / "examples" / "pick_and_place.toml"
    spec = evaluated_spec(parse_move_text(path.read_text(encoding="utf-8"), source=str(path)))
    cat = bundled_catalog
    mi = int(np.flatnonzero(cat.motors.terminal_inductance > 0.0)[40])
    pi = int(np.flatnonzero(cat.pairs.motor_index == mi)[0]) if kind == "gearhead" else -1
    one = _one_candidate(cat, mi, pi)
    spec = dataclasses.replace(spec, kinds=(kind,), include_flagged=True)
    rhos = np.array([0.0, 0.3, 1.0, 2.5])
    many = copies(one, rhos.size)
    built = build(dataclasses.replace(spec, series_resistance="rho"), many)
    assert len(built.motor_index) == rhos.size and np.all(built.valid)
    swept = eng.evaluate(dataclasses.replace(spec, series_resistance="rho", series_value=0.0), many, series_ratio=rhos)
    assert np.array_equal(swept.rho, rhos)
    assert np.count_nonzero((swept.unchecked & eng.INDUCTANCE_NEGLECTED) == 0) == rhos.size  # solved with L
    for j, r in enumerate(rhos):
        each = eng.evaluate(dataclasses.replace(spec, series_resistance="rho", series_value=float(r)), one)
        compared = 0
        for f in dataclasses.fields(each):
            a, b = getattr(each, f.name), getattr(swept, f.name)
            if f.name not in ("motor_index", "pair_index", "order") and isinstance(a, np.ndarray) and a.shape == (1,):
                compared += 1
                assert np.array_equal(a[0], b[j], equal_nan=True), (f.name, r)
        assert compared > 40
        ra, rb = each.ratings, swept.ratings
        for f in dataclasses.fields(ra):
            a = getattr(ra, f.name)
            if isinstance(a, np.ndarray) and a.shape == (1,):
                assert np.array_equal(a[0], getattr(rb, f.name)[j], equal_nan=True), (f.name, r)


def test_series_ratio_is_refused_where_it_has_no_meaning(catalog) -> None:
    from motorsel.core import engine as eng
    from motorsel.core.engine import AxisSpec, MoveSpec

    move = MoveSpec(1.2e-4, math.pi / 2, 0.06, kinds=("direct",))
    with pytest.raises(ValueError, match="series_ratio needs series_resistance = 'rho'"):
        eng.evaluate(move, catalog, series_ratio=np.zeros(len(catalog.motors)))
    with pytest.raises(ValueError, match="series_ratio is the paper engine's"):
        eng.evaluate(dataclasses.replace(move, axis=AxisSpec()), catalog, series_ratio=np.zeros(len(catalog.motors)))
