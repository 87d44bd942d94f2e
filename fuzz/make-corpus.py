#!/usr/bin/env python3
"""Writes the seed corpora fuzz/corpus/<target>/ and the hand-made part of
the regression corpora fuzz/regressions/<target>/ (the inputs behind the
rows of docs/reliability.md's tables). Inputs the fuzzer found are added
to fuzz/regressions/ by hand, under names that say what they broke; this
script leaves them alone and only (re)writes its own files.

Seeds are small on purpose: libFuzzer mutates the smallest inputs that reach
a path fastest, and the replay test reads them all in `make test`.
Usage: fuzz/make-corpus.py   (from anywhere; writes next to itself)"""
import struct
from pathlib import Path

FUZZ = Path(__file__).resolve().parent
ROOT = FUZZ.parent

CUBE = [(c & 1, (c >> 1) & 1, (c >> 2) & 1) for c in range(8)]
QUADS = [(0, 4, 6, 2), (1, 3, 7, 5), (0, 1, 5, 4), (2, 6, 7, 3), (0, 2, 3, 1), (4, 5, 7, 6)]
TRIS = [t for q in QUADS for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]


def write(kind, target, name, data):
    path = FUZZ / kind / target / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data if isinstance(data, bytes) else data.encode())


# ---- OBJ -------------------------------------------------------------------

def obj_cube(face=lambda q: ' '.join(str(v + 1) for v in q)):
    return ''.join('v %d %d %d\n' % p for p in CUBE) + ''.join('f %s\n' % face(q) for q in QUADS)


def obj():
    seed = lambda name, data: write('corpus', 'obj', name, data)
    seed('cube_quads.obj', obj_cube())
    seed('cube_normals_uvs.obj', '# v/vt/vn corners\n' + obj_cube(lambda q: ' '.join('%d/1/%d' % (v + 1, v + 1) for v in q)))
    seed('cube_negative.obj', ''.join('v %d %d %d\n' % p for p in CUBE) + 'vn 0 0 1\nvt 0 0\ng cube\nusemtl m\ns off\n' +
         ''.join('f %s\n' % ' '.join('%d//1' % (v - 8) for v in q) for q in QUADS))
    seed('cube_bom_crlf.obj', '\ufeff' + obj_cube().replace('\n', '\r\n'))
    seed('faces_first.obj', 'f 1 2 3\nf 1 3 4\nv 0 0 0\nv 1 0 0\nv 0 1 0 1\nv 0 0 1\n')
    for name in ['data/stress/heldout3/tapered_bar.obj', 'data/stress/heldout/l_bracket.obj']:
        seed(Path(name).name, (ROOT / name).read_bytes())
    seed('empty.obj', '')
    seed('index_zero.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n')
    seed('two_values.obj', 'v 1 2\n')
    seed('nan.obj', 'v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n')
    seed('malformed_corner.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2x 3\n')
    reg = lambda name, data: write('regressions', 'obj', name, data)
    # Was "vertex index 0 out of range" (the index wrapped to 32 bits).
    reg('index_2pow32.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967296\n')
    reg('index_int64_min.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -9223372036854775808\n')
    reg('control_bytes.obj', 'v 0 0 0\x1b[31m\nf 1 2 3\n')


# ---- STL -------------------------------------------------------------------

def stl_ascii(normal='0 0 1'):
    text = 'solid cube\n'
    for t in TRIS:
        text += ' facet normal %s\n  outer loop\n' % normal
        text += ''.join('   vertex %d %d %d\n' % CUBE[v] for v in t)
        text += '  endloop\n endfacet\n'
    return text + 'endsolid cube\n'


def stl_binary(header=b'binary cube', tris=TRIS, count=None):
    data = header.ljust(80, b' ') + struct.pack('<I', len(tris) if count is None else count)
    for t in tris:
        data += struct.pack('<3f', 0, 0, 1) + b''.join(struct.pack('<3f', *CUBE[v]) for v in t) + b'\0\0'
    return data


