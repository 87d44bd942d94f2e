// The fracture stage of a world step (thesis §4.3 selection, §5 cutting).
//
// Selection. Thesis mode: one cut per step, the candidate with the largest
// stretch, except that a candidate ahead of the last crack (the priority
// list of §4.3 step 6) goes first while it is stretched at least
// priority_ratio times as much. A pick that cuts nothing is not the end of
// the step: the next one is tried, a few at most. Multi mode: up to
// max_per_step clusters, largest first, each at least a cluster radius from
// the cracks made earlier in the step, with its stretch and direction
// measured again on the current mesh before it breaks (the thesis's §7.2
// stretching problem is the reason to offer it).
//
// A cut: region = tets around the members of the broken cluster and of the
// clusters its crack runs through (crackRun); plane through the cluster's
// rest centroid with the stretch direction as normal; cut (or, where the
// plane cuts nothing, follow the faces nearest it), keep crumbs joined,
// separate, then bring everything that indexes vertices up to date
// (handles, masses, adjacency, clusters with inherited warm starts and
// cooldowns, piece labels). All of that is local to the cut: adjacency rows,
// masses and clusters are redone only where the cut changed something, with
// results bit-identical to rebuilding everything (tests check it).
#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "fracture/compaction.hpp"
#include "fracture/plane_cut.hpp"
#include "fracture/separation.hpp"
#include "fracture/small_pieces.hpp"
#include "sim/momentum_projection.hpp"
#include "sim/piece_split.hpp"
#include "sim/shape_match.hpp"
#include "sim/world_state.hpp"

namespace csmfrac {

constexpr double kPi = 3.14159265358979323846;


float clusterRadius(const ClusterSet& cs, uint32_t c) {
  float r = 0.0f;
  for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) r = std::max(r, norm(cs.memberRestOffset[s]));
  return r;
}

