#!/usr/bin/env python3
"""Random in-range configs through the command line, as a clinic runs it unattended: every run is a separate
`orthocast design` process (a crash or a hang cannot hide), on every shared limb and the bundled scan. Each run
draws every numeric key of the scan, design, pattern, solid and fea sections uniformly inside the range below (the
README's documented ranges); one run in each block of ANALYZE_EVERY adds `--analyze` on a coarse FE mesh (the
block's position moves with the block, so the analyses cycle through the scans), and analyses run one at a time (two
lower-leg analyses side by side would exceed this machine's memory, which each size estimate checks alone). Outcomes by exit code:
valid (0), clean error (2: one line, naming a config key or the scan), no solid (3), time limit (6: a hang),
crash (anything else, or a signal). After a failed run the output folder must not exist (no partial outputs).
Prints one line per run with --verbose, then the tally per outcome and per scan, and every message kind.

usage: validation/cli_sweep.py ORTHOCAST OUTDIR [--count N] [--seed S] [--first F] [--analyze-every K] [--time-limit S] [--jobs J] [--verbose]
(--first F: run only runs F..N of the seed's N, e.g. to go on with a sweep that was stopped after run F - 1: the
configs are drawn up front, so run k is the same config whatever F is)
"""
import argparse
import concurrent.futures
import contextlib
import json
import os
import random
import re
import shutil
import subprocess
import sys
import threading
import time
from collections import Counter, defaultdict

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "..", "shared", "data")
FOREARM_CLIP = [{"point": [327.10, 336.81, 32.70], "normal": [0.5226, -0.4599, 0.7179]},
                {"point": [425.28, 250.41, 167.57], "normal": [-0.5226, 0.4599, -0.7179]}]
AMPSCAN_CLIP = [{"point": [0, 0, -170], "normal": [0, 0, 1]}, {"point": [0, 0, 20], "normal": [0, 0, -1]}]
# Clip planes and markers as validation/scan_matrix places them (../shared/data/README.md landmarks).
SCANS = {
    "bundled": (os.path.join(ROOT, "tools", "examples", "forearm_hand_scan.stl"), FOREARM_CLIP, [356.48, 303.10, 119.55]),
    "forearm_hand_coarse": (os.path.join(DATA, "forearm_hand_coarse.stl"), FOREARM_CLIP, [356.48, 303.10, 119.55]),
    "ampscan_limb_a": (os.path.join(DATA, "ampscan_limb_a.stl"), AMPSCAN_CLIP, [43.01, 2.00, -71.43]),
    "ampscan_limb_b": (os.path.join(DATA, "ampscan_limb_b.stl"), AMPSCAN_CLIP, [43.65, 0.44, -70.81]),
    "lowerleg_foot_coarse": (os.path.join(DATA, "lowerleg_foot_coarse.stl"),
                             [{"point": [165.48, -414.54, 28.05], "normal": [0.1611, -0.9832, -0.0862]},
                              {"point": [210.38, -688.50, 4.04], "normal": [-0.1611, 0.9832, 0.0862]}],
                             [191.22, -551.00, 41.34]),
}
# (section, key, low, high, integer): the documented ranges of every numeric key of these sections.
RANGES = [
    ("scan", "max_hole_mm", 5, 40, False), ("scan", "smoothing", 0, 30, True),
    ("scan", "refine_edge_mm", 2, 5, False), ("scan", "region_margin_mm", 5, 20, False),
    ("flare", "band_mm", 3, 8, False), ("flare", "max_coefficient", 1.0, 1.15, False),
    ("remesh", "target_edge_mm", 0.8, 2.5, False), ("remesh", "iterations", 1, 5, True),
    ("", "clearance_mm", 0, 3, False),
    ("ventilation", "hole_diameter_mm", 1.5, 6, False), ("ventilation", "holes_per_row", 2, 20, True),
    ("ventilation", "row_spacing_mm", 5, 15, False), ("ventilation", "blank_angle_deg", 0, 60, False),
    ("ventilation", "min_ligament_mm", 0.5, 3, False),
    ("gap", "width_mm", 1, 4, False),
    ("solid", "thickness_mm", 1.5, 4, False), ("solid", "step_mm", 0.5, 1.5, False),
    ("solid", "smoothing_iterations", 0, 6, True),
    ("fea", "max_edge_mm", 2.5, 4, False), ("fea", "stress_average_radius_mm", 0.3, 1.0, False),
]


