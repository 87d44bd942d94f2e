#!/usr/bin/env python3
"""Writes the closed surfaces of the tenth held-out stress set
(scenes/stress/heldout10/, data/stress/heldout10/*.obj), which the scenes
tetrahedralize with TetGen at load:

  lug.obj           a pin lug lying flat, 0.2 thick (y = 0 to 0.2): a
                    straight shank x = 0 to 1.0, 0.6 wide (z = -0.3 to
                    0.3), ending in a round end of radius 0.3 about
                    (1.0, 0) (to x = 1.3, 12 segments over its half
                    turn), with a pin hole through its thickness
                    concentric with the round end, a 24-gon of radius
                    0.12 with a corner on +x; net section beside the hole
                    (the plane x = 1.0) 2 x (0.3 - 0.12) x 0.2 = 0.072
  flanged_stud.obj  a round stud standing on a round flange, about the y
                    axis: the flange a 24-gon of radius 0.4, y = 0 to 0.2,
                    the stud a 24-gon of radius 0.15 (a corner on +x, as
                    the flange's), y = 0.2 to 1.0, with a sharp square
                    corner round its root; the stud's section, the
                    24-gon, 12 x 0.15^2 x sin(15 deg) = 0.06988
  lap_joint.obj     a single-lap joint standing in the xy plane, 0.3 deep
                    (z = -0.15 to 0.15): a lower plate x = 0 to 1.0,
                    y = 0 to 0.2, and an upper plate x = 0.6 to 1.6,
                    y = 0.2 to 0.4, one solid where they overlap
                    (x = 0.6 to 1.0); sharp re-entrant corners at the
                    overlap's ends, (0.6, 0.2) and (1.0, 0.2); each
                    plate's section 0.2 x 0.3 = 0.06

  notched_beam.obj  a beam standing on edge, x = 0 to 1.8, y = -0.2 to
                    0.2, 0.3 deep (z = -0.15 to 0.15), with a sharp V
                    notch across its top face off the middle, at x = 0.65:
                    0.08 wide at the face (x = 0.61 to 0.69), its tip
                    0.1 deep at (0.65, 0.1); ligament under the notch
                    0.3 x 0.3 = 0.09

Plain Python, no dependencies, nothing random; run from the repository
root:
  python3 scripts/make-heldout10-meshes.py
Every surface is closed (each edge used once in each direction), wound
outward and encloses a positive volume; this is checked before writing.
The outlines are triangulated with meshgen.ear_clip (through
union_layer), extruded with meshgen.prism, the stud lofted with
meshgen.loft_faces, and the surfaces checked with
meshgen.check_closed_oriented, as the other mesh scripts do."""
import math

from meshgen import place, prism, revolve, union_layer, write_meshes

SIDES = 24                   # sides of the stud, the flange and the pin hole
END_SEGMENTS = 6             # segments of each quarter of the lug's round end (15 degrees)


