#!/usr/bin/env python3
"""Writes the closed surfaces of the held-out stress scenes
(scenes/stress/heldout/, data/stress/heldout/*.obj), which the scenes
tetrahedralize with TetGen at load:

  l_bracket.obj     an L: arms 1.2 long and 0.3 x 0.3 thick along +x and
                    +y from a shared corner at the origin, 0.3 deep in z
  offset_hole_plate.obj
                    a plate 2 (x) x 0.2 (y, thickness) x 0.8 (z) with a
                    round hole of radius 0.1 (24-gon) through its thickness,
                    off centre at x = 0.8, z = 0.28
  oblique_bar.obj   a 2 x 0.4 x 0.4 bar whose axis runs from the origin
                    along d = Ry(40 deg) Rz(30 deg) x (no axis aligned with
                    x, y or z; the section is also turned 20 deg about d)
  cylinder.obj      a cylinder of radius 0.2 (24-gon) along y from y = 0
                    to y = 1.6, its axis through x = z = 0

Plain Python, no dependencies; run from the repository root:
  python3 scripts/make-heldout-meshes.py
Every surface is closed, wound outward and encloses a positive volume
(checked before writing)."""
import math
from pathlib import Path

from meshgen import ear_clip, place, write_checked_obj

SIDES = 24


def write_obj(path, vertices, faces, comment):
    return write_checked_obj(path, vertices, faces, comment, 'make-heldout-meshes.py')


def prism(layer, cap, rings, depth):
    """Extrudes a 2D layer (points in the uv plane) along w by depth.
    cap: counter-clockwise triangles of the layer; rings: closed loops of
    layer indices whose side quads are wanted, each oriented so that the
    solid is on its left (outer boundary ccw, holes cw)."""
    n = len(layer)
    vertices = [(u, v, 0.0) for u, v in layer] + [(u, v, depth) for u, v in layer]
    faces = []
    for a, b, c in cap:
        faces.append((c, b, a))              # w = 0: facing -w
        faces.append((n + a, n + b, n + c))  # w = depth: facing +w
    for ring in rings:
        for i in range(len(ring)):
            a, b = ring[i], ring[(i + 1) % len(ring)]
            faces.append((a, b, n + b, n + a))
    return vertices, faces


def extrude(poly, depth):
    return prism(poly, ear_clip(poly), [list(range(len(poly)))], depth)


def rectangle_with_hole(u0, u1, v0, v1, cu, cv, r, sides):
    """Layer, cap triangles and rings of the rectangle [u0, u1] x [v0, v1]
    with a round hole (sides-gon) about (cu, cv): each hole segment is
    fanned to the rectangle points on the rays through its ends."""
    hole = [(cu + r * math.cos(2 * math.pi * k / sides), cv + r * math.sin(2 * math.pi * k / sides))
            for k in range(sides)]
    ray_pts = []
    for k in range(sides):
        ang = 2 * math.pi * k / sides
        du, dv = math.cos(ang), math.sin(ang)
        tu = (u1 - cu) / du if du > 1e-12 else (u0 - cu) / du if du < -1e-12 else math.inf
        tv = (v1 - cv) / dv if dv > 1e-12 else (v0 - cv) / dv if dv < -1e-12 else math.inf
        t = min(tu, tv)
        ray_pts.append((cu + t * du, cv + t * dv))
    corners = [(u1, v1), (u0, v1), (u0, v0), (u1, v0)]
    outer = []  # ('r', k) ray point or ('c', i) corner, counter-clockwise
    for k in range(sides):
        outer.append(('r', k))
        a0, a1 = 2 * math.pi * k / sides, 2 * math.pi * (k + 1) / sides
        here = []
        for ci, (u, v) in enumerate(corners):
            ca = math.atan2(v - cv, u - cu) % (2 * math.pi)
            if a0 + 1e-9 < ca < a1 - 1e-9:
                here.append((ca, ci))
        outer += [('c', ci) for _, ci in sorted(here)]
    ring2d = [ray_pts[t[1]] if t[0] == 'r' else corners[t[1]] for t in outer]
    m = len(ring2d)
    layer = ring2d + hole
    index_of_ray = {t[1]: i for i, t in enumerate(outer) if t[0] == 'r'}
    cap = []
    for k in range(sides):
        kn = (k + 1) % sides
        i0, i1 = index_of_ray[k], index_of_ray[kn]
        seq, i = [i0], i0
        while i != i1:
            i = (i + 1) % m
            seq.append(i)
        for a, b in zip(seq, seq[1:]):
            cap.append((m + k, a, b))
        cap.append((m + k, i1, m + kn))
    rings = [list(range(m)), [m + k for k in reversed(range(sides))]]
    return layer, cap, rings


