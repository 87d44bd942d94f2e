// Clusters for Clustered Shape Matching: one per vertex, made of the vertex
// and its 1-ring (thesis §4.2). Stored as compressed rows so the sweeps walk
// contiguous member arrays; clusters appended by fracture go at the end.
// Internal: users see clusters through World::clusters() (a ClusterView).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/mat3.hpp"

#include "csmfrac/tet_mesh.hpp"
#include "mesh/adjacency.hpp"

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

  // Written after the sweeps of each step, on their result; read by fracture.
  std::vector<float> lambdaMax;        // largest principal stretch
  std::vector<Vec3f> crackNormalRest;  // its eigenvector, rest frame
  // The whole stretch S = sym(R^T F), rest frame: xx, yy, zz, xy, xz, yz.
  std::vector<std::array<float, 6>> stretch;
  std::vector<Vec3f> centroid;         // current centroid c
  // Where the last step was swept on the GPU: the row of its analysis
  // these four came from (src/gpu/), the cluster's own id, or its parent's
  // through a cut or a rebuild since (copyClusterState); kInvalidIndex for
  // a new cluster. Not kept after a step on the CPU (nothing is fetched
  // then).
  std::vector<uint32_t> analysisRow;

  // vertex -> member slots of valid clusters that hold it, in the order of
  // their clusters' centre vertices (the fixed order of the Jacobi gather,
  // and of the GPU's damping after either sweep). Kept by rebuildClustersAt.
  Csr vertexSlots;
  // vertex -> how many valid clusters hold it (the Jacobi weights' divisor).
  std::vector<uint32_t> clusterCount;
  // vertex -> its valid cluster, kInvalidIndex where it has none.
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

// A member list's rest shape: weighted centroid c0, total weight and
// Aqq^-1 = (sum w q q^T)^-1 with q = x0 - c0. `flat` when it has no weight
// or Aqq is singular to kFlatShapeTolerance (relative to the product of its
// column norms): such a cluster cannot define F and is not built. The
// inverse is written even then where Aqq is not exactly singular, for a
// list whose keeping was decided on other weights (the Jacobi weights of
// a kept cluster). Every cluster build uses this one function.
struct RestShape {
  Vec3d c0{};
  double totalWeight = 0.0;
  Mat3d invAqq;
  bool flat = true;
};
// 1e-9: a 1-ring whose vertices lie within about 1e-3 of its size of a
// plane; on such a shape F amplifies noise by a thousand and more.
inline constexpr double kFlatShapeTolerance = 1e-9;
template <typename WeightOf>
RestShape restShape(const TetMesh& mesh, std::span<const uint32_t> members, WeightOf weightOf) {
  RestShape shape;
  for (uint32_t m : members) {
    shape.totalWeight += weightOf(m);
    shape.c0 += mesh.restPos[m].cast<double>() * double(weightOf(m));
  }
  if (!(shape.totalWeight > 0.0)) return shape;
  shape.c0 = shape.c0 / shape.totalWeight;
  Mat3d aqq = Mat3d::zero();
  for (uint32_t m : members) {
    const Vec3d q = mesh.restPos[m].cast<double>() - shape.c0;
    aqq.addOuter(q * double(weightOf(m)), q);
  }
  shape.flat = !invert(aqq, shape.invAqq, kFlatShapeTolerance);
  if (shape.flat) invert(aqq, shape.invAqq, 0.0);
  return shape;
}

// Builds every cluster again from the mesh and its current adjacency, and
// carries each valid old cluster's state (copyClusterState) to the new
// cluster of the same centre vertex. `oldToNew` maps the old set's vertex
// ids to the mesh's after a compaction (kInvalidIndex: removed); empty when
// the vertices kept their ids. Serves every full rebuild: a cut through
// most of the mesh, too many dead clusters, a change of weights, compaction.
ClusterSet rebuildKeepingState(const ClusterSet& old, const TetMesh& mesh, const Csr& vertexTets, WeightMode mode,
                               std::span<const uint32_t> oldToNew = {});

// Largest rest distance of a member from the cluster's rest centroid.
float clusterRadius(const ClusterSet& cs, uint32_t c);
// Share of stored clusters that are invalid (replaced after cuts).
double deadClusterFraction(const ClusterSet& cs);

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