def lug():
    # Built in (u, v, w) = (x, z, y): the outline in the xz plane, split
    # along the lug's centre line z = 0 (through the hole) into an upper
    # and a lower half, each one simple counter-clockwise polygon,
    # extruded up along y by the thickness.
    cx, r_hole, r_end, half, length = 1.0, 0.12, 0.3, 0.3, 1.0
    n_hole = SIDES // 2

    def hole(a0, a1):
        return [(cx + r_hole * math.cos(math.radians(a0 + (a1 - a0) * k / n_hole)),
                 r_hole * math.sin(math.radians(a0 + (a1 - a0) * k / n_hole)))
                for k in range(n_hole + 1)]

    def end(a0, a1):
        return [(cx + r_end * math.cos(math.radians(a0 + (a1 - a0) * k / END_SEGMENTS)),
                 r_end * math.sin(math.radians(a0 + (a1 - a0) * k / END_SEGMENTS)))
                for k in range(END_SEGMENTS + 1)]

    # Upper half: along z = 0 to the hole, over the hole's upper half
    # (from 180 to 0 degrees), on along z = 0 to the end, round the end's
    # upper quarter (0 to 90 degrees), back along the side z = half.
    upper = ([(0.0, 0.0)] + hole(180, 0) + end(0, 90) + [(0.0, half)])
    # Lower half, its mirror image: along z = -half, round the end's lower
    # quarter (-90 to 0), back along z = 0 to the hole, under the hole's
    # lower half (0 to -180 degrees), and back along z = 0.
    lower = ([(0.0, -half)] + end(-90, 0) + hole(0, -180) + [(0.0, 0.0)])
    assert abs(end(0, 90)[-1][0] - length) < 1e-12
    layer, cap = union_layer([upper, lower])
    v, f = prism(layer, cap, 0.2)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def flanged_stud():
    # A surface of revolution about the x axis, then stood up along y:
    # rings of SIDES points at each (x, r) of the profile (the flange's
    # top and the stud's root share x = 0.2, joined by a flat annulus),
    # and a fan to a centre point on each end.
    profile = [(0.0, 0.4), (0.2, 0.4), (0.2, 0.15), (1.0, 0.15)]
    # (x, y, z) -> (y, x, z): the axis along y, a corner on +x.
    return revolve(profile, SIDES, lambda p: (p[1], p[0], p[2]))


def lap_joint():
    # Built in (u, v, w) = (x, y, z): the Z-shaped outline as four
    # counter-clockwise rectangles that share whole edges (the lower
    # plate's free part, the overlap's lower and upper halves, the upper
    # plate's free part), so that no triangle's edge runs through a corner
    # of the outline, extruded along z by the depth.
    rects = [(0.0, 0.6, 0.0, 0.2), (0.6, 1.0, 0.0, 0.2), (0.6, 1.0, 0.2, 0.4), (1.0, 1.6, 0.2, 0.4)]
    layer, cap = union_layer([[(x0, y0), (x1, y0), (x1, y1), (x0, y1)] for x0, x1, y0, y1 in rects])
    v, f = prism(layer, cap, 0.3)
    return place(v, f, lambda p: (p[0], p[1], p[2] - 0.15))


def notched_beam():
    # Built in (u, v, w) = (x, y, z): the side face split along the line
    # x = 0.65 through the notch's tip into two convex polygons, each
    # ear-clipped, and extruded along z by the depth.
    length, h, cx, half_w, tip = 1.8, 0.2, 0.65, 0.04, 0.1
    left = [(0.0, -h), (cx, -h), (cx, tip), (cx - half_w, h), (0.0, h)]
    right = [(cx, -h), (length, -h), (length, h), (cx + half_w, h), (cx, tip)]
    layer, cap = union_layer([left, right])
    v, f = prism(layer, cap, 0.3)
    return place(v, f, lambda p: (p[0], p[1], p[2] - 0.15))


def main():
    meshes = [
        ('lug.obj', lug(),
         'pin lug: shank x 0..1.0, z -0.3..0.3, round end r 0.3 about (1.0, 0); pin hole 24-gon r 0.12 there; y 0..0.2'),
        ('flanged_stud.obj', flanged_stud(),
         'flanged stud about the y axis: flange 24-gon r 0.4, y 0..0.2; stud 24-gon r 0.15, y 0.2..1.0'),
        ('lap_joint.obj', lap_joint(),
         'single-lap joint: lower plate x 0..1.0, y 0..0.2; upper plate x 0.6..1.6, y 0.2..0.4; z -0.15..0.15'),
        ('notched_beam.obj', notched_beam(),
         'beam x 0..1.8, y -0.2..0.2, z -0.15..0.15; V notch across the top at x 0.65, 0.08 wide, tip at y 0.1'),
    ]
    write_meshes('data/stress/heldout10', meshes, 'make-heldout10-meshes.py')


if __name__ == '__main__':
    main()
