#!/usr/bin/env python3
"""How evenly a scene's clusters are stretched: runs it with fracture off for
some frames (Python module) and prints, along one axis in bins of the rest
shape, the largest cluster stretch (lambda_max, read on the sweeps' result)
per bin, then the median, the 99th percentile and the largest, with where
the largest is. docs/fracture-quality.md (twenty-first session) used it to
measure Gauss-Seidel's strain noise on the bars in tension.

  PYTHONPATH=build/python python3 scripts/strain-profile.py SCENE
      [--frames 45] [--axis x] [--bins 20] [--set key=value ...] [--json F]

Needs numpy and the csmfrac module (make build; python3-numpy)."""
import argparse
import json
import sys

import numpy as np

import csmfrac


def profile(scene, frames, axis=0, bins=20, overrides=()):
    """The stretch profile of `scene` after `frames` frames, fracture off."""
    world = csmfrac.World.from_scene(csmfrac.load_scene(scene, ['fracture.enabled=false', *overrides]))
    for _ in range(frames):
        world.step_frame()
    clusters = world.clusters()
    lam = np.asarray(clusters['lambda_max'], dtype=float)
    if lam.size == 0:
        raise ValueError(f'{scene}: no valid cluster to profile')
    rest = np.asarray(world.rest_positions, dtype=float)
    at = rest[np.asarray(clusters['center']), axis]
    lo, hi = float(rest[:, axis].min()), float(rest[:, axis].max())
    edges = np.linspace(lo, hi, bins + 1)
    per_bin = []
    for i in range(bins):
        inside = (at >= edges[i]) & ((at < edges[i + 1]) if i + 1 < bins else (at <= edges[i + 1]))
        per_bin.append(float(lam[inside].max()) if inside.any() else None)
    top = int(np.argmax(lam))
    return {
        "scene": scene, "frames": frames, "axis": "xyz"[axis], "clusters": int(lam.size),
        "per_bin_max": per_bin, "median": float(np.median(lam)), "p99": float(np.percentile(lam, 99)),
        "max": float(lam[top]), "max_at": (float(at[top]) - lo) / (hi - lo) if hi > lo else 0.0,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('scene')
    ap.add_argument('--frames', type=int, default=45)
    ap.add_argument('--axis', choices=['x', 'y', 'z'], default='x')
    ap.add_argument('--bins', type=int, default=20)
    ap.add_argument('--set', action='append', default=[], metavar='KEY=VALUE')
    ap.add_argument('--json', default='')
    args = ap.parse_args()
    if args.frames < 0 or args.bins < 1:
        sys.exit('strain-profile.py: --frames must be >= 0 and --bins >= 1')
    try:
        p = profile(args.scene, args.frames, 'xyz'.index(args.axis), args.bins, args.set)
    except (csmfrac.Error, ValueError) as e:
        sys.exit(f'strain-profile.py: {e}')
    print(' '.join('-' if v is None else f'{v:.3f}' for v in p['per_bin_max']))
    print(f"median {p['median']:.3f}  p99 {p['p99']:.3f}  max {p['max']:.3f} at {p['axis']}/L {p['max_at']:.2f}"
          f"  ({p['clusters']} clusters, frame {p['frames']})")
    if args.json:
        with open(args.json, 'w') as f:
            json.dump(p, f, indent=2)
            f.write('\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())
