"""Benchmark of the theory core (issue 2): optimum eta for 10^6 tau_s values, psi over 10^6 pairs.

Run: ``python benchmarks/bench_theory.py [--n 1000000] [--repeat 5]``.  Prints figures; asserts nothing.
Targets (one core of a 2-core machine): optimum eta for 10^6 tau_s in < 0.5 s; psi evaluation over
10^6 (eta, tau_s) pairs in < 0.1 s.  Reports the best of ``--repeat`` runs and the first (cold) run.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

from motorsel.core import optimum, theory


def _time(fn, repeat: int) -> tuple[float, float]:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return times[0], min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    n = args.n
    rng = np.random.default_rng(1)
    tau = 10.0 ** rng.uniform(-6, 6, n)
    eta = rng.uniform(1e-6, 1 - 1e-6, n)
    print(f"n = {n:,} values, tau_s log-uniform in [1e-6, 1e6], eta uniform in (0, 1)")
    print(f"{'what':34s} {'cold [s]':>9s} {'best [s]':>9s} {'values/s':>12s}  target")
    for obj in optimum.OBJECTIVES:
        optimum.optimal_eta(tau[:10], obj)  # table set-up (once per process)
        cold, best = _time(lambda obj=obj: optimum.optimal_eta(tau, obj), args.repeat)
        print(f"{'optimal_eta ' + obj:34s} {cold:9.3f} {best:9.3f} {n / best:12.3e}  < 0.5 s")
    for name in ("psi_m", "psi_io", "psi_ir", "psi_iav"):
        fn = getattr(theory, name)
        cold, best = _time(lambda fn=fn: fn(eta, tau), args.repeat)
        print(f"{name + '(eta, tau_s)':34s} {cold:9.3f} {best:9.3f} {n / best:12.3e}  < 0.1 s")

    def all_four() -> None:
        theory.psi_io(eta, tau)
        theory.psi_ir(eta, tau)
        theory.psi_iav(eta, tau)

    cold, best = _time(all_four, args.repeat)
    print(f"{'psi_io + psi_ir + psi_iav':34s} {cold:9.3f} {best:9.3f} {n / best:12.3e}")
    cold, best = _time(lambda: optimum.optimum(tau, "rated"), args.repeat)
    print(f"{'optimum(): eta + all four psi':34s} {cold:9.3f} {best:9.3f} {n / best:12.3e}")


if __name__ == "__main__":
    main()