def l_bracket():
    arm, t, depth = 1.2, 0.3, 0.3
    profile = [(0, 0), (arm, 0), (arm, t), (t, t), (t, arm), (0, arm)]
    return extrude(profile, depth)


def offset_hole_plate():
    # Built in (u, v, w) = (x, z, y): the plate's face in the xz plane,
    # extruded along y by its thickness.
    layer, cap, rings = rectangle_with_hole(0.0, 2.0, 0.0, 0.8, 0.8, 0.28, 0.1, SIDES)
    v, f = prism(layer, cap, rings, 0.2)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def rotation(axis, degrees):
    a = math.radians(degrees)
    c, s = math.cos(a), math.sin(a)
    if axis == 'x':
        return [[1, 0, 0], [0, c, -s], [0, s, c]]
    if axis == 'y':
        return [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


OBLIQUE = matmul(rotation('y', 40), matmul(rotation('z', 30), rotation('x', 20)))


def oblique_bar():
    # The bar [0, 2] x [-0.2, 0.2] x [-0.2, 0.2], turned by OBLIQUE about the origin.
    profile = [(0, -0.2), (2, -0.2), (2, 0.2), (0, 0.2)]
    v, f = extrude(profile, 0.4)
    R = OBLIQUE
    return place(v, f, lambda p: tuple(sum(R[i][j] * q for j, q in enumerate((p[0], p[1], p[2] - 0.2)))
                                       for i in range(3)))


def cylinder():
    # Built in (u, v, w) = (x, z, y): the section in the xz plane, extruded along y.
    r, length = 0.2, 1.6
    poly = [(r * math.cos(2 * math.pi * k / SIDES), r * math.sin(2 * math.pi * k / SIDES)) for k in range(SIDES)]
    layer = [(0.0, 0.0)] + poly
    cap = [(0, 1 + k, 1 + (k + 1) % SIDES) for k in range(SIDES)]
    v, f = prism(layer, cap, [[1 + k for k in range(SIDES)]], length)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def main():
    out = Path('data/stress/heldout')
    out.mkdir(parents=True, exist_ok=True)
    d = [OBLIQUE[i][0] for i in range(3)]
    meshes = [
        ('l_bracket.obj', l_bracket(), 'L bracket: arms 1.2 long, 0.3 x 0.3 thick, along +x and +y, 0.3 deep in z'),
        ('offset_hole_plate.obj', offset_hole_plate(),
         'plate 2 x 0.2 x 0.8 (x, y, z) with a hole of radius 0.1 along y at x = 0.8, z = 0.28'),
        ('oblique_bar.obj', oblique_bar(),
         'bar 2 x 0.4 x 0.4 from the origin along d = (%.6f, %.6f, %.6f)' % tuple(d)),
        ('cylinder.obj', cylinder(), 'cylinder of radius 0.2 (24-gon) along y from 0 to 1.6'),
    ]
    for name, (v, f), comment in meshes:
        vol = write_obj(out / name, v, f, comment)
        print(f'{out / name}: {len(v)} vertices, {len(f)} faces, volume {vol:.6g}')
    print('oblique bar axis d = (%.9f, %.9f, %.9f)' % tuple(d))


if __name__ == '__main__':
    main()
