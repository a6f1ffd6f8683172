#!/usr/bin/python3
"""Is sleeping ice harmless? (docs/model.md#sleeping-ice, docs/performance.md)

Runs a case three times all awake, differing only in ice.seed (the random packing's seed; for
a hexagonal lattice the size jitter's, which --jitter sets, since the seed alone would then
change nothing; --jitter 0 leaves the case's jitter), and once more with solver.sleeping = true
for each of --sleep-seeds (default seed 1; optionally more sleeping runs with other
solver.wake_distance values), then compares the steady mean resistance and
the broken-bond and floe counts of each sleeping run with the spread of the awake runs: harmless
when inside [min, max] of the awake runs widened to +-3 % (resistance) and +-5 % (broken bonds,
floes) of their mean, whichever is wider.

    /usr/bin/python3 scripts/sleep_compare.py [--icedem build/release/icedem]
        [--case assets/cases/demo.toml] [--out runs/sleep_compare] [--threads 1]
        [--jitter 0.05] [--sleep-seeds 1 2 3] [--wake-distance 2 --wake-distance 6]
        [--no-default-wake] [--collect-only]

Runs already complete in --out (summary.json present) are not run again; --collect-only only
tabulates. Prints a Markdown table (docs/performance.md has the figures of one such run).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time


def run(icedem, case, out, threads, sets, log):
    if os.path.exists(os.path.join(out, "summary.json")):
        return
    cmd = [icedem, "--threads", str(threads), "--quiet", "run", case, "-o", out]
    for s in sets:
        cmd += ["--set", s]
    print("running:", " ".join(cmd), file=sys.stderr, flush=True)
    start_cpu = os.times()
    start = time.time()
    with open(log, "w") as f:
        rc = subprocess.call(["nice", "-n", "10"] + cmd, stdout=f, stderr=subprocess.STDOUT)
    end_cpu = os.times()
    if rc != 0:
        sys.exit(f"{' '.join(cmd)} failed with exit code {rc} (log: {log})")
    with open(os.path.join(out, "cpu_seconds.txt"), "w") as f:
        f.write(f"{end_cpu.children_user - start_cpu.children_user:.2f} "
                f"{time.time() - start:.2f}\n")


def load(out):
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    cpu = wall = float("nan")
    p = os.path.join(out, "cpu_seconds.txt")
    if os.path.exists(p):
        cpu, wall = (float(x) for x in open(p).read().split())
    sleeping = s.get("sleeping", {})
    return {
        "resistance": s["steady"]["mean_resistance"],
        "broken": s["fracture"]["broken_bonds"],
        "floes": s["floes"]["count"],
        "awake": sleeping.get("mean_awake_fraction", 1.0),
        "cpu": cpu,
        "wall": s["wall_seconds"],
        "steps": s["steps"],
        "particles": s["particles"],
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--icedem", default="build/release/icedem")
    ap.add_argument("--case", default="assets/cases/demo.toml")
    ap.add_argument("--out", default="runs/sleep_compare")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--jitter", type=float, default=0.05)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--sleep-seeds", type=int, nargs="+", default=[1],
                    help="seeds that also get the sleeping runs (default: seed 1 only)")
    ap.add_argument("--wake-distance", type=float, action="append", default=[],
                    help="extra sleeping runs with this solver.wake_distance (m)")
    ap.add_argument("--no-default-wake", action="store_true",
                    help="leave out the sleeping runs with the derived wake distance (where it "
                         "covers the field they repeat the awake runs: summary.json "
                         "sleeping.field_outside_wake_region [0, 0])")
    ap.add_argument("--collect-only", action="store_true")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    base = [f"ice.size_jitter={a.jitter}"] if a.jitter > 0 else []
    runs = [(f"awake_s{s}", base + [f"ice.seed={s}"]) for s in a.seeds]
    for seed in a.sleep_seeds:
        if not a.no_default_wake:
            runs.append((f"sleep_s{seed}", base + [f"ice.seed={seed}", "solver.sleeping=true"]))
        for wd in a.wake_distance:
            runs.append((f"sleep_s{seed}_wd{wd:g}", base + [f"ice.seed={seed}", "solver.sleeping=true",
                                                          f"solver.wake_distance={wd}"]))
    results = {}
    for name, sets in runs:
        out = os.path.join(a.out, name)
        if not a.collect_only:
            run(a.icedem, a.case, out, a.threads, sets, os.path.join(a.out, name + ".log"))
        if os.path.exists(os.path.join(out, "summary.json")):
            results[name] = load(out)

    awake = [results[n] for n, _ in runs if n.startswith("awake") and n in results]
    if not awake:
        sys.exit("no awake run found")

    def band(key, rel):
        vals = [r[key] for r in awake]
        mean = sum(vals) / len(vals)
        return min(min(vals), mean * (1 - rel)), max(max(vals), mean * (1 + rel)), mean

    r_lo, r_hi, r_mean = band("resistance", 0.03)
    b_lo, b_hi, b_mean = band("broken", 0.05)
    f_lo, f_hi, f_mean = band("floes", 0.05)
    cpu_awake = sum(r["cpu"] for r in awake) / len(awake)
    print("| run | steady mean resistance (N) | broken bonds | floes | mean awake fraction | CPU s | "
          "verdict |")
    print("|---|---|---|---|---|---|---|")
    for name, _ in runs:
        if name not in results:
            continue
        r = results[name]
        verdict = ""
        if name.startswith("sleep"):
            ok_r = r_lo <= r["resistance"] <= r_hi
            ok_b = b_lo <= r["broken"] <= b_hi
            ok_f = f_lo <= r["floes"] <= f_hi
            verdict = ("harmless" if ok_r and ok_b and ok_f else
                       "OUTSIDE: " + ", ".join(k for k, ok in (("resistance", ok_r),
                                                                 ("broken bonds", ok_b),
                                                                 ("floes", ok_f)) if not ok))
            if cpu_awake == cpu_awake and r["cpu"] == r["cpu"]:
                verdict += f"; CPU speed-up {cpu_awake / r['cpu']:.2f}x"
        print(f"| {name} | {r['resistance']:.0f} | {r['broken']} | {r['floes']} | {r['awake']:.3f} | "
              f"{r['cpu']:.1f} | {verdict} |")
    print(f"\nawake band: resistance [{r_lo:.0f}, {r_hi:.0f}] N (mean {r_mean:.0f}), "
          f"broken bonds [{b_lo:.0f}, {b_hi:.0f}] (mean {b_mean:.0f}), "
          f"floes [{f_lo:.1f}, {f_hi:.1f}] (mean {f_mean:.1f})")


if __name__ == "__main__":
    main()