def stl():
    seed = lambda name, data: write('corpus', 'stl', name, data)
    seed('cube_ascii.stl', stl_ascii())
    seed('cube_ascii_upper_nan_normal.stl', stl_ascii('-1.#IND00e+000 nan NaN').upper())
    seed('cube_binary.stl', stl_binary())
    seed('cube_binary_solid_header.stl', stl_binary(b'solid but binary'))
    seed('degenerate_facet.stl', 'solid d\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0 0 0\n'
         'vertex 1 0 0\nendloop\nendfacet\nendsolid\n')
    seed('truncated_binary.stl', stl_binary()[:200])
    seed('empty.stl', '')
    seed('missing_endsolid.stl', stl_ascii()[:-14])
    reg = lambda name, data: write('regressions', 'stl', name, data)
    # Text after "facet" and "outer" used to be accepted.
    reg('facet_text.stl', 'solid t\nfacet normal 0 0 1 extra\nouter loop\nvertex 0 0 0\nendloop\nendfacet\nendsolid\n')
    reg('outer_text.stl', 'solid t\nfacet normal 0 0 1\nouter space\n')
    reg('binary_count_max.stl', stl_binary(tris=TRIS[:1], count=0xffffffff))
    reg('binary_infinite.stl', stl_binary(tris=[])[:80] + struct.pack('<I', 1) + struct.pack('<3f', 0, 0, 1) +
        struct.pack('<9f', float('inf'), 0, 0, 1, 0, 0, 0, 1, 0) + b'\0\0')


# ---- PLY -------------------------------------------------------------------

def ply_ascii(extra_header='', face_type='uchar int', faces=QUADS):
    head = ('ply\nformat ascii 1.0\ncomment seed\nelement vertex 8\nproperty float x\nproperty float y\n'
            'property float z\n%selement face %d\nproperty list %s vertex_indices\nend_header\n'
            % (extra_header, len(faces), face_type))
    return head + ''.join('%d %d %d\n' % p for p in CUBE) + ''.join(
        '%d %s\n' % (len(f), ' '.join(map(str, f))) for f in faces)


def ply_binary(order):
    fmt = '<' if order == 'little' else '>'
    data = ('ply\nformat binary_%s_endian 1.0\nelement vertex 8\nproperty double x\nproperty double y\n'
            'property double z\nproperty uchar red\nelement face 12\nproperty list uchar uint vertex_indices\n'
            'element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n' % order).encode()
    data += b''.join(struct.pack(fmt + '3dB', *p, 200) for p in CUBE)
    data += b''.join(struct.pack(fmt + 'B3I', 3, *t) for t in TRIS)
    return data + struct.pack(fmt + '2i', 0, 1)


