#!/usr/bin/env python3
"""FEA studies on the bundled cast (units: mm, MPa, N, s, MiB). Standard library only.

  fea_studies.py calculix    [--remesh 1.5] [--holes 1]   orthocast vs CalculiX on the same mesh: answers and time ratio
  fea_studies.py table1      [--remesh 1.5] [--hole-edge 0.6] [--rows 2,3] [--solver iterative]
                                                          the paper's Table 1 beside ours, several loaded areas
  fea_studies.py convergence [--remesh 2.5] [--edge H] [--levels 3] [--kind both] [--ratio 1.26] [--local-ratio 2]
                             [--local-edge H0] [--local-radius R] [--faceted]
                                                          frozen geometry and load (holes round unless --faceted),
                                                          TetGen refining globally / at the loaded hole: max
                                                          displacement, compliance, stresses, orders
  fea_studies.py refinement  [--remesh 3] [--levels 2]     frozen geometry and load, tets refined uniformly
  fea_studies.py calibration [--remesh 2] [--coarse 2.5]   the optimizer's coarse vs full mesh at one design
  fea_studies.py estimate   [OUTDIR]                       the size estimate made before meshing against measured dofs
  fea_studies.py compare OUTDIR                            compare fea.json with CalculiX's model.dat in OUTDIR
  fea_studies.py benchmark   [--remesh 2.5] [--edges 2.5,1.82,1.37] [--ranks 2] [OUTDIR]
                                                          direct (CHOLMOD), iterative (PETSc on N ranks) and CalculiX
                                                          on the same decks: time, peak memory, agreement
convergence and benchmark take --solver / --ranks (mpirun -n N for the iterative solver) and keep their files in
OUTDIR when it is given.

Each study designs the bundled forearm (tools/examples) with the example config, varying only what it names, runs
`orthocast analyze` on fea_model.stl with the generated loads.json, and prints a table. Run from the repository root
after building (build/tools/orthocast); the calculix study needs `ccx` (Debian: calculix-ccx).
"""
import argparse, json, math, os, re, struct, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLI = os.environ.get('ORTHOCAST', os.path.join(ROOT, 'build', 'tools', 'orthocast'))
SCAN = os.path.join(ROOT, 'tools', 'examples', 'forearm_hand_scan.stl')
CONFIG = os.path.join(ROOT, 'tools', 'examples', 'forearm.json')


def process_tree_rss_mib(root):
    """Resident memory of process `root` and all its descendants now (MiB): mpirun's ranks together."""
    children = {}
    for pid in os.listdir('/proc'):
        if pid.isdigit():
            try:
                ppid = int(open(f'/proc/{pid}/stat').read().rsplit(')', 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(pid))
    total, todo = 0, [root]
    while todo:
        pid = todo.pop()
        todo += children.get(pid, [])
        try:
            for line in open(f'/proc/{pid}/status'):
                if line.startswith('VmRSS:'):
                    total += int(line.split()[1])
        except OSError:
            pass
    return total / 1024


def run_measured(cmd, cwd=None, env=None, check=True):
    """Runs cmd under /usr/bin/time -v; returns (wall seconds, peak RSS of its largest process MiB, peak RSS of
    all its processes together MiB - sampled every 0.25 s, so a peak shorter than that can be missed). A failure
    ends the study when `check`, else the times come back negated."""
    t0 = time.time()
    # stderr to a file, not a pipe: a child that writes more than a pipe holds would block while we poll.
    with tempfile.TemporaryFile(mode='w+') as err:
        p = subprocess.Popen(['/usr/bin/time', '-v'] + cmd, cwd=cwd, env=env, stdout=subprocess.DEVNULL,
                             stderr=err, text=True)
        peak_total = 0.0
        while p.poll() is None:
            peak_total = max(peak_total, process_tree_rss_mib(p.pid))
            time.sleep(0.25)
        err.seek(0)
        stderr = err.read()
    wall = time.time() - t0
    m = re.search(r'Maximum resident set size \(kbytes\): (\d+)', stderr)
    largest = int(m.group(1)) / 1024 if m else float('nan')
    if p.returncode != 0:
        if check:
            sys.exit(f'failed: {" ".join(cmd)}\n{stderr[-2000:]}')
        why = 'killed (SIGKILL: out of memory?)' if p.returncode in (137, -9) else f'exit {p.returncode}'
        print(f'({" ".join(cmd)}: {why})', flush=True)
        return -wall, largest, max(peak_total, largest)
    return wall, largest, max(peak_total, largest)


def peak_rss_mib(cmd, cwd=None):
    """Runs cmd under /usr/bin/time -v; returns (wall seconds, peak RSS MiB of its largest process)."""
    wall, largest, _ = run_measured(cmd, cwd)
    return wall, largest


def analyze_command(model, loads, out, ranks=1, export_ccx=False):
    """`orthocast analyze`, under `mpirun -n ranks` when ranks > 1 (the iterative solver's ranks)."""
    cmd = [CLI, 'analyze', model, '--loads', loads, '-o', out, '-q'] + (['--export-ccx'] if export_ccx else [])
    if ranks > 1:
        cmd = ['mpirun', '-n', str(ranks), '--oversubscribe'] + cmd
    return cmd


def mpi_env():
    # Open MPI refuses root unless told twice; yield when idle so that a rank waiting does not hold a core.
    return dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT='1', OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1',
                OMPI_MCA_mpi_yield_when_idle='1')


