#!/usr/bin/env python3
"""Writes the closed surfaces of the second held-out stress set
(scenes/stress/heldout2/, data/stress/heldout2/*.obj), which the scenes
tetrahedralize with TetGen at load:

  ring.obj      a thick ring lying flat: outer radius 0.6, inner radius
                0.35 (32-gons), 0.25 high along y (y = 0 to 0.25), its axis
                the y axis: a square section 0.25 x 0.25
  dog_bone.obj  a tensile specimen along x from x = 0 to 2.4, 0.2 thick
                (z = -0.1 to 0.1): grips 0.5 wide (y = -0.25 to 0.25) for
                x <= 0.6 and x >= 1.8, a gauge 0.2 wide (y = -0.1 to 0.1)
                for 0.9 <= x <= 1.5, and smooth (half-cosine) shoulders
                between them; gauge section 0.2 x 0.2
  t_part.obj    a T lying flat, 0.3 thick (y = 0 to 0.3): crossbar
                x = 0 to 0.3, z = -0.8 to 0.8; stem x = 0.3 to 1.5,
                z = -0.15 to 0.15 (stem section 0.3 x 0.3)

The cube of cube_shear_lift is a `tetgen_box` and needs no file.

Plain Python, no dependencies; run from the repository root:
  python3 scripts/make-heldout2-meshes.py
Every surface is closed (each edge used once in each direction), wound
outward and encloses a positive volume; this is checked before writing."""
import math

from meshgen import ear_clip, signed_volume as volume_of, write_meshes

RING_SIDES = 32
SHOULDER_STEPS = 6


def extrude_2d(flat, cap, loops, height):
    """A solid from a 2D region: flat (points), cap (its counter-clockwise
    triangles), loops (its boundary loops, solid on the left of each), swept
    along the third coordinate from 0 to height. Triangles only."""
    n = len(flat)
    pts = [(u, v, 0.0) for u, v in flat] + [(u, v, height) for u, v in flat]
    tris = []
    for a, b, c in cap:
        tris.append((a, c, b))                # bottom, facing -w
        tris.append((n + a, n + b, n + c))    # top, facing +w
    for loop in loops:
        for k in range(len(loop)):
            a, b = loop[k], loop[(k + 1) % len(loop)]
            tris.append((a, b, n + b))
            tris.append((a, n + b, n + a))
    return pts, tris


def mapped(pts, tris, fn):
    """Maps the points; turns the triangles round where the map is a reflection."""
    pts = [fn(p) for p in pts]
    if volume_of(pts, tris) < 0:
        tris = [(a, c, b) for a, b, c in tris]
    return pts, tris


def ring():
    r_out, r_in, height = 0.6, 0.35, 0.25
    outer = [(r_out * math.cos(2 * math.pi * k / RING_SIDES), r_out * math.sin(2 * math.pi * k / RING_SIDES))
             for k in range(RING_SIDES)]
    inner = [(r_in * math.cos(2 * math.pi * k / RING_SIDES), r_in * math.sin(2 * math.pi * k / RING_SIDES))
             for k in range(RING_SIDES)]
    flat = outer + inner
    n = RING_SIDES
    cap = []
    for k in range(n):
        k1 = (k + 1) % n
        cap.append((k, k1, n + k1))        # outer k, outer k+1, inner k+1 (ccw)
        cap.append((k, n + k1, n + k))
    loops = [list(range(n)), [n + k for k in reversed(range(n))]]
    pts, tris = extrude_2d(flat, cap, loops, height)
    # (u, v, w) -> (x, y, z) = (u, w, v): the ring in the xz plane, its height along y.
    return mapped(pts, tris, lambda p: (p[0], p[2], p[1]))


def dog_bone_half_width(x):
    grip, gauge = 0.25, 0.1
    if x <= 0.6 or x >= 1.8:
        return grip
    if 0.9 <= x <= 1.5:
        return gauge
    s = (x - 0.6) / 0.3 if x < 0.9 else (1.8 - x) / 0.3
    return gauge + (grip - gauge) * 0.5 * (1.0 + math.cos(math.pi * s))


def dog_bone():
    xs = [0.0, 0.3, 0.6]
    xs += [0.6 + 0.3 * k / SHOULDER_STEPS for k in range(1, SHOULDER_STEPS + 1)]
    xs += [1.2, 1.5]
    xs += [1.5 + 0.3 * k / SHOULDER_STEPS for k in range(1, SHOULDER_STEPS + 1)]
    xs += [2.1, 2.4]
    m = len(xs)
    bottom = [(x, -dog_bone_half_width(x)) for x in xs]
    top = [(x, dog_bone_half_width(x)) for x in xs]
    flat = bottom + top           # bottom i, top m + i
    cap = []
    for i in range(m - 1):
        cap.append((i, i + 1, m + i + 1))
        cap.append((i, m + i + 1, m + i))
    loop = list(range(m)) + [m + i for i in reversed(range(m))]
    pts, tris = extrude_2d(flat, cap, [loop], 0.2)
    return mapped(pts, tris, lambda p: (p[0], p[1], p[2] - 0.1))


def t_part():
    outline = [(0.0, -0.8), (0.3, -0.8), (0.3, -0.15), (1.5, -0.15),
               (1.5, 0.15), (0.3, 0.15), (0.3, 0.8), (0.0, 0.8)]
    pts, tris = extrude_2d(outline, ear_clip(outline), [list(range(len(outline)))], 0.3)
    # (u, v, w) -> (x, y, z) = (u, w, v): lying flat, 0.3 thick along y.
    return mapped(pts, tris, lambda p: (p[0], p[2], p[1]))


def main():
    items = [
        ('ring.obj', ring(), 'thick ring: outer radius 0.6, inner 0.35 (32-gons), y = 0 to 0.25, axis along y'),
        ('dog_bone.obj', dog_bone(),
         'dog-bone specimen along x, 0 to 2.4: grips 0.5 wide, gauge 0.2 wide (0.9 <= x <= 1.5), 0.2 thick'),
        ('t_part.obj', t_part(),
         'T lying flat, y = 0 to 0.3: crossbar x 0..0.3, z -0.8..0.8; stem x 0.3..1.5, z -0.15..0.15'),
    ]
    write_meshes('data/stress/heldout2', items, 'make-heldout2-meshes.py')


if __name__ == '__main__':
    main()
