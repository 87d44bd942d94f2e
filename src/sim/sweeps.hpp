// The two sweep kinds over all clusters (the "iterations" of thesis §4.2).
#pragma once

#include <vector>

#include "core/mat3.hpp"
#include "csmfrac/clusters.hpp"

namespace csmfrac {

struct SweepParams {
  int iterations = 1;
  // Caps on rotation updates per cluster fit: warm (from the cluster's last
  // rotation; the Newton-scaled update converges in two or three) and cold
  // (a cluster fitted for the first time).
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
// `scratch` holds every member slot's goal between the phases.
struct JacobiScratch {
  std::vector<Vec3f> goal;  // per member slot: R q + c of its cluster
  std::vector<Vec3f> next;
};
void sweepJacobi(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                 const SweepParams& params, JacobiScratch& scratch);

}  // namespace csmfrac
