// Cluster construction (thesis §4.2). Per member we store what the sweeps
// need without a second lookup: vertex id, weight and rest offset from the
// cluster's weighted rest centroid; per cluster Aqq^-1 for the deformation
// gradient F = Apq Aqq^-1 used by fracture detection.
#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/mat3.hpp"
#include "sim/clusters.hpp"

namespace csmfrac {

void copyClusterState(ClusterSet& to, uint32_t n, const ClusterSet& from, uint32_t k) {
  to.rotation[n] = from.rotation[k];
  to.rotationWarm[n] = from.rotationWarm[k];
  to.cooldown[n] = from.cooldown[k];
  to.lambdaMax[n] = from.lambdaMax[k];
  to.crackNormalRest[n] = from.crackNormalRest[k];
  to.stretch[n] = from.stretch[k];
  to.centroid[n] = from.centroid[k];
  to.analysisRow[n] = from.analysisRow[k];
}

std::size_t ClusterSet::validCount() const {
  return std::size_t(std::count(valid.begin(), valid.end(), uint8_t(1)));
}

namespace {

// Mass weights (Gauss-Seidel, and the flatness test of every build).
auto massOf(const TetMesh& mesh) {
  return [&mesh](uint32_t m) { return mesh.mass[m]; };
}

// Appends one cluster: its members (ascending, with their weights), rest
// offsets from c0, 1 / total weight, Aqq^-1, and a fresh state.
template <typename Weight>
uint32_t appendCluster(ClusterSet& cs, const TetMesh& mesh, uint32_t center, std::span<const uint32_t> members,
                       Weight weight, const RestShape& shape) {
  const uint32_t c = uint32_t(cs.size());
  const Vec3d& c0 = shape.c0;
  for (uint32_t m : members) {
    cs.memberVertex.push_back(m);
    cs.memberWeight.push_back(weight(m));
    cs.memberRestOffset.push_back((mesh.restPos[m].cast<double>() - c0).cast<float>());
    cs.memberCluster.push_back(c);
  }
  cs.offsets.push_back(uint32_t(cs.memberVertex.size()));
  cs.centerVertex.push_back(center);
  cs.restCentroid.push_back(c0.cast<float>());
  cs.invTotalWeight.push_back(float(1.0 / shape.totalWeight));
  Mat3f invf = shape.invAqq.cast<float>();
  cs.invAqq.push_back({invf.c0.x, invf.c0.y, invf.c0.z, invf.c1.x, invf.c1.y, invf.c1.z, invf.c2.x,
                       invf.c2.y, invf.c2.z});
  cs.rotation.push_back(RestQuat{});
  cs.rotationWarm.push_back(0);
  cs.valid.push_back(1);
  cs.cooldown.push_back(0);
  cs.lambdaMax.push_back(1.0f);
  cs.crackNormalRest.push_back(Vec3f{1, 0, 0});
  cs.stretch.push_back({1, 1, 1, 0, 0, 0});
  cs.centroid.push_back(c0.cast<float>());
  cs.analysisRow.push_back(kInvalidIndex);
  return c;
}

}  // namespace

ClusterSet buildClusters(const TetMesh& mesh, const Csr& oneRing, WeightMode mode) {
  const std::size_t nv = mesh.vertexCount();

  // Pass 1: member lists of the clusters we keep. A cluster needs 4 members
  // and a rest shape that is not flat; flatness does not depend on the
  // (positive) weights, so mass weights decide it here.
  std::vector<uint32_t> keptCenter;
  std::vector<uint32_t> keptOffsets{0};
  std::vector<uint32_t> keptMembers;
  std::vector<uint32_t> members;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!mesh.vertexValid[v] || oneRing.rowSize(v) < 3) continue;
    members.assign(1, uint32_t(v));
    members.insert(members.end(), oneRing.begin(v), oneRing.end(v));
    std::sort(members.begin(), members.end());
    if (restShape(mesh, members, massOf(mesh)).flat) continue;  // cannot define F
    keptCenter.push_back(uint32_t(v));
    keptMembers.insert(keptMembers.end(), members.begin(), members.end());
    keptOffsets.push_back(uint32_t(keptMembers.size()));
  }

  // How many kept clusters each vertex belongs to (for MassOverClusterCount,
  // which must match the Jacobi gather's divisor exactly).
  std::vector<uint32_t> clusterCount(nv, 0);
  for (uint32_t m : keptMembers) ++clusterCount[m];
  // A member's weight depends only on its vertex.
  std::vector<float> weight(nv, 0.0f);
  for (std::size_t v = 0; v < nv; ++v) {
    double w = mesh.mass[v];
    if (mode == WeightMode::MassOverClusterCount && clusterCount[v] > 0) w /= double(clusterCount[v]);
    weight[v] = float(w);
  }

  // Pass 2: weights, rest offsets and Aqq^-1 with the final weights.
  ClusterSet cs;
  static std::atomic<uint64_t> builds{0};
  cs.buildId = ++builds;
  cs.memberVertex.reserve(keptMembers.size());
  for (std::size_t k = 0; k < keptCenter.size(); ++k) {
    const std::span<const uint32_t> list(keptMembers.data() + keptOffsets[k], keptMembers.data() + keptOffsets[k + 1]);
    auto weightOf = [&weight](uint32_t m) { return weight[m]; };
    // Pass 1 decided flatness on mass weights; these weights give the same shape.
    appendCluster(cs, mesh, keptCenter[k], list, weightOf, restShape(mesh, list, weightOf));
  }

  // vertex -> slots, ascending by slot (so by cluster id): fixed gather order.
  cs.vertexSlots.offsets.assign(nv + 1, 0);
  for (uint32_t v : cs.memberVertex) ++cs.vertexSlots.offsets[v + 1];
  for (std::size_t v = 0; v < nv; ++v) cs.vertexSlots.offsets[v + 1] += cs.vertexSlots.offsets[v];
  cs.vertexSlots.items.resize(cs.memberVertex.size());
  std::vector<uint32_t> cursor(cs.vertexSlots.offsets.begin(), cs.vertexSlots.offsets.end() - 1);
  for (std::size_t s = 0; s < cs.memberVertex.size(); ++s)
    cs.vertexSlots.items[cursor[cs.memberVertex[s]]++] = uint32_t(s);
  cs.clusterOfVertex.assign(nv, kInvalidIndex);
  for (uint32_t k = 0; k < cs.size(); ++k) cs.clusterOfVertex[cs.centerVertex[k]] = k;
  cs.clusterCount = std::move(clusterCount);
  return cs;
}

