#!/usr/bin/env python3
"""The stress suite of the robust-fracture issue: runs every scene of
scenes/stress/suite.json in every setting with `csmfrac run`, measures the
result, judges it by the issue's limits and prints one table (markdown) and
a JSON report.

  python3 scripts/stress.py [--csmfrac build/csmfrac] [--out out/stress]
                            [--scenes a,b] [--settings default,jacobi]
                            [--frames N] [--json out/stress/report.json]
                            [--suite scenes/stress/suite.json]

--suite reads another suite file (same format); its scene paths are
relative to that file's folder.

Measured per run (from summary.json and the last frame's OBJs):
  cuts, pieces, crumbs (pieces under 1% of the volume), crack (area of the
  crack faces at rest, both sides counted once) over the ideal cross-section,
  break (area-weighted rest x of the crack over the bar's length, bars),
  stretch (worst tet principal stretch), taffy (surface edges over 3x, per
  mille), speed (top vertex speed over the health limit), escapes (escaped
  plus non-finite vertices, and pieces whose surface encloses no volume),
  tets (growth through the run), ms/frame. Exit status 1 when a run fails.

Then the issue's two limits that compare runs (cross_checks):
  break spread: per setting, the break positions (break x/L) of the scenes
    of one "family" in the suite file (the bars in tension, on two kinds of
    mesh at three resolutions) may differ by at most 10% of the length;
  sweeps agree: Gauss-Seidel ("default") and Jacobi ("jacobi") end in the
    same piece count, scene by scene, where both ran.
A limit broken there makes the exit status 1 too."""
import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# The limits.
CRACK_LIMIT = {"tension": 1.3, "notch": 1.5, "cantilever": 1.5, "two_sided": 1.5}
TAFFY_PER_MILLE = 1.0       # at most 0.1% of surface edges longer than 3x
CRUMB_SHARE = 0.01          # a piece under 1% of the volume is a crumb
MAX_CRUMBS = 1
MAX_TET_GROWTH = 1.5
BREAK_SPREAD = 0.10         # break positions of one family within 10% of the length


def read_obj(path):
    """Vertices and, per piece, (material, triangle) lists of a csmfrac OBJ."""
    vertices, pieces, piece, mtl = [], {}, None, None
    for line in path.read_text().splitlines():
        if line.startswith('v '):
            vertices.append(tuple(float(x) for x in line.split()[1:4]))
        elif line.startswith('o '):
            piece = line.split()[1]
            pieces.setdefault(piece, [])
        elif line.startswith('usemtl '):
            mtl = line.split()[1]
        elif line.startswith('f '):
            idx = [int(x.split('/')[0]) - 1 for x in line.split()[1:]]
            pieces.setdefault(piece, []).append((mtl, idx))
    return vertices, pieces


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def crack_measure(rest_obj):
    """Crack area (each crack face is on both sides: halved) and its area-weighted rest centroid x."""
    vertices, pieces = read_obj(rest_obj)
    area, moment = 0.0, 0.0
    for faces in pieces.values():
        for mtl, (a, b, c) in faces:
            if mtl != 'fracture':
                continue
            n = cross(sub(vertices[b], vertices[a]), sub(vertices[c], vertices[a]))
            s = 0.5 * (n[0] ** 2 + n[1] ** 2 + n[2] ** 2) ** 0.5
            area += s
            moment += s * (vertices[a][0] + vertices[b][0] + vertices[c][0]) / 3.0
    return area / 2.0, (moment / area if area > 0 else None)


def inside_out_pieces(obj):
    """Pieces whose current surface encloses no (or negative) volume."""
    vertices, pieces = read_obj(obj)
    bad = 0
    for faces in pieces.values():
        vol = 0.0
        for _, (a, b, c) in faces:
            pa, pb, pc = vertices[a], vertices[b], vertices[c]
            vol += (pa[0] * (pb[1] * pc[2] - pb[2] * pc[1]) - pa[1] * (pb[0] * pc[2] - pb[2] * pc[0]) +
                    pa[2] * (pb[0] * pc[1] - pb[1] * pc[0])) / 6.0
        bad += vol <= 0.0
    return bad