def draw(rng, scan):
    path, clip, marker = SCANS[scan]
    c = {"clip": clip, "marker": marker, "margin_mm": [rng.uniform(8, 25), rng.uniform(8, 25)]}
    for section, key, lo, hi, integer in RANGES:
        value = rng.randint(lo, hi) if integer else round(rng.uniform(lo, hi), 3)
        (c.setdefault(section, {}) if section else c)[key] = value
    return c


def kind_of(message):
    return re.sub(r"-?[0-9]+(\.[0-9]+)?(e[-+]?[0-9]+)?", "#", message)


def main():
    ap = argparse.ArgumentParser(usage=__doc__)
    ap.add_argument("orthocast")
    ap.add_argument("outdir")
    ap.add_argument("--count", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--first", type=int, default=1)
    ap.add_argument("--analyze-every", type=int, default=10)
    ap.add_argument("--time-limit", type=float, default=600)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--verbose", action="store_true")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    os.makedirs(a.outdir, exist_ok=True)
    names = list(SCANS)
    tally, per_scan, kinds = Counter(), defaultdict(Counter), Counter()
    partial, seconds = 0, 0.0
    runs = []
    for i in range(a.count):  # drawn up front, so that the configs do not depend on --jobs
        scan = names[i % len(names)]
        block = i // a.analyze_every if a.analyze_every > 0 else 0
        analyze = a.analyze_every > 0 and i % a.analyze_every == (a.analyze_every - 1 - block) % a.analyze_every
        runs.append((i, scan, draw(rng, scan), analyze))
    one_analysis_at_a_time = threading.Lock()

    def one(run_spec):
        i, scan, config, analyze = run_spec
        cfg = os.path.join(a.outdir, f"config_{i + 1}.json")
        json.dump(config, open(cfg, "w"), indent=1)
        out = os.path.join(a.outdir, f"run_{i + 1}")
        shutil.rmtree(out, ignore_errors=True)
        cmd = [a.orthocast, "design", SCANS[scan][0], "-c", cfg, "-o", out, "-q", "--time-limit", str(a.time_limit)]
        if analyze:
            cmd.append("--analyze")
        with one_analysis_at_a_time if analyze else contextlib.nullcontext():
            t0 = time.time()
            proc = subprocess.run(cmd, capture_output=True, text=True)
            s = time.time() - t0
        code = proc.returncode
        outcome = {0: "valid", 2: "clean error (exit 2)", 3: "no solid (exit 3)", 6: "time limit (exit 6)"}.get(
            code, f"crash (exit {code})")
        message = proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else ""
        if code == 2 and proc.stderr.strip().count("\n") > 0:
            outcome = "error not on one line"
        left = code != 0 and os.path.exists(out)
        if left:
            outcome += " + PARTIAL OUTPUT"
        if code == 0:
            shutil.rmtree(out, ignore_errors=True)  # keep the disk small
            os.remove(cfg)
        return i, scan, analyze, outcome, message, s, left

    runs = runs[max(0, a.first - 1):]
    count = len(runs)
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        for i, scan, analyze, outcome, message, s, left in pool.map(one, runs):
            seconds += s
            partial += left
            label = outcome + (" (+analyze)" if analyze else "")
            tally[label] += 1
            per_scan[scan][outcome] += 1
            if not outcome.startswith("valid"):
                kinds[f"{outcome}: {kind_of(message)}"] += 1
            if a.verbose:
                print(f"{i + 1:4d} {scan:22s} {label:32s} {s:6.1f} s  {message[:160]}", flush=True)
    print(f"\ncli sweep: {count} runs ({a.first}..{a.count} of seed {a.seed}), {a.jobs} at a time, "
          f"{seconds:.0f} s of runs ({seconds / max(1, count):.1f} s per run), "
          f"time limit {a.time_limit:g} s; partial outputs after a failure: {partial}")
    for k, n in sorted(tally.items()):
        print(f"  {k:44s} {n:4d}  ({100.0 * n / max(1, count):.1f} %)")
    for scan in names:
        print(f"  {scan:22s} " + ", ".join(f"{o} {n}" for o, n in sorted(per_scan[scan].items())))
    for k, n in kinds.most_common():
        print(f"  {n:4d} x {k[:200]}")
    failures = sum(n for k, n in tally.items() if k.startswith(("crash", "time limit", "error not"))) + partial
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
