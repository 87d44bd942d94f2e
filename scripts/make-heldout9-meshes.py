#!/usr/bin/env python3
"""Writes the closed surfaces of the ninth held-out stress set
(scenes/stress/heldout9/, data/stress/heldout9/*.obj), which the scenes
tetrahedralize with TetGen at load:

  c_clamp.obj       a C-shaped clamp frame standing in the xy plane, 0.3
                    deep (z = -0.15 to 0.15): a spine x = 0 to 0.3,
                    y = 0 to 1.2, and two arms 0.3 thick along +x to
                    x = 1.2, the bottom one y = 0 to 0.3 and the top one
                    y = 0.9 to 1.2, the gap between them 0.6 high; sharp
                    re-entrant corners at (0.3, 0.3) and (0.3, 0.9);
                    section of an arm or the spine 0.3 x 0.3 = 0.09
  puck.obj          a squat round puck standing on the plane y = 0: a
                    24-gon of radius 0.4 (a corner on the +x axis) in the
                    xz plane, 0.4 high (y = 0 to 0.4); its horizontal
                    section, the 24-gon, 12 x 0.4^2 x sin(15 deg) = 0.4969
  split_ring.obj    a split ring (circlip) lying flat, 0.2 thick (y = 0 to
                    0.2): inner radius 0.35, outer 0.55 about the y axis,
                    cut through by a slot |z| < 0.1 on the +x side, with
                    an ear on each side of the slot sticking out along +x
                    to x = 0.85 (z = 0.1 to 0.3 and -0.3 to -0.1); the
                    ring's section opposite the slot (z = 0, x = -0.55 to
                    -0.35) 0.2 x 0.2 = 0.04
  slotted_bar.obj   a thick bar standing on edge, x = 0 to 1.6, y = 0 to
                    0.7, 0.3 thick (z = -0.15 to 0.15), with a slot
                    through its thickness off the centre both ways: at
                    x = 0.55, running across the bar from y = 0.25 to
                    0.55, 0.1 wide with round ends (radius 0.05, 6
                    segments per end); ligaments 0.25 below the slot and
                    0.15 above it; net section at x = 0.55
                    (0.7 - 0.3) x 0.3 = 0.12

Plain Python, no dependencies, nothing random; run from the repository
root:
  python3 scripts/make-heldout9-meshes.py
Every surface is closed (each edge used once in each direction), wound
outward and encloses a positive volume; this is checked before writing.
The outlines are triangulated with meshgen.ear_clip (through
union_layer), extruded with meshgen.prism and the surfaces checked with
meshgen.check_closed_oriented, as the other mesh scripts do."""
import math

from meshgen import place, prism, union_layer, write_meshes

PUCK_SIDES = 24              # sides of the puck's polygon
RING_STEP_DEG = 15.0         # about this many degrees per segment of the ring's arcs
SLOT_QUARTER_STEPS = 3       # segments of each quarter of a slot end (30 degrees)


def c_clamp():
    # Built in (u, v, w) = (x, y, z): the C outline, one simple
    # counter-clockwise polygon, extruded along z by its depth.
    outline = [(0.0, 0.0), (1.2, 0.0), (1.2, 0.3), (0.3, 0.3),
               (0.3, 0.9), (1.2, 0.9), (1.2, 1.2), (0.0, 1.2)]
    layer, cap = union_layer([outline])
    v, f = prism(layer, cap, 0.3)
    return place(v, f, lambda p: (p[0], p[1], p[2] - 0.15))


def puck():
    # Built in (u, v, w) = (x, z, y): the 24-gon in the xz plane, extruded
    # up along y by the height.
    r = 0.4
    poly = [(r * math.cos(2 * math.pi * k / PUCK_SIDES), r * math.sin(2 * math.pi * k / PUCK_SIDES))
            for k in range(PUCK_SIDES)]
    layer, cap = union_layer([poly])
    v, f = prism(layer, cap, 0.4)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def arc(r, a0, a1, segments):
    """Points on the circle of radius r about the origin from angle a0 to
    a1 (degrees, either way round), both ends included."""
    return [(r * math.cos(math.radians(a0 + (a1 - a0) * k / segments)),
             r * math.sin(math.radians(a0 + (a1 - a0) * k / segments)))
            for k in range(segments + 1)]