void World::State::stageFracture() {
  if (!settings.fracture.enabled || candidates.empty()) return;
  const FractureSettings& fs = settings.fracture;

  if (fs.mode == FractureMode::Thesis) {
    // A priority cluster continues the last crack on the same plane, so one
    // crack grows into one flat surface instead of a staircase of facets
    // (the thesis reuses the broken cluster's direction for its neighbours).
    // It wins while it is stretched at least priority_ratio times as much as
    // the largest candidate; past that the largest goes first (the thesis's
    // §7.1.2 clusters that stretch on while the front is served). A pick
    // that cuts nothing does not end the step: the front has stopped there,
    // so its vertex leaves the priority list, and the next pick is tried,
    // up to kAttempts picks. Still at most one cut per step.
    constexpr int kAttempts = 4;
    const float strongest = candidates.front().lambdaMax;
    std::vector<std::pair<const FractureCandidate*, bool>> order;  // candidate, continues the last crack
    if (!priorityVertices.empty())
      for (const FractureCandidate& c : candidates)  // largest first
        if (c.lambdaMax >= float(fs.priorityRatio) * strongest &&
            std::binary_search(priorityVertices.begin(), priorityVertices.end(), clusters.centerVertex[c.cluster]))
          order.emplace_back(&c, true);
    for (const FractureCandidate& c : candidates) order.emplace_back(&c, false);
    int attempts = 0;
    for (const auto& [c, continues] : order) {
      if (attempts == kAttempts) break;
      if (clusters.cooldown[c->cluster] > 0) continue;  // failed earlier in this step
      ++attempts;
      const uint32_t center = clusters.centerVertex[c->cluster];
      const CutPlane plane = continues ? crackPlanes.back() : crackPlaneFor(c->cluster, c->restNormal);
      const CutOutcome outcome = applyFracture(c->cluster, c->lambdaMax, plane, !continues);
      if (outcome != CutOutcome::Nothing) return;  // cut, or cluster ids changed
      if (continues) {
        auto it = std::lower_bound(priorityVertices.begin(), priorityVertices.end(), center);
        if (it != priorityVertices.end() && *it == center) priorityVertices.erase(it);
      } else {
        clusters.cooldown[c->cluster] = fs.cooldownSteps;
      }
    }
    return;
  }

  // Multi mode: candidates by centre vertex, since cluster ids change with
  // every rebuild.
  struct Pending {
    uint32_t center;
    Vec3f restCentroid;
    float radius;
  };
  std::vector<Pending> pending;
  for (const FractureCandidate& c : candidates)
    pending.push_back({clusters.centerVertex[c.cluster], c.restCentroid, clusterRadius(clusters, c.cluster)});
  std::vector<std::pair<Vec3f, float>> cracks;  // rest centroid and radius of the cuts made this step
  const std::vector<uint32_t>& clusterOf = clusters.clusterOfVertex;  // centre vertex -> cluster, kept current
  int made = 0;
  for (const Pending& p : pending) {
    if (made >= fs.maxPerStep) break;
    bool near = false;
    for (const auto& [point, radius] : cracks) near = near || norm(point - p.restCentroid) < std::max(radius, p.radius);
    if (near) continue;
    // The cluster around this vertex now (it may have been rebuilt, and a
    // compaction may have renumbered the vertices: then stop for this step).
    if (p.center >= clusterOf.size()) break;
    uint32_t c = clusterOf[p.center];
    if (c == UINT32_MAX || clusters.cooldown[c] > 0) continue;
    ClusterFit fit = fitCluster(clusters, c, mesh.pos.data(), settings.solver.rotationIterations,
                                settings.solver.coldRotationIterations);
    analyzeStretch(clusters, c, fit);
    if (!(clusters.lambdaMax[c] > float(fs.threshold))) continue;
    cracks.emplace_back(clusters.restCentroid[c], p.radius);
    const uint64_t compactionsBefore = compactions;
    const CutOutcome outcome = applyFracture(c, clusters.lambdaMax[c], crackPlaneFor(c, clusters.crackNormalRest[c]), true);
    if (outcome == CutOutcome::Nothing) {
      clusters.cooldown[c] = fs.cooldownSteps;
      continue;
    }
    made += outcome == CutOutcome::Cut;
    if (compactions != compactionsBefore) break;  // vertex ids in `pending` are stale
  }
}

CutPlane World::State::crackPlaneFor(uint32_t c, const Vec3f& restNormal) const {
  // Cracks that start a little apart in the same direction would otherwise
  // leave parallel slivers between them that never join; putting the new cut
  // on the existing plane makes them one surface. 25 degrees and one cluster
  // radius decide "the same crack".
  const Vec3d point = clusters.restCentroid[c].cast<double>();
  const Vec3d normal = normalized(restNormal.cast<double>());
  const double radius = clusterRadius(clusters, c);
  const double kSameDirection = std::cos(25.0 * kPi / 180.0);
  const CutPlane* best = nullptr;
  double bestDistance = radius;
  for (const CutPlane& p : crackPlanes) {
    if (std::abs(dot(p.normal, normal)) < kSameDirection) continue;
    double d = std::abs(dot(point - p.point, p.normal));
    if (d < bestDistance) {
      bestDistance = d;
      best = &p;
    }
  }
  return best ? *best : CutPlane{point, normal};
}

