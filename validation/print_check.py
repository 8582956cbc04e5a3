#!/usr/bin/env python3
"""The printability check: design a cast with --slice, ask PrusaSlicer about cast_print.stl, check that it is
one manifold part standing on the bed and that the filament PrusaSlicer extrudes (0.2 mm layers, 100 % infill)
is within 3 % of the cast's volume. Prints one line per check (units: mm, mm3, g, s); exit 1 if any fails.

usage: validation/print_check.py ORTHOCAST SCAN CONFIG OUTDIR
"""
import json
import subprocess
import sys


def slicer_info(stl):
    out = subprocess.run(["prusa-slicer", "--info", stl], capture_output=True, text=True, check=True).stdout
    info = {}
    for line in out.splitlines():
        if " = " in line:
            key, value = line.split(" = ", 1)
            info[key.strip()] = value.strip()
    return info


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    orthocast, scan, config, outdir = sys.argv[1:]
    subprocess.run([orthocast, "design", scan, "-c", config, "-o", outdir, "--slice", "-q"], check=True)
    design = json.load(open(f"{outdir}/design.json"))
    cast_volume = design["solid"]["volume_mm3"]
    slicer = design["print"]["slicer"]
    info = slicer_info(f"{outdir}/cast_print.stl")
    ratio = slicer["filament_volume_mm3"] / cast_volume
    checks = [
        ("one part", info.get("number_of_parts") == "1", f"number_of_parts = {info.get('number_of_parts')}"),
        ("manifold", info.get("manifold") == "yes", f"manifold = {info.get('manifold')}"),
        ("on the bed", abs(float(info.get("min_z", "nan"))) < 1e-6, f"min_z = {info.get('min_z')} mm"),
        ("filament within 3 % of the cast", abs(ratio - 1) <= 0.03,
         f"{slicer['filament_volume_mm3']:.0f} mm3 vs {cast_volume:.0f} mm3: {ratio:.4f}"),
    ]
    print(f"{slicer['program']}: {slicer['layer_height_mm']} mm layers, {slicer['infill_percent']:.0f} % infill; "
          f"stands on the {design['print']['stands_on_rim']} rim, {design['print']['height_mm']:.0f} mm tall; "
          f"{slicer['filament_mass_g']:.1f} g, {slicer['print_time']} ({slicer['print_time_s']:.0f} s)")
    failed = 0
    for name, ok, detail in checks:
        print(f"{'PASS' if ok else 'FAIL'}  {name}: {detail}")
        failed += not ok
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
