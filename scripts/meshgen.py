"""Shared by the mesh scripts (make-stress-meshes.py and the
make-heldout*-meshes.py): the closed-surface check, triangulation of a
simple polygon, extruding a layer, revolving a profile, placing a solid,
and writing checked OBJs. Plain Python."""

import math
from pathlib import Path


def check_closed_oriented(path, faces):
    """Every edge used once in each direction: closed and consistently wound."""
    edges = {}
    for f in faces:
        for i in range(len(f)):
            a, b = f[i], f[(i + 1) % len(f)]
            edges[(a, b)] = edges.get((a, b), 0) + 1
    for (a, b), n in edges.items():
        assert n == 1 and edges.get((b, a)) == 1, f'{path}: edge {a}-{b} is not closed and oriented'


def ear_clip(poly):
    """Triangles (index triples) of a simple counter-clockwise polygon."""
    idx = list(range(len(poly)))
    tris = []

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def inside(p, a, b, c):
        return cross(a, b, p) > 1e-12 and cross(b, c, p) > 1e-12 and cross(c, a, p) > 1e-12

    while len(idx) > 3:
        for k in range(len(idx)):
            i, j, l = idx[k - 1], idx[k], idx[(k + 1) % len(idx)]
            a, b, c = poly[i], poly[j], poly[l]
            if cross(a, b, c) <= 1e-12:
                continue
            if any(inside(poly[m], a, b, c) for m in idx if m not in (i, j, l)):
                continue
            tris.append((i, j, l))
            idx.pop(k)
            break
        else:
            raise RuntimeError('ear clipping failed')
    tris.append(tuple(idx))
    return tris


def signed_volume(vertices, faces):
    """Volume enclosed by polygon faces (positive when wound outward)."""
    vol = 0.0
    for f in faces:
        a = vertices[f[0]]
        for i in range(1, len(f) - 1):
            b, c = vertices[f[i]], vertices[f[i + 1]]
            vol += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                    a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0
    return vol


def write_checked_obj(path, vertices, faces, comment, maker):
    """Writes a closed, outward surface as OBJ (asserting both); returns its volume."""
    check_closed_oriented(path, faces)
    vol = signed_volume(vertices, faces)
    assert vol > 0, f'{path}: encloses no volume ({vol})'
    with open(path, 'w') as out:
        out.write(f'# {comment}\n# volume {vol:.6g}\n# made by scripts/{maker}\n')
        for v in vertices:
            out.write('v %.9g %.9g %.9g\n' % tuple(v))
        for f in faces:
            out.write('f ' + ' '.join(str(i + 1) for i in f) + '\n')
    return vol


def loft_faces(rings, per_ring, cap0, cap1):
    """Triangles of a tube of `rings` rings of `per_ring` vertices each
    (ring i, vertex k at i * per_ring + k), closed by fans to the centre
    vertices cap0 (before ring 0) and cap1 (after the last), outward when
    the rings run along +x and each ring turns counter-clockwise seen
    from +x."""
    def at(i, k):
        return i * per_ring + k % per_ring

    faces = []
    for i in range(rings - 1):
        for k in range(per_ring):
            faces.append((at(i, k), at(i + 1, k), at(i + 1, k + 1)))
            faces.append((at(i, k), at(i + 1, k + 1), at(i, k + 1)))
    for k in range(per_ring):
        faces.append((cap0, at(0, k), at(0, k + 1)))
        faces.append((cap1, at(rings - 1, k + 1), at(rings - 1, k)))
    return faces


def revolve(profile, sides, transform=lambda p: p):
    """A closed surface of revolution about the x axis: a ring of `sides`
    points (the first on +y) at each (x, r) of `profile` (x rising; two
    rings at one x make a flat annulus), joined by strips, and a fan to a
    centre point on each end (at the first and last x), then `transform`
    (place)."""
    vertices = []
    for x, r in profile:
        for k in range(sides):
            t = 2 * math.pi * k / sides
            vertices.append((x, r * math.cos(t), r * math.sin(t)))
    c0, c1 = len(vertices), len(vertices) + 1
    vertices += [(profile[0][0], 0.0, 0.0), (profile[-1][0], 0.0, 0.0)]
    return place(vertices, loft_faces(len(profile), sides, c0, c1), transform)


def place(vertices, faces, transform):
    """Maps the vertices; reverses the faces if the map turns the solid inside out."""
    vertices = [transform(v) for v in vertices]
    if signed_volume(vertices, faces) < 0:
        faces = [tuple(reversed(f)) for f in faces]
    return vertices, faces


def area_2d(poly):
    return 0.5 * sum(poly[k - 1][0] * poly[k][1] - poly[k][0] * poly[k - 1][1] for k in range(len(poly)))


def prism(layer, cap, depth):
    """Extrudes a 2D layer (points in the uv plane) along w from 0 to depth.
    cap: counter-clockwise triangles covering the layer's region; the side
    walls are put on the cap's boundary edges (those used by one triangle
    only), each directed with the solid on its left. Triangles only."""
    n = len(layer)
    vertices = [(u, v, 0.0) for u, v in layer] + [(u, v, depth) for u, v in layer]
    faces = []
    directed = set()
    for a, b, c in cap:
        faces.append((c, b, a))              # w = 0: facing -w
        faces.append((n + a, n + b, n + c))  # w = depth: facing +w
        directed.update({(a, b), (b, c), (c, a)})
    for a, b in sorted(directed):
        if (b, a) in directed:
            continue                         # inside the region
        faces.append((a, b, n + b))
        faces.append((a, n + b, n + a))
    return vertices, faces


def union_layer(polygons):
    """One layer from several simple counter-clockwise polygons that share
    points along common edges: their points merged, their ear-clipped
    triangles in the merged indices."""
    layer, index, cap = [], {}, []
    for poly in polygons:
        assert area_2d(poly) > 0, 'polygons must be counter-clockwise'
        ids = []
        for u, v in poly:
            key = (round(u, 9), round(v, 9))
            if key not in index:
                index[key] = len(layer)
                layer.append((u, v))
            ids.append(index[key])
        cap += [(ids[a], ids[b], ids[c]) for a, b, c in ear_clip(poly)]
    return layer, cap


def write_meshes(folder, meshes, maker):
    """Writes every (name, (vertices, faces), comment) of `meshes` into
    `folder` (made if missing) with write_checked_obj, and prints each."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    for name, (vertices, faces), comment in meshes:
        volume = write_checked_obj(folder / name, vertices, faces, comment, maker)
        print(f'{folder / name}: {len(vertices)} vertices, {len(faces)} triangles, volume {volume:.6g}')
