"""How much the winding inductance changes the paper's move for a ranking's top candidates (a check, not a tool).

Usage::

    motorsel rank data/examples/disk_drive_seek.toml --db sqlite:////tmp/dev-default.sqlite --json > rank.json
    python scripts/inductance_effect.py rank.json /tmp/dev-default.sqlite

Reads each ranked motor's R, L, U_n, stall torque, no-load speed and rotor inertia from the SQLite catalogue
(read-only), rebuilds the ranking's paper move (``k_t = Q R / U_n``, ``k_e = U_n / w_0``, ``J = J_m + J_l / G^2``,
motor distance ``G D``) and solves it with and without ``L`` (:mod:`motorsel.core.moves.inductive`).  The gear
ratio is the ranking's (chosen with ``L = 0``), not re-optimised.
"""

from __future__ import annotations

import json
import sqlite3
import sys

from motorsel.core.moves import inductive


def main(rank_json: str, db_file: str) -> None:
    with open(rank_json) as f:
        d = json.load(f)
    mv = d["move"]
    con = sqlite3.connect(f"file:{db_file}?mode=ro", uri=True)
    q = ("select nominal_voltage, no_load_speed, stall_torque, rotor_inertia, terminal_resistance, "
         "terminal_inductance from motors where vendor = ? and part_number = ?")  # fmt: skip
    rows = []
    for c in d["candidates"]:
        (v_n, w0, stall, j_m, res, ind), *_ = con.execute(q, (c["vendor"], c["part_number"])).fetchall()
        g = c["gear_ratio"]
        j = j_m + mv["load_inertia"] / g**2
        r = inductive.solve(res, ind or 0.0, stall * res / v_n, j, mv["distance"] * g, mv["move_time"], v_n,
                            k_max=1.0, k_e=v_n / w0)  # fmt: skip
        share = float("nan") if ind is None else ind / res / mv["move_time"]
        u0 = r.k_neglected[0] * v_n
        rows.append((c["rank"], c["part_number"], c["coupling"], g, share, bool(r.underdamped[0]), u0, r.voltage[0],
                     r.voltage[0] / u0 - 1.0, c["peak_current"], r.peak_current[0], c["input_power_peak"],
                     r.voltage[0] * r.peak_current[0], r.reasons[0]))  # fmt: skip
    by_peak = sorted(rows, key=lambda z: z[12])
    print("rank part          coupling  G     L/R/T  under  U(L=0)  U(L)   +%    "
          "I_pk(L=0) I_pk(L)  P_pk(L=0) P_pk(L) rank(L)")  # fmt: skip
    for z in rows:
        print(f"{z[0]:4d} {z[1]:13s} {z[2]:8s} {z[3]:5.3f} {z[4]:6.3f} {z[5]!s:6s} {z[6]:6.2f} {z[7]:6.2f} "
              f"{100 * z[8]:5.1f} {z[9]:9.2f} {z[10]:8.2f} {z[11]:9.1f} {z[12]:7.1f} {by_peak.index(z) + 1:4d}  "
              f"reasons={z[13]}")  # fmt: skip


if __name__ == "__main__":
    main(*sys.argv[1:3])