namespace {

// The vertex and its 1-ring from the adjacency, ascending.
void clusterMembers(const TetMesh& mesh, const Csr& vertexTets, uint32_t v, std::vector<uint32_t>& members) {
  members.assign(1, v);
  for (const uint32_t* t = vertexTets.begin(v); t != vertexTets.end(v); ++t)
    for (uint32_t u : mesh.tets[*t]) members.push_back(u);
  std::sort(members.begin(), members.end());
  members.erase(std::unique(members.begin(), members.end()), members.end());
}

// Marks v's cluster invalid and forgets it (the arrays keep it until a rebuild).
void invalidateClusterOf(ClusterSet& cs, uint32_t v) {
  uint32_t& slot = cs.clusterOfVertex[v];
  if (slot != kInvalidIndex) {
    cs.valid[slot] = 0;
    ++cs.invalidCount;
  }
  slot = kInvalidIndex;
}

// Whether v still has a cluster: its members (into `members`), and the
// mass-weighted shape that decides keeping it, as pass 1 of buildClusters.
bool keepsCluster(const TetMesh& mesh, const Csr& vertexTets, uint32_t v, std::vector<uint32_t>& members,
                  RestShape& shape) {
  if (!mesh.vertexValid[v]) return false;
  clusterMembers(mesh, vertexTets, v, members);
  if (members.size() < 4) return false;
  shape = restShape(mesh, members, massOf(mesh));
  return !shape.flat;
}

// MassOverClusterCount, step 1: the member lists the centres keep, with the
// counts they change; returns the vertices whose count may have changed.
std::vector<uint32_t> recountAt(ClusterSet& cs, const TetMesh& mesh, const Csr& vertexTets,
                                const std::vector<uint32_t>& centers, std::vector<std::vector<uint32_t>>& kept) {
  std::vector<uint32_t> counted, members;
  RestShape shape;
  kept.assign(centers.size(), {});
  for (std::size_t i = 0; i < centers.size(); ++i) {
    const uint32_t v = centers[i];
    const uint32_t old = cs.clusterOfVertex[v];
    if (old != kInvalidIndex && cs.valid[old])
      for (uint32_t s = cs.offsets[old]; s < cs.offsets[old + 1]; ++s) {
        --cs.clusterCount[cs.memberVertex[s]];
        counted.push_back(cs.memberVertex[s]);
      }
    invalidateClusterOf(cs, v);
    if (!keepsCluster(mesh, vertexTets, v, members, shape)) continue;
    kept[i] = members;
    for (uint32_t m : members) {
      ++cs.clusterCount[m];
      counted.push_back(m);
    }
  }
  std::sort(counted.begin(), counted.end());
  counted.erase(std::unique(counted.begin(), counted.end()), counted.end());
  return counted;
}

// MassOverClusterCount, step 3: the gather rows of every vertex whose
// clusters changed: the slots of the valid clusters holding it, in
// centre-vertex order.
void redoSlotRows(ClusterSet& cs, const TetMesh& mesh, const Csr& vertexTets, std::vector<uint32_t> rows) {
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  std::vector<uint32_t> members;
  for (uint32_t u : rows) {
    clusterMembers(mesh, vertexTets, u, members);  // the centres whose clusters may hold u
    std::vector<uint32_t> row;
    for (uint32_t c : members) {
      const uint32_t k = c < cs.clusterOfVertex.size() ? cs.clusterOfVertex[c] : kInvalidIndex;
      if (k == kInvalidIndex || !cs.valid[k]) continue;
      const uint32_t* first = cs.memberVertex.data() + cs.offsets[k];
      const uint32_t* last = cs.memberVertex.data() + cs.offsets[k + 1];
      const uint32_t* at = std::lower_bound(first, last, u);
      if (at != last && *at == u) row.push_back(uint32_t(at - cs.memberVertex.data()));
    }
    cs.vertexSlots.setRow(u, std::move(row));
  }
}

void rebuildCountWeightedAt(ClusterSet& cs, const TetMesh& mesh, const Csr& vertexTets,
                            const std::vector<uint32_t>& centers) {
  const std::size_t nv = mesh.vertexCount();
  cs.clusterCount.resize(nv, 0);
  std::vector<std::vector<uint32_t>> kept;
  const std::vector<uint32_t> counted = recountAt(cs, mesh, vertexTets, centers, kept);

  // 2: every valid cluster holding a counted vertex gets its weights again
  // (its members are the counted vertex and its 1-ring's clusters).
  auto weight = [&](uint32_t m) {
    double w = mesh.mass[m];
    if (cs.clusterCount[m] > 0) w /= double(cs.clusterCount[m]);
    return float(w);
  };
  std::vector<uint32_t> reweigh;
  for (uint32_t m : counted) {
    reweigh.push_back(m);
    for (const uint32_t* t = vertexTets.begin(m); t != vertexTets.end(m); ++t)
      for (uint32_t u : mesh.tets[*t]) reweigh.push_back(u);
  }
  std::sort(reweigh.begin(), reweigh.end());
  reweigh.erase(std::unique(reweigh.begin(), reweigh.end()), reweigh.end());

  std::vector<uint32_t> slotRows(counted);  // rows of vertexSlots to redo
  auto build = [&](uint32_t v, const std::vector<uint32_t>& list) {
    const uint32_t k = appendCluster(cs, mesh, v, list, weight, restShape(mesh, list, weight));
    cs.clusterOfVertex[v] = k;
    slotRows.insert(slotRows.end(), list.begin(), list.end());
    return k;
  };
  for (uint32_t v : reweigh) {
    if (std::binary_search(centers.begin(), centers.end(), v)) continue;  // rebuilt below
    const uint32_t old = cs.clusterOfVertex[v];
    if (old == kInvalidIndex || !cs.valid[old]) continue;
    const std::vector<uint32_t> list(cs.memberVertex.begin() + cs.offsets[old],
                                     cs.memberVertex.begin() + cs.offsets[old + 1]);
    invalidateClusterOf(cs, v);
    const uint32_t k = build(v, list);
    copyClusterState(cs, k, cs, old);  // the same cluster with new weights keeps its state
  }
  for (std::size_t i = 0; i < centers.size(); ++i)
    if (!kept[i].empty()) build(centers[i], kept[i]);
  redoSlotRows(cs, mesh, vertexTets, std::move(slotRows));
}

}  // namespace

