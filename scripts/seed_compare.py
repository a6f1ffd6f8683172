#!/usr/bin/python3
"""Does a result-changing speed change stay within the seed spread? (docs/performance.md)

Runs a case with an old and a new icedem binary for each seed (--set ice.seed=N; the seed
of the default random packing), two runs at a time at most (-j), and compares the new runs
with the old ones: the steady mean resistance, broken bonds and floe count of each new run
must lie inside [min, max] of the old runs, widened to +-3 % (resistance) and +-5 % (broken
bonds, floes) of their mean, whichever is wider (the criterion of the sleeping comparison,
scripts/sleep_compare.py). Also tabulates Δt, steps and CPU time.

    /usr/bin/python3 scripts/seed_compare.py --old OLD_ICEDEM --new NEW_ICEDEM
        [--case assets/cases/demo.toml] [--out runs/seed_compare] [--seeds 1 2 3]
        [--threads 1] [-j 2] [--collect-only]

Runs are OUT/old-seedN and OUT/new-seedN; those already complete (summary.json present) are
not run again; --collect-only only tabulates. Prints a Markdown table.
"""
import argparse
import concurrent.futures
import json
import os
import re
import subprocess
import sys
import time


def run(icedem, case, out, threads, seed):
    if os.path.exists(os.path.join(out, "summary.json")):
        return
    cmd = [icedem, "--threads", str(threads), "--quiet", "run", case, "-o", out,
           "--set", f"ice.seed={seed}"]
    print("running:", " ".join(cmd), file=sys.stderr, flush=True)
    start = time.time()
    with open(out + ".log", "w") as f:
        rc = subprocess.call(["/usr/bin/time", "-v"] + cmd, stdout=f, stderr=subprocess.STDOUT)
    if rc != 0:
        sys.exit(f"{' '.join(cmd)} failed with exit code {rc} (log: {out}.log)")
    print(f"done: {out} in {time.time() - start:.0f} s", file=sys.stderr, flush=True)


def load(out):
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    cpu = float("nan")
    if os.path.exists(out + ".log"):
        m = re.search(r"User time \(seconds\): ([0-9.]+)", open(out + ".log").read())
        if m:
            cpu = float(m.group(1))
    return {
        "resistance": s["steady"]["mean_resistance"],
        "broken": s["fracture"]["broken_bonds"],
        "floes": s["floes"]["count"],
        "dt": s["time_step"],
        "steps": s["steps"],
        "cpu": cpu,
        "wall": s["wall_seconds"],
        "commit": s["git_commit"],
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--old", required=True, help="the reference icedem binary")
    ap.add_argument("--new", required=True, help="the changed icedem binary")
    ap.add_argument("--case", default="assets/cases/demo.toml")
    ap.add_argument("--out", default="runs/seed_compare")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("-j", type=int, default=2, help="runs at a time")
    ap.add_argument("--collect-only", action="store_true")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    jobs = [(tag, binary, s) for tag, binary in (("old", a.old), ("new", a.new))
            for s in a.seeds]
    if not a.collect_only:
        with concurrent.futures.ThreadPoolExecutor(max_workers=a.j) as pool:
            for f in [pool.submit(run, b, a.case, os.path.join(a.out, f"{t}-seed{s}"),
                                  a.threads, s) for t, b, s in jobs]:
                f.result()
    res = {}
    for t, _, s in jobs:
        out = os.path.join(a.out, f"{t}-seed{s}")
        if os.path.exists(os.path.join(out, "summary.json")):
            res[(t, s)] = load(out)
    old = [res[("old", s)] for s in a.seeds if ("old", s) in res]
    if not old:
        sys.exit("no old run found")

    def band(key, rel):
        vals = [r[key] for r in old]
        mean = sum(vals) / len(vals)
        return min(min(vals), mean * (1 - rel)), max(max(vals), mean * (1 + rel))

    bands = {"resistance": band("resistance", 0.03), "broken": band("broken", 0.05),
             "floes": band("floes", 0.05)}
    print("| run | commit | Δt (µs) | steps | steady mean resistance (N) | broken bonds | floes "
          "| CPU s | wall s | verdict |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for t, _, s in jobs:
        if (t, s) not in res:
            continue
        r = res[(t, s)]
        verdict = ""
        if t == "new":
            out = [k for k, (lo, hi) in bands.items() if not lo <= r[k] <= hi]
            verdict = "inside" if not out else "OUTSIDE: " + ", ".join(out)
        print(f"| {t} seed {s} | {r['commit']} | {r['dt'] * 1e6:.3f} | {r['steps']:,} | "
              f"{r['resistance']:,.0f} | {r['broken']} | {r['floes']} | {r['cpu']:.1f} | "
              f"{r['wall']:.0f} | {verdict} |")
    for tag in ("old", "new"):
        rs = [res[(tag, s)] for s in a.seeds if (tag, s) in res]
        if rs:
            n = len(rs)
            print(f"\n{tag}: mean resistance {sum(r['resistance'] for r in rs) / n:,.0f} N, "
                  f"broken {sum(r['broken'] for r in rs) / n:.1f}, floes "
                  f"{sum(r['floes'] for r in rs) / n:.2f}, steps "
                  f"{sum(r['steps'] for r in rs) / n:,.0f}, CPU {sum(r['cpu'] for r in rs) / n:.1f} s"
                  f" ({n} runs)")
    print(f"\nold band: resistance [{bands['resistance'][0]:,.0f}, {bands['resistance'][1]:,.0f}]"
          f" N, broken bonds [{bands['broken'][0]:.1f}, {bands['broken'][1]:.1f}], floes "
          f"[{bands['floes'][0]:.2f}, {bands['floes'][1]:.2f}]")


if __name__ == "__main__":
    main()
