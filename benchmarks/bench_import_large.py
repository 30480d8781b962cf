"""Benchmark: memory and time of ``motorsel import`` on a large vendor file, and the cost of stored rows.

Issue "Hardening", point 11: a 200,000-row (~50-75 MB) CSV must import in bounded memory (peak RSS under
300 MB whatever the file size) and in under 10 s on SQLite; a normal-sized file of a vendor must not get
slower as stored rows of that vendor accumulate (the unchanged-row check is an indexed, keyed lookup).

The large file is made from the real bundled maxon rows (``catalogs/maxon_web_2019_ekrimsk.csv``): each
copy gets a new part number (``<part>-<copy>``) and every plain number cell is scaled by a random factor
in [0.95, 1.05] (seeded), so every row is distinct and as realistic as the source.  Each import runs in a
child process (``python -m motorsel import``); its peak RSS is read with ``resource.getrusage`` of the
children, its wall time with ``time.perf_counter``.

Scenarios:

1. ``large``: import the N-row file into a fresh SQLite file (``db upgrade`` first, not timed).
2. ``reimport``: import the same file again (unchanged: no row is written).
3. ``accumulated``: import the real 641-row maxon file into that database holding N stored maxon rows,
   against the same import into an empty database (the old code read every stored maxon row).

Measured on the 2-core development machine shared with other jobs (so +-50 %), maxon rows, 77 MB, 200,000 rows,
the import pinned to one core (``taskset``).  The last two columns were measured back to back on the same
machine, the old and the new code one after the other under the same load (load average 2.5-2.9: another
job shared the cores, which is why the wall times exceed the CPU times; the same old code took 27.8 s wall,
27.0 s CPU on the quiet machine just before; "(2x)": against the same file into an empty database):

=========================  ============  ================  ==================  ==================
                           parse_file    streamed, chunks  compact sources     columnar numbers
=========================  ============  ================  ==================  ==================
large import, wall         81 s          61-72 s           27.8-40 s           29.5-34 s
large import, CPU                        56-65 s           27-29 s             24 s
large import, peak RSS     5,465 MB      100 MB            123-140 MB          104 MB
database size                            1,247 MB          839 MB              839 MB (same rows)
re-import, unchanged file  27.4 s        1.2-3.5 s         1.2-2.1 s           1.7 s
641-row file into full db  27.9 s (25x)  1.2-3.5 s (1-3x)  1.1-1.5 s (1.5-2x)  1.1-1.7 s (1.2-2x)
=========================  ============  ================  ==================  ==================

The < 10 s target is still not met (18 % less CPU than the old code under the same load, not the 3x needed). The
last step: the plain number columns of each 500-row chunk are converted at once (``motorsel.catalog.columnar``:
``float`` over the column, the range by its minimum and maximum), the chunk's cells are checked for control
characters in one pass, a second row of a vendor + part number is found by the stored row the earlier line wrote
(no temporary table for new rows), and the checks and unmapped-cells JSON are written directly. Per row (20,000
rows, rough: the machine was partly loaded): CSV reading ~4.5 us, the number columns ~5 us, control characters ~2.5
us, ``read_row`` ~13-18 us (most of it creating one ``FieldValue`` per field: ~24 Python objects a row),
derivations and checks ~7.5 us, serialising the row ~20-30 us, the SQLite inserts (4.2 KB a row) ~15-20 us, the
stored-row lookups ~3 us. What is left is Python work per field object; the next steps would be records without a
per-field object (columns of a chunk end to end: parse, derive, check, serialise) and per-file (not per-row) column
and unit text in ``sources`` (a schema change: half the bytes written).

Prints figures, asserts nothing, is never run by the tests.  Run:
``python benchmarks/bench_import_large.py [--rows 200000] [--keep DIR]``.
"""

from __future__ import annotations

import argparse
import csv
import random
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MAXON = ROOT / "catalogs" / "maxon_web_2019_ekrimsk.csv"
_PLAIN_NUMBER = re.compile(r"^[+-]?\d+(\.\d+)?$")