def design(out, remesh=None, holes=None, ring=None, gap=True, fea=None):
    cfg = json.load(open(CONFIG))
    if fea: cfg['fea'].update(fea)
    cfg['gap']['enabled'] = gap  # the analysis uses fea_model.stl, where the gap is bonded anyway
    if remesh: cfg['remesh']['target_edge_mm'] = remesh
    if holes: cfg['load']['holes'] = holes if holes == 'all' else int(holes)
    if ring: cfg['load']['ring_mm'] = ring
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, 'config.json')
    json.dump(cfg, open(path, 'w'))
    subprocess.run([CLI, 'design', SCAN, '-c', path, '-o', out, '-q'], check=True)
    return json.load(open(os.path.join(out, 'design.json')))


def analyze(out, ccx=False):
    cmd = analyze_command(os.path.join(out, 'fea_model.stl'), os.path.join(out, 'loads.json'), out, export_ccx=ccx)
    wall, rss = peak_rss_mib(cmd)
    fea = json.load(open(os.path.join(out, 'fea.json')))
    return fea, wall, rss


def read_ccx_dat(path):
    disp, vm_max, section = {}, 0.0, None
    for line in open(path):
        if 'displacements' in line: section = 'u'; continue
        if 'stresses' in line: section = 's'; continue
        try:
            vals = [float(x) for x in line.split()]
        except ValueError:
            continue
        if section == 'u' and len(vals) == 4:
            disp[int(vals[0])] = vals[1:]
        elif section == 's' and len(vals) == 8:
            sxx, syy, szz, sxy, sxz, syz = vals[2:]
            vm_max = max(vm_max, math.sqrt(0.5 * ((sxx - syy) ** 2 + (syy - szz) ** 2 + (szz - sxx) ** 2)
                                           + 3 * (sxy ** 2 + sxz ** 2 + syz ** 2)))
    return max(math.sqrt(sum(c * c for c in u)) for u in disp.values()), vm_max


def study_calculix(a):
    out = tempfile.mkdtemp(prefix='orthocast_ccx_')
    d = design(out, remesh=a.remesh, holes=a.holes)
    fea, ours_s, ours_mib = analyze(out, ccx=True)
    env = dict(os.environ, OMP_NUM_THREADS=str(os.cpu_count() or 2))
    ccx_s, ccx_mib, _ = run_measured(['ccx', '-i', 'model'], cwd=out, env=env)
    ccx_u, ccx_vm = read_ccx_dat(os.path.join(out, 'model.dat'))
    r, mesh = fea['results'], fea['mesh']
    print(f'# orthocast vs CalculiX {subprocess.run(["ccx", "-v"], capture_output=True, text=True).stdout.strip()}')
    print(f'mesh: {mesh["nodes"]} nodes, {mesh["elements"]} C3D10, {mesh["dofs"]} dofs (remesh {a.remesh} mm); '
          f'load: {fea["loads"]["loaded_area_mm2"]:.1f} mm2 at 3 MPa ({d["load"]["holes_loaded"]} hole rings)')
    print(f'{"":34s} {"orthocast":>12s} {"CalculiX":>12s} {"rel. diff":>10s}')
    print(f'{"max displacement (mm)":34s} {r["max_displacement_mm"]:12.6f} {ccx_u:12.6f} {abs(r["max_displacement_mm"] - ccx_u) / ccx_u:10.2e}')
    print(f'{"max von Mises, Gauss points (MPa)":34s} {r["max_von_mises_gauss_mpa"]:12.4f} {ccx_vm:12.4f} '
          f'{abs(r["max_von_mises_gauss_mpa"] - ccx_vm) / ccx_vm:10.2e}')
    t = fea['timings_s']
    print(f'{"wall time, whole run (s)":34s} {ours_s:12.1f} {ccx_s:12.1f} {"ratio " + format(ccx_s / ours_s, ".2f"):>10s}')
    print(f'{"peak memory (MiB)":34s} {ours_mib:12.0f} {ccx_mib:12.0f}')
    print(f'orthocast phases (s): mesh {t["mesh"]:.1f}, assemble {t["assemble"]:.1f}, solve {t["solve"]:.1f}, recover {t["recover"]:.1f}')
    print(f'(CalculiX time excludes TetGen: it reads the exported mesh; ours includes meshing)  files in {out}')


