#!/usr/bin/python3
"""Plots of an `icedem sweep` directory (docs/sweeps.md; paper Fig. 6 and 7).

    /usr/bin/python3 scripts/plot_sweep.py DIR [--out PLOTDIR]

Reads DIR/sweep.json (the varied keys, in order) and DIR/sweep.csv (one row per point, SI
units) and writes PLOTDIR (default DIR/plots)/resistance_vs_<key>.png for every varied key
with numeric values: mean (left) and maximum (right) steady resistance of the DEM runs
against that key, one curve per combination of the other keys, with the Lindqvist (1989)
and Riska et al. (1997) estimates of the same points beside them (dashed / dotted lines
in the same colour). Points that are not done are left out. Prints the files written.
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


# Units of the keys most often varied (docs/case-reference.md); others are shown bare.
UNITS = {"ice.thickness": "m", "ship.speed": "m/s", "ice.length": "m", "ice.width": "m",
         "ice.density": "kg/m^3", "ship.draught": "m", "ice.bond.tensile_strength": "Pa",
         "ice.contact.friction": "-", "ship.contact.friction": "-"}


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir", help="sweep directory (holds sweep.json and sweep.csv)")
    ap.add_argument("--out", help="folder for the plots (default DIR/plots)")
    args = ap.parse_args()

    with open(os.path.join(args.dir, "sweep.json")) as f:
        manifest = json.load(f)
    keys = [a["key"] for a in manifest["axes"]]
    with open(os.path.join(args.dir, "sweep.csv"), newline="") as f:
        rows = [r for r in csv.DictReader(f) if r.get("status") == "done"]
    out = args.out or os.path.join(args.dir, "plots")
    os.makedirs(out, exist_ok=True)
    if not rows:
        print("no finished points to plot", file=sys.stderr)
        return 0

    written = []
    for key in keys:
        if any(number(r[key]) is None for r in rows):
            print(f"{key}: values are not numbers, no plot", file=sys.stderr)
            continue
        others = [k for k in keys if k != key]
        groups = {}
        for r in rows:
            groups.setdefault(tuple(r[k] for k in others), []).append(r)
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharex=True)
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        for g, (label_values, members) in enumerate(sorted(groups.items())):
            members.sort(key=lambda r: number(r[key]))
            x = [number(r[key]) for r in members]
            label = ", ".join(f"{k}={v}" for k, v in zip(others, label_values))
            c = colours[g % len(colours)]
            for ax, column in zip(axes, ("mean_resistance", "max_resistance")):
                y = [number(r[column]) for r in members]
                pts = [(a, b / 1e3) for a, b in zip(x, y) if b is not None]
                if pts:
                    ax.plot(*zip(*pts), "o-", color=c,
                            label=f"DEM {label}" if label else "DEM")
                for emp, style in (("lindqvist", "--"), ("riska", ":")):
                    e = [(a, number(r[emp]) / 1e3) for a, r in zip(x, members)
                         if number(r[emp]) is not None]
                    if e:
                        name = "Lindqvist" if emp == "lindqvist" else "Riska"
                        ax.plot(*zip(*e), style, color=c,
                                label=f"{name} {label}" if label else name)
        axes[0].set_title("mean steady resistance")
        axes[1].set_title("maximum steady resistance")
        for ax in axes:
            ax.set_xlabel(f"{key} ({UNITS[key]})" if key in UNITS else key)
            ax.set_ylabel("resistance (kN)")
            ax.grid(True, alpha=0.3)
            ax.set_ylim(bottom=0)
        axes[0].legend(fontsize=7)
        fig.tight_layout()
        path = os.path.join(out, f"resistance_vs_{key}.png")
        fig.savefig(path, dpi=120)
        plt.close(fig)
        written.append(path)
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
