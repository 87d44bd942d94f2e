#!/usr/bin/env python3
"""Writes the closed surfaces of the seventeenth held-out stress set
(scenes/stress/heldout17/, data/stress/heldout17/*.obj), which the scenes
tetrahedralize with TetGen at load:

  inclined_notch_plate.obj
                    a plate lying flat, x = 0 to 1.6, z = -0.4 to 0.4,
                    0.15 thick (y = 0 to 0.15), with one sharp V notch cut
                    in from its z = 0.4 edge and leaning along +x: its tip
                    at (0.7, 0.2), 0.2 deep across the edge (a / W = 0.25),
                    its mouth on the edge from x = 0.7 - 0.2 / 0.7 =
                    0.41429 to 0.56, so its flanks run from the tip at
                    tan = 0.7 and 1 / 0.7 off the edge's normal (35.0 and
                    55.0 degrees): an opening of 20.0 degrees whose
                    bisector, through (0.5, 0.4), is at exactly 45 degrees
                    to the pull; the section x = 0.7 from the tip to the
                    far edge 0.6 x 0.15 = 0.09
  two_notch_beam.obj
                    a beam on edge, x = 0 to 2.4, y = 0 to 0.4 (depth),
                    z = -0.15 to 0.15 (0.3 thick), with two notches cut up
                    into its bottom face, the same depth (0.08, a / W =
                    0.2) and mirror placed about the middle x = 1.2: a
                    blunt U notch, a semicircle of radius 0.08 (half a
                    24-gon, 15 degrees per facet) about (0.95, 0), root at
                    (0.95, 0.08), shoulders at x = 0.87 and 1.03, and a
                    sharp V notch, 0.05 wide at the mouth (x = 1.425 to
                    1.475), tip at (1.45, 0.08), opening at
                    2 atan(0.025 / 0.08) = 34.7 degrees; the ligament over
                    either, 0.32 x 0.3 = 0.096
  diamond_hole_plate.obj
                    a thick plate lying flat, x = 0 to 1.6, z = -0.4 to
                    0.4, 0.25 thick (y = 0 to 0.25), with a diamond
                    (rhombus) hole right through it along y about
                    (0.65, 0): sharp corners at (0.65, -0.16) and
                    (0.65, 0.16), across the pull, each opening at
                    2 atan(0.07 / 0.16) = 47.3 degrees, and blunt ones
                    (132.7 degrees) at (0.58, 0) and (0.72, 0), along it;
                    the plane x = 0.65 through the sharp corners keeps
                    (0.24 + 0.24) x 0.25 = 0.12 of the 0.2 section
  face_groove_bar.obj
                    a rectangular bar along x from 0 to 1.6, y = 0 to 0.3
                    (depth), z = -0.2 to 0.2 (0.4 wide), with one shallow
                    flat-bottomed (square) groove across its top face only,
                    right across its width: for 1.0 <= x <= 1.08 the top
                    is at y = 0.24 (0.06 deep, 0.08 wide), with sharp
                    re-entrant corners along z where the floor meets each
                    wall, at (1.0, 0.24) and (1.08, 0.24); the section
                    under the groove 0.24 x 0.4 = 0.096, against 0.12
  blind_bore_rod.obj
                    a round rod along x from 0 to 1.6, a 16-gon of radius
                    0.2 with a corner on +y, with a blind bore along its
                    axis from its far end: a 16-gon of radius 0.12 (the
                    same corners' directions) from x = 1.6 in to a flat
                    bottom at x = 0.7, whose rim meets the bore's wall at a
                    sharp corner ring; solid section 8 x 0.2^2 x sin(22.5
                    deg) = 0.1225, the annulus round the bore
                    8 x (0.2^2 - 0.12^2) x sin(22.5 deg) = 0.0784

Plain Python, no dependencies, nothing random; run from the repository
root:
  python3 data/stress/heldout17/make_meshes.py
It uses scripts/meshgen.py as the other mesh scripts do (ear_clip through
union_layer, prism, place, write_meshes): every surface is closed (each
edge used once in each direction), wound outward and encloses a positive
volume; this is checked before writing."""
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / 'scripts'))
from meshgen import ear_clip, place, prism, union_layer, write_meshes  # noqa: E402

U_SEGMENTS = 12              # facets round the beam's U notch (half a 24-gon)
SIDES = 16                   # segments round the rod and its bore


