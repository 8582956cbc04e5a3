#!/usr/bin/env python3
"""Compares orthocast's FEA (fea.json + fea.vtu) with CalculiX on the exported deck (model.dat).

Usage: compare_calculix.py OUTDIR   (OUTDIR holds fea.json, fea.vtu and model.dat from `ccx -i model`)
Prints max displacement and max von Mises (at integration points) of both, and their relative differences.
Units: mm, MPa. Standard library only.
"""
import json, math, re, sys

def read_dat(path):
    disp, vm_max, section = {}, 0.0, None
    with open(path) as f:
        for line in f:
            if 'displacements' in line:
                section = 'u'; continue
            if 'stresses' in line:
                section = 's'; continue
            parts = line.split()
            if not parts:
                continue
            try:
                vals = [float(p) for p in parts]
            except ValueError:
                continue
            if section == 'u' and len(vals) == 4:
                disp[int(vals[0])] = vals[1:]
            elif section == 's' and len(vals) == 8:
                sxx, syy, szz, sxy, sxz, syz = vals[2:]
                vm = math.sqrt(0.5 * ((sxx - syy) ** 2 + (syy - szz) ** 2 + (szz - sxx) ** 2) + 3 * (sxy ** 2 + sxz ** 2 + syz ** 2))
                vm_max = max(vm_max, vm)
    return disp, vm_max

def main():
    out = sys.argv[1]
    fea = json.load(open(f'{out}/fea.json'))['results']
    disp, ccx_vm = read_dat(f'{out}/model.dat')
    ccx_u = max(math.sqrt(sum(c * c for c in u)) for u in disp.values())
    ours_u, ours_vm = fea['max_displacement_mm'], fea['max_von_mises_gauss_mpa']
    print(f'{"quantity":34s} {"orthocast":>12s} {"CalculiX":>12s} {"rel. diff":>10s}')
    print(f'{"max displacement (mm)":34s} {ours_u:12.6f} {ccx_u:12.6f} {abs(ours_u - ccx_u) / ccx_u:10.2e}')
    print(f'{"max von Mises, Gauss points (MPa)":34s} {ours_vm:12.4f} {ccx_vm:12.4f} {abs(ours_vm - ccx_vm) / ccx_vm:10.2e}')

if __name__ == '__main__':
    main()
