"""Benchmark of the selection engine (prints figures, asserts nothing).

    /work/venv/bin/python benchmarks/bench_engine.py [--candidates 1000000] [--sample 2000]

Builds a synthetic catalogue of ``M`` motors with 18 gearheads each, so that gear + gearhead + direct
candidates total about ``--candidates``; times :func:`motorsel.core.engine.evaluate` for every objective
(single thread: run it with ``OMP_NUM_THREADS=1``; numpy's elementwise kernels are single-threaded anyway),
reports candidates per second and the peak memory (tracemalloc, numpy allocations included), and compares
with a plain per-candidate ``scipy.optimize.minimize_scalar`` loop over the inertia ratio on a sample.
"""

from __future__ import annotations

import argparse
import math
import resource
import time
import tracemalloc

import numpy as np

from motorsel.core import theory
from motorsel.core.catalog_arrays import CatalogArrays, GearheadPairArrays, MotorArrays
from motorsel.core.engine import COUPLINGS, OBJECTIVES, MoveSpec, evaluate

PAIRS_PER_MOTOR = 18


def synthetic(n_candidates: int, seed: int = 0) -> CatalogArrays:
    """Ideal motors (``Q_mo = k_t V_n / R_m``, ``N_m_inf = V_n / k_t``) from 1 W to 1 kW class, 18 gearheads each."""
    rng = np.random.default_rng(seed)
    m = max(1, n_candidates // (PAIRS_PER_MOTOR + 2))
    v = rng.choice([6.0, 12.0, 24.0, 36.0, 48.0], m)
    r = np.exp(rng.uniform(np.log(0.05), np.log(50.0), m))
    kt = np.exp(rng.uniform(np.log(2e-3), np.log(0.3), m))
    q0, n0 = kt * v / r, v / kt
    inertia = np.exp(rng.uniform(np.log(1e-8), np.log(1e-3), m))
    obj = np.array(["x"] * m, dtype=object)
    motors = MotorArrays(
        id=np.arange(m),
        vendor=obj,
        part_number=obj,
        name=obj,
        kind=obj,
        nominal_voltage=v,
        no_load_speed=n0,
        stall_torque=q0,
        rotor_inertia=inertia,
        terminal_resistance=r,
        torque_constant=kt,
        stall_current=v / r,
        max_speed=n0 * rng.uniform(1.0, 3.0, m),
        nominal_torque=np.full(m, np.nan),
        nominal_current=np.full(m, np.nan),
        thermal_resistance_winding_housing=rng.uniform(0.5, 10.0, m),
        thermal_resistance_housing_ambient=rng.uniform(1.0, 30.0, m),
        max_winding_temperature=np.full(m, 398.15),
        mechanical_time_constant=np.full(m, np.nan),
        mass=rng.uniform(0.01, 3.0, m),
        price=rng.uniform(20.0, 800.0, m),
        flagged=rng.random(m) < 0.02,
    )
    p = m * PAIRS_PER_MOTOR
    mi = np.repeat(np.arange(m), PAIRS_PER_MOTOR)
    ratio = np.exp(rng.uniform(np.log(3.0), np.log(500.0), p))
    pobj = np.array(["g"] * p, dtype=object)
    pairs = GearheadPairArrays(
        motor_index=mi,
        gearhead_id=np.arange(p),
        vendor=pobj,
        part_number=pobj,
        kind=pobj,
        ratio=ratio,
        inertia=inertia[mi] * rng.uniform(0.01, 0.5, p),
        efficiency=np.full(p, 0.8),
        max_intermittent_torque=q0[mi] * ratio * rng.uniform(0.1, 2.0, p),
        max_continuous_torque=np.full(p, np.nan),
        mass=rng.uniform(0.01, 1.0, p),
    )
    return CatalogArrays(motors=motors, pairs=pairs)


def scipy_loop(move: MoveSpec, cat: CatalogArrays, sample: int) -> float:
    """What a user would write: per gear candidate, minimise psi over eta with minimize_scalar.  Seconds/cand."""
    from scipy.optimize import minimize_scalar

    m = cat.motors
    idx = np.arange(min(sample, len(m)))
    p_l = float(theory.load_power(move.distance, move.load_inertia, move.move_time))
    t0 = time.perf_counter()
    for i in idx:
        q0, n0, im = float(m.stall_torque[i]), float(m.no_load_speed[i]), float(m.rotor_inertia[i])
        tau = move.move_time / (im * n0 / q0)
        res = minimize_scalar(
            lambda e, tau=tau: float(theory.psi_io(e, tau)),
            bounds=(1e-9, 1 - 1e-9),
            method="bounded",
            options={"xatol": 1e-12},
        )
        eta = res.x
        k = math.sqrt(float(theory.psi_m(eta, tau)) * p_l / (0.25 * q0 * n0))
        _ = k * float(m.nominal_voltage[i])
    return (time.perf_counter() - t0) / idx.size


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--candidates", type=int, default=1_000_000)
    ap.add_argument("--sample", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    cat = synthetic(args.candidates)
    n = len(cat.motors) * 2 + len(cat.pairs)
    base = {
        "load_inertia": 1.2e-4,
        "distance": math.pi / 2,
        "move_time": 0.06,
        "voltage_max": 48.0,
        "current_max": 20.0,
        "dwell": 0.14,
    }
    print(f"candidates: {n} ({len(cat.motors)} motors x (gear, direct) + {len(cat.pairs)} gearhead pairs)")
    evaluate(MoveSpec(**base), synthetic(1000))  # warm caches (optimum tables)
    rates = {}
    for objective in OBJECTIVES:
        move = MoveSpec(**base, objective=objective)
        best = math.inf
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            res = evaluate(move, cat)
            best = min(best, time.perf_counter() - t0)
        rates[objective] = n / best
        share = {k: int(np.sum(res.feasible & (res.coupling == i))) for i, k in enumerate(COUPLINGS)}
        print(f"  {objective:8s} {best:7.3f} s  {n / best:12.3e} candidates/s  feasible {share}")
    # voltage-clipped case: a move where many free-gear peak/average optima exceed the voltage limit
    for objective in ("peak", "average"):
        move = MoveSpec(**{**base, "move_time": 0.02, "voltage_max": None}, objective=objective)
        t0 = time.perf_counter()
        res = evaluate(move, cat)
        dt = time.perf_counter() - t0
        gear = res.coupling == 0
        clipped = int(np.sum(gear & (res.eta != res.eta_opt) & (np.abs(res.voltage_fraction - 1) < 1e-9)))
        print(
            f"  {objective:8s} (T_s 20 ms, k <= 1) {dt:7.3f} s  {n / dt:12.3e} candidates/s, "
            f"{clipped} free gears clipped to k = 1"
        )
    move = MoveSpec(**{**base, "voltage_max": None, "current_max": None}, series_resistance="auto")
    t0 = time.perf_counter()
    res = evaluate(move, cat)
    dt = time.perf_counter() - t0
    print(
        f"  rated, series resistance auto: {dt:7.3f} s  {n / dt:12.3e} candidates/s, "
        f"{int(np.sum(res.rho > 0))} candidates given rho > 0"
    )

    tracemalloc.start()
    evaluate(MoveSpec(**base, objective="average"), cat)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak memory of one evaluate (tracemalloc): {peak / 2**20:.0f} MiB; process max RSS {rss:.0f} MiB")

    per = scipy_loop(MoveSpec(**base), cat, args.sample)
    print(
        f"per-candidate minimize_scalar loop: {per * 1e6:.1f} us/candidate ({1 / per:.3e}/s) on {args.sample}; "
        f"engine (rated) is {rates['rated'] * per:.0f}x faster"
    )


if __name__ == "__main__":
    main()