def ply():
    seed = lambda name, data: write('corpus', 'ply', name, data)
    seed('cube_ascii.ply', ply_ascii())
    seed('cube_ascii_crlf.ply', ply_ascii().replace('\n', '\r\n'))
    seed('cube_ascii_vertex_index.ply', ply_ascii(face_type='int uint').replace('vertex_indices', 'vertex_index'))
    seed('cube_binary_le.ply', ply_binary('little'))
    seed('cube_binary_be.ply', ply_binary('big'))
    seed('no_z.ply', 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nend_header\n')
    seed('no_end_header.ply', 'ply\nformat ascii 1.0\nelement vertex 3\n')
    seed('truncated.ply', ply_ascii()[:-20])
    seed('empty.ply', '')
    reg = lambda name, data: write('regressions', 'ply', name, data)
    # "format ascii 9.9" used to be accepted.
    reg('version_9_9.ply', ply_ascii().replace('ascii 1.0', 'ascii 9.9'))
    reg('count_beyond_body.ply', ply_ascii().replace('element vertex 8', 'element vertex 4294967295'))
    reg('element_without_properties.ply', 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n'
        'property float y\nproperty float z\nelement junk 4000000000\nend_header\n' + '\0' * 36)
    reg('list_length_huge.ply', ply_ascii(faces=[(0, 1, 2)]).replace('\n3 0 1 2\n', '\n4294967295 0 1 2\n'))


# ---- TetGen ----------------------------------------------------------------

def grid_tets(nx, ny, nz):
    """Points and 0-based tets of a box of nx*ny*nz cubes, six tets each."""
    points = [(x, y, z) for z in range(nz + 1) for y in range(ny + 1) for x in range(nx + 1)]
    at = lambda x, y, z: x + (nx + 1) * (y + (ny + 1) * z)
    tets = []
    for z in range(nz):
        for y in range(ny):
            for x in range(nx):
                c = [at(x + (i & 1), y + ((i >> 1) & 1), z + (i >> 2)) for i in range(8)]
                for a, b in [(1, 3), (3, 2), (2, 6), (6, 4), (4, 5), (5, 1)]:
                    tets.append((c[0], c[a], c[b], c[7]))
    return points, tets


def tetgen_pair(points, tets, first=0, node_extra='', ele_extra='', node_head=None, ele_head=None):
    node = node_head or '%d 3 %d %d\n' % (len(points), len(node_extra.split()), 0)
    node += ''.join('%d %g %g %g%s\n' % ((i + first,) + tuple(p) + ((' ' + node_extra) if node_extra else '',))
                    for i, p in enumerate(points))
    ele = ele_head or '%d 4 %d\n' % (len(tets), len(ele_extra.split()))
    ele += ''.join('%d %s%s\n' % (i + first, ' '.join(str(v + first) for v in t), (' ' + ele_extra) if ele_extra else '')
                   for i, t in enumerate(tets))
    return node + '@@ele\n' + ele


TET = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]


def tetgen():
    seed = lambda name, data: write('corpus', 'tetgen', name, data)
    seed('single_tet', tetgen_pair(TET, [(0, 1, 2, 3)]))
    seed('single_tet_one_based_attributes', tetgen_pair(TET, [(0, 1, 2, 3)], first=1, node_extra='0.5 7',
                                                          ele_extra='2', node_head='4 3 1 1\n'))
    seed('grid_2x1x1', tetgen_pair(*grid_tets(2, 1, 1)))
    seed('inverted_tet', tetgen_pair(TET, [(0, 2, 1, 3)]))
    seed('comments_and_defaults', '# header with defaults\n4\n0 0 0 0 # a comment\n1 1 0 0\n2 0 1 0\n3 0 0 1\n'
         '@@ele\n1\n0 0 1 2 3\n')
    seed('second_order', tetgen_pair(TET + [(0.5, 0, 0), (0.5, 0.5, 0), (0, 0.5, 0), (0, 0, 0.5), (0, 0.5, 0.5),
                                           (0.5, 0, 0.5)], [(0, 1, 2, 3)], ele_head='1 10 0\n').replace(
        '0 0 1 2 3\n', '0 0 1 2 3 4 5 6 7 8 9\n'))
    seed('grid_1x1x2_one_based', tetgen_pair(*grid_tets(1, 1, 2), first=1))
    seed('degenerate', tetgen_pair([(0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0)], [(0, 1, 2, 3)]))
    seed('duplicate_tet', tetgen_pair(TET, [(0, 1, 2, 3), (3, 2, 1, 0)]))
    seed('vertex_out_of_range', tetgen_pair(TET, [(0, 1, 2, 4)]))
    seed('no_ele', tetgen_pair(TET, [])[:-len('@@ele\n0 4 0\n')])
    reg = lambda name, data: write('regressions', 'tetgen', name, data)
    # A coordinate beyond float range was "tet 0 is degenerate (volume -inf)".
    reg('coordinate_1e39', tetgen_pair([(1e39, 0, 0)] + TET[1:], [(0, 1, 2, 3)]))
    # Any value in the .ele index column used to be accepted.
    reg('ele_index_column', tetgen_pair(TET, [(0, 1, 2, 3)]).replace('\n0 0 1 2 3', '\n7 0 1 2 3'))
    reg('counts_huge', '4294967295 3 1000000 1\n@@ele\n4294967295 10 1000000\n')
    reg('attributes_overflow', '1 3 9223372036854775807 1\n0 0 0 0\n@@ele\n')


