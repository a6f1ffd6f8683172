#!/usr/bin/python3
"""Time-step budget check of the validation tier (docs/validation.md).

Runs the demo case (assets/cases/demo.toml) four times with `icedem run`:
  * seed runs: ice.size_jitter = JITTER with ice.seed = S1, S2, S3 (default 1, 2, 3), the
    case's own time step (time.step_fraction, default 1/30);
  * the halved-step run: the first seed's case with time.step_fraction halved.
The check: the halved-step steady mean resistance R_half differs from the first seed's R_base
by no more than the spread of the seed runs,

    |R_half - R_base| <= max(R_seed) - min(R_seed),

i.e. the discretisation error of the step is not larger than the sensitivity of the result to
an imperceptible change of the ice sheet (radii jittered by < JITTER * r). Writes
OUT/timestep.json and OUT/timestep.md (default OUT = docs/validation) and exits 1 when the
check fails, 2 on bad usage or a failed run. Finished runs in WORK (summary.json complete,
same case and overrides) are reused, so an interrupted check resumes.

Not part of CI: the demo takes ~1.5-3 min per run alone and twice that with the halved step.
Usage: /usr/bin/python3 scripts/validate_timestep.py [--icedem build/release/icedem] [-j 2]
"""

import argparse
import json
import os
import platform
import shlex
import subprocess
import sys
import time
from datetime import datetime, timezone

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--icedem", default=os.path.join(ROOT, "build/release/icedem"),
                   help="icedem executable (default: build/release/icedem of this tree)")
    p.add_argument("--case", default=os.path.join(ROOT, "assets/cases/demo.toml"))
    p.add_argument("--jitter", type=float, default=0.02,
                   help="ice.size_jitter of every run (default 0.02: radii up to 2%% smaller, "
                        "every lattice bond still forms as the gap stays < gap_tolerance * d)")
    p.add_argument("--seeds", type=int, nargs=3, default=[1, 2, 3], metavar="SEED",
                   help="the three ice.seed values; the first one is the base of the halved run")
    p.add_argument("--work", default=os.path.join(ROOT, "runs/validate_timestep"),
                   help="run directories (default runs/validate_timestep)")
    p.add_argument("--out", default=os.path.join(ROOT, "docs/validation"),
                   help="where timestep.json and timestep.md go (default docs/validation)")
    p.add_argument("-j", "--jobs", type=int, default=2, help="runs at the same time (default 2)")
    p.add_argument("--threads", type=int, default=1,
                   help="threads per run (results do not depend on it; default 1)")
    a = p.parse_args()
    if a.jobs < 1 or a.threads < 1:
        p.error("--jobs and --threads must be >= 1")
    if not (0.0 < a.jitter < 1.0):
        p.error("--jitter must be in (0, 1): with 0 the seed changes nothing")
    if len(set(a.seeds)) != 3:
        p.error("--seeds must be three different values")
    return a


def resolved_case(icedem, case, overrides):
    """`icedem check CASE --json` with the overrides: the resolved case (dict)."""
    cmd = [icedem, "check", case, "--json", "--quiet"]
    for ov in overrides:
        cmd += ["--set", ov]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"validate_timestep: {shlex.join(cmd)} failed (exit {r.returncode}):\n{r.stderr}")
    return json.loads(r.stdout)["case"]