def study_table1(a):
    print('# Table 1 (paper) and orthocast on the bundled forearm cast: 2 mm PP, 3 mm holes, 3 MPa, rim walls fixed')
    print(f'remesh {a.remesh} mm, FE {a.edge or 1.5} mm, holes round in the FE mesh, {a.hole_edge} mm at the loaded '
          f'holes (not with all loaded); "loaded" = rings of width ring_mm around the named holes\' edges on the outer '
          f'surface; safety factor = yield / Gauss peak beyond 3 walls of the rims, +- its change at the mesh halved '
          f'at the hot spot\n')
    print('| case | loaded area (mm2) | total force p*A (N) | max von Mises, Gauss (MPa) | beyond the support band (MPa) |'
          ' max displacement (mm) | min safety factor | at the hot spot halved | 0.5 mm ball average (MPa) | dofs |')
    print('|---|---|---|---|---|---|---|---|---|---|')
    print('| paper, Table 1 (ANSYS) | not given | not given | 10.2 | | 0.15 | 3.44 | | | |')
    rows = [(1, 1.5), (4, 1.5), (16, 1.5), ('all', 1.5), (1, 0.5)]
    for holes, ring in (rows[int(k)] for k in a.rows.split(',')) if a.rows else rows:
        out = tempfile.mkdtemp(prefix='orthocast_t1_')
        fea_cfg = {'max_edge_mm': a.edge or 1.5, 'safety_factor_basis': 'gauss_peak'}  # the paper's measure
        if holes != 'all' and a.hole_edge > 0: fea_cfg['hole_edge_mm'] = a.hole_edge
        d = design(out, remesh=a.remesh, holes=holes, ring=ring, fea=fea_cfg)
        if a.solver:
            path = os.path.join(out, 'loads.json')
            loads = json.load(open(path))
            loads['solver'] = a.solver
            json.dump(loads, open(path, 'w'))
        fea, _, _ = analyze(out)
        r = fea['results']
        h = fea.get('hot_spot_check', {})
        print(f'| {holes} hole(s), ring {ring} mm | {d["load"]["loaded_area_mm2"]:.1f} | {d["load"]["total_force_n"]:.0f} | '
              f'{r["max_von_mises_gauss_mpa"]:.2f} | {r["max_von_mises_gauss_away_from_supports_mpa"]:.2f} | '
              f'{r["max_displacement_mm"]:.4f} | {r["min_safety_factor"]:.2f} ± {r.get("min_safety_factor_error", float("nan")):.2f} | '
              f'{h.get("min_safety_factor", float("nan")):.2f} ({h.get("refined_edge_mm", float("nan")):.2f} mm) | '
              f'{r["max_von_mises_averaged_mpa"]:.2f} | {fea["mesh"]["dofs"]} |', flush=True)