// A crack runs (DESIGN.md §2 differs from the thesis here). Cutting one
// cluster per step, a crack crosses a 1-unit cube in some 20 steps while the
// handles keep pulling; the ligament left ahead of it stretches, its
// clusters turn their stretch directions and start cracks of their own, and
// the result is a staircase of facets or a neck that never breaks (the
// thesis's Fig. 7.5). A brittle crack runs at the speed of sound instead,
// and the stress at its tip is far above what the coarse clusters there
// measure. So a crack goes on, in the same step and on the same plane,
// through every neighbouring cluster that is stretched past
// 1 + run_fraction * (threshold - 1) in nearly the plane's direction and is
// centred within its radius of the plane.
std::vector<uint32_t> World::State::crackRun(uint32_t c, const CutPlane& plane) const {
  std::vector<uint32_t> run{c};
  if (!settings.fracture.run) return run;
  const std::vector<uint32_t>& clusterOf = clusters.clusterOfVertex;
  const double cosMax = std::cos(45.0 * kPi / 180.0);  // stretched along the plane's normal: within 45 degrees
  const float threshold = float(1.0 + settings.fracture.runFraction * (settings.fracture.threshold - 1.0));
  std::unordered_set<uint32_t> seen{c};
  for (std::size_t i = 0; i < run.size(); ++i) {
    const uint32_t k = run[i];
    for (uint32_t s = clusters.offsets[k]; s < clusters.offsets[k + 1]; ++s) {
      const uint32_t v = clusters.memberVertex[s];
      const uint32_t n = v < clusterOf.size() ? clusterOf[v] : UINT32_MAX;
      if (n == UINT32_MAX || !seen.insert(n).second) continue;
      if (clusters.cooldown[n] > 0 || !(clusters.lambdaMax[n] > threshold)) continue;
      if (std::abs(dot(normalized(clusters.crackNormalRest[n].cast<double>()), plane.normal)) < cosMax) continue;
      if (std::abs(dot(clusters.restCentroid[n].cast<double>() - plane.point, plane.normal)) > clusterRadius(clusters, n)) continue;
      run.push_back(n);
    }
  }
  return run;
}

