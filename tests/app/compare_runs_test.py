#!/usr/bin/python3
"""Test of scripts/compare_runs.py on two small synthetic run directories.

Each run has a summary.json and a results.h5 written by hand with known steady-window figures,
so the table's columns can be checked against them: the lateral load (mean, std, largest |F_y|
as its absolute value), the panel maxima (NaN for a run without panels), the first crack,
l_c, the pressure part of the resistance from /panels (its rows inside the steady window only)
and the rest, Lindqvist's crushing share, the awake fraction (1 for a run without sleeping) and the step count. Then checks that the markdown table has one cell per header in every row (no header may
contain a bare '|'), that --plot writes a PNG, and that an argument without LABEL= is an error
that names it. Exit code 0 on success. Usage: compare_runs_test.py PATH/TO/scripts/compare_runs.py
"""
import json
import math
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

CASE = """[ice]
thickness = 0.6
gravity = 9.81
[water]
density = 1025.0
[ship]
start_gap = 0.5
speed = 1.0
"""


def make_run(path, fy_max, panels, awake=None):
    os.makedirs(path)
    t = np.linspace(0.0, 2.0, 41)
    dist = 1.0 * t
    force = np.zeros((len(t), 3))
    force[:, 0] = -1000.0
    force[:, 1] = np.where(np.arange(len(t)) == 20, fy_max, 0.0)
    with h5py.File(os.path.join(path, "results.h5"), "w") as f:
        f.attrs["case_toml"] = CASE
        f["loads/time"] = t
        f["loads/distance"] = dist
        f["loads/force"] = force
        if panels:
            # two panels, outward normals +x (the bow) and +y; rows at t = 0.25 ... 1.75 s, the
            # steady window (0.5-1.5 m of travel = t 0.5-1.5 s) holds t = 0.75, 1.25: their
            # mean pressure resistance is (600 + 800) / 2 = 700 N; the rows outside are 10 kN
            tp = np.array([0.25, 0.75, 1.25, 1.75])
            f["panels/time"] = tp
            f["panels/normal"] = np.array([[1.0, 0, 0], [0, 1.0, 0]])
            f["panels/force"] = np.array([[1e4, 5.0], [600.0, 50.0], [800.0, 70.0], [1e4, 0.0]],
                                         dtype=np.float32)
        f["fracture/time"] = np.array([0.5, 0.55, 0.9])
        # stem at -0.5 + t: first break 0.25 m ahead (t = 0.5), the crack runs 1.95 m (t = 0.55)
        f["fracture/position"] = np.array([[0.25, 0, 0], [2.0, 0, 0], [9.0, 0, 0]])
    s = {
        "steady": {"mean_resistance": 1000.0, "max_resistance": 1500.0,
                   "mean_force": [-1000.0, 250.0, 300.0], "max_force": [-1500.0, fy_max, 700.0],
                   "std_force": [10.0, 40.0, 20.0], "start_distance": 0.5, "end_distance": 1.5},
        "fracture": {"broken_bonds": 7},
        "floes": {"count": 2, "area_weighted_mean_area": 12.0},
        "ice": {"achieved_young_modulus": 3.0e9},
        "empirical": {"lindqvist": 50e3, "lindqvist_terms": {"crushing": 20e3}},
        "steps": 1234,
        "wall_seconds": 1.5,
    }
    if awake is not None:
        s["sleeping"] = {"enabled": True, "mean_awake_fraction": awake}
    if panels:
        s["panels"] = {"max_pressure": 2.5e6, "max_line_load": 4.0e5}
    with open(os.path.join(path, "summary.json"), "w") as f:
        json.dump(s, f)