# ---- Gmsh ------------------------------------------------------------------

MSH22 = ('$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n3 1 "solid"\n$EndPhysicalNames\n'
         '$Nodes\n5\n40 0 0 1\n10 0 0 0\n20 1 0 0\n30 0 1 0\n99 1 1 1\n$EndNodes\n'
         '$Elements\n4\n1 15 2 0 10 10\n2 2 2 0 1 10 20 30\n3 4 2 1 1 10 20 30 40\n4 4 3 1 1 7 20 30 40 99\n'
         '$EndElements\n')
MSH41 = ('$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n0 0 0 1\n1 0 0 0 1 1 1 0 0\n$EndEntities\n'
         '$Nodes\n2 5 10 99\n2 1 1 2\n10\n20\n0 0 0 0.0 0.0\n1 0 0 1.0 0.0\n3 1 0 3\n30\n40\n99\n0 1 0\n0 0 1\n'
         '1 1 1\n$EndNodes\n$Elements\n2 3 1 3\n2 1 2 1\n1 10 20 30\n3 1 4 2\n2 10 20 30 40\n3 20 30 40 99\n'
         '$EndElements\n')


def gmsh():
    seed = lambda name, data: write('corpus', 'gmsh', name, data)
    seed('two_tets_22.msh', MSH22)
    seed('two_tets_22_crlf.msh', MSH22.replace('\n', '\r\n'))
    seed('two_tets_41.msh', MSH41)
    seed('tet10_22.msh', '$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n10\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n'
         '5 0.5 0 0\n6 0.5 0.5 0\n7 0 0.5 0\n8 0 0 0.5\n9 0 0.5 0.5\n10 0.5 0 0.5\n$EndNodes\n'
         '$Elements\n1\n1 11 0 1 2 3 4 5 6 7 8 9 10\n$EndElements\n')
    seed('binary.msh', '$MeshFormat\n4.1 1 8\n\x01\x00\x00\x00\n$EndMeshFormat\n')
    seed('version_4_0.msh', MSH41.replace('4.1 0 8', '4.0 0 8'))
    seed('elements_before_nodes.msh', '$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Elements\n0\n$EndElements\n')
    seed('unterminated.msh', MSH22[:MSH22.index('$EndPhysicalNames')])
    seed('empty.msh', '')
    reg = lambda name, data: write('regressions', 'gmsh', name, data)
    # A negative entity dimension was "expected 18446744073709551614 values".
    reg('entity_dimension_negative.msh', MSH41.replace('\n2 1 1 2\n', '\n-2 1 1 2\n'))
    reg('coordinate_1e39.msh', MSH22.replace('40 0 0 1', '40 0 0 1e39'))
    reg('duplicate_node_tag.msh', MSH22.replace('99 1 1 1', '10 1 1 1'))
    reg('block_counts_over_total.msh', MSH41.replace('$Nodes\n2 5 10 99', '$Nodes\n2 4 10 99'))


# ---- scenes and overrides --------------------------------------------------

