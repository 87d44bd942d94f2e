#!/usr/bin/env python3
"""Writes the closed surfaces of the seventh held-out stress set
(scenes/stress/heldout7/, data/stress/heldout7/*.obj), which the scenes
tetrahedralize with TetGen at load:

  grooved_cylinder.obj
                    a round bar (24-gon) of radius 0.25 along x from x = 0
                    to 1.8 with a V groove right round it at mid-length:
                    the radius falls from 0.25 at x = 0.82 to 0.17 at
                    x = 0.9 and rises back to 0.25 at x = 0.98; section
                    at the groove's root (24-gon of radius 0.17)
                    12 x 0.17^2 x sin(15 deg) = 0.0898
  stepped_bar.obj   a bar along x from x = 0 to 2, 0.3 thick (z = -0.15
                    to 0.15), 0.5 high (y = -0.25 to 0.25) for x <= 1 and
                    0.25 high (y = -0.125 to 0.125) for x >= 1: a sharp
                    square shoulder at x = 1; thin section 0.25 x 0.3
                    = 0.075
  edge_slit_plate.obj
                    a single-edge-notched (SENT) plate lying flat along x
                    from x = 0 to 2, 0.8 wide (z = -0.4 to 0.4), 0.2 thick
                    (y = 0 to 0.2), with one slit cut in from the z = -0.4
                    edge at x = 1, 0.06 wide (x = 0.97 to 1.03) up to
                    z = -0.15, ending in a V tip at z = -0.1; ligament from
                    the tip to the far edge 0.5 x 0.2 = 0.1

The beam of clamped_beam_side_pull is a `grid_box` and needs no file.

Plain Python, no dependencies; run from the repository root:
  python3 scripts/make-heldout7-meshes.py
Every surface is closed (each edge used once in each direction), wound
outward and encloses a positive volume; this is checked before writing.
The outlines are triangulated with meshgen.ear_clip and the surfaces
checked with meshgen.check_closed_oriented, as the other mesh scripts do."""

from meshgen import ear_clip, place, prism, revolve, write_meshes

SIDES = 24                   # segments round the grooved cylinder


def grooved_cylinder():
    # A surface of revolution about the x axis: rings of SIDES points at
    # each (x, r) of the profile, joined by triangle strips, and a fan to
    # a centre point on each end.
    profile = [(0.0, 0.25), (0.82, 0.25), (0.9, 0.17), (0.98, 0.25), (1.8, 0.25)]
    return revolve(profile, SIDES)


def stepped_bar():
    outline = [(0.0, -0.25), (1.0, -0.25), (1.0, -0.125), (2.0, -0.125),
               (2.0, 0.125), (1.0, 0.125), (1.0, 0.25), (0.0, 0.25)]
    v, f = prism(outline, ear_clip(outline), 0.3)
    return place(v, f, lambda p: (p[0], p[1], p[2] - 0.15))


def edge_slit_plate():
    # Built in (u, v, w) = (x, z, y): the outline in the xz plane, extruded
    # along y by the plate's thickness.
    outline = [(0.0, -0.4), (0.97, -0.4), (0.97, -0.15), (1.0, -0.1), (1.03, -0.15),
               (1.03, -0.4), (2.0, -0.4), (2.0, 0.4), (0.0, 0.4)]
    v, f = prism(outline, ear_clip(outline), 0.2)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def main():
    meshes = [
        ('grooved_cylinder.obj', grooved_cylinder(),
         'round bar r 0.25 (24-gon) along x, 0 to 1.8; V groove round it to r 0.17 at x = 0.9 (0.82 to 0.98)'),
        ('stepped_bar.obj', stepped_bar(),
         'stepped bar x 0..2, z -0.15..0.15; y -0.25..0.25 for x <= 1, -0.125..0.125 for x >= 1'),
        ('edge_slit_plate.obj', edge_slit_plate(),
         'SENT plate x 0..2, z -0.4..0.4, y 0..0.2; slit from z = -0.4 at x = 0.97..1.03, V tip at z = -0.1'),
    ]
    write_meshes('data/stress/heldout7', meshes, 'make-heldout7-meshes.py')


if __name__ == '__main__':
    main()
