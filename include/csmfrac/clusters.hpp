// Clusters for Clustered Shape Matching: one per vertex, made of the vertex
// and its 1-ring (thesis §4.2). Stored as compressed rows so the sweeps walk
// contiguous member arrays; clusters appended by fracture go at the end.
#pragma once

#include <cstdint>
#include <vector>

#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

// Member weights. Gauss-Seidel writes every goal straight back (p = g), so
// each cluster must preserve sum(m p) of its members: weight = mass.
// Jacobi averages a vertex's goals over its n clusters, which preserves the
// total momentum when each cluster weighs a member by mass / n.
enum class WeightMode { Mass, MassOverClusterCount };

struct RestQuat {  // warm-start rotation, stored as plain floats (w, x, y, z)
  float w = 1, x = 0, y = 0, z = 0;
};

struct ClusterSet {
  // Members (hot): rows offsets[c] .. offsets[c + 1].
  std::vector<uint32_t> offsets{0};
  std::vector<uint32_t> memberVertex;
  std::vector<float> memberWeight;
  std::vector<Vec3f> memberRestOffset;  // q = x0 - c0
  std::vector<uint32_t> memberCluster;  // owning cluster of each member slot

  // Per cluster.
  std::vector<uint32_t> centerVertex;
  std::vector<Vec3f> restCentroid;              // c0
  std::vector<float> invTotalWeight;            // 1 / sum(w)
  std::vector<std::array<float, 9>> invAqq;     // column-major (sum w q q^T)^-1
  std::vector<RestQuat> rotation;               // warm start
  std::vector<uint8_t> rotationWarm;            // rotation holds a previous result
  std::vector<uint8_t> valid;
  std::vector<int32_t> cooldown;                // steps left before it may break

  // Written on the last sweep of each step, read by fracture.
  std::vector<float> lambdaMax;        // largest principal stretch
  std::vector<Vec3f> crackNormalRest;  // its eigenvector, rest frame
  std::vector<Vec3f> centroid;         // current centroid c

  // vertex -> member slots of valid clusters that hold it, in the order of
  // their clusters' centre vertices (the fixed order of the Jacobi gather).
  // Kept by rebuildClustersAt for MassOverClusterCount sets; left empty
  // there for mass-weighted ones (the Gauss-Seidel sweep does not read it).
  Csr vertexSlots;
  // vertex -> how many valid clusters hold it (the Jacobi weights' divisor).
  std::vector<uint32_t> clusterCount;
  // vertex -> its valid cluster, UINT32_MAX where it has none.
  std::vector<uint32_t> clusterOfVertex;
  std::size_t invalidCount = 0;  // clusters with valid == 0 (replaced by rebuildClustersAt)
  // Different for every set buildClusters makes (in a process), so what
  // is derived from a set (the colouring of the coloured sweep) can tell a
  // rebuilt set from the one it was made for.
  uint64_t buildId = 0;

  std::size_t size() const { return centerVertex.size(); }
  std::size_t memberCount() const { return memberVertex.size(); }
  std::size_t validCount() const;
};

// Builds one cluster per valid vertex from its 1-ring. Clusters with fewer
// than 4 members or a flat rest shape (singular Aqq) are left out.
ClusterSet buildClusters(const TetMesh& mesh, const Csr& oneRing, WeightMode mode);

// Warm start, cooldown and the last sweep's stretch of cluster k of `from`
// into cluster n of `to` (the same centre vertex, rebuilt; `to` may be `from`).
void copyClusterState(ClusterSet& to, uint32_t n, const ClusterSet& from, uint32_t k);

// After a local change of the mesh: the clusters centred at `centers`
// (ascending) are invalidated and, where the vertex still has a cluster (4
// members, a rest shape that is not flat), rebuilt from `vertexTets` (the
// current adjacency) and appended, exactly as buildClusters would build
// them; their state is the caller's to set. With MassOverClusterCount
// weights, clusters elsewhere whose members' counts changed are rebuilt
// too (same members, new weights; they keep their state), and the vertex
// slot rows are updated. Every other cluster keeps its id and its state.
void rebuildClustersAt(ClusterSet& cs, const TetMesh& mesh, const Csr& vertexTets,
                       const std::vector<uint32_t>& centers, WeightMode mode);

}  // namespace csmfrac