def inclined_notch_plate():
    # Built in (u, v, w) = (x, z, y): the plan in the xz plane, extruded
    # along y by the plate's thickness.
    edge, tip_x, tip_z = 0.4, 0.7, 0.2
    depth = edge - tip_z
    near, far = tip_x - depth / 0.7, tip_x - depth * 0.7          # mouth on the edge: 0.41429 and 0.56
    outline = [(0.0, -edge), (1.6, -edge), (1.6, edge), (far, edge), (tip_x, tip_z), (near, edge), (0.0, edge)]
    v, f = prism(outline, ear_clip(outline), 0.15)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def two_notch_beam():
    # Built in (u, v, w) = (x, y, z): the side view extruded along z.
    xu, rho, n = 0.95, 0.08, U_SEGMENTS
    u_notch = [(xu + rho * math.cos(math.pi * (1 - k / n)), rho * math.sin(math.pi * (1 - k / n)))
               for k in range(n + 1)]
    u_notch[0], u_notch[n // 2], u_notch[-1] = (xu - rho, 0.0), (xu, rho), (xu + rho, 0.0)   # exact
    # The side view is cut at the load bands' edges (x = 0.55, 0.7, 1.7,
    # 1.85) into five strips, so that the top face has corners there and
    # each band's handle takes whole lines of vertices; the notches are in
    # the middle strip.
    def strip(x0, x1, bottom=()):
        return [(x0, 0.0)] + list(bottom) + [(x1, 0.0), (x1, 0.4), (x0, 0.4)]

    middle = u_notch + [(1.425, 0.0), (1.45, 0.08), (1.475, 0.0)]
    layer, cap = union_layer([strip(0.0, 0.55), strip(0.55, 0.7), strip(0.7, 1.7, middle), strip(1.7, 1.85),
                              strip(1.85, 2.4)])
    v, f = prism(layer, cap, 0.3)
    return place(v, f, lambda p: (p[0], p[1], p[2] - 0.15))


def diamond_hole_plate():
    # Built in (u, v, w) = (x, z, y): the plan (xz) with the hole, split
    # along the pull's line z = 0 through the blunt corners (so no cut
    # lies in the plane x = 0.65 that the crack should take) into two
    # simple polygons, and extruded along y.
    x1, h, xc, a, b = 1.6, 0.4, 0.65, 0.16, 0.07
    lower = [(0.0, -h), (x1, -h), (x1, 0.0), (xc + b, 0.0), (xc, -a), (xc - b, 0.0), (0.0, 0.0)]
    upper = [(0.0, 0.0), (xc - b, 0.0), (xc, a), (xc + b, 0.0), (x1, 0.0), (x1, h), (0.0, h)]
    layer, cap = union_layer([lower, upper])
    v, f = prism(layer, cap, 0.25)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def face_groove_bar():
    # Built in (u, v, w) = (x, y, z): the side view extruded along z.
    outline = [(0.0, 0.0), (1.6, 0.0), (1.6, 0.3), (1.08, 0.3), (1.08, 0.24), (1.0, 0.24), (1.0, 0.3),
               (0.0, 0.3)]
    v, f = prism(outline, ear_clip(outline), 0.4)
    return place(v, f, lambda p: (p[0], p[1], p[2] - 0.2))


def blind_bore_rod():
    # The outside: rings of SIDES points at x = 0 and 1.6 (radius 0.2),
    # closed at x = 0 by a fan to the axis; the bore: rings at x = 0.7 and
    # 1.6 (radius 0.12), closed at its bottom by a fan to (0.7, 0, 0); the
    # far end face is the annulus between the two rings at x = 1.6.
    radius, bore, bottom, length, n = 0.2, 0.12, 0.7, 1.6, SIDES
    vertices = []
    for x, r in ((0.0, radius), (length, radius), (bottom, bore), (length, bore)):
        for k in range(n):
            t = 2 * math.pi * k / n
            vertices.append((x, r * math.cos(t), r * math.sin(t)))
    c0, cb = len(vertices), len(vertices) + 1
    vertices += [(0.0, 0.0, 0.0), (bottom, 0.0, 0.0)]

    def outer(i, k):
        return i * n + k % n

    def inner(i, k):
        return (2 + i) * n + k % n

    faces = []
    for k in range(n):
        faces.append((outer(0, k), outer(1, k), outer(1, k + 1)))
        faces.append((outer(0, k), outer(1, k + 1), outer(0, k + 1)))
        faces.append((inner(0, k + 1), inner(1, k + 1), inner(0, k)))
        faces.append((inner(1, k + 1), inner(1, k), inner(0, k)))
        faces.append((c0, outer(0, k), outer(0, k + 1)))                 # the near end
        faces.append((cb, inner(0, k + 1), inner(0, k)))                 # the bore's bottom
        faces.append((outer(1, k + 1), outer(1, k), inner(1, k)))        # the far end's annulus
        faces.append((outer(1, k + 1), inner(1, k), inner(1, k + 1)))
    return place(vertices, faces, lambda p: p)


def main():
    meshes = [
        ('inclined_notch_plate.obj', inclined_notch_plate(),
         'plate x 0..1.6, z -0.4..0.4, y 0..0.15; V notch from z = 0.4 at x 0.41429..0.56 to its tip (0.7, 0.2), '
         'bisector at 45 degrees'),
        ('two_notch_beam.obj', two_notch_beam(),
         'beam x 0..2.4, y 0..0.4, z -0.15..0.15; U notch r 0.08 about (0.95, 0) and V notch x 1.425..1.475 to '
         '(1.45, 0.08), both up from y = 0'),
        ('diamond_hole_plate.obj', diamond_hole_plate(),
         'plate x 0..1.6, z -0.4..0.4, y 0..0.25; diamond hole through y, corners (0.65, -+0.16), (0.58, 0), '
         '(0.72, 0)'),
        ('face_groove_bar.obj', face_groove_bar(),
         'bar x 0..1.6, y 0..0.3, z -0.2..0.2; square groove across the top face to y = 0.24 for x 1.0..1.08'),
        ('blind_bore_rod.obj', blind_bore_rod(),
         'round rod r 0.2 (16-gon) along x, 0 to 1.6; axial bore r 0.12 (16-gon) from x = 1.6 to a flat bottom '
         'at x = 0.7'),
    ]
    write_meshes(ROOT / 'data/stress/heldout17', meshes, '../data/stress/heldout17/make_meshes.py')


if __name__ == '__main__':
    main()
