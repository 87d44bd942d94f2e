"""Checks what Blender and three.js made of csmfrac GLB frames against the
OBJ of the same frame (scripts/open-glb-in-tools.sh):
    compare_glb_tools.py OUT_DIR [blender] [threejs]
Per file and tool: the same piece ids, the same triangles per piece, UVs and
normals on every piece, and only the "surface" and "fracture" materials."""
import json
import re
import sys
from collections import Counter
from pathlib import Path


def obj_pieces(path):
    """Triangles per piece id of a csmfrac surface OBJ, and whether it has UVs."""
    triangles, piece, has_uv = Counter(), None, False
    for line in Path(path).read_text().splitlines():
        if line.startswith("o piece_"):
            piece = int(line[8:])
        elif line.startswith("vt "):
            has_uv = True
        elif line.startswith("f "):
            triangles[piece] += 1
    return triangles, has_uv


def blender_pieces(entry):
    triangles, problems = Counter(), []
    for o in entry["objects"]:
        pid = int(re.fullmatch(r"piece_(\d+)", o["name"]).group(1))
        triangles[pid] += o["polygons"]
        if o["piece_id"] != pid:
            problems.append(f"{o['name']}: piece_id {o['piece_id']}")
        if not o["uv_layers"]:
            problems.append(f"{o['name']}: no UV layer")
        if not set(o["materials"]) <= {"surface", "fracture"}:
            problems.append(f"{o['name']}: materials {o['materials']}")
    if entry["status"] != ["FINISHED"]:
        problems.append(f"import status {entry['status']}")
    return triangles, problems


def threejs_pieces(meshes):
    triangles, problems = Counter(), []
    for m in meshes:
        pid = m["piece_id"]
        if m["node"] != f"piece_{pid}":
            problems.append(f"{m['name']}: in node {m['node']}, piece_id {pid}")
        triangles[pid] += m["triangles"]
        if not (m["uv"] and m["normal"]):
            problems.append(f"{m['name']}: uv {m['uv']}, normal {m['normal']}")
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
            expected, has_uv = obj_pieces(Path(glb).with_suffix(".obj"))
            got, problems = (blender_pieces if tool == "blender" else threejs_pieces)(entry)
            if not has_uv:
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
