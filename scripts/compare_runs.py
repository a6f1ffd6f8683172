#!/usr/bin/env python3
"""Side-by-side table of icedem runs (docs/validation.md, the model variants).

Usage: /usr/bin/python3 scripts/compare_runs.py LABEL=RUN_DIR [LABEL=RUN_DIR ...] [--markdown]

Per run, from summary.json and results.h5: steady mean and max resistance (-F_x) and mean and
max F_z; broken bonds; floe count and area-weighted mean floe area against l_c^2, where
l_c = (E h^3 / (12 (1 - nu^2) rho_w g))^(1/4) with the sheet's achieved E (summary.json "ice",
or "empirical" for runs of versions before it) and nu = 0.3; and the first-crack distance:
how far ahead of the stem's waterline point the first broken bond lies, and the farthest
break ahead of the stem within 0.1 s of it (how far the first crack ran). The stem is at
x = -ship.start_gap + travel(t) (prescribed motion, loads/distance).
"""
import json
import sys
from pathlib import Path

import tomllib

import h5py
import numpy as np

NU = 0.3


def run_row(label, run):
    run = Path(run)
    s = json.loads((run / "summary.json").read_text())
    with h5py.File(run / "results.h5", "r") as f:
        ct = f.attrs["case_toml"]
        cfg = tomllib.loads(ct.decode() if isinstance(ct, bytes) else ct)
        t_load = f["loads/time"][:]
        dist = f["loads/distance"][:]
        t_br = f["fracture/time"][:]
        x_br = f["fracture/position"][:]
        h = cfg["ice"]["thickness"]
    g = cfg["ice"]["gravity"]
    gap = cfg["ship"]["start_gap"]
    rho_w = cfg["water"]["density"]
    E = (s.get("ice") or {}).get("achieved_young_modulus") or s["empirical"]["young_modulus"]
    lc = (E * h**3 / (12 * (1 - NU**2) * rho_w * g)) ** 0.25
    st = s["steady"]
    first_break = first_run = float("nan")
    if len(t_br):
        x_stem = -gap + np.interp(t_br, t_load, dist)
        ahead = x_br[:, 0] - x_stem
        first_break = float(ahead[0])
        first_run = float(np.max(ahead[t_br <= t_br[0] + 0.1]))
    fl = s["floes"]
    return {
        "label": label,
        "E (GPa)": E / 1e9,
        "mean R (kN)": st["mean_resistance"] / 1e3,
        "max R (kN)": st["max_resistance"] / 1e3,
        "mean F_z (kN)": st["mean_force"][2] / 1e3,
        "max F_z (kN)": st["max_force"][2] / 1e3,
        "broken bonds": s["fracture"]["broken_bonds"],
        "floes": fl["count"],
        "aw mean floe (m2)": fl.get("area_weighted_mean_area", float("nan")),
        "l_c (m)": lc,
        "aw floe / l_c^2": fl.get("area_weighted_mean_area", float("nan")) / lc**2,
        "first break (m)": first_break,
        "first crack run (m)": first_run,
        "first crack run / l_c": first_run / lc,
        "wall (s)": s["wall_seconds"],
    }


def main(argv):
    md = "--markdown" in argv
    rows = [run_row(*a.split("=", 1)) for a in argv if "=" in a]
    keys = list(rows[0].keys())
    if md:
        print("| " + " | ".join(keys) + " |")
        print("|" + "---|" * len(keys))
    for row in rows:
        vals = [row[k] if isinstance(row[k], str) else (f"{row[k]:.3g}" if isinstance(row[k], float) else str(row[k])) for k in keys]
        print(("| " + " | ".join(vals) + " |") if md else "  ".join(f"{k}={v}" for k, v in zip(keys, vals)))


if __name__ == "__main__":
    main(sys.argv[1:])
