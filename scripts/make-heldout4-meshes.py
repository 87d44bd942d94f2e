#!/usr/bin/env python3
"""Writes the closed surfaces of the fourth held-out stress set
(scenes/stress/heldout4/, data/stress/heldout4/*.obj), whose loads are
force handles; the scenes tetrahedralize them with TetGen at load:

  cross_bar.obj     a bar along x from x = 0 to 2 with a cross-shaped
                    (plus) section centred on the x axis: two arms 0.4
                    long and 0.16 thick, one along y and one along z
                    (|y| <= 0.2 with |z| <= 0.08, and |z| <= 0.2 with
                    |y| <= 0.08); section 2 x 0.4 x 0.16 - 0.16^2 = 0.1024
  corner_tab_plate.obj
                    a plate lying flat, 0.15 thick (y = 0 to 0.15): x = 0
                    to 1.2, z = -0.5 to 0.5, with a tab 0.3 wide on one
                    corner of its far edge, flush with the side z = 0.5:
                    x = 1.2 to 1.6, z = 0.2 to 0.5 (tab section
                    0.3 x 0.15 = 0.045; one re-entrant corner, at x = 1.2,
                    z = 0.2)
  crane_hook.obj    a hook standing in the xy plane, 0.2 thick
                    (z = -0.1 to 0.1): a straight shank x = -0.1 to 0.1 up
                    to y = 1.3, standing on the top of an open ring (bowl)
                    centred on the origin, inner radius 0.25, outer 0.45
                    (section 0.2 x 0.2 = 0.04 everywhere); the ring runs
                    from the shank down the right side (+x), round the
                    bottom and up the left side to a tip at 160 degrees,
                    which leaves an opening between the tip and the shank

The hanging bar of hanging_bar_force is a `tetgen_box` and needs no file.

Plain Python, no dependencies; run from the repository root:
  python3 scripts/make-heldout4-meshes.py
Every surface is closed (each edge used once in each direction), wound
outward and encloses a positive volume; this is checked before writing.
The outlines are triangulated with meshgen.ear_clip and the surfaces
checked with meshgen.check_closed_oriented, as the other mesh scripts do."""
import math

from meshgen import area_2d, ear_clip, place, prism, union_layer, write_meshes

HOOK_STEP_DEGREES = 10.0     # arc segments of the hook's bowl, at most this many degrees each


def outline_prism(outline, depth):
    """prism() of one simple counter-clockwise outline, ear-clipped."""
    assert area_2d(outline) > 0, 'outline must be counter-clockwise'
    return prism(outline, ear_clip(outline), depth)


def cross_bar():
    # Built in (u, v, w) = (y, z, x): the plus-shaped section in the yz
    # plane, extruded along x by the bar's length.
    # The plus is the union of five squares and rectangles (the centre and
    # the four arms), which share whole edges, so the cap is conforming.
    a, b, length = 0.2, 0.08, 2.0

    def rect(u0, v0, u1, v1):
        return [(u0, v0), (u1, v0), (u1, v1), (u0, v1)]

    layer, cap = union_layer([rect(-b, -b, b, b), rect(b, -b, a, b), rect(-a, -b, -b, b),
                              rect(-b, b, b, a), rect(-b, -a, b, -b)])
    v, f = prism(layer, cap, length)
    return place(v, f, lambda p: (p[2], p[0], p[1]))


def corner_tab_plate():
    # Built in (u, v, w) = (x, z, y): the plate's face in the xz plane,
    # extruded along y by its thickness.
    outline = [(0.0, -0.5), (1.2, -0.5), (1.2, 0.2), (1.6, 0.2), (1.6, 0.5), (0.0, 0.5)]
    v, f = outline_prism(outline, 0.15)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def arc(radius, start_deg, end_deg):
    """Points on a circle about the origin from start_deg to end_deg (both
    included), in steps of at most HOOK_STEP_DEGREES."""
    steps = max(1, math.ceil(abs(end_deg - start_deg) / HOOK_STEP_DEGREES))
    return [(radius * math.cos(math.radians(start_deg + (end_deg - start_deg) * k / steps)),
             radius * math.sin(math.radians(start_deg + (end_deg - start_deg) * k / steps)))
            for k in range(steps + 1)]


def crane_hook():
    # Built in (u, v, w) = (x, y, z + 0.1): the hook's face in the xy plane,
    # extruded along z by its thickness. Counter-clockwise outline: down the
    # shank's left edge to the inner circle, clockwise round the inner circle
    # (right side, bottom, left side) to the tip at 160 degrees, across the
    # tip, back counter-clockwise round the outer circle to the shank's right
    # edge, and up it.
    r_in, r_out, half_shank, top, tip = 0.25, 0.45, 0.1, 1.3, -200.0
    y_in = math.sqrt(r_in ** 2 - half_shank ** 2)     # the shank's edges meet the inner circle
    y_out = math.sqrt(r_out ** 2 - half_shank ** 2)   # and the outer circle
    inner_start = math.degrees(math.atan2(y_in, -half_shank))   # about 113.6 degrees
    outer_end = math.degrees(math.atan2(y_out, half_shank))     # about 77.2 degrees
    outline = ([(half_shank, top), (-half_shank, top)] + arc(r_in, inner_start, tip) +
               arc(r_out, tip, outer_end))
    v, f = outline_prism(outline, 0.2)
    return place(v, f, lambda p: (p[0], p[1], p[2] - 0.1))


def main():
    meshes = [
        ('cross_bar.obj', cross_bar(),
         'bar along x, 0 to 2, plus-shaped section: arms 0.4 long, 0.16 thick along y and z (section 0.1024)'),
        ('corner_tab_plate.obj', corner_tab_plate(),
         'plate x 0..1.2, z -0.5..0.5, y 0..0.15; corner tab x 1.2..1.6, z 0.2..0.5'),
        ('crane_hook.obj', crane_hook(),
         'hook in the xy plane, z -0.1..0.1: shank x -0.1..0.1 up to y = 1.3 on an open ring r 0.25..0.45, tip at 160 deg'),
    ]
    write_meshes('data/stress/heldout4', meshes, 'make-heldout4-meshes.py')


if __name__ == '__main__':
    main()
