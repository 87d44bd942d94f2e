#!/usr/bin/env python3
"""Writes the closed surfaces of the eleventh held-out stress set
(scenes/stress/heldout11/, data/stress/heldout11/*.obj), which the scenes
tetrahedralize with TetGen at load (the fourth scene, the pin in double
shear, is a grid_box and needs no surface):

  dumbbell.obj      a dumbbell along the x axis, from x = 0 to 1.8: two
                    balls of radius 0.3 about (0.3, 0, 0) and (1.5, 0, 0)
                    (rings every 25 degrees of latitude from each pole),
                    joined where the balls' radius is 0.15 (x = 0.5598
                    and 1.2402, 150 degrees from each pole, a re-entrant
                    kink of 44 degrees) by a waisted neck whose radius
                    falls as a parabola to 0.1 at the waist, x = 0.9 (6
                    segments); every section a 16-gon (a corner on +y);
                    the waist's section 8 x 0.1^2 x sin(22.5 deg) =
                    0.03061, the neck's ends' 8 x 0.15^2 x sin(22.5 deg)
                    = 0.06888
  pipe_elbow.obj    a thick-walled pipe elbow lying flat (axis in the
                    plane y = 0.2, so y = 0 to 0.4): outer radius 0.2,
                    bore radius 0.12 (16-gons, walls 0.08 thick); its
                    centre line a straight leg from (0.6, 0.2, -0.5) to
                    (0.6, 0.2, 0) along +z, a quarter circle of radius
                    0.6 about the y axis through (0, 0.2, 0) on to
                    (0, 0.2, 0.6) (9 segments of 10 degrees), and a
                    straight leg on to (-0.5, 0.2, 0.6) along -x (rings
                    every 0.1 m along the legs); the bend's inner side
                    (intrados) at radius 0.4, its outer (extrados) at
                    0.8; the pipe's section, the 16-gon annulus,
                    8 x (0.2^2 - 0.12^2) x sin(22.5 deg) = 0.07837
  keyhole_plate.obj a plate lying flat, x = 0 to 1.8, z = -0.45 to 0.45,
                    0.15 thick (y = 0 to 0.15), with a keyhole cut in
                    from its z = 0.45 edge at mid-length: a slot
                    x = 0.9 -+ 0.02588 from the edge down to a round hole
                    of radius 0.1 about (0.9, 0.1) (a 24-gon with a
                    corner on +x; the slot's walls meet it at its corners
                    at 75 and 105 degrees, z = 0.19659), so the hole's
                    bottom is at z = 0 and the ligament below it runs to
                    z = -0.45; net section at x = 0.9, 0.45 x 0.15 =
                    0.0675, half the plate's 0.135

Plain Python, no dependencies, nothing random; run from the repository
root:
  python3 scripts/make-heldout11-meshes.py
Every surface is closed (each edge used once in each direction), wound
outward and encloses a positive volume; this is checked before writing.
The dumbbell is lofted with meshgen.loft_faces, the keyhole plate's
outline (one simple polygon, the keyhole being open to the edge)
triangulated with meshgen.ear_clip (through union_layer) and extruded
with meshgen.prism, the pipe's two walls and end annuli put together
here (tube_faces), and the surfaces checked with
meshgen.check_closed_oriented, as the other mesh scripts do."""
import math

from meshgen import loft_faces, place, prism, union_layer, write_meshes

DUMBBELL_SIDES = 16          # sides of the dumbbell's sections
DUMBBELL_LATITUDE_DEG = 25   # latitude step of the balls' rings (150 degrees in 6)
PIPE_SIDES = 16              # sides of the pipe's sections
HOLE_SIDES = 24              # sides of the keyhole's round hole


def ring(center, u, v, radius, sides):
    """`sides` points round `center` in the plane of the unit vectors u and v."""
    return [tuple(center[i] + radius * (math.cos(2 * math.pi * k / sides) * u[i] +
                                        math.sin(2 * math.pi * k / sides) * v[i]) for i in range(3))
            for k in range(sides)]


def dumbbell():
    # A surface of revolution about the x axis: rings at the stations
    # (x, r) of the profile, a fan to each pole.
    r_ball, c_left, length = 0.3, 0.3, 1.8
    r_join, r_waist, neck_segments = 0.15, 0.1, 6
    x_join = c_left + math.sqrt(r_ball ** 2 - r_join ** 2)          # 150 degrees from the pole
    waist = length / 2
    left = [(c_left - r_ball * math.cos(math.radians(a)), r_ball * math.sin(math.radians(a)))
            for a in range(DUMBBELL_LATITUDE_DEG, 151, DUMBBELL_LATITUDE_DEG)]
    assert abs(left[-1][0] - x_join) < 1e-12 and abs(left[-1][1] - r_join) < 1e-12
    neck = []
    for k in range(1, neck_segments):
        x = x_join + (length - 2 * x_join) * k / neck_segments
        u = (x - waist) / (waist - x_join)
        neck.append((x, r_waist + (r_join - r_waist) * u * u))
    profile = left + neck + [(length - x, r) for x, r in reversed(left)]
    vertices = []
    for x, r in profile:
        vertices += ring((x, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), r, DUMBBELL_SIDES)
    c0, c1 = len(vertices), len(vertices) + 1
    vertices += [(0.0, 0.0, 0.0), (length, 0.0, 0.0)]
    return place(vertices, loft_faces(len(profile), DUMBBELL_SIDES, c0, c1), lambda p: p)


