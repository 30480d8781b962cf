"""Benchmark: full import of the bundled catalogues into a fresh SQLite file, and loading it into arrays.

Targets (issue 3): full import < 10 s; loading the ~60,000 motor-gearhead pairs into CatalogArrays < 0.3 s.
Prints figures, asserts nothing.  Run: ``python benchmarks/bench_catalog.py [--repeat N] [--pg URL]``.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path


def _import_all(url: str) -> tuple[float, float, float, int]:
    """(parse seconds, store seconds, total seconds, files) for one full import into ``url``."""
    from motorsel.catalog import db
    from motorsel.catalog.bootstrap import bundled_files
    from motorsel.catalog.parse import parse_file
    from motorsel.catalog.store import store_in_transaction

    t0 = time.perf_counter()
    engine = db.make_engine(url)
    db.ensure_schema(engine)
    files = bundled_files()
    t_parse = t_store = 0.0
    with db.write_transaction(engine) as conn:
        for path, profile in files:
            a = time.perf_counter()
            parsed = parse_file(path, profile)
            b = time.perf_counter()
            store_in_transaction(conn, parsed)
            t_parse += b - a
            t_store += time.perf_counter() - b
    total = time.perf_counter() - t0
    engine.dispose()
    return t_parse, t_store, total, len(files)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--pg", help="also time a PostgreSQL URL (its tables are dropped and recreated)")
    args = ap.parse_args()

    from motorsel.catalog import db
    from motorsel.catalog.load import load_catalog

    with tempfile.TemporaryDirectory() as tmp:
        runs = []
        for i in range(args.repeat):
            url = f"sqlite:///{Path(tmp) / f'bench{i}.sqlite'}"
            runs.append(_import_all(url))
        parse, store, total, nfiles = (statistics.median(r[k] for r in runs) for k in range(4))
        print(f"full import of {int(nfiles)} bundled files into a fresh SQLite file (median of {args.repeat}):")
        print(
            f"  total {total:.2f} s  (parse {parse:.2f} s, store {store:.2f} s, schema + commit the rest)"
            "   target < 10 s"
        )

        engine = db.make_engine(url)
        times = []
        for _ in range(max(5, args.repeat)):
            t = time.perf_counter()
            arrays = load_catalog(engine)
            times.append(time.perf_counter() - t)
        n_pairs, n_motors = len(arrays.pairs), len(arrays.motors)
        maxon = int((arrays.motors.vendor[arrays.pairs.motor_index] == "maxon").sum())
        print(
            f"load_catalog: {n_motors} motors, {n_pairs} pairs ({maxon} maxon):"
            f" median {statistics.median(times) * 1e3:.1f} ms, best {min(times) * 1e3:.1f} ms   target < 300 ms"
        )
        engine.dispose()

    if args.pg:
        _bench_pg(args.pg)


def _bench_pg(base_url: str) -> None:
    """The same on PostgreSQL, in a throw-away schema (nothing else in that database is touched)."""
    import os

    from sqlalchemy import create_engine, text

    from motorsel.catalog.load import load_catalog

    schema = f"bench_{os.getpid()}"
    admin = create_engine(base_url)
    with admin.begin() as conn:
        conn.execute(text(f'CREATE SCHEMA "{schema}"'))
    url = f"{base_url}{'&' if '?' in base_url else '?'}options=-csearch_path%3D{schema}"
    try:
        parse, store, total, _ = _import_all(url)
        print(f"PostgreSQL full import: total {total:.2f} s (parse {parse:.2f} s, store {store:.2f} s)")
        from motorsel.catalog import db

        engine = db.make_engine(url)
        t = time.perf_counter()
        arrays = load_catalog(engine)
        print(f"PostgreSQL load_catalog: {len(arrays.pairs)} pairs in {(time.perf_counter() - t) * 1e3:.1f} ms")
        engine.dispose()
    finally:
        with admin.begin() as conn:
            conn.execute(text(f'DROP SCHEMA "{schema}" CASCADE'))
        admin.dispose()


if __name__ == "__main__":
    main()