World::State::CutOutcome World::State::applyFracture(uint32_t c, float lambdaMax, const CutPlane& plane, bool alongFaces) {
  const FractureSettings& fs = settings.fracture;
  const uint32_t centerVertex = clusters.centerVertex[c];
  const RestQuat brokenRotation = clusters.rotation[c];
  const float reach = clusterRadius(clusters, c);  // of the priority list, below

  std::vector<uint32_t> region;
  const std::vector<uint32_t> runClusters = crackRun(c, plane);
  for (uint32_t k : runClusters) {
    for (uint32_t s = clusters.offsets[k]; s < clusters.offsets[k + 1]; ++s) {
      uint32_t v = clusters.memberVertex[s];
      region.insert(region.end(), vertexTets.begin(v), vertexTets.end(v));
    }
  }
  std::sort(region.begin(), region.end());
  region.erase(std::unique(region.begin(), region.end()), region.end());
  std::vector<uint32_t> regionVertices;
  for (uint32_t t : region) regionVertices.insert(regionVertices.end(), mesh.tets[t].begin(), mesh.tets[t].end());

  CutOptions options;
  // A small cluster (a refined neighbourhood) is cut with the widest snap,
  // so the crack follows its existing faces and adds few or no vertices.
  options.snap = clusterRadius(clusters, c) < minBreakRadius ? 0.45 : fs.snap;
  options.vertexTets = &vertexTets;
  CutResult cut = cutMesh(mesh, plane, region, options);
  bool followedFaces = false;
  // Only where the plane split nothing: after splits the region's tets are
  // not the ones there now.
  if (cut.crackFaces.empty() && cut.newVertices.empty() && alongFaces) {
    cut.crackFaces = crackAlongFaces(mesh, plane, region);
    followedFaces = !cut.crackFaces.empty();
  }
  deadTets += cut.killedTets.size();
  if (!cut.killedTets.empty()) updateAdjacencyAfterSplits(cut);
  keepCrumbsJoined(mesh, vertexTets, cut.crackFaces, minPieceVolume);
  if (cut.crackFaces.empty() && cut.newVertices.empty()) return CutOutcome::Nothing;
  SeparationResult sep = separateAlongCrack(mesh, cut.crackFaces, &vertexTets);

  // Per-vertex state for the new vertices. An edge vertex joins a handle
  // that holds both ends of its edge; a copy belongs where its original does.
  const std::size_t oldCount = pinned.size(), nv = mesh.vertexCount();
  pinned.resize(nv, 0);
  kinematicHandle.resize(nv, -1);
  externalAccel.resize(nv, Vec3f{});
  std::vector<uint32_t> parentA(nv - oldCount), parentB(nv - oldCount);
  for (std::size_t i = 0; i < cut.newVertices.size(); ++i) {
    parentA[cut.newVertices[i] - oldCount] = cut.newVertexEdge[i][0];
    parentB[cut.newVertices[i] - oldCount] = cut.newVertexEdge[i][1];
  }
  // A copy's parents are its original's: the original vertex, or the two
  // ends of the edge an edge vertex came from.
  for (std::size_t i = 0; i < sep.copies.size(); ++i) {
    uint32_t o = sep.copyOf[i];
    parentA[sep.copies[i] - oldCount] = o < oldCount ? o : parentA[o - oldCount];
    parentB[sep.copies[i] - oldCount] = o < oldCount ? o : parentB[o - oldCount];
  }
  for (std::size_t v = oldCount; v < nv; ++v) {
    uint32_t a = parentA[v - oldCount], b = parentB[v - oldCount];
    if (kinematicHandle[a] >= 0 && kinematicHandle[a] == kinematicHandle[b]) {
      kinematicHandle[v] = kinematicHandle[a];
      pinned[v] = 1;
    }
  }
  for (std::vector<uint32_t>& list : handleVertices) {
    std::size_t before = list.size();
    for (std::size_t v = oldCount; v < nv; ++v) {
      uint32_t a = parentA[v - oldCount], b = parentB[v - oldCount];
      if (std::binary_search(list.begin(), list.begin() + long(before), a) &&
          std::binary_search(list.begin(), list.begin() + long(before), b))
        list.push_back(uint32_t(v));
    }
  }

  // Adjacency first: masses and clusters are read from it.
  if (!sep.copies.empty()) updateAdjacencyAfterSeparation(sep);

  // Vertices whose incident tets changed: those of the split tets and their
  // children, the separation copies and their originals, and every vertex
  // of a tet that moved to a copy (its 1-ring changed).
  std::vector<uint32_t> changed;
  for (uint32_t t : cut.killedTets) changed.insert(changed.end(), mesh.tets[t].begin(), mesh.tets[t].end());
  for (uint32_t t : cut.newTets) changed.insert(changed.end(), mesh.tets[t].begin(), mesh.tets[t].end());
  for (std::size_t i = 0; i < sep.copies.size(); ++i) {
    changed.push_back(sep.copyOf[i]);
    const uint32_t v = sep.copies[i];
    changed.push_back(v);
    for (const uint32_t* t = vertexTets.begin(v); t != vertexTets.end(v); ++t)
      changed.insert(changed.end(), mesh.tets[*t].begin(), mesh.tets[*t].end());
  }
  std::sort(changed.begin(), changed.end());
  changed.erase(std::unique(changed.begin(), changed.end()), changed.end());

  // Masses of exactly those vertices, summed in the order
  // computeRestVolumesAndMasses uses (ascending tets): the same bits.
  const double density = settings.material.density;
  for (uint32_t v : changed) {
    double m = 0.0;
    for (const uint32_t* t = vertexTets.begin(v); t != vertexTets.end(v); ++t)
      m += density * mesh.tetRestVolume[*t] * 0.25;
    mesh.mass[v] = float(m);
    mesh.vertexValid[v] = m > 0.0 ? 1 : 0;
  }
  for (std::size_t h = 0; h < handleVertices.size(); ++h) {
    double m = 0.0;
    for (uint32_t v : handleVertices[h]) m += mesh.vertexValid[v] ? mesh.mass[v] : 0.0f;
    handleMass[h] = m;
  }

  // Clusters: rebuild those centred at a changed vertex or next to one (a
  // member's mass or the 1-ring changed) and keep every other (Jacobi
  // weights divide by how many clusters hold a vertex, so rebuildClustersAt
  // also reweighs the clusters around a changed count). Warm starts and
  // cooldowns carry over by centre vertex, new vertices start from the
  // broken cluster's rotation (copies from their original's), and every
  // cluster around the cut cools down.
  std::unordered_set<uint32_t> touched(regionVertices.begin(), regionVertices.end());
  for (std::size_t v = oldCount; v < nv; ++v) touched.insert(uint32_t(v));
  // The cluster a vertex had before the cut (copies and edge vertices: their original's).
  auto previousOf = [&](uint32_t v) {
    const uint32_t o = v < oldCount ? v : parentA[v - oldCount];
    const uint32_t k = o < clusters.clusterOfVertex.size() ? clusters.clusterOfVertex[o] : UINT32_MAX;
    return k != UINT32_MAX && clusters.valid[k] ? k : UINT32_MAX;
  };
  {
    std::vector<uint32_t> centers = changed;
    for (uint32_t v : changed)
      for (const uint32_t* t = vertexTets.begin(v); t != vertexTets.end(v); ++t)
        centers.insert(centers.end(), mesh.tets[*t].begin(), mesh.tets[*t].end());
    std::sort(centers.begin(), centers.end());
    centers.erase(std::unique(centers.begin(), centers.end()), centers.end());
    std::vector<uint32_t> previous(centers.size());
    for (std::size_t i = 0; i < centers.size(); ++i) previous[i] = previousOf(centers[i]);
    // Old clusters stay in the arrays (invalidated, not overwritten) after
    // a local rebuild, so their state is read from there; after a rebuild
    // of everything, from the old set.
    ClusterSet old;
    const ClusterSet* from = &clusters;
    if (centers.size() * 4 > mesh.vertexCount()) {
      // A cut through most of the mesh: one rebuild of everything is
      // cheaper than many local ones (and gives the same clusters).
      old = std::move(clusters);
      from = &old;
      clusters = buildClusters(mesh, buildOneRing(mesh, vertexTets), weightModeFor(settings.solver.sweep));
      for (uint32_t k = 0; k < clusters.size(); ++k) {
        const uint32_t v = clusters.centerVertex[k];
        if (std::binary_search(centers.begin(), centers.end(), v)) continue;
        const uint32_t o = v < old.clusterOfVertex.size() ? old.clusterOfVertex[v] : UINT32_MAX;
        if (o != UINT32_MAX && old.valid[o]) copyClusterState(clusters, k, old, o);
      }
    } else {
      rebuildClustersAt(clusters, mesh, vertexTets, centers, weightModeFor(settings.solver.sweep));
    }
    for (std::size_t i = 0; i < centers.size(); ++i) {
      const uint32_t k = clusters.clusterOfVertex[centers[i]];
      if (k == UINT32_MAX) continue;
      const uint32_t v = centers[i];
      if (v >= oldCount && parentA[v - oldCount] != parentB[v - oldCount]) {  // an edge vertex
        clusters.rotation[k] = brokenRotation;
        clusters.rotationWarm[k] = 1;
      } else if (previous[i] != UINT32_MAX) {
        // Warm start, cooldown and the last sweep's stretch (for a later
        // crack in the same step to run through: multi mode).
        copyClusterState(clusters, k, *from, previous[i]);
      }
    }
  }
  for (uint32_t v : touched) {
    const uint32_t k = v < clusters.clusterOfVertex.size() ? clusters.clusterOfVertex[v] : UINT32_MAX;
    if (k != UINT32_MAX) clusters.cooldown[k] = fs.cooldownSteps;
  }
  if (deadClusterFraction(clusters) > kCompactDeadFraction) rebuildAllClusters();

  surfaceDirty = true;
  // Piece labels: split locally where they are current, else left to the
  // next full labelling.
  if (!piecesDirty && centerVertex < vertexPiece.size()) {
    std::vector<uint32_t> seeds(sep.copies);
    seeds.insert(seeds.end(), sep.copyOf.begin(), sep.copyOf.end());
    splitPiecesAfterCut(mesh, vertexTets, seeds, vertexPiece[centerVertex], vertexPiece, pieces);
    for (uint32_t v : changed)
      if (!mesh.vertexValid[v]) vertexPiece[v] = kNoPiece;
  } else {
    piecesDirty = true;
  }
  if (cut.crackFaces.empty()) {  // refined only: the mesh changed, nothing broke
    if (double(deadTets) > kCompactDeadFraction * double(mesh.tetCount())) compact();
    return CutOutcome::Refined;
  }

  // Priority list (thesis §4.3 step 6): vertices next to the region, near
  // the plane, whose clusters the crack would run into next.
  priorityVertices.clear();
  for (uint32_t v : touched) {
    for (const uint32_t* t = vertexTets.begin(v); t != vertexTets.end(v); ++t)
      for (uint32_t u : mesh.tets[*t]) {
        if (touched.count(u)) continue;
        double d = dot(mesh.restPos[u].cast<double>() - plane.point, plane.normal);
        if (std::abs(d) <= reach) priorityVertices.push_back(u);
      }
  }
  std::sort(priorityVertices.begin(), priorityVertices.end());
  priorityVertices.erase(std::unique(priorityVertices.begin(), priorityVertices.end()), priorityVertices.end());

  FractureEvent event;
  event.step = steps;
  event.timeSeconds = time + settings.solver.dtSeconds;
  event.centerVertex = centerVertex;
  event.lambdaMax = lambdaMax;
  event.restNormal = plane.normal.cast<float>();
  event.restPoint = plane.point.cast<float>();
  event.tetsCut = uint32_t(cut.killedTets.size());
  event.tetsAdded = uint32_t(cut.newTets.size());
  event.verticesAdded = uint32_t(nv - oldCount);
  event.crackFaces = uint32_t(cut.crackFaces.size());
  event.snappedVertices = uint32_t(cut.snappedVertices);
  event.alongFaces = followedFaces;
  fractureLog.push_back(event);
  crackPlanes.push_back(plane);
  if (double(deadTets) > kCompactDeadFraction * double(mesh.tetCount())) compact();
  return CutOutcome::Cut;
}

