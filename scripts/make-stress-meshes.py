#!/usr/bin/env python3
"""Writes the closed surfaces of the stress suite (data/stress/*.obj), which
the scenes tetrahedralize with TetGen at load:

  notched_bar.obj  2 x 0.4 x 0.4 bar along x with a V-notch 0.12 deep and
                   0.08 wide across the top face at x = 1
  holed_bar.obj    2 x 0.4 x 0.4 bar along x with a round hole of radius
                   0.08 through it along z at x = 1 (24-gon)
  sphere.obj       unit-diameter sphere about the origin (icosphere, 3
                   subdivisions: 642 vertices, 1280 triangles)

Plain Python, no dependencies; run from the repository root:
  python3 scripts/make-stress-meshes.py
Every surface is closed and wound outward (checked before writing)."""
import math
from pathlib import Path

from meshgen import check_closed_oriented, ear_clip


def write_obj(path, vertices, faces, comment):
    check_closed_oriented(path, faces)
    with open(path, 'w') as out:
        out.write(f'# {comment}\n# made by scripts/make-stress-meshes.py\n')
        for v in vertices:
            out.write('v %.9g %.9g %.9g\n' % v)
        for f in faces:
            out.write('f ' + ' '.join(str(i + 1) for i in f) + '\n')


def box_with_notch():
    L, H, W = 2.0, 0.4, 0.4
    depth, half = 0.12, 0.04
    # Profile in the xy plane (x along the bar, y up), counter-clockwise.
    outer = [(0, 0), (L, 0), (L, H), (1 + half, H), (1, H - depth), (1 - half, H), (0, H)]
    return extrude(outer, W)


def extrude(poly, W):
    n = len(poly)
    vertices = [(x, y, 0.0) for x, y in poly] + [(x, y, W) for x, y in poly]
    faces = []
    for i in range(n):
        j = (i + 1) % n
        faces.append((i, j, n + j, n + i))  # side quads, outward for a ccw profile
    # Caps by ear clipping of the simple polygon.
    tris = ear_clip(poly)
    for a, b, c in tris:
        faces.append((c, b, a))              # z = 0: facing -z
        faces.append((n + a, n + b, n + c))  # z = W: facing +z
    return vertices, faces


def box_with_hole():
    L, H, W, r, sides = 2.0, 0.4, 0.4, 0.08, 24
    cx, cy = 1.0, 0.2
    # Outer box profile with extra points on the top and bottom edges above
    # and below the hole, so the caps triangulate into well-shaped pieces.
    hole = [(cx + r * math.cos(2 * math.pi * k / sides), cy + r * math.sin(2 * math.pi * k / sides)) for k in range(sides)]
    # Caps: the annulus between the hole and the box outline, as quads per
    # hole segment fanned to the box outline points at the same angles.
    faces = []
    box_pts = []
    for k in range(sides):
        ang = 2 * math.pi * k / sides
        dx, dy = math.cos(ang), math.sin(ang)
        # Ray from the centre to the rectangle [0, L] x [0, H].
        t = min((L - cx) / dx if dx > 1e-12 else (-cx) / dx if dx < -1e-12 else math.inf,
                (H - cy) / dy if dy > 1e-12 else (-cy) / dy if dy < -1e-12 else math.inf)
        box_pts.append((cx + t * dx, cy + t * dy))
    corners = [(L, H), (0, H), (0, 0), (L, 0)]
    # Build the outer ring: box_pts in angle order with the corners inserted.
    outer = []
    for k in range(sides):
        outer.append(('b', k))
        a0 = 2 * math.pi * k / sides
        a1 = 2 * math.pi * (k + 1) / sides
        for ci, (x, y) in enumerate(corners):
            ca = math.atan2(y - cy, x - cx) % (2 * math.pi)
            if a0 < ca < a1 or (k == sides - 1 and (ca > a0 or ca < 1e-12)):
                outer.append(('c', ci))
    def pt(tag):
        return box_pts[tag[1]] if tag[0] == 'b' else corners[tag[1]]
    ring2d = [pt(t) for t in outer]
    m = len(ring2d)
    # vertices: outer ring, hole ring, at z = 0 then z = W
    layer = ring2d + hole
    n = len(layer)
    vertices = [(x, y, 0.0) for x, y in layer] + [(x, y, W) for x, y in layer]
    hole0 = m
    outer_index_of_box = {k: i for i, t in enumerate(outer) if t[0] == 'b' for k in [t[1]]}
    cap = []
    for k in range(sides):
        kn = (k + 1) % sides
        i0, i1 = outer_index_of_box[k], outer_index_of_box[kn]
        # outer points from i0 to i1 (ccw), hole points k, kn
        seq = [i0]
        i = i0
        while i != i1:
            i = (i + 1) % m
            seq.append(i)
        # triangles: (hole k, seq..., ) fan from hole k over seq, then (hole k, i1, hole kn)
        for a, b in zip(seq, seq[1:]):
            cap.append((hole0 + k, a, b))
        cap.append((hole0 + k, i1, hole0 + kn))
    for a, b, c in cap:
        faces.append((c, b, a))
        faces.append((n + a, n + b, n + c))
    for i in range(m):  # outer sides
        j = (i + 1) % m
        faces.append((i, j, n + j, n + i))
    for k in range(sides):  # hole sides, facing into the hole
        a, b = hole0 + k, hole0 + (k + 1) % sides
        faces.append((b, a, n + a, n + b))
    return vertices, faces


def icosphere(subdivisions, radius):
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
         (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
         (8, 6, 7), (9, 8, 1)]
    v = [tuple(c / math.sqrt(sum(x * x for x in p)) for c in p) for p in v]
    for _ in range(subdivisions):
        mid = {}

        def midpoint(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                p = [(v[a][i] + v[b][i]) / 2 for i in range(3)]
                n = math.sqrt(sum(x * x for x in p))
                v.append(tuple(x / n for x in p))
                mid[key] = len(v) - 1
            return mid[key]
        nf = []
        for a, b, c in f:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    return [tuple(radius * x for x in p) for p in v], f


def main():
    out = Path('data/stress')
    out.mkdir(parents=True, exist_ok=True)
    v, f = box_with_notch()
    write_obj(out / 'notched_bar.obj', v, f, 'bar 2 x 0.4 x 0.4 with a V-notch 0.12 deep across the top at x = 1')
    v, f = box_with_hole()
    write_obj(out / 'holed_bar.obj', v, f, 'bar 2 x 0.4 x 0.4 with a hole of radius 0.08 along z at x = 1')
    v, f = icosphere(3, 0.5)
    write_obj(out / 'sphere.obj', v, f, 'sphere of diameter 1 about the origin (icosphere, 3 subdivisions)')


if __name__ == '__main__':
    main()