def run_one(csmfrac, scene_path, setting, overrides, out_dir, frames):
    args = [str(csmfrac), 'run', str(scene_path), '--out', str(out_dir), '-q', '--set', 'output.every=1000000',
            '--set', 'output.rest_obj=true', '--set', 'output.surface_obj=true', '--set', 'output.vtu=false']
    for o in overrides:
        args += ['--set', o]
    if frames:
        args += ['--frames', str(frames)]
    t0 = time.time()
    proc = subprocess.run(args, capture_output=True, text=True)
    wall = time.time() - t0
    if proc.returncode != 0:
        return {"error": (proc.stderr.strip().splitlines() or ['exit %d' % proc.returncode])[-1], "wall_s": wall}
    summary = json.loads((out_dir / 'summary.json').read_text())
    last = max((out_dir / 'frames').glob('surface_*.obj'))
    rest = max((out_dir / 'frames').glob('rest_surface_*.obj'))
    crack, crack_x = crack_measure(rest)
    volume = sum(summary['piece_rest_volumes'])
    big = [v for v in summary['piece_rest_volumes'] if v >= CRUMB_SHARE * volume]
    health = summary['health']
    return {
        "cuts": summary['fracture_events'], "pieces": summary['pieces'], "big_pieces": len(big),
        "crumbs": summary['pieces'] - len(big), "crack_area": crack, "crack_x": crack_x,
        "worst_stretch": health['worst_tet_stretch'],
        "taffy_per_mille": 1000.0 * health['surface_edges_over_3x'] / max(1, health['surface_edges']),
        "speed": health['max_speed'], "speed_limit": health['speed_limit'],
        "escapes": health['escaped_vertices'] + health['non_finite_vertices'], "inside_out": inside_out_pieces(last),
        "unstable_frame": health['unstable_frame'], "tet_growth": summary['tets'] / max(1, summary['tets_initial']),
        "ms_per_frame": summary['ms_per_frame']['mean'], "wall_s": wall,
        "warning": proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else "",
    }


def judge(entry, r):
    """The limits this run breaks (empty: pass)."""
    if 'error' in r:
        return ['error: ' + r['error']]
    fails = []
    if r['escapes'] or r['inside_out']:
        fails.append('escape')
    if r['speed'] > r['speed_limit']:
        fails.append('speed')
    if r['taffy_per_mille'] > TAFFY_PER_MILLE:
        fails.append('taffy')
    if r['big_pieces'] < 2:
        fails.append('no break')
    limit = CRACK_LIMIT.get(entry['kind'])
    if limit and 'cross_section' in entry and r['crack_area'] / entry['cross_section'] > limit:
        fails.append('rough')
    if r['crumbs'] > MAX_CRUMBS:
        fails.append('crumbs')
    if r['tet_growth'] > MAX_TET_GROWTH:
        fails.append('tets')
    return fails


def cross_checks(entries, report):
    """The limits that compare runs: per setting, the spread of the break
    positions (x/L) within each family of scenes, which fails where a
    member did not end in exactly two big pieces (or did not run), and,
    per scene, whether Gauss-Seidel and Jacobi end in the same piece count
    (every piece counted, crumbs too: the issue's "same piece count").
    Returns (rows, failed)."""
    by = {(r['scene'], r['setting']): r for r in report if 'error' not in r}
    family = {}
    for e in entries:
        if 'family' in e:
            family.setdefault(e['family'], []).append(e)
    rows, failed = [], 0
    settings = sorted({r['setting'] for r in report})
    for name, members in family.items():
        for setting in settings:
            xs, ran = {}, 0
            for e in members:
                scene = e['scene'].removesuffix('.json')
                ran += any(r['scene'] == scene and r['setting'] == setting for r in report)
                r = by.get((scene, setting))
                # Two big pieces: one break (a slit alone is none, and two
                # breaks' mean x is no break's position).
                broke = r is not None and r.get('big_pieces', r['pieces']) == 2
                if broke and r['crack_x'] is not None and 'length' in e:
                    xs[scene] = r['crack_x'] / e['length']
            if ran < 2:
                continue
            spread = max(xs.values()) - min(xs.values()) if xs else 0.0
            ok = spread <= BREAK_SPREAD and len(xs) == len(members)
            failed += not ok
            rows.append({"check": "break spread", "family": name, "setting": setting, "spread": spread,
                         "positions": xs, "runs": len(members), "pass": ok})
    for e in entries:
        scene = e['scene'].removesuffix('.json')
        gs, jac = by.get((scene, 'default')), by.get((scene, 'jacobi'))
        if gs is None or jac is None:
            continue
        ok = gs['pieces'] == jac['pieces']
        failed += not ok
        rows.append({"check": "sweeps agree", "scene": scene, "gauss_seidel": gs['pieces'], "jacobi": jac['pieces'],
                     "pass": ok})
    return rows, failed


