// The two sweep kinds over all clusters (the "iterations" of thesis §4.2).
#pragma once

#include <vector>

#include "core/mat3.hpp"
#include "csmfrac/clusters.hpp"

namespace csmfrac {

struct SweepParams {
  int iterations = 1;
  // Cap on Müller updates per cluster fit. The first sweep of a step sees the
  // whole rotation the object made since the last step, and the update is
  // only linearly convergent (error x lambda_max(S)/tr(S), >= 1/3, per
  // update), so that sweep iterates to convergence up to the cold cap; a
  // 2-update cap there dragged the shape back toward last step's rotation
  // and stopped free spins within a second. Later sweeps see small changes
  // and use the warm cap.
  int warmRotationIterations = 2;
  int coldRotationIterations = 30;
  int threads = 1;
  bool analyze = true;  // stretch analysis on the last sweep
};

// Gauss-Seidel style (thesis CPU, §4.2): clusters in index order, each reads
// the latest working positions and writes its goals back. `pinned[v]` != 0
// keeps vertex v where it is (fixed and scripted handles).
void sweepGaussSeidel(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                      const SweepParams& params);

// Jacobi (thesis §6.1, eq. 6.1): every cluster reads the same positions;
// every vertex then gathers its clusters' goals in slot order and averages
// them. No atomics, so results are bit-identical for any thread count.
// `scratch` holds per-cluster rotations and centroids between the phases.
struct JacobiScratch {
  std::vector<Mat3f> rotation;
  std::vector<Vec3f> centroid;
  std::vector<Vec3f> next;
};
void sweepJacobi(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                 const SweepParams& params, JacobiScratch& scratch);

}  // namespace csmfrac
