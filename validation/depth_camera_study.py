#!/usr/bin/env python3
"""A depth camera's forearm scan through the default design: the coarse MakeHuman forearm remeshed to ~10 mm
facets, 0.5 mm of noise and a pinched vertex beyond the elbow-side clip plane (validation/depth_camera_scan),
designed with tools/examples/forearm.json at 2 and 3 mm walls. Prints what the import repaired, how far the
smoother moved the skin, and the casts' checks (units: mm, mm3, g, s); renders each cast to OUTDIR/cast_T.png when
f3d and xvfb-run are installed. Exit 1 if a cast is not valid.

usage: validation/depth_camera_study.py BUILD_DIR OUTDIR
"""
import json
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COARSE = os.path.join(ROOT, "..", "shared", "data", "forearm_hand_coarse.stl")
# 40 mm beyond the elbow joint along the forearm's axis (../shared/data/README.md landmarks): outside the clip.
PINCH = (292.0, 367.7, -15.5)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    build, outdir = sys.argv[1:]
    os.makedirs(outdir, exist_ok=True)
    scan = os.path.join(outdir, "depth_camera_forearm.stl")
    subprocess.run([os.path.join(build, "validation", "depth_camera_scan"), COARSE, scan, "10", "0.5",
                    *map(str, PINCH)], check=True)
    config = json.load(open(os.path.join(ROOT, "tools", "examples", "forearm.json")))
    failed = 0
    for t in (2.0, 3.0):
        config.setdefault("solid", {})["thickness_mm"] = t
        cfg = os.path.join(outdir, f"config_{t:g}.json")
        json.dump(config, open(cfg, "w"), indent=2)
        out = os.path.join(outdir, f"t{t:g}")
        run = subprocess.run([os.path.join(build, "tools", "orthocast"), "design", scan, "-c", cfg, "-o", out, "-q"],
                             capture_output=True, text=True)
        if run.returncode != 0:
            print(f"t = {t:g} mm: FAIL exit {run.returncode}: {run.stderr.strip()}")
            failed += 1
            continue
        d = json.load(open(os.path.join(out, "design.json")))
        rep = {k: v for k, v in d["input"]["repairs"].items() if v}
        sm = d["input"]["smoothing"]
        s = d["solid"]
        ok = s["closed"] and s["manifold"] and s["self_intersections"] == 0 and s["genus"] == d["holes"]["count"]
        failed += not ok
        print(f"t = {t:g} mm: {'PASS' if ok else 'FAIL'}; scan {d['input']['file_triangles']} triangles, mean edge "
              f"{d['input']['mean_edge_mm']:.1f} mm; repaired {rep or 'nothing'}; smoothing refined to "
              f"{sm['refined_to_edge_mm']:g} mm, moved max {sm['moved_max_mm']:.2f} / mean {sm['moved_mean_mm']:.2f} mm; "
              f"cast genus {s['genus']}, {d['holes']['count']} holes, gap {d['gap']['length_mm']:.0f} mm, "
              f"{s['mass_g']:.1f} g, {d['timings_s']['total']:.1f} s")
        if shutil.which("f3d") and shutil.which("xvfb-run"):
            subprocess.run(["xvfb-run", "-a", "f3d", f"--output={outdir}/cast_{t:g}.png", "--resolution=900,600",
                            os.path.join(out, "cast.stl")], capture_output=True)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
