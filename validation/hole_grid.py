#!/usr/bin/env python3
"""Solids over the hole-diameter x wall-thickness grid the optimizer searches (units: mm, s). Standard library only.

  validation/hole_grid.py [--remesh 2.0 2.5] [--diameters 1.5 2.5 4 6] [--thickness 1.5 2.5 4]

Designs the bundled forearm (tools/examples/forearm.json, 10 holes per row, gap on) at each surface remesh size,
hole diameter and wall thickness, and prints one row per design: exit code, holes, the cast's and the fea model's
closed / manifold / outward / self-intersecting pairs / genus (cast: one per hole; fea model: one more, the gap
bonded), overlaps resolved, the measured wall and the hole rims' largest distance from their circles (the inner
rim corners of the fea model's hole walls, radially about each hole's axis). Exit 1 if any design is not a clean solid.
Run from the repository root after building (build/tools/orthocast).
"""
import argparse
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLI = os.environ.get('ORTHOCAST', os.path.join(ROOT, 'build', 'tools', 'orthocast'))
SCAN = os.path.join(ROOT, 'tools', 'examples', 'forearm_hand_scan.stl')
CONFIG = os.path.join(ROOT, 'tools', 'examples', 'forearm.json')


def rim_deviation(case):
    """Largest | distance from the axis - radius | over the fea model's hole-wall corners (loads.json's
    mesh.round_holes: each hole's centre, axis, radius and wall triangles of fea_model.stl)."""
    data = open(os.path.join(case, 'fea_model.stl'), 'rb').read()
    n = struct.unpack_from('<I', data, 80)[0]
    holes = json.load(open(os.path.join(case, 'loads.json')))['mesh'].get('round_holes', [])
    worst = 0.0
    for h in holes:
        for t in h['wall']['triangles']:
            tri = struct.unpack_from('<9f', data, 84 + 50 * t + 12)
            for k in range(3):
                d = [tri[3 * k + i] - h['center'][i] for i in range(3)]
                along = sum(a * b for a, b in zip(d, h['axis']))
                rho = math.sqrt(max(sum(x * x for x in d) - along * along, 0.0))
                if along < 0.5: worst = max(worst, abs(rho - h['radius_mm']))  # inner rim: on the skin
    return worst if holes else float('nan')


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--remesh', type=float, nargs='+', default=[2.0, 2.5])
    ap.add_argument('--diameters', type=float, nargs='+', default=[1.5, 2.5, 4.0, 6.0])
    ap.add_argument('--thickness', type=float, nargs='+', default=[1.5, 2.5, 4.0])
    a = ap.parse_args()
    out = tempfile.mkdtemp(prefix='orthocast_grid_')
    print('| remesh (mm) | hole d (mm) | t (mm) | exit | holes | cast closed/manifold/outward | cast SI pairs | cast genus | '
          'fea SI pairs | fea genus | overlaps resolved | wall min/mean (mm) | rim off circle (mm) | s |')
    print('|---' * 14 + '|')
    bad = 0
    for remesh in a.remesh:
        for d in a.diameters:
            for t in a.thickness:
                cfg = json.load(open(CONFIG))
                cfg['remesh']['target_edge_mm'] = remesh
                cfg['ventilation']['hole_diameter_mm'] = d
                cfg['solid']['thickness_mm'] = t
                case = os.path.join(out, f'r{remesh}_d{d}_t{t}')
                os.makedirs(case, exist_ok=True)
                path = os.path.join(case, 'config.json')
                json.dump(cfg, open(path, 'w'))
                t0 = time.time()
                p = subprocess.run([CLI, 'design', SCAN, '-c', path, '-o', case, '-q'], capture_output=True, text=True)
                wall = time.time() - t0
                if p.returncode != 0:
                    bad += p.returncode != 2
                    msg = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ''
                    print(f'| {remesh} | {d} | {t} | {p.returncode} | {msg} |' + ' |' * 8 + f' {wall:.0f} |', flush=True)
                    continue
                j = json.load(open(os.path.join(case, 'design.json')))
                s, f = j['solid'], j['fea_model']
                holes = j['holes']['count']
                clean = (s['closed'] and s['manifold'] and s['outward_oriented'] and s['self_intersections'] == 0
                         and f['self_intersections'] == 0 and f['closed'])
                bad += not clean
                rim = rim_deviation(case)
                w = s['measured_thickness_mm']
                print(f'| {remesh} | {d} | {t} | 0 | {holes} | {int(s["closed"])}/{int(s["manifold"])}/{int(s["outward_oriented"])} | '
                      f'{s["self_intersections"]} | {s["genus"]} | {f["self_intersections"]} | {f["genus"]} | '
                      f'{s["overlapping_triangle_pairs_resolved"]} | {w["min"]:.2f}/{w["mean"]:.2f} | {rim:.3f} | {wall:.0f} |',
                      flush=True)
    print(f'\n{bad} design(s) without a clean solid; files in {out}')
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main())