def scene():
    seed = lambda name, data: write('corpus', 'scene', name, data)
    for name in ['scenes/cube_pull.json', 'scenes/single_tet.json', 'scenes/stress/cantilever_force.json',
                 'scenes/stress/twisted_bar.json', 'scenes/stress/bar_tetgen_coarse.json']:
        seed(Path(name).name, (ROOT / name).read_bytes())
    seed('minimal.json', '{"mesh": {"generator": "single_tet"}}')
    seed('grid_box_morton.json', '{"mesh": {"generator": "grid_box", "origin": [1, 2, 3], "size": [4, 5, 6], '
         '"cells": [7, 8, 9], "reorder": "morton"}, "solver": {"sweep": "gauss_seidel_colored", "threads": 2}}')
    seed('surface_file.json', '{"mesh": {"file": "bunny.obj", "switches": "pq1.2a0.01", "tetgen_seconds": 5, '
         '"tetgen_memory_mb": 256}, "fracture": {"mode": "multi", "run": false, "recoil": 0.5}}')
    seed('sphere_ids.json', '{"mesh": {"generator": "grid_box"}, "handles": [{"type": "fixed", "select": '
         '{"sphere": {"center": [0, 0, 0], "radius": 0.5}}}, {"type": "scripted", "select": {"ids": [1, 2]}, '
         '"axis": [0, 1, 0], "pivot": [0, 0, 0], "keyframes": [{"t": 0, "offset": [0, 0, 0], "angle": 90}]}]}')
    seed('duplicate_key.json', '{"mesh": {"generator": "single_tet"}, "frames": 1, "frames": 2}')
    seed('syntax_error.json', '{"mesh": {"generator": "single_tet"},\n  "frames": 1,\n}')
    seed('not_object.json', '[1, 2, 3]')
    seed('empty.json', '  \n')
    reg = lambda name, data: write('regressions', 'scene', name, data)
    # Each of these once gave a message of two lines, a raw ESC or one cut
    # short at the NUL (docs/reliability.md, "Messages").
    reg('newline_in_key.json', '{"mesh": {"generator": "single_tet"}, "bad\\nkey": 1}')
    reg('escape_in_name.json', '{"mesh": {"generator": "single_tet"}, "name": "x\\u001b[31m\\r"}')
    reg('nul_in_key.json', '{"mesh": {"generator": "single_tet"}, "x\\u0000tail": 1}')
    reg('number_overflow.json', '{"mesh": {"generator": "single_tet"}, "frames": 1e400}')
    reg('deep_nesting.json', '{"mesh": {"generator": "single_tet"}, "description": ' + '[' * 3000 + ']' * 3000 + '}')
    reg('switches_control_bytes.json', '{"mesh": {"generator": "tetgen_box", "switches": "pq1.4\\u0007\\u007f"}}')
    reg('invalid_utf8.json', b'{"mesh": {"generator": "single_tet"}, "name": "\xff\xfe"}')


def overrides():
    seed = lambda name, data: write('corpus', 'overrides', name, data)
    seed('material', 'material.alpha=0.5\nmaterial.iterations=20\n')
    seed('words_and_json', 'solver.sweep=jacobi\nsolver.gravity=[0, 0, -1]\nfracture.enabled=false\n')
    seed('array_index', 'handles.1.keyframes.0.t=0.5\nhandles.2.force.0=3\n')
    seed('new_key', 'output.dir=out/x\nmesh.reorder="morton"\n')
    seed('replace_section', 'handles=[]\nmesh={"generator": "single_tet"}\n')
    seed('out_of_range', 'handles.9.name=x\n')
    seed('no_equals', 'material.alpha\n')
    seed('empty_segment', 'material..alpha=1\n')
    reg = lambda name, data: write('regressions', 'overrides', name, data)
    reg('newline_value', 'name=a\\nb\n')
    reg('control_bytes', 'name=x\x1b[31m\r\x7f\nsolver.sweep=\x01\n')
    reg('invalid_utf8', b'solver.sweep=\xff\xfe\n')
    reg('index_into_number', 'frames.0=1\nmaterial.alpha.x=1\n')
    reg('index_huge', 'handles.18446744073709551616.name=x\n')


if __name__ == '__main__':
    for make in (obj, stl, ply, tetgen, gmsh, scene, overrides):
        make()
