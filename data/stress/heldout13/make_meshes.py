#!/usr/bin/env python3
"""Writes the closed surfaces of the thirteenth held-out stress set
(scenes/stress/heldout13/, data/stress/heldout13/*.obj), which the scenes
tetrahedralize with TetGen at load (the thin strip is a grid_box and
needs no surface):

  inclined_slit_plate.obj
                    a plate lying flat, x = 0 to 1.6, z = -0.45 to 0.45,
                    0.12 thick (y = 0 to 0.12), with a narrow slit through
                    its thickness at its centre (0.8, 0), its long axis at
                    45 degrees to x (along (1, 0, 1)/sqrt 2): 0.36 long tip
                    to tip, 0.03 wide, straight flanks for |s| <= 0.15 and
                    pointed (V) tips at s = -+0.18; the tips at
                    (0.8 -+ 0.1273, -+0.1273)
  tapered_beam.obj  a beam along x from 0 to 1.6, 0.3 wide (z = -0.15 to
                    0.15), its depth (y) tapering linearly and
                    symmetrically about y = 0 from 0.5 at x = 0 to 0.1 at
                    x = 1.6: h(x) = 0.5 - 0.25 x
  meander_spring.obj
                    a flat meander (zig-zag) spring lying in the xz plane,
                    0.12 thick (y = 0 to 0.12), a strip 0.1 wide whose
                    centre line runs (0, -0.3) -> (0.35, -0.3) ->
                    (0.35, 0.3) -> (0.65, 0.3) -> (0.65, -0.3) ->
                    (0.95, -0.3) -> (0.95, 0.3) -> (1.25, 0.3) ->
                    (1.25, -0.3) -> (1.6, -0.3) in (x, z): four legs 0.6
                    long across z at x = 0.35, 0.65, 0.95, 1.25, eight
                    square 90-degree bends with sharp inner and outer
                    corners, 4.0 m of centre line; section 0.1 x 0.12

Plain Python, no dependencies, nothing random; run from the repository
root:
  python3 data/stress/heldout13/make_meshes.py
It uses scripts/meshgen.py as the make-heldout*-meshes.py scripts do
(ear_clip through union_layer, prism, check_closed_oriented): every
surface is closed (each edge used once in each direction), wound outward
and encloses a positive volume; this is checked before writing."""
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / 'scripts'))
from meshgen import place, prism, union_layer, write_meshes  # noqa: E402


def inclined_slit_plate():
    # Built in (u, v, w) = (x, z, y). Split along x = 0.8 through the
    # slit's centre into a left polygon and its point image (a turn of
    # 180 degrees about (0.8, 0), which keeps the winding).
    length, half_width, cx = 1.6, 0.45, 0.8
    half_slit, flank, w = 0.18, 0.15, 0.015
    c = s = math.sqrt(0.5)

    def at(a, n):      # slit coordinates (along, across) to (x, z)
        return (cx + a * c - n * s, a * s + n * c)

    # The slit's long edges cross x = 0.8 where a = n: (0.8, -+w sqrt 2).
    around = [at(-w, -w), at(-flank, -w), at(-half_slit, 0.0), at(-flank, w), at(w, w)]
    left = [(0.0, -half_width), (cx, -half_width)] + around + [(cx, half_width), (0.0, half_width)]
    right = [(2 * cx - u, -v) for u, v in left]
    layer, cap = union_layer([left, right])
    v, f = prism(layer, cap, 0.12)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def tapered_beam():
    # Built in (u, v, w) = (x, y, z): the side view, a trapezoid, extruded
    # along z by the width.
    side = [(0.0, -0.25), (1.6, -0.05), (1.6, 0.05), (0.0, 0.25)]
    layer, cap = union_layer([side])
    v, f = prism(layer, cap, 0.3)
    return place(v, f, lambda p: (p[0], p[1], p[2] - 0.15))


def meander_spring():
    # Built in (u, v, w) = (x, z, y): counter-clockwise rectangles that
    # share whole edges (arms, corner squares, legs, connectors), extruded
    # up along y.
    lo, hi = (-0.35, -0.25), (0.25, 0.35)      # bottom and top runs in z
    leg = (-0.25, 0.25)
    rects = [(0.0, 0.3, *lo)]                   # arm at the held end
    for x0 in (0.3, 0.6, 0.9, 1.2):             # the four legs and their corners
        rects += [(x0, x0 + 0.1, *lo), (x0, x0 + 0.1, *leg), (x0, x0 + 0.1, *hi)]
    rects += [(0.4, 0.6, *hi), (0.7, 0.9, *lo), (1.0, 1.2, *hi)]   # connectors
    rects.append((1.3, 1.6, *lo))               # arm at the pulled end
    layer, cap = union_layer([[(u0, v0), (u1, v0), (u1, v1), (u0, v1)] for u0, u1, v0, v1 in rects])
    v, f = prism(layer, cap, 0.12)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def main():
    meshes = [
        ('inclined_slit_plate.obj', inclined_slit_plate(),
         'plate x 0..1.6, z -0.45..0.45, y 0..0.12; slit 0.36 x 0.03 at (0.8, 0), its axis at 45 deg along (1, 0, 1)'),
        ('tapered_beam.obj', tapered_beam(),
         'beam x 0..1.6, z -0.15..0.15, depth y tapering symmetrically from 0.5 at x = 0 to 0.1 at x = 1.6'),
        ('meander_spring.obj', meander_spring(),
         'meander strip 0.1 wide, y 0..0.12: legs across z -0.35..0.35 at x = 0.35, 0.65, 0.95, 1.25; arms to x = 0, 1.6'),
    ]
    write_meshes(ROOT / 'data/stress/heldout13', meshes, '../data/stress/heldout13/make_meshes.py')


if __name__ == '__main__':
    main()
