#!/usr/bin/python3
"""Free ship in surge only against the prescribed motion (docs/free-ship.md, "Validation").

Runs the demo case (assets/cases/demo.toml) with `icedem run`:
  * three prescribed runs: ice.size_jitter = JITTER, ice.seed = S1, S2, S3 (the seed spread);
  * one free run of the first seed: ship.motion = "free", ship.free_dofs = ["surge"], no
    open-water resistance (ship.open_water_resistance = [[0, 0], [10, 0]]) and a constant
    thrust equal to the mean of the three prescribed steady mean resistances R_bar
    (ship.thrust.curve = [[0, R_bar], [10, R_bar]]), starting at the prescribed speed.
The free ship then settles where the ice resistance equals R_bar, i.e. at about the
prescribed speed. The check: its steady mean resistance R_free lies within the seed spread of
the prescribed runs' steady means, |R_free - R_seed1| <= max(R_seed) - min(R_seed), and its
steady mean speed is printed beside the prescribed speed. Writes OUT/free_surge.json (default
OUT = docs/validation) and exits 1 when the check fails, 2 on bad usage or a failed run.
Finished runs in WORK are reused.

Not part of CI: four demo runs of ~1.5-3 min each on two cores.
Usage: /usr/bin/python3 scripts/validate_free_surge.py [--icedem build/release/icedem]
           [--set KEY=VALUE]... [-j JOBS] [--threads N]
--set overrides a case key in every run (e.g. --set ice.length=40.0 for a longer steady
window); -j runs the three prescribed seeds that many at a time (each with --threads).
"""

import argparse
import concurrent.futures
import json
import os
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(icedem, case, run_dir, overrides, threads):
    """icedem run (reused when a complete summary with the same overrides exists)."""
    stamp = os.path.join(run_dir, "validate_free_surge.json")
    try:
        with open(stamp) as f, open(os.path.join(run_dir, "summary.json")) as g:
            if json.load(f) == overrides and json.load(g).get("complete"):
                return
    except (OSError, ValueError):
        pass
    os.makedirs(run_dir, exist_ok=True)
    cmd = [icedem, "run", case, "-o", run_dir, "--threads", str(threads), "--quiet"]
    for ov in overrides:
        cmd += ["--set", ov]
    print(" ".join(cmd), file=sys.stderr)
    with open(os.path.join(run_dir, "run.log"), "w") as log:
        if subprocess.run(cmd, stdout=log, stderr=log).returncode != 0:
            sys.exit(f"validate_free_surge: {run_dir} failed, see run.log")
    with open(stamp, "w") as f:
        json.dump(overrides, f)


def summary(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


def window_motion(run_dir, start, end):
    """Speed (m/s) at the steady window's start and end travel, and its duration (s)."""
    with h5py.File(os.path.join(run_dir, "results.h5"), "r") as f:
        d = f["ship/distance"][:]
        t = f["ship/time"][:]
        v = f["ship/velocity"][:, 0]
    return (float(np.interp(start, d, v)), float(np.interp(end, d, v)),
            float(np.interp(end, d, t) - np.interp(start, d, t)))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--icedem", default=os.path.join(ROOT, "build/release/icedem"))
    p.add_argument("--case", default=os.path.join(ROOT, "assets/cases/demo.toml"))
    p.add_argument("--jitter", type=float, default=0.02)
    p.add_argument("--seeds", type=int, nargs=3, default=[1, 2, 3])
    p.add_argument("--work", default=os.path.join(ROOT, "runs/validate_free_surge"))
    p.add_argument("--out", default=os.path.join(ROOT, "docs/validation"))
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="case override for every run")
    p.add_argument("-j", "--jobs", type=int, default=1, help="prescribed runs at a time")
    a = p.parse_args()
    if not os.access(a.icedem, os.X_OK):
        print(f"validate_free_surge: {a.icedem}: no icedem executable", file=sys.stderr)
        return 2
    dirs = [os.path.join(a.work, f"prescribed_seed{s}") for s in a.seeds]
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        for job in [pool.submit(run, a.icedem, a.case, d,
                                a.set + [f"ice.size_jitter={a.jitter!r}", f"ice.seed={s}"],
                                a.threads) for s, d in zip(a.seeds, dirs)]:
            job.result()
    means = [summary(d)["steady"]["mean_resistance"] for d in dirs]
    r_bar = sum(means) / len(means)
    base = summary(os.path.join(a.work, f"prescribed_seed{a.seeds[0]}"))
    check = [a.icedem, "check", a.case, "--json", "--quiet"] + [x for o in a.set for x in ("--set", o)]
    speed = json.loads(subprocess.run(check,
                                      capture_output=True, text=True).stdout)["case"]["ship"]["speed"]
    end = 3.0 * base["simulated_time"]
    free_dir = os.path.join(a.work, "free_surge")
    run(a.icedem, a.case, free_dir,
        a.set + [f"ice.size_jitter={a.jitter!r}", f"ice.seed={a.seeds[0]}", "ship.motion=free",
         "ship.free_dofs=surge", "ship.open_water_resistance=[[0.0, 0.0], [10.0, 0.0]]",
         f"ship.thrust.curve=[[0.0, {r_bar!r}], [10.0, {r_bar!r}]]", f"time.end={end!r}"],
        a.threads)
    free = summary(free_dir)
    r_free = free["steady"]["mean_resistance"]
    spread = max(means) - min(means)
    passed = r_free is not None and abs(r_free - means[0]) <= spread
    st = free["steady"]
    v0, v1, dt = window_motion(free_dir, st["start_distance"], st["end_distance"])
    result = {
        "check": "|R_free - R_seed1| <= max(R_seed) - min(R_seed) (steady mean resistance)",
        "passed": passed,
        "prescribed_mean_resistance": means,
        "thrust": r_bar,
        "free_mean_resistance": r_free,
        "seed_spread": spread,
        "prescribed_speed": speed,
        "free_mean_speed": free.get("ship", {}).get("mean_speed"),
        "free_min_speed": free.get("ship", {}).get("min_speed"),
        "free_window_speeds": [v0, v1],
        "free_window_duration": dt,
        "free_implied_surge_inertia": (r_bar - r_free) * dt / (v1 - v0)
        if r_free is not None and v1 != v0 else None,
        "displacement_mass": free["hull"]["displacement_mass"],
        "git_commit": free.get("git_commit"),
        "overrides": a.set,
    }
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "free_surge.json"), "w") as f:
        json.dump(result, f, indent=1)
    print(json.dumps(result, indent=1))
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
