#!/usr/bin/env python3
"""Writes the closed surfaces of the twelfth held-out stress set
(scenes/stress/heldout12/, data/stress/heldout12/*.obj), which the scenes
tetrahedralize with TetGen at load:

  box_section.obj   a thin-walled square tube (box section) lying along z,
                    z = -0.4 to 0.4: outer section x = 0 to 0.6, y = 0 to
                    0.6, a bore x, y = 0.06 to 0.54 through its whole
                    length (walls 0.06 thick), sharp square corners
                    inside and out; the bottom and top walls' sections
                    across x, 0.8 x 0.06 = 0.048 each
  threaded_rod.obj  a round rod along x from 0 to 1.6, a 16-gon of radius
                    0.15 (a corner on +y), with seven shallow V grooves
                    right round it, 0.15 apart, at x = 0.3, 0.45, ..., 1.2:
                    each 0.07 wide at the surface (x -+ 0.035) and 0.035
                    deep, its sharp root a 16-gon of radius 0.115 (a 90
                    degree V); the root's section 8 x 0.115^2 x
                    sin(22.5 deg) = 0.04049, the rod's 8 x 0.15^2 x
                    sin(22.5 deg) = 0.06888
  perforated_plate.obj
                    a plate lying flat, x = 0 to 1.6, z = -0.45 to 0.45,
                    0.12 thick (y = 0 to 0.12), with a row of three round
                    holes of radius 0.09 (24-gons) through its thickness
                    across it at x = 0.8, z = -0.3, 0 and 0.3 (a
                    perforation line: ligaments 0.06, 0.12, 0.12 and 0.06
                    wide from z = -0.45 to 0.45); net section at x = 0.8,
                    0.36 x 0.12 = 0.0432, 0.4 of the plate's 0.108
  cruciform.obj     a cruciform (plus-shaped) plate lying flat, 0.12 thick
                    (y = 0 to 0.12): a centre square |x|, |z| <= 0.15 and
                    four arms 0.3 wide out from it along +x, -x, +z and
                    -z to 0.8 from the centre; sharp re-entrant corners at
                    (+-0.15, +-0.15); each arm's section 0.3 x 0.12 =
                    0.036

Plain Python, no dependencies, nothing random; run from the repository
root:
  python3 scripts/make-heldout12-meshes.py
Every surface is closed (each edge used once in each direction), wound
outward and encloses a positive volume; this is checked before writing.
The box section's frame (four trapezoids), the plate's halves and the
cruciform's five squares and rectangles are triangulated with
meshgen.ear_clip (through union_layer) and extruded with meshgen.prism,
the rod lofted with meshgen.loft_faces, and the surfaces checked with
meshgen.check_closed_oriented, as the other mesh scripts do."""
import math

from meshgen import place, prism, revolve, union_layer, write_meshes

ROD_SIDES = 16               # sides of the rod's sections
HOLE_HALF_STEPS = 12         # segments of each half of a plate hole (24-gons)


def box_section():
    # Built in (u, v, w) = (x, y, z): the square frame of the section as
    # four counter-clockwise trapezoids (one per wall, meeting on the
    # corners' diagonals), extruded along z by the length.
    outer, inner, wall, length = 0.6, 0.48, 0.06, 0.8
    o = [(0.0, 0.0), (outer, 0.0), (outer, outer), (0.0, outer)]
    i = [(wall, wall), (wall + inner, wall), (wall + inner, wall + inner), (wall, wall + inner)]
    walls = [[o[k], o[(k + 1) % 4], i[(k + 1) % 4], i[k]] for k in range(4)]
    layer, cap = union_layer(walls)
    v, f = prism(layer, cap, length)
    return place(v, f, lambda p: (p[0], p[1], p[2] - length / 2))


def threaded_rod():
    # A surface of revolution about the x axis: rings of ROD_SIDES points
    # at each station (x, r) of the profile (plain ends, a V per groove:
    # its two shoulders at the full radius and its root), a fan to a
    # centre point on each end.
    length, radius, root, half_width = 1.6, 0.15, 0.115, 0.035
    profile = [(0.0, radius)]
    for k in range(7):
        g = 0.3 + 0.15 * k
        profile += [(g - half_width, radius), (g, root), (g + half_width, radius)]
    profile.append((length, radius))
    return revolve(profile, ROD_SIDES)


def perforated_plate():
    # Built in (u, v, w) = (x, z, y). The face is split along the line
    # x = 0.8 through the three holes' centres into a left and a right
    # polygon (the mirror image), each ear-clipped.
    length, half_width, cx, r = 1.6, 0.45, 0.8, 0.09

    def left_half(cz):
        # From (cx, cz - r) round the hole's left side to (cx, cz + r),
        # the hole on the right of the path (the solid on its left).
        return [(cx + r * math.cos(math.radians(-90 - 180 * k / HOLE_HALF_STEPS)),
                 cz + r * math.sin(math.radians(-90 - 180 * k / HOLE_HALF_STEPS)))
                for k in range(HOLE_HALF_STEPS + 1)]

    left = ([(0.0, -half_width), (cx, -half_width)] + left_half(-0.3) + left_half(0.0) + left_half(0.3) +
            [(cx, half_width), (0.0, half_width)])
    right = [(length - u, v) for u, v in reversed(left)]
    layer, cap = union_layer([left, right])
    v, f = prism(layer, cap, 0.12)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def cruciform():
    # Built in (u, v, w) = (x, z, y): the centre square and the four arms
    # as counter-clockwise rectangles that share whole edges (each arm's
    # inner edge is a side of the centre square), extruded up along y.
    a, reach = 0.15, 0.8
    rects = [(-a, a, -a, a), (a, reach, -a, a), (-reach, -a, -a, a), (-a, a, a, reach), (-a, a, -reach, -a)]
    layer, cap = union_layer([[(u0, v0), (u1, v0), (u1, v1), (u0, v1)] for u0, u1, v0, v1 in rects])
    v, f = prism(layer, cap, 0.12)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def main():
    meshes = [
        ('box_section.obj', box_section(),
         'thin-walled square tube along z -0.4..0.4: outer x, y 0..0.6, bore x, y 0.06..0.54 (walls 0.06)'),
        ('threaded_rod.obj', threaded_rod(),
         'rod along x 0..1.6, 16-gon r 0.15; seven V grooves 0.035 deep, 0.07 wide at x = 0.3, 0.45, ..., 1.2'),
        ('perforated_plate.obj', perforated_plate(),
         'plate x 0..1.6, z -0.45..0.45, y 0..0.12; holes r 0.09 (24-gons) at x = 0.8, z = -0.3, 0 and 0.3'),
        ('cruciform.obj', cruciform(),
         'cruciform plate y 0..0.12: centre square |x|, |z| <= 0.15, arms 0.3 wide out to 0.8 along -+x and -+z'),
    ]
    write_meshes('data/stress/heldout12', meshes, 'make-heldout12-meshes.py')


if __name__ == '__main__':
    main()
