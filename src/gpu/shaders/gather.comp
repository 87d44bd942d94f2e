#version 450
// Phase 2 of a Jacobi iteration (src/sim/sweep_jacobi.cpp, gather): every
// vertex averages the goals of its clusters' slots, in the CPU's slot
// order, and with omega != 1 is pushed past that mean from the iterate
// before (Chebyshev). Pinned vertices and vertices in no cluster stay.
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 64) in;
#include "shape_match.glsl"

void main() {
  uint v = gl_GlobalInvocationID.x;
  if (v >= pc.vertexCount) return;
  uint first = rows[2u * v], end = rows[2u * v + 1u];
  vec3 x = loadPos(pc.posIn + v);
  if (byteOf(pinnedBytes[v >> 2], v) != 0u || first == end) {
    storePos(pc.posOut + v, x);
    return;
  }
  vec3 sum = vec3(0.0);
  for (uint k = first; k < end; ++k) {
    uint s = slotItems[k];
    sum += vec3(goals[3u * s], goals[3u * s + 1u], goals[3u * s + 2u]);
  }
  vec3 mean = sum * (1.0 / float(end - first));
  if (pc.omega != 1.0) {
    vec3 old = loadPos(pc.posOld + v);
    mean = (mean - old) * pc.omega + old;
  }
  storePos(pc.posOut + v, mean);
}
