#version 450
// Phase 1 of a Jacobi iteration (src/sim/sweep_jacobi.cpp, fitBlock): every
// valid cluster fits the positions of ring slot posIn (centroid, Apq,
// warm-started rotation) and writes its members' goals R q + c, one triple
// per member slot (compliant: MemberGoals). With pc.analyze set, it fits
// the sweeps' result instead and writes the stretch analysis
// (shape_match.hpp, analyzeStretch), and counts the clusters whose
// lambdaMax passes pc.above: a step with none brings back that count alone
// (vulkan_sweeper_record.cpp).
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 64) in;
#include "shape_match.glsl"
#include "fit_cluster.glsl"

// The analysis buffer's words, for the count after its 13 floats a cluster
// (zeroed by the step's command buffer before this dispatch).
layout(std430, binding = 14) buffer AnalysisCount { uint analysisWords[]; };

void main() {
  uint c = invocationIndex();
  if (c >= pc.clusterCount || byteOf(validBytes[c >> 2], c) == 0u) return;
  ClusterFit fit = fitCluster(c, pc.posIn, pc.analyze == 0u && pc.held != 0u);
  uint begin = offsets[c], end = offsets[c + 1u];
  vec3 center = fit.center;
  mat3 apq = fit.apq;
  vec4 rot = fit.rot;
  mat3 rm = quatMatrix(rot);
  if (pc.analyze == 0u) {
    for (uint s = begin; s < end; ++s) {
      vec3 g = memberGoal(fit, rm, s);
      goals[3u * s] = g.x;
      goals[3u * s + 1u] = g.y;
      goals[3u * s + 2u] = g.z;
    }
    return;
  }
  mat3 inv;
  for (int j = 0; j < 3; ++j)
    inv[j] = vec3(invAqq[9u * c + 3u * j], invAqq[9u * c + 3u * j + 1u], invAqq[9u * c + 3u * j + 2u]);
  mat3 rtf = transpose(rm) * (apq * inv);
  vec3 normal;
  vec3 values = symmetricEigen(rtf, normal);
  // lambdaMax first, for every cluster, then the rest, twelve a cluster.
  analysis[c] = values.x;
  if (values.x > pc.above) atomicAdd(analysisWords[13u * pc.clusterCount], 1u);
  uint at = pc.clusterCount + 12u * c;
  analysis[at] = normal.x;
  analysis[at + 1u] = normal.y;
  analysis[at + 2u] = normal.z;
  analysis[at + 3u] = rtf[0][0];
  analysis[at + 4u] = rtf[1][1];
  analysis[at + 5u] = rtf[2][2];
  analysis[at + 6u] = 0.5 * (rtf[1][0] + rtf[0][1]);
  analysis[at + 7u] = 0.5 * (rtf[2][0] + rtf[0][2]);
  analysis[at + 8u] = 0.5 * (rtf[2][1] + rtf[1][2]);
  analysis[at + 9u] = center.x;
  analysis[at + 10u] = center.y;
  analysis[at + 11u] = center.z;
}