def tube_faces(stations):
    """Triangles of a thick-walled tube: `stations` rings of PIPE_SIDES
    outer vertices (station i, vertex k at i * PIPE_SIDES + k), then as
    many inner rings (at (stations + i) * PIPE_SIDES + k), every inner
    vertex straight in from its outer one; the two walls and an annulus
    at each end. Wound one consistent way (place turns it outward)."""
    def outer(i, k):
        return i * PIPE_SIDES + k % PIPE_SIDES

    def inner(i, k):
        return (stations + i) * PIPE_SIDES + k % PIPE_SIDES

    faces = []
    for i in range(stations - 1):
        for k in range(PIPE_SIDES):
            faces.append((outer(i, k), outer(i + 1, k), outer(i + 1, k + 1)))
            faces.append((outer(i, k), outer(i + 1, k + 1), outer(i, k + 1)))
            faces.append((inner(i, k), inner(i + 1, k + 1), inner(i + 1, k)))
            faces.append((inner(i, k), inner(i, k + 1), inner(i + 1, k + 1)))
    last = stations - 1
    for k in range(PIPE_SIDES):
        faces.append((outer(0, k), outer(0, k + 1), inner(0, k + 1)))
        faces.append((outer(0, k), inner(0, k + 1), inner(0, k)))
        faces.append((outer(last, k), inner(last, k + 1), outer(last, k + 1)))
        faces.append((outer(last, k), inner(last, k), inner(last, k + 1)))
    return faces


def pipe_elbow():
    # The centre line's stations with each section's in-plane normal n
    # (pointing away from the bend's centre) and the binormal +y: leg A
    # along +z at x = 0.6, the quarter circle, leg B along -x at z = 0.6.
    bend, leg, y0, r_out, r_in, bend_segments = 0.6, 0.5, 0.2, 0.2, 0.12, 9
    up = (0.0, 1.0, 0.0)
    stations = [((bend, y0, -leg + 0.1 * i), (1.0, 0.0, 0.0)) for i in range(5)]
    for j in range(bend_segments + 1):
        t = math.radians(90.0 * j / bend_segments)
        n = (math.cos(t), 0.0, math.sin(t))
        stations.append(((bend * n[0], y0, bend * n[2]), n))
    stations += [((-0.1 * i, y0, bend), (0.0, 0.0, 1.0)) for i in range(1, 6)]
    outer = [p for c, n in stations for p in ring(c, n, up, r_out, PIPE_SIDES)]
    inner = [p for c, n in stations for p in ring(c, n, up, r_in, PIPE_SIDES)]
    return place(outer + inner, tube_faces(len(stations)), lambda p: p)


def keyhole_plate():
    # Built in (u, v, w) = (x, z, y): the outline in the xz plane, one
    # simple counter-clockwise polygon (the keyhole opens onto the edge
    # z = 0.45, so the plate stays simply connected), extruded up along y.
    length, half, cx, cz, r_hole = 1.8, 0.45, 0.9, 0.1, 0.1
    step = 360 // HOLE_SIDES

    def hole(a):
        return (cx + r_hole * math.cos(math.radians(a)), cz + r_hole * math.sin(math.radians(a)))

    right_wall, left_wall = hole(75), hole(105)
    # Round the hole clockwise (material on the left), from the right
    # slot wall's corner at 75 degrees down through 0 and -180 to the left
    # wall's at 105 (= -255) degrees.
    arc = [hole(a) for a in range(75, -256, -step)]
    outline = ([(0.0, -half), (length, -half), (length, half), (right_wall[0], half)] + arc +
               [(left_wall[0], half), (0.0, half)])
    layer, cap = union_layer([outline])
    v, f = prism(layer, cap, 0.15)
    return place(v, f, lambda p: (p[0], p[2], p[1]))


def main():
    meshes = [
        ('dumbbell.obj', dumbbell(),
         'dumbbell along x 0..1.8: balls r 0.3 about x 0.3 and 1.5; waisted neck r 0.15 to 0.1 at x 0.9; 16-gons'),
        ('pipe_elbow.obj', pipe_elbow(),
         'pipe elbow: r 0.2, bore 0.12; legs along z at x 0.6 from z -0.5 and along x at z 0.6 to x -0.5, '
         'joined by a quarter bend of radius 0.6 about (0, 0.2, 0); axis at y 0.2'),
        ('keyhole_plate.obj', keyhole_plate(),
         'keyhole plate x 0..1.8, z -0.45..0.45, y 0..0.15; slot 0.052 wide from z 0.45 to a hole r 0.1 '
         'about (0.9, 0.1)'),
    ]
    write_meshes('data/stress/heldout11', meshes, 'make-heldout11-meshes.py')


if __name__ == '__main__':
    main()
