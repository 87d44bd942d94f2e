#!/usr/bin/env python3
"""Writes the closed surfaces of the eighth held-out stress set
(scenes/stress/heldout8/, data/stress/heldout8/*.obj), which the scenes
tetrahedralize with TetGen at load:

  grooved_square_bar.obj
                    a square bar along x from x = 0 to 2, section 0.4 x 0.4
                    (y, z from -0.2 to 0.2), with a V groove right round it
                    on all four faces at mid-length: the half-width falls
                    from 0.2 at x = 0.92 to 0.12 at the groove's root,
                    x = 1, and rises back to 0.2 at x = 1.08; section at
                    the root 0.24 x 0.24 = 0.0576
  i_beam.obj        an I-beam along x from x = 0 to 2.4, 0.4 high (y = 0
                    to 0.4): flanges 0.3 wide (z = -0.15 to 0.15) and 0.08
                    thick (y = 0 to 0.08 and 0.32 to 0.4), web 0.08 thick
                    (z = -0.04 to 0.04); section 2 x 0.3 x 0.08
                    + 0.24 x 0.08 = 0.0672
  holed_block.obj   a stout square block x = 0 to 1, y = 0 to 1, 0.4 thick
                    (z = -0.2 to 0.2), with a round hole of radius 0.15
                    (24-gon) drilled through it along z at its centre
                    (0.5, 0.5); section along the anti-diagonal through
                    the hole (sqrt(2) - 0.3) x 0.4 = 0.4457

The twisted plate of twisted_plate is a `grid_box` and needs no file.

Plain Python, no dependencies; run from the repository root:
  python3 scripts/make-heldout8-meshes.py
Every surface is closed (each edge used once in each direction), wound
outward and encloses a positive volume; this is checked before writing.
The outlines are triangulated with meshgen.ear_clip (through union_layer) and the surfaces
checked with meshgen.check_closed_oriented, as the other mesh scripts do."""
import math

from meshgen import loft_faces, place, prism, union_layer, write_meshes

HOLE_HALF_STEPS = 12         # segments of each half of the hole (24-gon)


def grooved_square_bar():
    # A loft along x: a ring of the four corners of the square section at
    # each (x, half-width) of the profile, joined by triangle strips (each
    # quad is planar: a side of the bar or a flank of the groove), and a
    # fan to a centre point on each end.
    profile = [(0.0, 0.2), (0.92, 0.2), (1.0, 0.12), (1.08, 0.2), (2.0, 0.2)]
    corners = [(-1, -1), (1, -1), (1, 1), (-1, 1)]
    n, m = len(corners), len(profile)
    vertices = [(x, h * s, h * t) for x, h in profile for s, t in corners]
    c0, c1 = len(vertices), len(vertices) + 1
    vertices += [(profile[0][0], 0.0, 0.0), (profile[-1][0], 0.0, 0.0)]
    return place(vertices, loft_faces(m, n, c0, c1), lambda p: p)


def i_beam():
    # Built in (u, v, w) = (z, y, x): the I section in the zy plane as seven
    # rectangles on the grid of its corners (each flange in three: the
    # two outstands and the part over the web; the web between them), which
    # share their points along common edges, extruded along x by the length.
    b, h, tf, tw = 0.15, 0.4, 0.08, 0.04
    us, vs = (-b, -tw, tw, b), (0.0, tf, h - tf, h)

    def rect(i, j):
        return [(us[i], vs[j]), (us[i + 1], vs[j]), (us[i + 1], vs[j + 1]), (us[i], vs[j + 1])]

    cells = [(i, 0) for i in range(3)] + [(1, 1)] + [(i, 2) for i in range(3)]
    layer, cap = union_layer([rect(i, j) for i, j in cells])
    v, f = prism(layer, cap, 2.4)
    return place(v, f, lambda p: (p[2], p[1], p[0]))


def holed_block():
    # Built in (u, v, w) = (x, y, z). The face is split along the line
    # x = 0.5 through the hole's centre into a left and a right polygon
    # (the mirror image), each ear-clipped, and extruded along z.
    size, cx, cy, r = 1.0, 0.5, 0.5, 0.15
    # From (cx, cy - r) round the hole's left side to (cx, cy + r), the
    # hole on the right of the path (the solid on its left).
    arc = [(cx + r * math.cos(math.radians(-90 - 180 * k / HOLE_HALF_STEPS)),
            cy + r * math.sin(math.radians(-90 - 180 * k / HOLE_HALF_STEPS)))
           for k in range(HOLE_HALF_STEPS + 1)]
    left = [(0.0, 0.0), (cx, 0.0)] + arc + [(cx, size), (0.0, size)]
    right = [(size - u, v) for u, v in reversed(left)]
    layer, cap = union_layer([left, right])
    v, f = prism(layer, cap, 0.4)
    return place(v, f, lambda p: (p[0], p[1], p[2] - 0.2))


def main():
    meshes = [
        ('grooved_square_bar.obj', grooved_square_bar(),
         'square bar x 0..2, y, z -0.2..0.2; V groove round all four faces to half-width 0.12 at x = 1 (0.92 to 1.08)'),
        ('i_beam.obj', i_beam(),
         'I-beam x 0..2.4, y 0..0.4; flanges z -0.15..0.15, 0.08 thick; web z -0.04..0.04'),
        ('holed_block.obj', holed_block(),
         'block x 0..1, y 0..1, z -0.2..0.2; hole r 0.15 (24-gon) along z at (0.5, 0.5)'),
    ]
    write_meshes('data/stress/heldout8', meshes, 'make-heldout8-meshes.py')


if __name__ == '__main__':
    main()