def make_large_csv(path: Path, rows: int, seed: int = 2024) -> int:
    """Write ``rows`` perturbed copies of the maxon rows to ``path``; returns its size in bytes."""
    rng = random.Random(seed)
    with MAXON.open(encoding="utf-8", newline="") as fh:
        reader = csv.reader(fh)
        header = next(reader)
        source = list(reader)
    part = header.index("Part number")
    with path.open("w", encoding="utf-8", newline="") as out:
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(header)
        for i in range(rows):
            row = list(source[i % len(source)])
            row[part] = f"{row[part]}-{i // len(source)}"
            for j, cell in enumerate(row):
                if j != part and _PLAIN_NUMBER.match(cell):
                    value = float(cell) * rng.uniform(0.95, 1.05)
                    row[j] = f"{value:.4g}" if "." in cell else str(max(1, round(value)))
            writer.writerow(row)
    return path.stat().st_size


CPU: dict[str, float] = {}


def _motorsel(*args: str) -> tuple[float, float, str]:
    """(wall seconds, peak RSS of the child in MB, stdout) of one ``python -m motorsel`` run; its CPU seconds
    (user + system) go to ``CPU["last"]`` (the wall time includes waiting for a shared machine and the disk)."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    before, cpu = usage.ru_maxrss, usage.ru_utime + usage.ru_stime
    t0 = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "motorsel", *args], capture_output=True, text=True)
    wall = time.perf_counter() - t0
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    CPU["last"] = usage.ru_utime + usage.ru_stime - cpu
    peak = usage.ru_maxrss  # KiB on Linux: max over all children
    if done.returncode != 0:
        raise SystemExit(f"motorsel {' '.join(args)} failed ({done.returncode}): {done.stderr.strip()}")
    # ru_maxrss of RUSAGE_CHILDREN is the largest child so far: report it only when it grew
    rss = peak / 1024 if peak > before else float("nan")
    return wall, rss, done.stdout.strip()


def _fresh_db(folder: Path, name: str) -> str:
    url = f"sqlite:///{folder / name}"
    _motorsel("db", "upgrade", "--db", url)
    return url


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rows", type=int, default=200_000)
    ap.add_argument("--keep", type=Path, help="write the files here and keep them (default: a temp folder)")
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        folder = args.keep or Path(tmp)
        folder.mkdir(parents=True, exist_ok=True)
        big = folder / f"maxon_{args.rows}.csv"
        t = time.perf_counter()
        size = make_large_csv(big, args.rows)
        print(f"generated {big.name}: {args.rows} rows, {size / 1e6:.1f} MB in {time.perf_counter() - t:.1f} s")

        # the small import first, so that its RSS is not hidden by the large one (ru_maxrss is a maximum)
        empty = _fresh_db(folder, "empty.sqlite")
        wall_small_empty, rss_small, _ = _motorsel("import", str(MAXON), "--db", empty)
        print(f"641-row maxon file into an empty database: {wall_small_empty:.2f} s, peak RSS {rss_small:.0f} MB")

        url = _fresh_db(folder, "large.sqlite")
        wall, rss, out = _motorsel("import", str(big), "--db", url)
        print(f"large:       {wall:.2f} s ({CPU['last']:.1f} s CPU), peak RSS {rss:.0f} MB  (targets < 10 s, < 300 MB)")
        print(f"             database {Path(url.removeprefix('sqlite:///')).stat().st_size / 1e6:.0f} MB")
        print(f"             {out}")
        wall_re, _, out_re = _motorsel("import", str(big), "--db", url)
        print(f"reimport:    {wall_re:.2f} s   {out_re}")
        wall_acc, _, out_acc = _motorsel("import", str(MAXON), "--db", url)
        print(
            f"accumulated: 641-row maxon file into the database holding {args.rows} maxon rows: {wall_acc:.2f} s "
            f"(empty database: {wall_small_empty:.2f} s, ratio {wall_acc / wall_small_empty:.2f})"
        )
        print(f"             {out_acc}")


if __name__ == "__main__":
    main()
