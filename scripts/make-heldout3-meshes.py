#!/usr/bin/env python3
"""Writes the closed surfaces of the third held-out stress set
(scenes/stress/heldout3/, data/stress/heldout3/*.obj), which the scenes
tetrahedralize with TetGen at load:

  tapered_bar.obj   a wedge-shaped bar along x from x = 0 to 2, 0.3 thick
                    (z = -0.15 to 0.15): 0.5 wide (y = -0.25 to 0.25) at
                    x = 0, narrowing linearly to 0.2 wide (y = -0.1 to 0.1)
                    at x = 2; section 0.15 at the wide end, 0.06 at the
                    narrow end
  double_notch_plate.obj
                    a plate lying flat along x from x = 0 to 2, 0.6 wide
                    (z = -0.3 to 0.3), 0.25 thick (y = 0 to 0.25), with two
                    opposite V-notches at x = 1 cut in from its side edges
                    z = -0.3 and z = 0.3: each 0.15 deep (tips at
                    z = -0.15 and 0.15), 0.12 wide at the mouth; ligament
                    0.3 x 0.25
  slot_plate.obj    a thick plate lying flat along x from x = 0 to 1.6,
                    0.9 wide (z = -0.45 to 0.45), 0.3 thick (y = 0 to 0.3),
                    with a slot through its thickness at x = 0.8 running
                    across the plate (along z) from z = -0.2 to 0.2, 0.1
                    wide with round ends (radius 0.05, 6 segments each);
                    ligaments 2 x 0.25 x 0.3

The panel of shear_panel is a `grid_box` and needs no file.

Plain Python, no dependencies; run from the repository root:
  python3 scripts/make-heldout3-meshes.py
Every surface is closed (each edge used once in each direction), wound
outward and encloses a positive volume; this is checked before writing.
The outlines are triangulated with meshgen.ear_clip and the surfaces
checked with meshgen.check_closed_oriented, as make-heldout-meshes.py and
make-stress-meshes.py do."""
import math

from meshgen import ear_clip, place, prism, union_layer, write_meshes

SLOT_END_STEPS = 3


def tapered_bar():
    outline = [(0.0, -0.25), (2.0, -0.1), (2.0, 0.1), (0.0, 0.25)]
    v, f = prism(outline, ear_clip(outline), 0.3)
    return place(v, f, lambda p: (p[0], p[1], p[2] - 0.15))


def double_notch_plate():
    # Built in (u, v, w) = (x, z, y): the plate's face in the xz plane,
    # extruded along y by its thickness.
    outline = [(0.0, -0.3), (0.94, -0.3), (1.0, -0.15), (1.06, -0.3), (2.0, -0.3),
               (2.0, 0.3), (1.06, 0.3), (1.0, 0.15), (0.94, 0.3), (0.0, 0.3)]
    v, f = prism(outline, ear_clip(outline), 0.25)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def slot_plate():
    # Built in (u, v, w) = (x, z, y). The face with its slot is split along
    # the slot's centre line x = 0.8 into two simple polygons, left and
    # right (the mirror image), each ear-clipped.
    length, half_width, cx, r, c = 1.6, 0.45, 0.8, 0.05, 0.15
    bottom_end = [(cx + r * math.cos(math.radians(-90 - 90 * k / SLOT_END_STEPS)),
                   -c + r * math.sin(math.radians(-90 - 90 * k / SLOT_END_STEPS)))
                  for k in range(SLOT_END_STEPS + 1)]          # (0.8, -0.2) round to (0.75, -0.15)
    top_end = [(cx + r * math.cos(math.radians(180 - 90 * k / SLOT_END_STEPS)),
                c + r * math.sin(math.radians(180 - 90 * k / SLOT_END_STEPS)))
               for k in range(SLOT_END_STEPS + 1)]             # (0.75, 0.15) round to (0.8, 0.2)
    left = ([(0.0, -half_width), (cx, -half_width)] + bottom_end + top_end +
            [(cx, half_width), (0.0, half_width)])
    right = [(length - u, v) for u, v in reversed(left)]
    layer, cap = union_layer([left, right])
    v, f = prism(layer, cap, 0.3)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def main():
    meshes = [
        ('tapered_bar.obj', tapered_bar(),
         'wedge bar along x, 0 to 2: 0.5 wide at x = 0 to 0.2 wide at x = 2 (y), 0.3 thick (z -0.15..0.15)'),
        ('double_notch_plate.obj', double_notch_plate(),
         'plate x 0..2, z -0.3..0.3, y 0..0.25; V-notches 0.15 deep, 0.12 wide, from z = -0.3 and 0.3 at x = 1'),
        ('slot_plate.obj', slot_plate(),
         'plate x 0..1.6, z -0.45..0.45, y 0..0.3; slot along z at x = 0.8, z -0.2..0.2, 0.1 wide, round ends'),
    ]
    write_meshes('data/stress/heldout3', meshes, 'make-heldout3-meshes.py')


if __name__ == '__main__':
    main()