def split_ring():
    # Built in (u, v, w) = (x, z, y): the outline, one simple
    # counter-clockwise polygon in the xz plane, extruded up along y by the
    # thickness. From the inner corner of the upper end face (z = g) out
    # along it to the tip of the upper ear, round the ear, along the outer
    # arc the long way round (through 180 degrees) to the lower ear, round
    # that ear, in along the lower end face and back along the inner arc.
    ri, ro, g, e, xe = 0.35, 0.55, 0.1, 0.2, 0.85
    xi = math.sqrt(ri * ri - g * g)              # the end faces meet the inner arc
    xd = math.sqrt(ro * ro - (g + e) ** 2)       # the ears' outer sides meet the outer arc
    a_out = math.degrees(math.atan2(g + e, xd))
    a_in = math.degrees(math.atan2(g, xi))
    n_out = round((360 - 2 * a_out) / RING_STEP_DEG)
    n_in = round((360 - 2 * a_in) / RING_STEP_DEG)
    assert n_out % 2 == 0 and n_in % 2 == 0, 'both arcs need a point at 180 degrees'
    outer = arc(ro, a_out, 360 - a_out, n_out)   # from (xd, g + e) to (xd, -g - e)
    inner = arc(ri, 360 - a_in, a_in, n_in)      # from (xi, -g) back to (xi, g)
    outline = ([(xi, g), (xe, g), (xe, g + e)] + outer +
               [(xe, -g - e), (xe, -g)] + inner[:-1])
    layer, cap = union_layer([outline])
    v, f = prism(layer, cap, 0.2)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def slotted_bar():
    # Built in (u, v, w) = (x, y, z). The side face is split along the line
    # x = cx through the slot into a left and a right polygon, each
    # ear-clipped, and extruded along z.
    length, height, cx, y0, y1, r = 1.6, 0.7, 0.55, 0.25, 0.55, 0.05
    lo, hi = (cx, y0 + r), (cx, y1 - r)          # centres of the slot's round ends
    n = SLOT_QUARTER_STEPS

    def quarter(c, a0, a1):
        return [(c[0] + r * math.cos(math.radians(a0 + (a1 - a0) * k / n)),
                 c[1] + r * math.sin(math.radians(a0 + (a1 - a0) * k / n)))
                for k in range(n + 1)]

    # Round the slot's left side from its bottom (cx, y0) to its top
    # (cx, y1), and its right side from the top back to the bottom; the
    # slot on the right of each path, the solid on its left.
    left_side = quarter(lo, -90, -180) + quarter(hi, 180, 90)
    right_side = quarter(hi, 90, 0) + quarter(lo, 0, -90)
    left = [(0.0, 0.0), (cx, 0.0)] + left_side + [(cx, height), (0.0, height)]
    right = [(cx, 0.0), (length, 0.0), (length, height), (cx, height)] + right_side
    layer, cap = union_layer([left, right])
    v, f = prism(layer, cap, 0.3)
    return place(v, f, lambda p: (p[0], p[1], p[2] - 0.15))


def main():
    meshes = [
        ('c_clamp.obj', c_clamp(),
         'C clamp frame: spine x 0..0.3, y 0..1.2; arms to x 1.2 at y 0..0.3 and 0.9..1.2; z -0.15..0.15'),
        ('puck.obj', puck(),
         'puck: 24-gon of radius 0.4 in xz about the y axis, y 0..0.4'),
        ('split_ring.obj', split_ring(),
         'split ring: radii 0.35..0.55 about the y axis, y 0..0.2; slot |z| < 0.1 at +x; ears to x 0.85, |z| 0.1..0.3'),
        ('slotted_bar.obj', slotted_bar(),
         'bar x 0..1.6, y 0..0.7, z -0.15..0.15; slot along y 0.25..0.55 at x 0.55, 0.1 wide, round ends'),
    ]
    write_meshes('data/stress/heldout9', meshes, 'make-heldout9-meshes.py')


if __name__ == '__main__':
    main()