void World::State::updateAdjacencyAfterSplits(const CutResult& cut) {
  // A split tet's vertices lose it and gain its children; a new vertex has
  // only children. Each such row: its old tets and the new ones that hold
  // the vertex, valid ones only, ascending.
  std::unordered_map<uint32_t, std::vector<uint32_t>> gained;
  for (uint32_t t : cut.newTets)
    if (mesh.tetValid[t])
      for (uint32_t v : mesh.tets[t]) gained[v].push_back(t);
  std::vector<uint32_t> rows;
  for (uint32_t t : cut.killedTets) rows.insert(rows.end(), mesh.tets[t].begin(), mesh.tets[t].end());
  for (const auto& [v, tets] : gained) rows.push_back(v);
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  for (uint32_t v : rows) {
    std::vector<uint32_t> row;
    for (const uint32_t* t = vertexTets.begin(v); t != vertexTets.end(v); ++t)
      if (mesh.tetValid[*t]) row.push_back(*t);
    auto it = gained.find(v);
    if (it != gained.end()) row.insert(row.end(), it->second.begin(), it->second.end());
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
    vertexTets.setRow(v, std::move(row));
  }
}

void World::State::updateAdjacencyAfterSeparation(const SeparationResult& sep) {
  // Each copy took some of its original's tets: split the original's row
  // by which of the two each tet now holds.
  std::unordered_map<uint32_t, std::vector<uint32_t>> copiesOf;
  for (std::size_t i = 0; i < sep.copies.size(); ++i) copiesOf[sep.copyOf[i]].push_back(sep.copies[i]);
  std::vector<uint32_t> originals;
  for (const auto& [o, copies] : copiesOf) originals.push_back(o);
  std::sort(originals.begin(), originals.end());
  for (uint32_t o : originals) {
    const std::vector<uint32_t> before(vertexTets.begin(o), vertexTets.end(o));
    auto holding = [&](uint32_t v) {
      std::vector<uint32_t> row;
      for (uint32_t t : before) {
        const Tet& tet = mesh.tets[t];
        if (tet[0] == v || tet[1] == v || tet[2] == v || tet[3] == v) row.push_back(t);
      }
      return row;
    };
    for (uint32_t c : copiesOf[o]) vertexTets.setRow(c, holding(c));
    vertexTets.setRow(o, holding(o));
  }
}


