#!/usr/bin/env python3
"""Writes the closed surfaces of the fourteenth held-out stress set
(scenes/stress/heldout14/, data/stress/heldout14/*.obj), which the scenes
tetrahedralize with TetGen at load:

  blind_hole_bar.obj
                    a square bar along x from 0 to 1.6, y and z from -0.18
                    to 0.18 (section 0.36 x 0.36 = 0.1296), with one blind
                    round hole (16-gon of radius 0.05) drilled into its
                    top face (y = 0.18) straight down along -y to a flat
                    bottom at y = 0.02 (0.16 deep, not through), its axis
                    at x = 0.6, z = 0.07: off the middle of the bar's
                    length and off the centre line of the face, 0.06 from
                    the z = 0.18 side and 0.20 from the z = -0.18 side;
                    the plane x = 0.6 through its axis keeps
                    0.1296 - 0.1 x 0.16 = 0.1136 of section
  square_groove_rod.obj
                    a round rod (24-gon of radius 0.2) along x from 0 to
                    1.6 with one flat-bottomed (square) groove right round
                    it off the middle: radius 0.14 for 0.5 <= x <= 0.58,
                    with sharp square corners at both sides and at both
                    edges of its root; root section (24-gon of radius
                    0.14) 12 x 0.14^2 x sin(15 deg) = 0.0609, against
                    0.1242 for the rod
  u_notch_plate.obj a plate lying flat, x = 0 to 1.6, z = -0.4 to 0.4,
                    0.15 thick (y = 0 to 0.15), with one semicircular (U)
                    edge notch of radius 0.12 (a half 24-gon, 12 segments)
                    cut into its z = 0.4 edge about (0.95, 0.4): its root
                    at (0.95, 0.28); ligament from the root to the far
                    edge 0.68 x 0.15 = 0.102
  senb_beam.obj     a single-edge-notched bend (SENB) beam on edge, x = 0
                    to 2, y = 0 to 0.4, z = -0.125 to 0.125, with a notch
                    cut up into its bottom face at mid-span: a slot 0.04
                    wide (x = 0.98 to 1.02) up to y = 0.12, ending in a V
                    tip at (1.0, 0.16) (a / W = 0.4); ligament from the tip
                    to the top face 0.24 x 0.25 = 0.06

Plain Python, no dependencies, nothing random; run from the repository
root:
  python3 data/stress/heldout14/make_meshes.py
It uses scripts/meshgen.py as the other mesh scripts do (ear_clip, prism,
loft_faces, place, write_meshes): every surface is closed (each edge used
once in each direction), wound outward and encloses a positive volume;
this is checked before writing."""
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / 'scripts'))
from meshgen import area_2d, ear_clip, place, prism, revolve, write_meshes  # noqa: E402


class Solid:
    """Vertices shared by exact position, and triangles each turned to face
    a given outward normal (for a solid that is no prism or loft)."""

    def __init__(self):
        self.vertices, self.index, self.faces = [], {}, []

    def vid(self, p):
        key = tuple(round(c, 9) for c in p)
        if key not in self.index:
            self.index[key] = len(self.vertices)
            self.vertices.append(tuple(p))
        return self.index[key]

    def tri(self, a, b, c, normal):
        pa, pb, pc = (self.vertices[i] for i in (a, b, c))
        u = [pb[k] - pa[k] for k in range(3)]
        w = [pc[k] - pa[k] for k in range(3)]
        n = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
        dot = sum(n[k] * normal[k] for k in range(3))
        assert abs(dot) > 1e-12, 'a degenerate or edge-on triangle'
        if dot < 0:
            b, c = c, b
        self.faces.append((a, b, c))

    def polygon(self, points, normal):
        """A planar simple polygon (3D points in order round it), ear-clipped
        in the plane across its normal's largest axis."""
        axis = max(range(3), key=lambda k: abs(normal[k]))
        keep = [k for k in range(3) if k != axis]
        flat = [(p[keep[0]], p[keep[1]]) for p in points]
        if area_2d(flat) < 0:
            points, flat = points[::-1], flat[::-1]
        ids = [self.vid(p) for p in points]
        for a, b, c in ear_clip(flat):
            self.tri(ids[a], ids[b], ids[c], normal)