def print_cross_checks(rows):
    if not rows:
        return
    print('\n| check | what | setting | measured | limit | result |')
    print('|' + '---|' * 6)
    for c in rows:
        verdict = 'pass' if c['pass'] else '**FAIL**'
        if c['check'] == 'break spread':
            where = ', '.join(f'{x:.2f}' for x in c['positions'].values())
            missing = ('' if len(c['positions']) == c['runs'] else
                       f' ({c["runs"] - len(c["positions"])} without one break position)')
            print(f'| break spread | {c["family"]} (x/L: {where}){missing} | {c["setting"]} | {c["spread"]:.2f} '
                  f'| {BREAK_SPREAD:.2f} | {verdict} |')
        else:
            print(f'| sweeps agree | {c["scene"]} | default vs jacobi | {c["gauss_seidel"]} vs {c["jacobi"]} pieces '
                  f'| equal | {verdict} |')


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--csmfrac', default=str(ROOT / 'build' / 'csmfrac'))
    ap.add_argument('--out', default=str(ROOT / 'out' / 'stress'))
    ap.add_argument('--scenes', default='')
    ap.add_argument('--settings', default='')
    ap.add_argument('--frames', type=int, default=0)
    ap.add_argument('--json', default='')
    ap.add_argument('--suite', default=str(ROOT / 'scenes' / 'stress' / 'suite.json'))
    ap.add_argument('--set', action='append', default=[], metavar='KEY=VALUE',
                    help='an override for every run, before the setting\'s own (e.g. material.youngs_modulus=4e6)')
    args = ap.parse_args()
    for o in args.set:
        if '=' not in o:
            sys.exit(f'stress.py: --set: "{o}" is not KEY=VALUE')
    suite_path = Path(args.suite).resolve()
    suite = json.loads(suite_path.read_text())
    settings = suite['settings']
    pick_settings = args.settings.split(',') if args.settings else list(settings)
    for s in pick_settings:
        if s not in settings:
            sys.exit(f'stress.py: --settings: "{s}" is not one of {", ".join(settings)}')
    entries = suite['scenes']
    if args.scenes:
        names = args.scenes.split(',')
        entries = [e for e in entries if e['scene'].removesuffix('.json') in names]
        if len(entries) != len(names):
            sys.exit('stress.py: --scenes: unknown scene among ' + args.scenes)
    if not os.access(args.csmfrac, os.X_OK):
        sys.exit(f'stress.py: {args.csmfrac} not found: build first (make build)')
    report, failed = [], 0
    header = ('| scene | setting | cuts | pieces | crumbs | crack/ideal | break x/L | worst stretch | taffy ‰ '
              '| top speed / limit m/s | escapes | tets × | ms/frame | result |')
    print(header)
    print('|' + '---|' * 14)
    total = len(entries) * len(pick_settings)
    for entry in entries:
        name = entry['scene'].removesuffix('.json')
        for setting in pick_settings:
            print(f'stress.py: [{len(report) + 1}/{total}] {name}, {setting}', file=sys.stderr)
            out_dir = Path(args.out) / name / setting
            r = run_one(args.csmfrac, suite_path.parent / entry['scene'], setting, args.set + settings[setting],
                        out_dir, args.frames)
            fails = judge(entry, r)
            failed += bool(fails)
            r.update(scene=name, setting=setting, fails=fails)
            report.append(r)
            if 'error' in r:
                print(f'| {name} | {setting} | | | | | | | | | | | | **FAIL** ({r["error"]}) |')
                continue
            ratio = f'{r["crack_area"] / entry["cross_section"]:.2f}' if 'cross_section' in entry else '–'
            brk = f'{r["crack_x"] / entry["length"]:.2f}' if 'length' in entry and r['crack_x'] is not None else '–'
            print(f'| {name} | {setting} | {r["cuts"]} | {r["pieces"]} | {r["crumbs"]} | {ratio} | {brk} '
                  f'| {r["worst_stretch"]:.3g} | {r["taffy_per_mille"]:.1f} | {r["speed"]:.3g} / {r["speed_limit"]:.3g} '
                  f'| {r["escapes"] + r["inside_out"]} | {r["tet_growth"]:.2f} | {r["ms_per_frame"]:.1f} '
                  f'| {"pass" if not fails else "**FAIL** (" + ", ".join(fails) + ")"} |', flush=True)
    print(f'\n{total - failed} passed, {failed} failed')
    rows, cross_failed = cross_checks(entries, report)
    print_cross_checks(rows)
    if rows:
        print(f'\n{len(rows) - cross_failed} cross-run checks passed, {cross_failed} failed')
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(report, indent=2) + '\n')
        cross = Path(args.json).with_suffix('.cross.json')
        cross.write_text(json.dumps(rows, indent=2) + '\n')
    return 1 if failed or cross_failed else 0


if __name__ == '__main__':
    sys.exit(main())
