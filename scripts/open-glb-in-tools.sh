#!/usr/bin/env bash
# Opens csmfrac's GLB output in the tools users take it to, Blender and
# three.js, and checks that each sees what the file holds: the same pieces
# (named piece_<id>, with their piece_id), the same triangles per piece as
# the OBJ of the same frame, UVs, normals and both materials.
#
#   scripts/open-glb-in-tools.sh [BUILD_DIR]      (default: build)
#
# Not part of `make test`: Blender (Debian package `blender`, about 300 MB)
# and three.js (npm package `three`, fetched into ~/.cache/csmfrac-three)
# are too big, or come from outside Debian. The scene is
# scenes/textured_bar.json, whose input OBJ has a UV atlas. With Blender,
# a Cycles picture of the last frame with a checker texture on its UVs is
# written to OUT/blender.png. A tool that is not installed is skipped with a
# line saying so; the script fails if a tool that ran disagrees.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${OUT:-/tmp/csmfrac-open-glb}
rm -rf "$out" && mkdir -p "$out"
"$build/csmfrac" run scenes/textured_bar.json --out "$out/run" --quiet
frames=("$out"/run/frames/surface_00010.glb "$out"/run/frames/surface_00240.glb)
for f in "${frames[@]}"; do test -f "$f" || { echo "open-glb-in-tools: $f was not written" >&2; exit 1; }; done

results=()
if command -v blender > /dev/null; then
  blender -b --factory-startup --python scripts/tools/blender_glb_check.py -- --render "$out/blender.png" \
    "${frames[@]}" > "$out/blender.log" 2>&1 || true
  grep '^RESULT ' "$out/blender.log" | sed 's/^RESULT //' > "$out/blender.json" || {
    echo "open-glb-in-tools: Blender failed; see $out/blender.log" >&2; exit 1; }
  results+=(blender)
else
  echo "open-glb-in-tools: blender is not installed (apt-get install blender): skipped"
fi
if command -v node > /dev/null; then
  cache=${CSMFRAC_THREE_CACHE:-$HOME/.cache/csmfrac-three}
  if [ ! -d "$cache/node_modules/three" ]; then
    mkdir -p "$cache" && npm install --prefix "$cache" --no-audit --no-fund three > "$out/npm.log" 2>&1 || {
      echo "open-glb-in-tools: npm could not install three (see $out/npm.log): three.js skipped"; }
  fi
  if [ -d "$cache/node_modules/three" ]; then
    cp scripts/tools/threejs_glb_check.mjs "$cache/"
    node "$cache/threejs_glb_check.mjs" "${frames[@]}" | grep '^RESULT ' | sed 's/^RESULT //' > "$out/threejs.json"
    results+=(threejs)
  fi
else
  echo "open-glb-in-tools: node is not installed: three.js skipped"
fi
python3 scripts/tools/compare_glb_tools.py "$out" "${results[@]}"