void rebuildClustersAt(ClusterSet& cs, const TetMesh& mesh, const Csr& vertexTets,
                       const std::vector<uint32_t>& centers, WeightMode mode) {
  cs.clusterOfVertex.resize(mesh.vertexCount(), kInvalidIndex);
  if (mode == WeightMode::MassOverClusterCount) {
    rebuildCountWeightedAt(cs, mesh, vertexTets, centers);
    return;
  }
  // Mass weights: buildClusters' two passes give the same numbers as this
  // one. The slot rows of the vertices the old and new clusters hold are
  // made again (the GPU's damping gathers by them; no sweep reads them).
  std::vector<uint32_t> members, rows;
  RestShape shape;
  for (uint32_t v : centers) {
    const uint32_t old = cs.clusterOfVertex[v];
    if (old != kInvalidIndex && cs.valid[old])
      rows.insert(rows.end(), cs.memberVertex.begin() + cs.offsets[old], cs.memberVertex.begin() + cs.offsets[old + 1]);
    invalidateClusterOf(cs, v);
    if (!keepsCluster(mesh, vertexTets, v, members, shape)) continue;
    cs.clusterOfVertex[v] = appendCluster(cs, mesh, v, members, massOf(mesh), shape);
    rows.insert(rows.end(), members.begin(), members.end());
  }
  redoSlotRows(cs, mesh, vertexTets, std::move(rows));
}

ClusterSet rebuildKeepingState(const ClusterSet& old, const TetMesh& mesh, const Csr& vertexTets, WeightMode mode,
                               std::span<const uint32_t> oldToNew) {
  ClusterSet fresh = buildClusters(mesh, buildOneRing(mesh, vertexTets), mode);
  for (uint32_t k = 0; k < old.size(); ++k) {
    if (!old.valid[k]) continue;  // replaced by a later cluster of the same centre
    const uint32_t v = oldToNew.empty() ? old.centerVertex[k] : oldToNew[old.centerVertex[k]];
    if (v >= fresh.clusterOfVertex.size() || fresh.clusterOfVertex[v] == kInvalidIndex) continue;
    copyClusterState(fresh, fresh.clusterOfVertex[v], old, k);
  }
  return fresh;
}

float clusterRadius(const ClusterSet& cs, uint32_t c) {
  float r = 0.0f;
  for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) r = std::max(r, norm(cs.memberRestOffset[s]));
  return r;
}

double deadClusterFraction(const ClusterSet& cs) {
  return cs.size() == 0 ? 0.0 : double(cs.invalidCount) / double(cs.size());
}

}  // namespace csmfrac