def study_refinement(a):
    """Frozen geometry and load: one design, the TetGen mesh refined uniformly (each level: 8x the tets)."""
    out = tempfile.mkdtemp(prefix='orthocast_ref_')
    design(out, remesh=a.remesh, holes=a.holes, gap=False)
    loads = json.load(open(os.path.join(out, 'loads.json')))
    print(f'# frozen-geometry refinement on the bundled cast (surface remesh {a.remesh} mm), load: {a.holes} hole ring(s) at 3 MPa')
    print('| refine level | dofs | max displacement (mm) | max von Mises Gauss (MPa) | max von Mises nodal (MPa) | seconds | peak MiB |')
    print('|---|---|---|---|---|---|---|')
    rows = []
    for level in range(a.levels):
        loads['mesh']['refine'] = level
        path = os.path.join(out, f'loads{level}.json')
        json.dump(loads, open(path, 'w'))
        sub = os.path.join(out, f'level{level}')
        wall, rss = peak_rss_mib(analyze_command(os.path.join(out, 'fea_model.stl'), path, sub))
        fea = json.load(open(os.path.join(sub, 'fea.json')))
        r = fea['results']
        rows.append((r['max_displacement_mm'], r['max_von_mises_gauss_mpa']))
        print(f'| {level} | {fea["mesh"]["dofs"]} | {r["max_displacement_mm"]:.6f} | {r["max_von_mises_gauss_mpa"]:.3f} | '
              f'{r["max_von_mises_nodal_mpa"]:.3f} | {wall:.0f} | {rss:.0f} |')
    if len(rows) >= 3:
        for k, name in ((0, 'displacement'), (1, 'stress')):
            f1, f2, f3 = rows[-3][k], rows[-2][k], rows[-1][k]
            if (f1 - f2) * (f2 - f3) > 0:
                print(f'observed order ({name}): {math.log(abs(f1 - f2) / abs(f2 - f3)) / math.log(2):.2f}')
    elif len(rows) == 2:
        for k, name in ((0, 'displacement'), (1, 'stress')):
            print(f'change {name} from level 0 to 1: {100 * (rows[1][k] - rows[0][k]) / rows[1][k]:+.2f} %')


def read_stl_triangles(path):
    """Triangles of a binary STL as a list of three (x, y, z) tuples."""
    data = open(path, 'rb').read()
    n = struct.unpack_from('<I', data, 80)[0]
    return [struct.unpack_from('<9f', data, 84 + 50 * i + 12) for i in range(n)]


def observed_order(values, ratio):
    """Observed order p of the last three values at a constant refinement ratio, and the Richardson
    extrapolation f3 + (f3 - f2) / (r^p - 1); None when the differences do not shrink monotonically."""
    f1, f2, f3 = values[-3:]
    if (f1 - f2) * (f2 - f3) <= 0 or abs(f2 - f3) >= abs(f1 - f2):
        return None
    p = math.log(abs(f1 - f2) / abs(f2 - f3)) / math.log(ratio)
    return p, f3 + (f3 - f2) / (ratio ** p - 1)


QUANTITIES = (('max_displacement_mm', 'max displacement (mm)'), ('compliance_nmm', 'compliance f.u (N mm)'),
              ('max_von_mises_averaged_mpa', 'max von Mises, 0.5 mm ball average (MPa)'),
              ('max_von_mises_gauss_mpa', 'max von Mises, Gauss points (MPa)'),
              ('max_von_mises_nodal_mpa', 'max von Mises, nodal (MPa)'),
              ('max_von_mises_gauss_away_from_supports_mpa', 'Gauss peak beyond the support band (MPa)'),
              ('min_safety_factor', 'safety factor'))


def run_sequence(out, loads, meshes, label, solver=None, ranks=1):
    """Analyzes fea_model.stl in `out` once per mesh dict; prints a table; returns the result rows."""
    print(f'| {label} | dofs | ' + ' | '.join(q[1] for q in QUANTITIES) +
          ' | solver (iterations) | s | peak MiB (all processes) |')
    print('|---' * (len(QUANTITIES) + 5) + '|')
    rows = []
    round_holes = loads['mesh'].get('round_holes')
    loads.setdefault('stress', {})['hot_spot_check'] = False  # the sequence is the mesh check
    if solver: loads['solver'] = solver
    for key, mesh in meshes:
        loads['mesh'] = dict(mesh, round_holes=round_holes) if round_holes and mesh.get('surface') == 'refine' else mesh
        path = os.path.join(out, f'loads_{key}.json')
        json.dump(loads, open(path, 'w'))
        sub = os.path.join(out, key)
        wall, _, rss = run_measured(analyze_command(os.path.join(out, 'fea_model.stl'), path, sub, ranks), env=mpi_env())
        fea = json.load(open(os.path.join(sub, 'fea.json')))
        r = fea['results']
        rows.append(r)
        how = solver_summary(r)
        print(f'| {key} | {fea["mesh"]["dofs"]} | ' + ' | '.join(f'{r[q[0]]:.5g}' for q in QUANTITIES) +
              f' | {how} | {wall:.0f} | {rss:.0f} |', flush=True)
    return rows


