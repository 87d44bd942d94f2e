#!/usr/bin/env python3
"""Writes the closed surfaces of the sixth held-out stress set
(scenes/stress/heldout6/, data/stress/heldout6/*.obj), which the scenes
tetrahedralize with TetGen at load:

  compact_tension.obj
                    a compact-tension (CT) specimen standing in the xy
                    plane, 0.3 thick (z = -0.15 to 0.15): a square block
                    x = 0 to 1.2, y = -0.6 to 0.6 with a slot cut in from
                    its left edge along y = 0, 0.1 wide (y = -0.05 to 0.05)
                    up to x = 0.45, ending in a V tip at x = 0.55, y = 0;
                    ligament from the tip to the back edge 0.65 x 0.3
                    = 0.195
  two_hole_plate.obj
                    a plate lying flat along x from x = 0 to 2, 0.8 wide
                    (z = -0.4 to 0.4), 0.2 thick (y = 0 to 0.2), with two
                    round holes of radius 0.1 (16-gons) through its
                    thickness side by side at x = 1, z = -0.2 and z = 0.2;
                    the three ligaments across x = 1 (0.1, 0.2 and 0.1
                    wide) 0.4 x 0.2 = 0.08
  hollow_tube.obj   a square hollow tube along x from x = 0 to 2: outer
                    section 0.5 x 0.5 (y and z from -0.25 to 0.25), inner
                    0.3 x 0.3 (walls 0.1 thick); section 0.25 - 0.09 = 0.16

The block of stubby_grid_block is a `grid_box` and needs no file.

Plain Python, no dependencies; run from the repository root:
  python3 scripts/make-heldout6-meshes.py
Every surface is closed (each edge used once in each direction), wound
outward and encloses a positive volume; this is checked before writing.
The outlines are triangulated with meshgen.ear_clip and the surfaces
checked with meshgen.check_closed_oriented, as the other mesh scripts do."""
import math

from meshgen import ear_clip, place, prism, union_layer, write_meshes

HOLE_HALF_STEPS = 8          # segments of each half of a hole (16-gons)


def compact_tension():
    outline = [(0.0, -0.6), (1.2, -0.6), (1.2, 0.6), (0.0, 0.6),
               (0.0, 0.05), (0.45, 0.05), (0.55, 0.0), (0.45, -0.05), (0.0, -0.05)]
    v, f = prism(outline, ear_clip(outline), 0.3)
    return place(v, f, lambda p: (p[0], p[1], p[2] - 0.15))


def two_hole_plate():
    # Built in (u, v, w) = (x, z, y). The face is split along the line
    # x = 1 through both holes' centres into a left and a right polygon
    # (the mirror image), each ear-clipped.
    length, half_width, cx, r = 2.0, 0.4, 1.0, 0.1

    def left_half(cz):
        # From (cx, cz - r) round the hole's left side to (cx, cz + r),
        # the hole on the right of the path (the solid on its left).
        return [(cx + r * math.cos(math.radians(-90 - 180 * k / HOLE_HALF_STEPS)),
                 cz + r * math.sin(math.radians(-90 - 180 * k / HOLE_HALF_STEPS)))
                for k in range(HOLE_HALF_STEPS + 1)]

    left = ([(0.0, -half_width), (cx, -half_width)] + left_half(-0.2) + left_half(0.2) +
            [(cx, half_width), (0.0, half_width)])
    right = [(length - u, v) for u, v in reversed(left)]
    layer, cap = union_layer([left, right])
    v, f = prism(layer, cap, 0.2)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def hollow_tube():
    # Built in (u, v, w) = (y, z, x): the square frame of the section,
    # extruded along x by the tube's length.
    a, b = 0.25, 0.15
    corners = [(-1, -1), (1, -1), (1, 1), (-1, 1)]
    layer = [(a * s, a * t) for s, t in corners] + [(b * s, b * t) for s, t in corners]
    cap = []
    for k in range(4):
        k1 = (k + 1) % 4
        cap.append((k, k1, 4 + k1))       # outer k, outer k+1, inner k+1 (ccw)
        cap.append((k, 4 + k1, 4 + k))
    v, f = prism(layer, cap, 2.0)
    return place(v, f, lambda p: (p[2], p[0], p[1]))


def main():
    meshes = [
        ('compact_tension.obj', compact_tension(),
         'CT specimen x 0..1.2, y -0.6..0.6, z -0.15..0.15; slot along y = 0 from x = 0, 0.1 wide, V tip at x = 0.55'),
        ('two_hole_plate.obj', two_hole_plate(),
         'plate x 0..2, z -0.4..0.4, y 0..0.2; holes r 0.1 (16-gons) at x = 1, z = -0.2 and 0.2'),
        ('hollow_tube.obj', hollow_tube(),
         'square tube along x, 0 to 2: outer 0.5 x 0.5, inner 0.3 x 0.3 (y, z centred on the x axis)'),
    ]
    write_meshes('data/stress/heldout6', meshes, 'make-heldout6-meshes.py')


if __name__ == '__main__':
    main()
