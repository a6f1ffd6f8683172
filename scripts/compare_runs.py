#!/usr/bin/env python3
"""Side-by-side table of icedem runs (docs/validation.md, the model variants).

Usage: /usr/bin/python3 scripts/compare_runs.py LABEL=RUN_DIR [LABEL=RUN_DIR ...] [--markdown]
       [--plot OUT.png]

Per run, from summary.json and results.h5: steady mean and max resistance (-F_x), mean and
max F_z, and the lateral load (mean, standard deviation and largest |F_y|); the largest
single-step panel pressure and line load (summary.json "panels", if the run had panels);
the steady mean resistance split into its pressure part (each panel's force along its outward
normal, /panels) and the rest, the shear (friction) part on the panels; Lindqvist's resistance
and the share of it that is his crushing term R_c (1 + 1.4 v/sqrt(g h)), the ice failing against the
stem; broken bonds; floe count and area-weighted mean floe area against l_c^2, where
l_c = (E h^3 / (12 (1 - nu^2) rho_w g))^(1/4) with the sheet's achieved E (summary.json "ice",
or "empirical" for runs of versions before it) and nu = 0.3; and the first-crack distance:
how far ahead of the stem's waterline point the first broken bond lies, and the farthest
break ahead of the stem within 0.1 s of it (how far the first crack ran). The stem is at
x = -ship.start_gap + travel(t) (prescribed motion, loads/distance). Last the run's cost: the
mean awake fraction over its steps (1 when solver.sleeping was off or the summary predates it),
its step count and its wall time.
"""
import argparse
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
        R_pressure = float("nan")
        if "panels/force" in f:
            # -F_x of each panel's force along its outward normal n: Σ_p f_p n_x,p (f_p >= 0
            # pressing), per panel row, averaged over the rows inside the steady window
            d_rows = np.interp(f["panels/time"][:], t_load, dist)
            rows = (d_rows >= s["steady"]["start_distance"]) & (d_rows <= s["steady"]["end_distance"])
            if rows.any():
                nx = f["panels/normal"][:, 0]
                R_pressure = float(np.mean(f["panels/force"][rows, :].astype(np.float64) @ nx))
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
    emp = s.get("empirical") or {}
    lq = emp.get("lindqvist") or float("nan")
    # Lindqvist's crushing term with its speed factor, R_c (1 + 1.4 v / sqrt(g h))
    # (docs/model.md#empirical-formulas)
    r_c = (emp.get("lindqvist_terms") or {}).get("crushing")
    v = cfg.get("ship", {}).get("speed", float("nan"))
    lq_crush = r_c * (1 + 1.4 * v / np.sqrt(g * h)) if r_c is not None else float("nan")
    return {
        "label": label,
        "E (GPa)": E / 1e9,
        "mean R (kN)": st["mean_resistance"] / 1e3,
        "max R (kN)": st["max_resistance"] / 1e3,
        "mean F_z (kN)": st["mean_force"][2] / 1e3,
        "max F_z (kN)": st["max_force"][2] / 1e3,
        "mean F_y (kN)": st["mean_force"][1] / 1e3,
        "std F_y (kN)": st["std_force"][1] / 1e3,
        "max abs F_y (kN)": abs(st["max_force"][1]) / 1e3,
        "max panel p (MPa)": (s.get("panels") or {}).get("max_pressure", float("nan")) / 1e6,
        "max line load (MN/m)": (s.get("panels") or {}).get("max_line_load", float("nan")) / 1e6,
        "R pressure (kN)": R_pressure / 1e3,
        "R shear (kN)": (st["mean_resistance"] - R_pressure) / 1e3,
        "Lindqvist (kN)": lq / 1e3,
        "crushing share": lq_crush / lq,
        "broken bonds": s["fracture"]["broken_bonds"],
        "floes": fl["count"],
        "aw mean floe (m2)": fl.get("area_weighted_mean_area", float("nan")),
        "l_c (m)": lc,
        "aw floe / l_c^2": fl.get("area_weighted_mean_area", float("nan")) / lc**2,
        "first break (m)": first_break,
        "first crack run (m)": first_run,
        "first crack run / l_c": first_run / lc,
        "awake fraction": (s.get("sleeping") or {}).get("mean_awake_fraction", 1.0),
        "steps": s.get("steps", float("nan")),
        "wall (s)": s["wall_seconds"],
    }


def plot_loads(runs, out):
    """F_x, F_y and F_z against travel, one line per run, steady windows marked (PNG at out)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    names = ("resistance -F_x", "lateral F_y", "vertical F_z")
    for label, run in runs:
        run = Path(run)
        st = json.loads((run / "summary.json").read_text())["steady"]
        with h5py.File(run / "results.h5", "r") as f:
            d = f["loads/distance"][:]
            F = f["loads/force"][:]
        for k, ax in enumerate(axes):
            ax.plot(d, (-F[:, 0] if k == 0 else F[:, k]) / 1e3, lw=0.8, label=label)
        for ax in axes:
            ax.axvspan(st["start_distance"], st["end_distance"], color="0.5", alpha=0.04)
    for ax, name in zip(axes, names):
        ax.set_ylabel(f"{name} (kN)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, ncol=2)
    axes[-1].set_xlabel("ship travel (m); shaded: steady windows")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("runs", nargs="+", metavar="LABEL=RUN_DIR")
    ap.add_argument("--markdown", action="store_true", help="print a markdown table")
    ap.add_argument("--plot", metavar="OUT.png", help="also plot F_x, F_y, F_z against travel")
    args = ap.parse_args(argv)
    runs = []
    for a in args.runs:
        if "=" not in a:
            ap.error(f"run '{a}': expected LABEL=RUN_DIR")
        runs.append(tuple(a.split("=", 1)))
    rows = [run_row(*r) for r in runs]
    keys = list(rows[0].keys())
    if args.markdown:
        print("| " + " | ".join(keys) + " |")
        print("|" + "---|" * len(keys))
    for row in rows:
        vals = [row[k] if isinstance(row[k], str) else (f"{row[k]:.3g}" if isinstance(row[k], float) else str(row[k])) for k in keys]
        print(("| " + " | ".join(vals) + " |") if args.markdown else "  ".join(f"{k}={v}" for k, v in zip(keys, vals)))
    if args.plot:
        plot_loads(runs, args.plot)


if __name__ == "__main__":
    main(sys.argv[1:])