def solver_summary(r):
    if 'PETSc' not in r.get('solver', ''):
        return 'direct'
    return f'iterative, {r["solver_ranks"]} rank{"s" if r["solver_ranks"] > 1 else ""} ({r["solver_iterations"]} it.)'


def study_dir(a, prefix):
    """The study's files: OUTDIR when given, else a fresh temporary directory."""
    if a.outdir != '.':
        os.makedirs(a.outdir, exist_ok=True)
        return a.outdir
    return tempfile.mkdtemp(prefix=prefix)


def print_orders(rows, ratio):
    for key, name in QUANTITIES:
        o = observed_order([r[key] for r in rows], ratio)
        if o:
            print(f'- {name}: observed order {o[0]:.2f}, Richardson extrapolation {o[1]:.5g} '
                  f'(finest is {100 * (rows[-1][key] - o[1]) / o[1]:+.1f} % from it)')
        else:
            v = ', '.join(f'{r[key]:.4g}' for r in rows[-3:])
            print(f'- {name}: no observed order - the differences do not shrink ({v}): not converging at these sizes')


def loaded_ring_centre(tris, loads):
    """Centroid of the corners of the first pressure's triangles (the loaded ring): where local sizes go."""
    loaded = loads['pressure'][0]['faces']['triangles']
    return [sum(tris[t][3 * v + k] for t in loaded for v in range(3)) / (3 * len(loaded)) for k in range(3)]


def study_convergence(a):
    """Frozen geometry and load: one fea_model.stl, the FE mesh refined by TetGen within the same polyhedron."""
    out = study_dir(a, 'orthocast_conv_')
    d = design(out, remesh=a.remesh, holes=a.holes, gap=False,
               fea=None if a.faceted else {'surface': 'refine', 'round_holes': True})
    loads = json.load(open(os.path.join(out, 'loads.json')))
    tris = read_stl_triangles(os.path.join(out, 'fea_model.stl'))
    holes = 'faceted holes' if a.faceted else f'{len(loads["mesh"]["round_holes"])} holes rounded as the surface is split'

    centre = loaded_ring_centre(tris, loads)
    print(f'# mesh convergence on the bundled cast, frozen geometry (surface remesh {a.remesh} mm, '
          f'{len(tris)} triangles) and load ({d["load"]["holes_loaded"]} hole ring(s), '
          f'{d["load"]["loaded_area_mm2"]:.1f} mm2 at 3 MPa); {holes}\n')
    h = a.edge or a.remesh
    if a.kind in ('global', 'both'):
        r = a.ratio
        print(f'## global: target edge {h} mm / {r:.4g}^k everywhere')
        rows = run_sequence(out, loads, [(f'h{h / r ** k:.3g}', {'max_edge_mm': h / r ** k, 'surface': 'refine'})
                                         for k in range(a.levels)], 'edge (mm)', a.solver, a.ranks)
        if len(rows) >= 3: print_orders(rows, r)
        print()
    if a.kind in ('local', 'both'):
        radius = a.local_radius or d['config']['ventilation']['hole_diameter_mm'] / 2 + d['config']['load']['ring_mm'] + 2.0
        q = a.local_ratio
        h0 = a.local_edge or h / 2
        print(f'## local: {h} mm everywhere, target edge {h0} / {q:.4g}^k mm on the faces within {radius:.1f} mm of '
              f'the loaded ring\'s centre {[round(c, 2) for c in centre]}')
        sphere = {'sphere': {'center': centre, 'radius_mm': radius}}
        rows = run_sequence(out, loads, [(f'local{h0 / q ** k:.3g}', {'max_edge_mm': h, 'surface': 'refine',
                                           'local': [{'faces': sphere, 'max_edge_mm': h0 / q ** k}]})
                                          for k in range(a.levels)], 'local edge (mm)', a.solver, a.ranks)
        if len(rows) >= 3: print_orders(rows, q)
    print(f'\nfiles in {out}')


