#!/usr/bin/env python3
"""Writes the closed surfaces of the fifteenth held-out stress set
(scenes/stress/heldout15/, data/stress/heldout15/*.obj), which the scenes
tetrahedralize with TetGen at load:

  u_groove_rod.obj  a round rod (24-gon of radius 0.2) along x from 0 to
                    1.6 with one U (round-bottomed) groove right round it
                    off the middle: a semicircle of radius 0.05 about
                    (x, r) = (1.1, 0.2), faceted as half an octagon (rings
                    at x = 1.05, 1.0646, 1.1, 1.1354, 1.15; the surface
                    turns by 45 degrees at each ring), so the radius falls
                    from 0.2 at x = 1.05 through 0.1646 to 0.15 at the
                    root, x = 1.1, and rises back to 0.2 at x = 1.15 (a
                    blunt root, no sharp corner); root section (24-gon of
                    radius 0.15) 12 x 0.15^2 x sin(15 deg) = 0.0699,
                    against 0.1242 for the rod
  dent_plate.obj    a double-edge-notched tension (DENT) plate lying flat,
                    x = 0 to 1.6, z = -0.4 to 0.4, 0.15 thick (y = 0 to
                    0.15), with two opposite sharp V notches cut in from
                    both long edges off the middle, at x = 0.55: each
                    0.1 wide at the mouth (x = 0.5 to 0.6) and 0.16 deep,
                    tips at (0.55, -0.24) and (0.55, 0.24) (an opening
                    angle of 2 atan(0.05 / 0.16) = 35 degrees); ligament
                    between the tips 0.48 x 0.15 = 0.072
  edge_hole_bar.obj a rectangular bar along x from 0 to 1.6, 0.3 deep
                    (y = 0 to 0.3) and 0.4 wide (z = -0.2 to 0.2), with one
                    plain round hole (16-gon of radius 0.07) right through
                    it along y, its axis at x = 0.7, z = 0.07, off the
                    centre line towards the z = 0.2 face: 0.06 of solid
                    between the hole and that face, 0.20 between the hole
                    and the z = -0.2 face; the plane x = 0.7 through its
                    axis keeps (0.06 + 0.20) x 0.3 = 0.078 of the 0.12
                    section
  root_notch_cantilever.obj
                    a cantilever on edge along x from 0 to 1.8, 0.4 deep
                    (y = -0.2 to 0.2), 0.3 thick (z = -0.15 to 0.15), with
                    one shallow sharp V notch across its top face near the
                    root: 0.06 wide at the mouth (x = 0.27 to 0.33), 0.06
                    deep, tip at (0.3, 0.14); ligament under the tip
                    0.34 x 0.3 = 0.102
  cone_bar.obj      a short conical (frustum) bar along x from 0 to 1.2, a
                    24-gon whose radius falls linearly from 0.24 at x = 0
                    to 0.12 at x = 1.2, r(x) = 0.24 - 0.1 x (rings every
                    0.1); section 12 r^2 sin(15 deg) = 3.1058 r^2, 0.0525
                    at x = 1.1 (r = 0.13), where the narrow end's grip
                    begins

Plain Python, no dependencies, nothing random; run from the repository
root:
  python3 data/stress/heldout15/make_meshes.py
It uses scripts/meshgen.py as the other mesh scripts do (ear_clip through
union_layer, prism, loft_faces, place, write_meshes): every surface is
closed (each edge used once in each direction), wound outward and
encloses a positive volume; this is checked before writing."""
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / 'scripts'))
from meshgen import ear_clip, place, prism, revolve, union_layer, write_meshes  # noqa: E402

SIDES = 24                   # segments round the rod and the cone
HOLE_SIDES = 16              # segments round the bar's hole


def u_groove_rod():
    xc, rho, radius, segments = 1.1, 0.05, 0.2, 4
    groove = [(xc - rho * math.cos(math.pi * k / segments), radius - rho * math.sin(math.pi * k / segments))
              for k in range(segments + 1)]
    groove[0], groove[-1] = (xc - rho, radius), (xc + rho, radius)   # exact shoulders
    return revolve([(0.0, radius)] + groove + [(1.6, radius)], SIDES)


def dent_plate():
    # Built in (u, v, w) = (x, z, y): the outline in the xz plane, extruded
    # along y by the plate's thickness.
    edge, xn, half_mouth, tip = 0.4, 0.55, 0.05, 0.24
    outline = [(0.0, -edge), (xn - half_mouth, -edge), (xn, -tip), (xn + half_mouth, -edge),
               (1.6, -edge), (1.6, edge), (xn + half_mouth, edge), (xn, tip), (xn - half_mouth, edge),
               (0.0, edge)]
    v, f = prism(outline, ear_clip(outline), 0.15)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def edge_hole_bar():
    # Built in (u, v, w) = (x, z, y): the bar's plan (xz) with the hole,
    # split along x = 0.7 through the hole's axis into two simple
    # polygons (ring[n / 4] and ring[3 n / 4] lie on that line), and
    # extruded along y.
    x1, h, xh, zh, r, n = 1.6, 0.2, 0.7, 0.07, 0.07, HOLE_SIDES
    ring = [(xh + r * math.cos(2 * math.pi * k / n), zh + r * math.sin(2 * math.pi * k / n)) for k in range(n)]
    q, t = n // 4, 3 * n // 4
    ring[q], ring[t] = (xh, zh + r), (xh, zh - r)                   # exactly on the split line
    left = [(0.0, -h), (xh, -h)] + [ring[k] for k in range(t, q - 1, -1)] + [(xh, h), (0.0, h)]
    right = [(xh, -h), (x1, -h), (x1, h), (xh, h)] + [ring[k % n] for k in range(q, t - n - 1, -1)]
    layer, cap = union_layer([left, right])
    v, f = prism(layer, cap, 0.3)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def root_notch_cantilever():
    # Built in (u, v, w) = (x, y, z): the side view extruded along z.
    outline = [(0.0, -0.2), (1.8, -0.2), (1.8, 0.2), (0.33, 0.2), (0.3, 0.14), (0.27, 0.2), (0.0, 0.2)]
    v, f = prism(outline, ear_clip(outline), 0.3)
    return place(v, f, lambda p: (p[0], p[1], p[2] - 0.15))


def cone_bar():
    return revolve([(0.1 * i, 0.24 - 0.01 * i) for i in range(13)], SIDES)


def main():
    meshes = [
        ('u_groove_rod.obj', u_groove_rod(),
         'round rod r 0.2 (24-gon) along x, 0 to 1.6; U groove (half octagon, r 0.05) round it to r 0.15 at x = 1.1'),
        ('dent_plate.obj', dent_plate(),
         'DENT plate x 0..1.6, z -0.4..0.4, y 0..0.15; two V notches 0.16 deep at x = 0.5..0.6, tips (0.55, -+0.24)'),
        ('edge_hole_bar.obj', edge_hole_bar(),
         'bar x 0..1.6, y 0..0.3, z -0.2..0.2; through hole r 0.07 (16-gon) along y at x = 0.7, z = 0.07'),
        ('root_notch_cantilever.obj', root_notch_cantilever(),
         'cantilever x 0..1.8, y -0.2..0.2, z -0.15..0.15; V notch 0.06 deep in the top face at x = 0.27..0.33'),
        ('cone_bar.obj', cone_bar(),
         'conical bar (24-gon) along x, 0 to 1.2, radius 0.24 - 0.1 x (0.24 to 0.12)'),
    ]
    write_meshes(ROOT / 'data/stress/heldout15', meshes, '../data/stress/heldout15/make_meshes.py')


if __name__ == '__main__':
    main()