def read_summary(run_dir):
    try:
        with open(os.path.join(run_dir, "summary.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def main():
    a = parse_args()
    icedem = os.path.abspath(a.icedem)
    case = os.path.abspath(a.case)
    if not os.access(icedem, os.X_OK):
        print(f"validate_timestep: {icedem}: no icedem executable (build it: cmake --build "
              f"build/release --target icedem, or pass --icedem)", file=sys.stderr)
        return 2
    version = subprocess.run([icedem, "--version"], capture_output=True, text=True).stdout.strip()

    base_over = [f"ice.size_jitter={a.jitter!r}"]
    base = resolved_case(icedem, case, base_over + [f"ice.seed={a.seeds[0]}"])
    if base["time"]["step"] is not None:
        print(f"validate_timestep: {case}: time.step is set ({base['time']['step']} s); the check "
              "halves time.step_fraction, so the case must leave time.step unset", file=sys.stderr)
        return 2
    fraction = base["time"]["step_fraction"]
    half = fraction / 2.0

    runs = []  # (label, kind, overrides)
    for s in a.seeds:
        runs.append((f"seed{s}", "seed", base_over + [f"ice.seed={s}"]))
    runs.insert(0, (f"seed{a.seeds[0]}_half_step", "half_step",
                    base_over + [f"ice.seed={a.seeds[0]}", f"time.step_fraction={half!r}"]))

    os.makedirs(a.work, exist_ok=True)
    pending = []
    for label, kind, over in runs:
        run_dir = os.path.join(a.work, label)
        stamp = os.path.join(run_dir, "validate_timestep.json")  # what the run was made with
        want = {"case": case, "overrides": over}
        s = read_summary(run_dir)
        try:
            with open(stamp) as f:
                same = json.load(f) == want
        except (OSError, ValueError):
            same = False
        if s and s.get("complete") and same:
            print(f"{label}: reusing {run_dir}", file=sys.stderr)
            continue
        pending.append((label, run_dir, stamp, want, over))

    # Run the pending ones, a.jobs at a time (the halved step, the longest, first).
    procs = []
    failed = []
    queue = list(pending)
    t0 = time.time()
    while queue or procs:
        while queue and len(procs) < a.jobs:
            label, run_dir, stamp, want, over = queue.pop(0)
            os.makedirs(run_dir, exist_ok=True)
            with open(stamp, "w") as f:
                json.dump(want, f, indent=1)
            cmd = [icedem, "run", case, "-o", run_dir, "--threads", str(a.threads), "--quiet"]
            for ov in over:
                cmd += ["--set", ov]
            log = open(os.path.join(run_dir, "run.log"), "w")
            print(f"{label}: {shlex.join(cmd)}", file=sys.stderr)
            procs.append((label, run_dir, subprocess.Popen(cmd, stdout=log, stderr=log), log))
        time.sleep(1.0)
        for item in list(procs):
            label, run_dir, proc, log = item
            if proc.poll() is None:
                continue
            log.close()
            procs.remove(item)
            s = read_summary(run_dir)
            ok = proc.returncode == 0 and s and s.get("complete")
            print(f"{label}: {'done' if ok else 'FAILED'} (exit {proc.returncode}) after "
                  f"{time.time() - t0:.0f} s", file=sys.stderr)
            if not ok:
                failed.append(f"{label} (exit {proc.returncode}, see {run_dir}/run.log)")
    if failed:
        print("validate_timestep: runs failed: " + "; ".join(failed), file=sys.stderr)
        return 2

    rows = []
    for label, kind, over in runs:
        s = read_summary(os.path.join(a.work, label))
        st = s["steady"]
        rows.append({
            "run": label,
            "kind": kind,
            "overrides": over,
            "time_step": s["time_step"],
            "steps": s["steps"],
            "particles": s["particles"],
            "mean_resistance": st["mean_resistance"],
            "max_resistance": st["max_resistance"],
            "std_force_x": st["std_force"][0],
            "samples": st["samples"],
            "broken_bonds": s["fracture"]["broken_bonds"],
            "floes": s["floes"]["count"],
            "wall_seconds": s["wall_seconds"],
        })
    seed_r = [r["mean_resistance"] for r in rows if r["kind"] == "seed"]
    r_base = rows[1]["mean_resistance"]  # the first seed (rows[0] is the halved step)
    r_half = rows[0]["mean_resistance"]
    change = abs(r_half - r_base)
    spread = max(seed_r) - min(seed_r)
    passed = change <= spread
    result = {
        "check": "|R_half - R_base| <= max(R_seed) - min(R_seed) (steady mean resistance)",
        "passed": passed,
        "dt_change": change,
        "dt_change_relative": change / r_base if r_base else None,
        "seed_spread": spread,
        "seed_spread_relative": spread / r_base if r_base else None,
        "base_mean_resistance": r_base,
        "half_step_mean_resistance": r_half,
        "step_fraction": fraction,
        "half_step_fraction": half,
        "size_jitter": a.jitter,
        "seeds": a.seeds,
        "case": os.path.relpath(case, ROOT),
        "icedem": version,
        "threads_per_run": a.threads,
        "machine": f"{platform.machine()} {os.cpu_count()} cores, {platform.node()}",
        "date": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "runs": rows,
    }
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "timestep.json"), "w") as f:
        json.dump(result, f, indent=1)
        f.write("\n")

    kn = lambda x: f"{x / 1e3:.2f}"  # noqa: E731
    md = [
        "# Time-step budget check (scripts/validate_timestep.py)",
        "",
        f"Case `{result['case']}` with `ice.size_jitter = {a.jitter}`; {version}; "
        f"{a.threads} thread(s) per run; {result['machine']}; {result['date']}.",
        "Steady window as in the case (default: stem one bow length into the ice until one bow "
        "length before the far edge). R = steady mean resistance (-F_x).",
        "",
        "| run | ice.seed | time.step_fraction | Δt (s) | steps | mean R (kN) | max R (kN) "
        "| std F_x (kN) | samples | broken bonds | floes | wall (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        seed = next(o.split("=")[1] for o in r["overrides"] if o.startswith("ice.seed="))
        frac = half if r["kind"] == "half_step" else fraction
        md.append(f"| {r['run']} | {seed} | {frac:.6g} | {r['time_step']:.4g} | {r['steps']} | "
                  f"{kn(r['mean_resistance'])} | {kn(r['max_resistance'])} | "
                  f"{kn(r['std_force_x'])} | {r['samples']} | {r['broken_bonds']} | "
                  f"{r['floes']} | {r['wall_seconds']:.0f} |")
    md += [
        "",
        f"- Δt change: |R_half − R_base| = {kn(change)} kN "
        f"({100 * result['dt_change_relative']:.1f} % of R_base = {kn(r_base)} kN).",
        f"- Seed spread: max − min of R over seeds {a.seeds} = {kn(spread)} kN "
        f"({100 * result['seed_spread_relative']:.1f} % of R_base).",
        f"- Check |R_half − R_base| ≤ spread: **{'PASS' if passed else 'FAIL'}**.",
        "",
    ]
    with open(os.path.join(a.out, "timestep.md"), "w") as f:
        f.write("\n".join(md))
    print("\n".join(md[-5:]), file=sys.stderr)
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
