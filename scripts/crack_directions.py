#!/usr/bin/env python3
"""Histogram of crack directions of a run: the plan-view normals of its broken bonds.

    scripts/crack_directions.py RUN_DIR/results.h5 [--bins 12] [--json]

A broken bond's normal is the unit vector between its two sphere centres in the first
snapshot (the sheet as generated), projected on the plane and folded to [0°, 180°); a crack
runs perpendicular to the normals of the bonds it breaks. Prints counts and the ratio to the
mean per bin (12 bins of 15° by default), and the same for all bonds of the sheet, whose
histogram is the packing's own (flat for ice.packing = "random", three spikes at 0°, 60°,
120° for the hexagonal lattice). Reads the datasets (docs/model.md#outputs) /fracture/bond,
/bonds/pairs and /snapshots/NNNNNN/position.
"""
import argparse
import json
import sys

import h5py
import numpy as np


def normal_angles(pos, pairs):
    d = pos[pairs[:, 1], :2] - pos[pairs[:, 0], :2]
    return np.mod(np.degrees(np.arctan2(d[:, 1], d[:, 0])), 180.0)


def histogram(angles, bins):
    counts, edges = np.histogram(angles, bins=bins, range=(0.0, 180.0))
    mean = counts.mean() if counts.size and counts.sum() > 0 else 1.0
    return counts, edges, counts / mean


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("results", help="results.h5 of an icedem run")
    ap.add_argument("--bins", type=int, default=12)
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    with h5py.File(a.results, "r") as f:
        snaps = sorted(f["snapshots"].keys())
        if not snaps:
            sys.exit("no snapshot in " + a.results)
        pos = f["snapshots"][snaps[0]]["position"][...]
        pairs = f["bonds"]["pairs"][...].astype(np.int64)
        broken = f["fracture"]["bond"][...].astype(np.int64) if "fracture" in f else np.array([], np.int64)
    out = {"broken_bonds": int(broken.size), "bins_deg": None, "broken": None, "all_bonds": None}
    c_b, edges, r_b = histogram(normal_angles(pos, pairs[broken]), a.bins)
    c_a, _, r_a = histogram(normal_angles(pos, pairs), a.bins)
    out["bins_deg"] = edges.tolist()
    out["broken"] = {"counts": c_b.tolist(), "ratio_to_mean": r_b.round(4).tolist()}
    out["all_bonds"] = {"counts": c_a.tolist(), "ratio_to_mean": r_a.round(4).tolist()}
    if a.json:
        print(json.dumps(out))
        return
    print(f"{broken.size} broken bonds; normal direction bins (deg), broken / all bonds:")
    for k in range(a.bins):
        print(f"  {edges[k]:5.1f}-{edges[k + 1]:5.1f}: {c_b[k]:7d} ({r_b[k]:.3f} of the mean)"
              f"   all {c_a[k]:7d} ({r_a[k]:.3f})")


if __name__ == "__main__":
    main()