def study_benchmark(a):
    """The linear solvers on the same decks: orthocast's direct solver (CHOLMOD), its iterative one (PETSc, on
    --ranks MPI ranks) and CalculiX (on the deck orthocast exports), one fea model meshed at each --edges size."""
    out = study_dir(a, 'orthocast_bench_')
    d = design(out, remesh=a.remesh, holes=a.holes, gap=False, fea={'surface': 'refine', 'round_holes': True})
    loads = json.load(open(os.path.join(out, 'loads.json')))
    loads.setdefault('stress', {})['hot_spot_check'] = False
    model = os.path.join(out, 'fea_model.stl')
    ccx_version = subprocess.run(['ccx', '-v'], capture_output=True, text=True).stdout.strip()
    print(f'# solver benchmark on the bundled cast (surface remesh {a.remesh} mm, {d["load"]["holes_loaded"]} hole '
          f'ring(s) at 3 MPa), {os.cpu_count()} cores; {ccx_version}; wall time of the whole run (orthocast: mesh, '
          f'assemble, solve, recover - the direct run also writes the CalculiX deck; CalculiX: read the deck, solve, '
          f'write), peak resident memory of all processes together\n')
    print('| FE edge (mm) | dofs | solver | wall s | factorize + solve s | peak MiB | max displacement (mm) | '
          'max von Mises, Gauss (MPa) | rel. diff. to direct (displacement, Gauss peak) |')
    print('|---|---|---|---|---|---|---|---|---|')
    for h in a.edges:
        key = f'h{h:g}'
        loads['mesh'] = {'max_edge_mm': h, 'surface': 'refine', 'round_holes': loads['mesh'].get('round_holes')}
        runs, dofs, deck = [], 0, None
        for solver, ranks in (('direct', 1), ('iterative', a.ranks)):
            loads['solver'] = solver
            path = os.path.join(out, f'loads_{key}_{solver}.json')
            json.dump(loads, open(path, 'w'))
            sub = os.path.join(out, f'{key}_{solver}')
            cmd = analyze_command(model, path, sub, ranks, export_ccx=solver == 'direct')
            wall, _, rss = run_measured(cmd, env=mpi_env(), check=False)
            if wall < 0:
                runs.append((solver, wall, rss, None, None, None))
                continue
            fea = json.load(open(os.path.join(sub, 'fea.json')))
            r, t = fea['results'], fea['timings_s']
            runs.append((solver_summary(r), wall, rss, r['max_displacement_mm'], r['max_von_mises_gauss_mpa'],
                         t['factorize'] + t['solve']))
            dofs = fea['mesh']['dofs']
            if solver == 'direct': deck = sub
        env = dict(os.environ, OMP_NUM_THREADS=str(os.cpu_count() or 2))
        wall, _, rss = run_measured(['ccx', '-i', 'model'], cwd=deck, env=env, check=False) if deck else (-0.0, 0, 0)
        runs.append(('CalculiX', wall, rss,
                     *(read_ccx_dat(os.path.join(deck, 'model.dat')) if wall > 0 else (None, None)), None))
        ref = next((r for r in runs if r[3] is not None and r[0] == 'direct'), None)
        for name, wall, rss, u, vm, solve_s in runs:
            if u is None:
                print(f'| {h:g} | {dofs:,} | {name} | failed after {-wall:.0f} | | {rss:,.0f} | | | |', flush=True)
                continue
            diff = '' if name == 'direct' or not ref else f'{abs(u - ref[3]) / ref[3]:.1e}, {abs(vm - ref[4]) / ref[4]:.1e}'
            phase = '' if solve_s is None else f'{solve_s:.0f}'
            print(f'| {h:g} | {dofs:,} | {name} | {wall:.0f} | {phase} | {rss:,.0f} | {u:.6f} | {vm:.4f} | {diff} |',
                  flush=True)
    print(f'\nfiles in {out}')


