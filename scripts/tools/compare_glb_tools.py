"""Checks what Blender and three.js made of csmfrac GLB frames against the
OBJ of the same frame (scripts/open-glb-in-tools.sh):
    compare_glb_tools.py OUT_DIR [blender] [threejs]
Per file and tool: the same piece ids, the same triangles per piece, UVs and
normals on every piece, UVs the way up the OBJ has them (each sampled UV is
one of the OBJ's vt, after the tool's own convention: Blender's v runs up
as OBJ's does, three.js keeps glTF's, which runs down), and only the
"surface" and "fracture" materials."""
import json
import re
import sys
from collections import Counter
from pathlib import Path


def key(u, v):
    return (round(u * 1e4), round(v * 1e4))


def obj_pieces(path):
    """Triangles per piece id of a csmfrac surface OBJ, and its UVs (rounded)."""
    triangles, piece, uvs = Counter(), None, set()
    for line in Path(path).read_text().splitlines():
        if line.startswith("o piece_"):
            piece = int(line[8:])
        elif line.startswith("vt "):
            u, v = map(float, line.split()[1:3])
            uvs.add(key(u, v))
        elif line.startswith("f "):
            triangles[piece] += 1
    return triangles, uvs


def foreign_uvs(sample, uvs, flip):
    """How many of a tool's sampled UVs are no vt of the OBJ (within 1e-4)."""
    missing = 0
    for u, v in sample:
        v = 1.0 - v if flip else v
        if not any((key(u, v)[0] + du, key(u, v)[1] + dv) in uvs for du in (-1, 0, 1) for dv in (-1, 0, 1)):
            missing += 1
    return missing


def blender_pieces(entry, uvs):
    triangles, problems = Counter(), []
    for o in entry["objects"]:
        pid = int(re.fullmatch(r"piece_(\d+)", o["name"]).group(1))
        triangles[pid] += o["polygons"]
        if o["piece_id"] != pid:
            problems.append(f"{o['name']}: piece_id {o['piece_id']}")
        if not o["uv_layers"]:
            problems.append(f"{o['name']}: no UV layer")
        if missing := foreign_uvs(o["uv_sample"], uvs, flip=False):
            problems.append(f"{o['name']}: {missing} of {len(o['uv_sample'])} UVs are not the OBJ's")
        if not set(o["materials"]) <= {"surface", "fracture"}:
            problems.append(f"{o['name']}: materials {o['materials']}")
    if entry["status"] != ["FINISHED"]:
        problems.append(f"import status {entry['status']}")
    return triangles, problems


def threejs_pieces(meshes, uvs):
    triangles, problems = Counter(), []
    for m in meshes:
        pid = m["piece_id"]
        if m["node"] != f"piece_{pid}":
            problems.append(f"{m['name']}: in node {m['node']}, piece_id {pid}")
        triangles[pid] += m["triangles"]
        if not (m["uv"] and m["normal"]):
            problems.append(f"{m['name']}: uv {m['uv']}, normal {m['normal']}")
        if missing := foreign_uvs(m["uv_sample"], uvs, flip=True):
            problems.append(f"{m['name']}: {missing} of {len(m['uv_sample'])} UVs are not the OBJ's")
        if m["material"] not in ("surface", "fracture"):
            problems.append(f"{m['name']}: material {m['material']}")
    return triangles, problems


def main():
    out, tools = Path(sys.argv[1]), sys.argv[2:]
    failed = False
    for tool in tools:
        data = json.loads((out / f"{tool}.json").read_text())
        for glb, entry in data.items():
            if glb == "render":
                continue
            expected, uvs = obj_pieces(Path(glb).with_suffix(".obj"))
            got, problems = (blender_pieces if tool == "blender" else threejs_pieces)(entry, uvs)
            if not uvs:
                problems.append("the OBJ of this frame has no vt lines")
            if got != expected:
                problems.append(f"triangles per piece {dict(got)}, the OBJ has {dict(expected)}")
            name = Path(glb).name
            pieces = ", ".join(f"piece_{k}: {v}" for k, v in sorted(got.items()))
            print(f"{tool:8} {name}: {'ok' if not problems else 'FAILED'} ({len(got)} pieces; {pieces} triangles)")
            for p in problems:
                print(f"    {p}")
            failed |= bool(problems)
    if not tools:
        print("open-glb-in-tools: neither tool ran")
    sys.exit(1 if failed else 0)


main()