double deadClusterFraction(const ClusterSet& cs) {
  return cs.size() == 0 ? 0.0 : double(cs.invalidCount) / double(cs.size());
}

void World::State::rebuildAllClusters() {
  ClusterSet old = std::move(clusters);
  clusters = buildClusters(mesh, buildOneRing(mesh, vertexTets), weightModeFor(settings.solver.sweep));
  for (uint32_t k = 0; k < clusters.size(); ++k) {
    const uint32_t v = clusters.centerVertex[k];
    const uint32_t o = v < old.clusterOfVertex.size() ? old.clusterOfVertex[v] : UINT32_MAX;
    if (o == UINT32_MAX || !old.valid[o]) continue;
    copyClusterState(clusters, k, old, o);
  }
}

void World::State::compact() {
  CompactionMap map = compactMesh(mesh);
  deadTets = 0;
  const std::size_t nv = mesh.vertexCount();
  auto keep = [&map, nv](auto& array) {
    for (std::size_t i = 0; i < map.vertex.size(); ++i)
      if (map.vertex[i] != kRemoved) array[map.vertex[i]] = array[i];
    array.resize(nv);
  };
  keep(pinned);
  keep(kinematicHandle);
  keep(externalAccel);
  work = mesh.pos;
  auto remapList = [&map](std::vector<uint32_t>& list) {
    std::size_t n = 0;
    for (uint32_t v : list)
      if (map.vertex[v] != kRemoved) list[n++] = map.vertex[v];
    list.resize(n);
  };
  for (std::vector<uint32_t>& list : handleVertices) remapList(list);
  remapList(priorityVertices);
  {
    std::size_t n = 0;
    for (std::size_t i = 0; i < grabVertices.size(); ++i) {
      if (map.vertex[grabVertices[i]] == kRemoved) continue;
      grabVertices[n] = map.vertex[grabVertices[i]];
      grabTargets[n++] = grabTargets[i];
    }
    grabVertices.resize(n);
    grabTargets.resize(n);
  }

  // Clusters are rebuilt from the compacted mesh, as after a cut; warm
  // starts and cooldowns follow their centre vertex.
  ClusterSet old = std::move(clusters);
  vertexTets = buildVertexTets(mesh);
  Csr oneRing = buildOneRing(mesh, vertexTets);
  clusters = buildClusters(mesh, oneRing, weightModeFor(settings.solver.sweep));
  std::vector<uint32_t> newCluster(mesh.vertexCount(), kRemoved);
  for (uint32_t k = 0; k < clusters.size(); ++k) newCluster[clusters.centerVertex[k]] = k;
  for (uint32_t k = 0; k < old.size(); ++k) {
    if (!old.valid[k]) continue;  // replaced by a later cluster of the same centre
    uint32_t v = map.vertex[old.centerVertex[k]];
    if (v == kRemoved || newCluster[v] == kRemoved) continue;
    copyClusterState(clusters, newCluster[v], old, k);
  }
  ++compactions;
  surfaceDirty = true;
  piecesDirty = true;
}

}  // namespace csmfrac