def blind_hole_bar():
    x1, h = 1.6, 0.18                       # x = 0 to x1; y, z = -h to h
    xh, zh, r, y_bottom, n = 0.6, 0.07, 0.05, 0.02, 16
    s = Solid()
    ring = [(xh + r * math.cos(2 * math.pi * k / n), zh + r * math.sin(2 * math.pi * k / n)) for k in range(n)]
    # Top face (y = h), split along x = xh through the hole's axis into
    # two simple polygons; ring[n/4] and ring[3n/4] lie on that line.
    q, t = n // 4, 3 * n // 4
    left = [(0, -h), (xh, -h)] + [ring[k] for k in range(t, q - 1, -1)] + [(xh, h), (0, h)]
    right = [(xh, -h), (x1, -h), (x1, h), (xh, h)] + [ring[k % n] for k in range(q, t - n - 1, -1)]
    for poly in (left, right):
        s.polygon([(u, h, v) for u, v in poly], (0, 1, 0))
    s.polygon([(0, -h, -h), (x1, -h, -h), (x1, -h, h), (0, -h, h)], (0, -1, 0))
    s.polygon([(0, -h, -h), (0, h, -h), (0, h, h), (0, -h, h)], (-1, 0, 0))
    s.polygon([(x1, -h, -h), (x1, h, -h), (x1, h, h), (x1, -h, h)], (1, 0, 0))
    for z in (-h, h):                       # the sides carry the split point:
        apex = s.vid((xh, h, z))            # a fan from it (no ear clip of
        normal = (0, 0, 1 if z > 0 else -1)  # its three collinear points)
        rim = [s.vid(p) for p in ((0, h, z), (0, -h, z), (x1, -h, z), (x1, h, z))]
        for a, b in zip(rim, rim[1:]):
            s.tri(apex, a, b, normal)
    # The hole's wall (the solid's outside faces the axis) and flat bottom.
    for k in range(n):
        (u0, v0), (u1, v1) = ring[k], ring[(k + 1) % n]
        a, b = s.vid((u0, h, v0)), s.vid((u1, h, v1))
        c, d = s.vid((u1, y_bottom, v1)), s.vid((u0, y_bottom, v0))
        mid = 2 * math.pi * (k + 0.5) / n
        inward = (-math.cos(mid), 0, -math.sin(mid))
        s.tri(a, b, c, inward)
        s.tri(a, c, d, inward)
        s.tri(s.vid((xh, y_bottom, zh)), d, c, (0, 1, 0))
    return place(s.vertices, s.faces, lambda p: p)


def square_groove_rod():
    # A surface of revolution about the x axis, as the grooved cylinder of
    # heldout7: rings of 24 points at each (x, r), the groove's sides flat
    # annuli between two rings at the same x.
    sides = 24
    profile = [(0.0, 0.2), (0.5, 0.2), (0.5, 0.14), (0.58, 0.14), (0.58, 0.2), (1.6, 0.2)]
    return revolve(profile, sides)


def u_notch_plate():
    # Built in (u, v, w) = (x, z, y): the outline in the xz plane, extruded
    # along y by the plate's thickness.
    cx, r, edge = 0.95, 0.12, 0.4
    arc = [(cx + r * math.cos(-math.pi * k / 12), edge + r * math.sin(-math.pi * k / 12)) for k in range(13)]
    outline = [(0.0, -edge), (1.6, -edge), (1.6, edge)] + arc + [(0.0, edge)]
    v, f = prism(outline, ear_clip(outline), 0.15)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def senb_beam():
    # Built in (u, v, w) = (x, y, z): the side view extruded along z.
    outline = [(0.0, 0.0), (0.98, 0.0), (0.98, 0.12), (1.0, 0.16), (1.02, 0.12), (1.02, 0.0),
               (2.0, 0.0), (2.0, 0.4), (0.0, 0.4)]
    v, f = prism(outline, ear_clip(outline), 0.25)
    return place(v, f, lambda p: (p[0], p[1], p[2] - 0.125))


def main():
    meshes = [
        ('blind_hole_bar.obj', blind_hole_bar(),
         'bar x 0..1.6, y, z -0.18..0.18; blind hole r 0.05 (16-gon) down from y = 0.18 to 0.02 at x = 0.6, z = 0.07'),
        ('square_groove_rod.obj', square_groove_rod(),
         'round rod r 0.2 (24-gon) along x, 0 to 1.6; square groove to r 0.14 for x 0.5..0.58'),
        ('u_notch_plate.obj', u_notch_plate(),
         'plate x 0..1.6, z -0.4..0.4, y 0..0.15; U notch r 0.12 into the z = 0.4 edge about x = 0.95'),
        ('senb_beam.obj', senb_beam(),
         'SENB beam x 0..2, y 0..0.4, z -0.125..0.125; notch up from y = 0 at x 0.98..1.02, V tip at (1.0, 0.16)'),
    ]
    write_meshes(ROOT / 'data/stress/heldout14', meshes, '../data/stress/heldout14/make_meshes.py')


if __name__ == '__main__':
    main()