def study_calibration(a):
    """The optimizer's question: does the coarse search mesh rank designs as the full mesh does? One design (the
    optimize demo's start), analysed at the coarse and full surface remesh, with the FE mesh as the optimizer uses it
    today and with the surface refined by TetGen and finer at the loaded hole."""
    base = json.load(open(os.path.join(ROOT, 'tools', 'examples', 'forearm_optimize.json')))
    base.pop('optimize')
    coarse, full = a.coarse, a.remesh
    settings = [('kept surface', lambda h: {'max_edge_mm': h if h == coarse else 1.5}),
                (f'refined, holes {a.hole_edge} mm', lambda h: {'max_edge_mm': h, 'surface': 'refine', 'hole_edge_mm': a.hole_edge})]
    print(f'# coarse ({coarse} mm) vs full ({full} mm) surface remesh, one design (d {base["ventilation"]["hole_diameter_mm"]} mm,'
          f' m {base["ventilation"]["holes_per_row"]}, t {base["solid"]["thickness_mm"]} mm), 1 hole ring at 3 MPa')
    print('| FE mesh | remesh (mm) | dofs | max displacement (mm) | max von Mises Gauss (MPa) | 0.5 mm ball average (MPa) | s |')
    print('|---|---|---|---|---|---|---|')
    for name, fea in settings:
        vals = []
        for h in (coarse, full):
            out = tempfile.mkdtemp(prefix='orthocast_cal_')
            cfg = json.loads(json.dumps(base))
            cfg['remesh']['target_edge_mm'] = h
            cfg['gap']['enabled'] = False  # the fea model bonds the gap anyway; at 2.5 mm the cast folds there
            cfg['fea'] = fea(h)
            path = os.path.join(out, 'config.json')
            json.dump(cfg, open(path, 'w'))
            t0 = time.time()
            subprocess.run([CLI, 'design', SCAN, '-c', path, '-o', out, '-q', '--analyze'], check=True)
            fea_json = json.load(open(os.path.join(out, 'fea.json')))
            r = fea_json['results']
            vals.append(r)
            print(f'| {name} | {h} | {fea_json["mesh"]["dofs"]} | {r["max_displacement_mm"]:.4f} | '
                  f'{r["max_von_mises_gauss_mpa"]:.2f} | {r["max_von_mises_averaged_mpa"]:.2f} | {time.time() - t0:.0f} |', flush=True)
        print(f'| {name}: coarse / full | | | {vals[0]["max_displacement_mm"] / vals[1]["max_displacement_mm"]:.3f} | '
              f'{vals[0]["max_von_mises_gauss_mpa"] / vals[1]["max_von_mises_gauss_mpa"]:.3f} | '
              f'{vals[0]["max_von_mises_averaged_mpa"] / vals[1]["max_von_mises_averaged_mpa"]:.3f} | |', flush=True)


def study_compare(a):
    fea = json.load(open(os.path.join(a.outdir, 'fea.json')))['results']
    ccx_u, ccx_vm = read_ccx_dat(os.path.join(a.outdir, 'model.dat'))
    ours_u, ours_vm = fea['max_displacement_mm'], fea['max_von_mises_gauss_mpa']
    print(f'{"quantity":34s} {"orthocast":>12s} {"CalculiX":>12s} {"rel. diff":>10s}')
    print(f'{"max displacement (mm)":34s} {ours_u:12.6f} {ccx_u:12.6f} {abs(ours_u - ccx_u) / ccx_u:10.2e}')
    print(f'{"max von Mises, Gauss points (MPa)":34s} {ours_vm:12.4f} {ccx_vm:12.4f} {abs(ours_vm - ccx_vm) / ccx_vm:10.2e}')


# Dofs of TetGen's meshes of the bundled cast's fea models (1 hole ring, round holes, "surface": "refine"),
# measured by the convergence studies of validation/README.md: (surface remesh, edge, local edge, local radius,
# dofs). The default geometry's global levels (remesh 1.0, no local size) were measured on a design of the same
# cast a few hundred triangles apart; the others on this code's designs.
MEASURED_DOFS = [
    (2.5, 1.6, None, 0, 1860927), (2.5, 1.6 / 1.26, None, 0, 2972055), (2.5, 1.6 / 1.26 ** 2, None, 0, 6798420),
    (2.0, 2.0, 0.6, 2.5, 800010), (2.0, 2.0, 0.3, 2.5, 833895), (2.0, 2.0, 0.15, 2.5, 963000),
    (2.0, 2.0, 0.075, 2.5, 1469256),
    (1.0, 1.6, None, 0, 2166618), (1.0, 1.6 / 1.26, None, 0, 2735625), (1.0, 1.6 / 1.26 ** 2, None, 0, 5666307),
    (1.0, 1.5, 0.6, 2.5, 2366664), (1.0, 1.5, 0.3, 2.5, 2390799), (1.0, 1.5, 0.15, 2.5, 2479113)]