def main(script):
    failures = []

    def check(cond, what):
        if not cond:
            failures.append(what)

    with tempfile.TemporaryDirectory() as tmp:
        a, b = os.path.join(tmp, "a"), os.path.join(tmp, "b")
        make_run(a, -80e3, panels=True)
        make_run(b, 30e3, panels=False, awake=0.625)
        png = os.path.join(tmp, "loads.png")
        out = subprocess.run(["/usr/bin/python3", script, f"held, 1={a}", f"free={b}", "--markdown",
                              "--plot", png], capture_output=True, text=True)
        check(out.returncode == 0, f"exit {out.returncode}: {out.stderr}")
        lines = [ln for ln in out.stdout.splitlines() if ln.startswith("|")]
        check(len(lines) == 4, f"expected header, rule and 2 rows, got {len(lines)}")
        cells = [[c.strip() for c in ln.strip().strip("|").split("|")] for ln in lines]
        check(all(len(c) == len(cells[0]) for c in cells), "rows and header differ in cell count")
        if not failures:
            rows = [dict(zip(cells[0], c)) for c in cells[2:]]
            ra, rb = rows
            check(ra["label"] == "held, 1", f"label {ra['label']}")
            check(ra["mean F_y (kN)"] == "0.25", f"mean F_y {ra['mean F_y (kN)']}")
            check(ra["std F_y (kN)"] == "0.04", f"std F_y {ra['std F_y (kN)']}")
            check(ra["max abs F_y (kN)"] == "80", f"max abs F_y {ra['max abs F_y (kN)']}")
            check(rb["max abs F_y (kN)"] == "30", f"max abs F_y (b) {rb['max abs F_y (kN)']}")
            check(ra["max panel p (MPa)"] == "2.5", f"max panel p {ra['max panel p (MPa)']}")
            check(ra["max line load (MN/m)"] == "0.4", f"line load {ra['max line load (MN/m)']}")
            check(rb["max panel p (MPa)"] == "nan", f"no panels: {rb['max panel p (MPa)']}")
            check(ra["R pressure (kN)"] == "0.7", f"R pressure {ra['R pressure (kN)']}")
            check(ra["R shear (kN)"] == "0.3", f"R shear {ra['R shear (kN)']}")
            check(rb["R pressure (kN)"] == "nan", f"no panels: R pressure {rb['R pressure (kN)']}")
            share = 20e3 * (1 + 1.4 / math.sqrt(9.81 * 0.6)) / 50e3  # R_c (1 + 1.4 v/sqrt(g h)) / R
            check(math.isclose(float(ra["crushing share"]), share, rel_tol=2e-3),
                  f"crushing share {ra['crushing share']} against {share:.4g}")
            check(ra["awake fraction"] == "1", f"no sleeping: awake {ra['awake fraction']}")
            check(rb["awake fraction"] == "0.625", f"awake fraction {rb['awake fraction']}")
            check(ra["steps"] == "1234", f"steps {ra['steps']}")
            check(ra["first break (m)"] == "0.25", f"first break {ra['first break (m)']}")
            check(ra["first crack run (m)"] == "1.95", f"first crack run {ra['first crack run (m)']}")
            lc = (3.0e9 * 0.6**3 / (12 * (1 - 0.09) * 1025.0 * 9.81)) ** 0.25
            check(math.isclose(float(ra["l_c (m)"]), lc, rel_tol=1e-2), f"l_c {ra['l_c (m)']}")
        check(os.path.exists(png) and os.path.getsize(png) > 10_000, "no plot written")
        if os.path.exists(png):
            with open(png, "rb") as f:
                check(f.read(8) == b"\x89PNG\r\n\x1a\n", "plot is not a PNG")
        bad = subprocess.run(["/usr/bin/python3", script, a], capture_output=True, text=True)
        check(bad.returncode != 0 and "expected LABEL=RUN_DIR" in bad.stderr and a in bad.stderr,
              f"bad argument: exit {bad.returncode}, stderr {bad.stderr!r}")
    for f in failures:
        print("FAIL:", f)
    print("compare_runs test:", "FAILED" if failures else "passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
