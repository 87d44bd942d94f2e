#version 450
// Phase 2 of a Jacobi iteration (src/sim/sweep_jacobi.cpp, gather): every
// vertex averages the goals of its clusters' slots, in the CPU's slot
// order, and with omega != 1 is pushed past that mean from the iterate
// before (Chebyshev); compliant, it takes the compliant step. Pinned
// vertices and vertices in no cluster stay.
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 64) in;
#include "shape_match.glsl"

vec3 goalOf(uint s) { return vec3(goals[3u * s], goals[3u * s + 1u], goals[3u * s + 2u]); }

vec3 meanGoal(uint first, uint end) {
  vec3 sum = vec3(0.0);
  for (uint k = first; k < end; ++k) sum += goalOf(slotItems[k]);
  return sum * (1.0 / float(end - first));
}

// The compliant step (sweep_jacobi.cpp, CompliantGather::step): every
// cluster of the vertex proposes dx = -(x - g + b L) h r / (1 + h b),
// b = beta n; the vertex moves by their mean, each slot's L by its dx over
// n (pushed on from the ring before with omega, as the positions are).
vec3 compliantStep(vec3 x, uint first, uint end) {
  float count = float(end - first);
  float share = 1.0 / count;
  vec3 sum = vec3(0.0);
  for (uint k = first; k < end; ++k) {
    uint s = slotItems[k];
    float b = min(beta[memberCluster[s]] * count, 1e30);
    vec3 l = loadLambda(pc.lamIn + s);
    float h = gain[s];
    vec3 dx = ((x - goalOf(s)) + l * b) * (-h * pc.relaxation / (1.0 + h * b));
    vec3 next = l + dx * share;
    if (pc.omega == 1.0) {
      storeLambda(pc.lamOut + s, next);
    } else {
      vec3 old = loadLambda(pc.lamOld + s);
      storeLambda(pc.lamOut + s, (next - old) * pc.omega + old);
    }
    sum += dx;
  }
  return x + sum * share;
}

void main() {
  uint v = invocationIndex();
  if (v >= pc.vertexCount) return;
  uint first = rows[2u * v], end = rows[2u * v + 1u];
  vec3 x = loadPos(pc.posIn + v);
  if (byteOf(pinnedBytes[v >> 2], v) != 0u || first == end) {
    storePos(pc.posOut + v, x);
    return;
  }
  vec3 mean = pc.compliant != 0u ? compliantStep(x, first, end) : meanGoal(first, end);
  if (pc.omega != 1.0) {
    vec3 old = loadPos(pc.posOld + v);
    mean = (mean - old) * pc.omega + old;
  }
  storePos(pc.posOut + v, mean);
}