def study_estimate(a):
    """The estimate `analyze` makes before meshing (it refuses with it when the memory limit is below it: the
    limit is set to 1e-6 GiB here, so nothing is meshed) beside the dofs TetGen's mesh of the same model had."""
    out = study_dir(a, 'orthocast_estimate_')
    print('| surface remesh (mm) | edge (mm) | local edge (mm) | local radius (mm) | estimated dofs | measured dofs | ratio |')
    print('|---|---|---|---|---|---|---|')
    ratios = []
    for remesh in sorted({m[0] for m in MEASURED_DOFS}, reverse=True):
        sub = os.path.join(out, f'remesh{remesh}')
        design(sub, remesh=remesh, holes='1', gap=False, fea={'surface': 'refine', 'round_holes': True})
        loads = json.load(open(os.path.join(sub, 'loads.json')))
        centre = loaded_ring_centre(read_stl_triangles(os.path.join(sub, 'fea_model.stl')), loads)
        round_holes = loads['mesh']['round_holes']
        for _, h, local, radius, measured in (m for m in MEASURED_DOFS if m[0] == remesh):
            loads['mesh'] = {'max_edge_mm': h, 'surface': 'refine', 'round_holes': round_holes, 'max_memory_gib': 1e-6}
            if local:
                loads['mesh']['local'] = [{'faces': {'sphere': {'center': centre, 'radius_mm': radius}},
                                           'max_edge_mm': local}]
            loads['solver'] = 'iterative'
            path = os.path.join(sub, 'loads_estimate.json')
            json.dump(loads, open(path, 'w'))
            p = subprocess.run([CLI, 'analyze', os.path.join(sub, 'fea_model.stl'), '--loads', path, '-o',
                                os.path.join(sub, 'refused'), '-q'], capture_output=True, text=True)
            m = re.search(r'about ([0-9.e+]+) M dofs', p.stderr)
            if not m:
                sys.exit(f'no estimate in the refusal: {p.stderr.strip()}')
            estimate = float(m.group(1)) * 1e6
            ratios.append(estimate / measured)
            print(f'| {remesh} | {h:.3g} | {local or "-"} | {radius or "-"} | {estimate:,.0f} | {measured:,} | '
                  f'{estimate / measured:.2f} |', flush=True)
    print(f'\nestimate / measured: {min(ratios):.2f} ... {max(ratios):.2f} (3 significant digits of the estimate)')


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('study', choices=['calculix', 'table1', 'convergence', 'refinement', 'calibration', 'compare', 'estimate',
                                      'benchmark'])
    ap.add_argument('--coarse', type=float, default=2.5, help='calibration: coarse surface remesh (mm)')
    ap.add_argument('--hole-edge', type=float, default=0.6, help='calibration, table1: FE edge at the loaded holes (mm; 0: none)')
    ap.add_argument('--levels', type=int, default=2)
    ap.add_argument('--rows', default='', help='table1: comma-separated row indices to run (0-4; default all)')
    ap.add_argument('outdir', nargs='?', default='.')
    ap.add_argument('--remesh', type=float, default=1.5)
    ap.add_argument('--holes', default='1')
    ap.add_argument('--kind', choices=['global', 'local', 'both'], default='both', help='convergence: which refinement')
    ap.add_argument('--ratio', type=float, default=2 ** (1 / 3), help='convergence: global refinement ratio')
    ap.add_argument('--edge', type=float, default=None, help='convergence: coarsest FE edge (default: --remesh)')
    ap.add_argument('--local-ratio', type=float, default=2.0, help='convergence: local refinement ratio')
    ap.add_argument('--local-edge', type=float, help='convergence: the first local edge (default: half the edge)')
    ap.add_argument('--local-radius', type=float, help='convergence: radius of the refined ball (default r + ring + 2)')
    ap.add_argument('--faceted', action='store_true', help='convergence: leave the holes faceted (no round_holes)')
    ap.add_argument('--solver', choices=['auto', 'direct', 'iterative'],
                    help='convergence, table1: the load case\'s solver (default: as designed, auto)')
    ap.add_argument('--ranks', type=int, default=1, help='convergence, benchmark: MPI ranks for the iterative solver')
    ap.add_argument('--edges', type=lambda t: [float(x) for x in t.split(',')], default=[2.5, 1.82, 1.37],
                    help='benchmark: comma-separated FE edges (mm)')
    a = ap.parse_intermixed_args()
    if a.study != 'compare' and not os.path.exists(CLI):
        sys.exit('build first: tools/setup.sh test (or cmake --build build)')
    {'calculix': study_calculix, 'table1': study_table1, 'convergence': study_convergence, 'refinement': study_refinement,
     'calibration': study_calibration, 'compare': study_compare, 'benchmark': study_benchmark,
     'estimate': study_estimate}[a.study](a)


if __name__ == '__main__':
    main()
