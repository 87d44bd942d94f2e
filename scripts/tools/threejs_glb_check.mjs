// Loads csmfrac GLB frames with three.js's GLTFLoader in Node (run by
// scripts/open-glb-in-tools.sh, which installs the `three` package from npm
// into a cache folder first):  node threejs_glb_check.mjs FILE.glb...
// Prints one line "RESULT {json}": per file, each mesh three.js made (one per
// glTF primitive, under a group per node), its triangles, whether it has
// normals and UVs (and a sample of them), its material, and the node's
// piece_id from extras.
import { readFileSync } from 'node:fs';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
const out = {};
for (const path of process.argv.slice(2)) {
  const bytes = readFileSync(path);
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  const gltf = await new Promise((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
  const pieces = [];
  gltf.scene.traverse((o) => {
    if (!o.isMesh) return;
    const g = o.geometry;
    // A node with one primitive is the mesh itself; with more, a group of meshes.
    const node = o.userData.piece_id !== undefined ? o : o.parent;
    // three.js keeps glTF's UVs (v down from the image's top): the first 400.
    const uvSample = [];
    for (let k = 0; g.attributes.uv && k < Math.min(400, g.attributes.uv.count); ++k)
      uvSample.push([g.attributes.uv.getX(k), g.attributes.uv.getY(k)]);
    pieces.push({ name: o.name, node: node.name, triangles: g.index.count / 3, vertices: g.attributes.position.count,
                  uv: !!g.attributes.uv, normal: !!g.attributes.normal, material: o.material.name,
                  piece_id: node.userData.piece_id, uv_sample: uvSample });
  });
  out[path] = pieces;
}
console.log('RESULT ' + JSON.stringify(out));
