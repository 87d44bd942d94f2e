#!/usr/bin/env python3
"""Writes the closed surfaces of the sixteenth held-out stress set
(scenes/stress/heldout16/, data/stress/heldout16/*.obj), which the scenes
tetrahedralize with TetGen at load:

  notched_four_point_beam.obj
                    a beam on edge, x = 0 to 2.4, y = 0 to 0.4 (depth),
                    z = -0.125 to 0.125 (0.25 thick), with one sharp V
                    notch cut up into its bottom face off the middle of
                    its length: 0.06 wide at the mouth (x = 1.02 to 1.08)
                    and 0.1 deep (a / W = 0.25), tip at (1.05, 0.1), an
                    opening angle of 2 atan(0.03 / 0.1) = 33 degrees;
                    ligament above the tip 0.3 x 0.25 = 0.075
  grooved_tube.obj  a thick-walled round tube along x from 0 to 1.6: outer
                    radius 0.26, bore radius 0.15 (both 16-gons with a
                    corner on +y, walls 0.11 thick), with one V groove
                    right round its outside off the middle: the outer
                    radius falls from 0.26 at x = 0.61 to 0.21 at the
                    root, x = 0.65, and rises back to 0.26 at x = 0.69
                    (0.05 deep, leaving 0.06 of wall; 0.08 wide at the
                    mouth, an opening angle of 2 atan(0.04 / 0.05) = 77
                    degrees); the bore is straight; root section (the
                    annulus between 16-gons of radius 0.21 and 0.15)
                    8 x (0.21^2 - 0.15^2) x sin(22.5 deg) = 0.0661, against
                    0.1381 for the tube
  l_plate.obj       an L-shaped plate lying flat, 0.15 thick (y = 0 to
                    0.15): a held leg x = 0 to 0.6, z = 0 to 1.3 and a free
                    leg x = 0 to 1.5, z = 0 to 0.3, one solid, with a sharp
                    re-entrant (inside) corner at (0.6, 0.3) and a square
                    outside corner at the origin; the free leg's section at
                    its root, x = 0.6, 0.3 x 0.15 = 0.045
  twin_hole_bar.obj a rectangular bar along x from 0 to 1.6, 0.25 deep
                    (y = 0 to 0.25) and 0.6 wide (z = -0.3 to 0.3), with
                    two identical plain round holes (16-gons of radius
                    0.075) right through it along y, side by side across
                    its width at x = 0.95, their axes at z = -0.105 and
                    0.105: 0.06 of solid between them and 0.12 between
                    each and its face; the plane x = 0.95 through both
                    axes keeps (0.12 + 0.06 + 0.12) x 0.25 = 0.075 of the
                    0.15 section
  stepped_cantilever.obj
                    a cantilever along x from 0 to 1.8, 0.3 high (y =
                    -0.15 to 0.15), with a sharp square step in its
                    thickness along z: a thick root z = -0.225 to 0.225
                    (0.45) for x <= 0.45 and a thin span z = -0.1 to 0.1
                    (0.2) for x >= 0.45, the step the same on both faces;
                    the span's section 0.2 x 0.3 = 0.06

Plain Python, no dependencies, nothing random; run from the repository
root:
  python3 data/stress/heldout16/make_meshes.py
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

SIDES = 16                   # segments round the tube and its bore
HOLE_SIDES = 16              # segments round the bar's holes


def notched_four_point_beam():
    # Built in (u, v, w) = (x, y, z): the side view extruded along z.
    outline = [(0.0, 0.0), (1.02, 0.0), (1.05, 0.1), (1.08, 0.0), (2.4, 0.0), (2.4, 0.4), (0.0, 0.4)]
    v, f = prism(outline, ear_clip(outline), 0.25)
    return place(v, f, lambda p: (p[0], p[1], p[2] - 0.125))


def grooved_tube():
    # Two surfaces of revolution about the x axis, each ring of SIDES
    # points at the same x stations: the outside (x, r) of the profile,
    # wound outward, and the bore (radius 0.15), wound towards the axis;
    # the two end faces are annuli between the first and the last rings.
    profile = [(0.0, 0.26), (0.61, 0.26), (0.65, 0.21), (0.69, 0.26), (1.6, 0.26)]
    bore, n, rings = 0.15, SIDES, len(profile)
    vertices = []
    for radii in ([r for _, r in profile], [bore] * rings):
        for (x, _), r in zip(profile, radii):
            for k in range(n):
                a = 2 * math.pi * k / n
                vertices.append((x, r * math.cos(a), r * math.sin(a)))

    def outer(i, k):
        return i * n + k % n

    def inner(i, k):
        return (rings + i) * n + k % n

    faces = []
    for i in range(rings - 1):
        for k in range(n):
            faces.append((outer(i, k), outer(i + 1, k), outer(i + 1, k + 1)))
            faces.append((outer(i, k), outer(i + 1, k + 1), outer(i, k + 1)))
            faces.append((inner(i, k + 1), inner(i + 1, k + 1), inner(i, k)))
            faces.append((inner(i + 1, k + 1), inner(i + 1, k), inner(i, k)))
    last = rings - 1
    for k in range(n):
        faces.append((outer(0, k), outer(0, k + 1), inner(0, k + 1)))
        faces.append((outer(0, k), inner(0, k + 1), inner(0, k)))
        faces.append((outer(last, k + 1), outer(last, k), inner(last, k)))
        faces.append((outer(last, k + 1), inner(last, k), inner(last, k + 1)))
    return place(vertices, faces, lambda p: p)


def l_plate():
    # Built in (u, v, w) = (x, z, y): the plan in the xz plane, extruded
    # along y by the plate's thickness.
    outline = [(0.0, 0.0), (1.5, 0.0), (1.5, 0.3), (0.6, 0.3), (0.6, 1.3), (0.0, 1.3)]
    v, f = prism(outline, ear_clip(outline), 0.15)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def twin_hole_bar():
    # Built in (u, v, w) = (x, z, y): the bar's plan (xz) with the two
    # holes, split along x = 0.95 through both axes into two simple
    # polygons (each ring's points n / 4 and 3 n / 4 lie on that line),
    # and extruded along y.
    x1, h, xh, zc, r, n = 1.6, 0.3, 0.95, 0.105, 0.075, HOLE_SIDES
    q, t = n // 4, 3 * n // 4

    def ring(z0):
        pts = [(xh + r * math.cos(2 * math.pi * k / n), z0 + r * math.sin(2 * math.pi * k / n)) for k in range(n)]
        pts[q], pts[t] = (xh, z0 + r), (xh, z0 - r)                 # exactly on the split line
        return pts

    lower, upper = ring(-zc), ring(zc)
    left_half = list(range(t, q - 1, -1))                            # bottom to top round the -x side
    right_half = [k % n for k in range(q, t - n - 1, -1)]            # top to bottom round the +x side
    left = ([(0.0, -h), (xh, -h)] + [lower[k] for k in left_half] + [upper[k] for k in left_half] +
            [(xh, h), (0.0, h)])
    right = ([(xh, -h), (x1, -h), (x1, h), (xh, h)] + [upper[k] for k in right_half] +
             [lower[k] for k in right_half])
    layer, cap = union_layer([left, right])
    v, f = prism(layer, cap, 0.25)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def stepped_cantilever():
    # Built in (u, v, w) = (x, z, y): the plan in the xz plane (the step
    # on both faces), extruded along y by the height.
    root, span, xs = 0.225, 0.1, 0.45
    outline = [(0.0, -root), (xs, -root), (xs, -span), (1.8, -span), (1.8, span), (xs, span), (xs, root),
               (0.0, root)]
    v, f = prism(outline, ear_clip(outline), 0.3)
    return place(v, f, lambda p: (p[0], p[2] - 0.15, p[1]))


def main():
    meshes = [
        ('notched_four_point_beam.obj', notched_four_point_beam(),
         'beam x 0..2.4, y 0..0.4, z -0.125..0.125; V notch up from y = 0 at x 1.02..1.08, tip at (1.05, 0.1)'),
        ('grooved_tube.obj', grooved_tube(),
         'tube r 0.26, bore 0.15 (16-gons) along x, 0 to 1.6; V groove outside to r 0.21 at x = 0.65 (0.61..0.69)'),
        ('l_plate.obj', l_plate(),
         'L plate y 0..0.15: leg x 0..0.6, z 0..1.3 and leg x 0..1.5, z 0..0.3; inside corner at (0.6, 0.3)'),
        ('twin_hole_bar.obj', twin_hole_bar(),
         'bar x 0..1.6, y 0..0.25, z -0.3..0.3; two through holes r 0.075 (16-gons) along y at x = 0.95, z = -+0.105'),
        ('stepped_cantilever.obj', stepped_cantilever(),
         'cantilever x 0..1.8, y -0.15..0.15; z -0.225..0.225 for x <= 0.45, z -0.1..0.1 beyond (square step)'),
    ]
    write_meshes(ROOT / 'data/stress/heldout16', meshes, '../data/stress/heldout16/make_meshes.py')


if __name__ == '__main__':
    main()
