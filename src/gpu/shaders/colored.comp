#version 450
// One colour of a coloured Gauss-Seidel iteration
// (src/sim/sweep_colored.cpp): the clusters groupClusters[groupFirst ..
// groupFirst + groupCount) share no vertex, so each fits the current
// positions (ring slot posIn, read and written in place) and moves its
// unpinned members onto its goals R q + c, side by side. With pc.serial
// set, one invocation runs them one after another instead (the clusters
// that found no free colour, which may share vertices).
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 64) in;
#include "shape_match.glsl"
#include "fit_cluster.glsl"

// Compliant (writeGoalsCompliant): each free member moves
// dx = (x - g + beta L) * step towards its goal, and L += dx.
void matchAndMove(uint c) {
  if (byteOf(validBytes[c >> 2], c) == 0u) return;
  ClusterFit fit = fitCluster(c, pc.posIn, pc.held != 0u);
  mat3 rm = quatMatrix(fit.rot);
  for (uint s = offsets[c]; s < offsets[c + 1u]; ++s) {
    uint v = memberVertex[s];
    if (byteOf(pinnedBytes[v >> 2], v) != 0u) continue;
    vec3 g = memberGoal(fit, rm, s);
    if (pc.compliant == 0u) {
      storePos(pc.posIn + v, g);
      continue;
    }
    vec3 x = loadPos(pc.posIn + v), l = loadLambda(s);
    vec3 dx = ((x - g) + l * beta[c]) * slotStep[s];
    storePos(pc.posIn + v, x + dx);
    storeLambda(s, l + dx);
  }
}

void main() {
  uint i = invocationIndex();
  if (pc.serial != 0u) {
    if (i == 0u)
      for (uint k = 0u; k < pc.groupCount; ++k) matchAndMove(groupClusters[pc.groupFirst + k]);
    return;
  }
  if (i < pc.groupCount) matchAndMove(groupClusters[pc.groupFirst + i]);
}
