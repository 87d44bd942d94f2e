// One cut, and everything it changes (thesis §5), as a list of small steps
// over one TopologyChange value:
//   crack region     tets around the members of the broken cluster and of
//                    the clusters its crack runs through (crackRun), less
//                    those it would split a grip in (splitsOneHandle)
//   cut              edge splits on the plane through the cluster's rest
//                    centroid (or the faces nearest it), crumbs kept joined
//   separate         vertices copied along the crack faces (a crack that
//                    copies none opens nothing: dropped, CutOutcome::Stopped)
//   vertex data      handle membership and pins for the new vertices; the
//                    copies of a grip's vertices beyond its face let go
//                    (releaseCopiesOffGrips)
//   masses           of the vertices whose tets changed
//   clusters         rebuilt around the change, inheriting warm starts and
//                    cooldowns; everything around the cut cools down
//   pieces           labels split locally
//   release          the pieces it touched relax in position in the next
//                    step (fracture.recoil; SimState::releaseSeeds)
//   priority list    the clusters the crack would run into next
//   event log
//   compaction       when dead tets pass kCompactDeadFraction
// The mesh kernels (src/fracture) keep the adjacency current row by row;
// the steps here are local to the cut too, with results bit-identical to
// rebuilding everything (tests check it).
#include <algorithm>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "mesh/pieces.hpp"
#include "world/world_state.hpp"

namespace csmfrac {

namespace {

// A cluster smaller than minBreakRadius (a neighbourhood refined by earlier
// cracks) is cut with this snap, the widest that still leaves each tet a
// side: the crack follows its existing faces and adds few or no vertices.
constexpr double kSmallClusterSnap = 0.45;
// A cut that changes the clusters of more than this share of the vertices
// rebuilds all of them at once instead of one by one: a local rebuild pays
// a sort and an append per cluster, a full one a single pass, and a quarter
// is where the two were left by the work that made rebuilds local (not a
// measured optimum).
constexpr double kFullRebuildShare = 0.25;

struct CrackRegion {
  std::vector<uint32_t> tets;      // ascending, unique: the tets the plane may cut
  std::vector<uint32_t> vertices;  // of those tets, with repeats
};

// Whether `plane` has vertices of tet t that one handle holds strictly on
// both of its sides. What one handle holds moves with it rigidly and does
// not strain, so no crack runs between two of its vertices: a plane that
// reaches into a grip stops at its face instead of splitting the grip
// between the pieces (which left the body still held past the crack and
// tearing again beside it: sphere_poles, docs/fracture-quality.md).
// All fixed handles count as one (VertexData::motionGroup). Vertices of
// two scripted handles, or of a fixed and a scripted one, move apart, and
// may.
bool splitsOneHandle(const SimState& sim, const std::vector<HandleSpec>& handles, const CutPlane& plane, uint32_t t) {
  const VertexData& vd = sim.vertices;
  int32_t above[4], below[4];
  int na = 0, nb = 0;
  for (uint32_t v : sim.mesh.tets[t]) {
    if (!vd.pinned[v]) continue;
    const int32_t handle = vd.motionGroup(v, handles);
    const double d = plane.distance(sim.mesh.restPos[v].cast<double>());
    if (d > 0.0) above[na++] = handle;
    if (d < 0.0) below[nb++] = handle;
  }
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < nb; ++j)
      if (above[i] == below[j]) return true;
  return false;
}

// The tets of the run's clusters, less those in which the plane would split
// what one handle holds; the vertices are all the run's (they cool down).
CrackRegion crackRegion(const SimState& sim, const std::vector<HandleSpec>& handles,
                        const std::vector<uint32_t>& runClusters, const CutPlane& plane) {
  const ClusterSet& clusters = sim.clusters;
  CrackRegion region;
  for (uint32_t k : runClusters)
    for (uint32_t s = clusters.offsets[k]; s < clusters.offsets[k + 1]; ++s) {
      const uint32_t v = clusters.memberVertex[s];
      region.tets.insert(region.tets.end(), sim.vertexTets.begin(v), sim.vertexTets.end(v));
    }
  std::sort(region.tets.begin(), region.tets.end());
  region.tets.erase(std::unique(region.tets.begin(), region.tets.end()), region.tets.end());
  for (uint32_t t : region.tets)
    region.vertices.insert(region.vertices.end(), sim.mesh.tets[t].begin(), sim.mesh.tets[t].end());
  std::erase_if(region.tets, [&](uint32_t t) { return splitsOneHandle(sim, handles, plane, t); });
  return region;
}

// The copies of a held vertex on a crack: each stays held only where its
// grip is, on the side whose tets hold other vertices held with it
// (VertexData::motionGroup: the same scripted handle, or any fixed one)
// off the crack.
// A crack along a grip's face (its held vertices snapped onto the plane)
// would otherwise leave copies held on both sides, and the piece beyond the
// face hanging on the grip by them. Where no copy, or every copy, has its
// grip beside it (a grip that is one layer of vertices), all stay. A
// released vertex leaves every kinematic handle's list (a force handle's
// list is the material it pulls, and keeps it), and stays pinned only if
// the grab holds it.
void releaseCopiesOffGrips(SimState& sim, const std::vector<HandleSpec>& handles, const TopologyChange& change) {
  VertexData& vd = sim.vertices;
  const SeparationResult& sep = change.separation;
  std::unordered_map<uint32_t, std::vector<uint32_t>> copies;  // held original -> it and its copies
  for (std::size_t i = 0; i < sep.copies.size(); ++i) {
    const uint32_t o = sep.copyOf[i];
    if (vd.kinematicHandle[o] < 0) continue;
    std::vector<uint32_t>& members = copies[o];
    if (members.empty()) members.push_back(o);
    members.push_back(sep.copies[i]);
  }
  if (copies.empty()) return;
  // Every vertex on the crack, copied or not: none of them is the grip
  // beside a copy.
  std::unordered_set<uint32_t> onCrack(sep.copies.begin(), sep.copies.end());
  for (const Tri& f : change.cut.crackFaces) onCrack.insert(f.begin(), f.end());
  auto gripBeside = [&](uint32_t u) {
    for (const uint32_t* t = sim.vertexTets.begin(u); t != sim.vertexTets.end(u); ++t)
      for (uint32_t w : sim.mesh.tets[*t])
        if (w != u && !onCrack.count(w) && vd.kinematicHandle[w] >= 0 &&
            vd.motionGroup(w, handles) == vd.motionGroup(u, handles))
          return true;
    return false;
  };
  for (const auto& [original, members] : copies) {
    std::vector<uint32_t> loose;
    for (uint32_t u : members)
      if (!gripBeside(u)) loose.push_back(u);
    if (loose.empty() || loose.size() == members.size()) continue;
    for (uint32_t u : loose) {
      for (std::size_t h = 0; h < handles.size(); ++h) {
        if (handles[h].type == HandleSpec::Type::Force) continue;
        std::vector<uint32_t>& list = vd.handleVertices[h];
        const auto it = std::lower_bound(list.begin(), list.end(), u);
        if (it != list.end() && *it == u) list.erase(it);
      }
      vd.kinematicHandle[u] = -1;
      vd.pinned[u] = std::find(vd.grabVertices.begin(), vd.grabVertices.end(), u) != vd.grabVertices.end() ? 1 : 0;
    }
  }
}

}  // namespace

World::State::CutReport World::State::applyFracture(const StepContext& ctx, uint32_t c, float lambdaMax,
                                                     const CutPlane& plane, FaceFallback fallback) {
  StepProfile& prof = profile;
  const uint32_t centerVertex = sim.clusters.centerVertex[c];
  const RestQuat brokenRotation = sim.clusters.rotation[c];
  const float reach = clusterRadius(sim.clusters, c);  // of the priority list
  const CrackRegion region = crackRegion(sim, settings.handles, crackRun(c, plane), plane);

  CutOptions options;
  options.snap = reach < fracture.minBreakRadius ? kSmallClusterSnap : settings.fracture.snap;
  options.seat = settings.fracture.seat;
  options.seatOuterSurface = settings.fracture.seatOuterSurface;
  options.fixedVertices = &sim.vertices.pinned;
  options.vertexTets = &sim.vertexTets;
  TopologyChange change;
  std::pair<uint32_t, std::vector<uint32_t>> pieces;  // the piece cut, and its parts' ids if it broke
  {
    ScopedTimer timer(prof.fractureMs[StepProfile::kCut]);
    change = cutRegion(sim.mesh, sim.vertexTets, plane, region.tets, options, fallback, fracture.minPieceVolume);
  }
  sim.deadTets += change.cut.killedTets.size();
  if (change.empty()) return {CutOutcome::Nothing, false};
  {
    ScopedTimer timer(prof.fractureMs[StepProfile::kSeparate]);
    separateCut(sim.mesh, sim.vertexTets, change);
    if (change.empty()) {
      // Its crack opened nothing (separateCut): the mesh is as it was. The
      // region cools down as after a cut, so the same blocked crack is not
      // tried again at once, and no event is logged.
      coolDownAt(region.vertices);
      return {CutOutcome::Stopped, false};
    }
    sim.vertices.append(change.parents);
    releaseCopiesOffGrips(sim, settings.handles, change);
    tetDensities(sim.tetDensity);
    updateMassesAt(sim.mesh, sim.vertexTets, change.changedVertices, settings.material.density, sim.tetDensity);
    sim.vertices.updateHandleMasses(sim.mesh);
  }
  // Every vertex of the region and every new vertex: their clusters cool
  // down, and the priority list starts next to them.
  std::vector<uint32_t> touched = region.vertices;
  for (std::size_t v = change.firstNewVertex; v < sim.mesh.vertexCount(); ++v) touched.push_back(uint32_t(v));
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  {
    ScopedTimer timer(prof.fractureMs[StepProfile::kRebuild]);
    rebuildClustersAround(change, touched, brokenRotation);
  }
  {
    ScopedTimer timer(prof.fractureMs[StepProfile::kSeparate]);
    topologyChanged();
    pieces = updatePieces(ctx, change, centerVertex);
  }
  if (!change.separates()) {  // refined only: the mesh changed, nothing broke
    compactIfDue(change);
    return {CutOutcome::Refined, change.compaction.has_value()};
  }
  markReleased(touched);
  updatePriorityList(touched, plane, reach);
  logEvent(ctx, change, centerVertex, lambdaMax, plane, touched, std::move(pieces));
  compactIfDue(change);
  return {CutOutcome::Cut, change.compaction.has_value()};
}

void World::State::markReleased(const std::vector<uint32_t>& touched) {
  // The pieces themselves are found in the next step, from current labels
  // (a later cut of this step may split them again).
  if (!(settings.fracture.recoil < 1.0)) return;
  sim.releaseSeeds.insert(sim.releaseSeeds.end(), touched.begin(), touched.end());
}

void World::State::rebuildClustersAround(const TopologyChange& change, const std::vector<uint32_t>& touched,
                                         const RestQuat& brokenRotation) {
  // Rebuilt: the clusters centred at a changed vertex or next to one (a
  // member's mass or the 1-ring changed); every other is kept (Jacobi
  // weights divide by how many clusters hold a vertex, so
  // rebuildClustersAt also reweighs the clusters around a changed count).
  // Warm starts and cooldowns carry over by centre vertex; edge vertices
  // start from the broken cluster's rotation (copies from their original's).
  const TetMesh& mesh = sim.mesh;
  const uint32_t first = change.firstNewVertex;
  std::vector<uint32_t> centers = change.changedVertices;
  for (uint32_t v : change.changedVertices)
    for (const uint32_t* t = sim.vertexTets.begin(v); t != sim.vertexTets.end(v); ++t)
      centers.insert(centers.end(), mesh.tets[*t].begin(), mesh.tets[*t].end());
  std::sort(centers.begin(), centers.end());
  centers.erase(std::unique(centers.begin(), centers.end()), centers.end());
  // The cluster each centre had before the cut (a new vertex: its first parent's).
  auto previousOf = [&](const ClusterSet& cs, uint32_t v) {
    const uint32_t o = v < first ? v : change.parents[v - first][0];
    const uint32_t k = o < cs.clusterOfVertex.size() ? cs.clusterOfVertex[o] : kInvalidIndex;
    return k != kInvalidIndex && cs.valid[k] ? k : kInvalidIndex;
  };
  std::vector<uint32_t> previous(centers.size());
  for (std::size_t i = 0; i < centers.size(); ++i) previous[i] = previousOf(sim.clusters, centers[i]);
  const WeightMode mode = weightModeFor(settings.solver.sweep);
  // Old clusters stay in the arrays (invalidated, not overwritten) after a
  // local rebuild, so their state is read from there; after a rebuild of
  // everything, from the old set.
  ClusterSet old;
  const ClusterSet* from = &sim.clusters;
  if (double(centers.size()) > kFullRebuildShare * double(mesh.vertexCount())) {
    // A cut through most of the mesh: one rebuild of everything is cheaper
    // than many local ones (and gives the same clusters).
    old = std::move(sim.clusters);
    from = &old;
    sim.clusters = rebuildKeepingState(old, mesh, sim.vertexTets, mode);
  } else {
    rebuildClustersAt(sim.clusters, mesh, sim.vertexTets, centers, mode);
  }
  ClusterSet& clusters = sim.clusters;
  for (std::size_t i = 0; i < centers.size(); ++i) {
    const uint32_t v = centers[i], k = clusters.clusterOfVertex[v];
    if (k == kInvalidIndex) continue;
    if (v >= first && change.parents[v - first][0] != change.parents[v - first][1]) {  // an edge vertex
      clusters.rotation[k] = brokenRotation;
      clusters.rotationWarm[k] = 1;
    } else if (previous[i] != kInvalidIndex) {
      // Warm start, cooldown and the last sweep's stretch (for a later
      // crack in the same step to run through: multi mode).
      copyClusterState(clusters, k, *from, previous[i]);
    }
  }
  coolDownAt(touched);
  if (deadClusterFraction(clusters) > kCompactDeadFraction) rebuildAllClusters();
}

void World::State::coolDownAt(const std::vector<uint32_t>& vertices) {
  ClusterSet& clusters = sim.clusters;
  for (uint32_t v : vertices) {
    const uint32_t k = v < clusters.clusterOfVertex.size() ? clusters.clusterOfVertex[v] : kInvalidIndex;
    if (k != kInvalidIndex) clusters.cooldown[k] = settings.fracture.cooldownSteps;
  }
}

std::pair<uint32_t, std::vector<uint32_t>> World::State::updatePieces(const StepContext& ctx,
                                                                      const TopologyChange& change,
                                                                      uint32_t centerVertex) {
  // Split locally: the labels are current for every vertex that existed
  // before the cut (the centre vertex among them).
  PieceLabels& pieces = sim.pieces;
  std::vector<uint32_t> seeds(change.separation.copies);
  seeds.insert(seeds.end(), change.separation.copyOf.begin(), change.separation.copyOf.end());
  const uint32_t piece = pieces.vertexPiece[centerVertex], before = pieces.count;
  const uint32_t id = pieces.id[piece];
  splitPiecesAfterCut(sim.mesh, sim.vertexTets, seeds, piece, pieces.vertexPiece, pieces.count);
  for (uint32_t v : change.changedVertices)
    if (!sim.mesh.vertexValid[v]) pieces.vertexPiece[v] = kInvalidIndex;
  return {id, pieces.renameParts(piece, before, ctx.step, ctx.tNext)};
}

void World::State::updatePriorityList(const std::vector<uint32_t>& touched, const CutPlane& plane, float reach) {
  // Thesis §4.3 step 6: vertices next to the region, near the plane, whose
  // clusters the crack would run into next. In thesis mode with
  // fracture.run=false the fronts of earlier cuts stay (the thesis keeps
  // the last cut's): with that one only, the rest of the crack's edge was
  // forgotten, and where that spot stalled the crack stayed in the piece
  // as a slit. A running crack keeps the last cut's front: kept, they made
  // the default setting worse (docs/fracture-quality.md).
  std::vector<uint32_t>& vertices = fracture.priorityVertices;
  std::vector<uint32_t>& planes = fracture.priorityPlanes;
  const uint32_t planeIndex = uint32_t(fracture.crackPlanes.size());  // logEvent adds the plane next
  std::vector<std::pair<uint32_t, uint32_t>> entries;
  if (!settings.fracture.run && settings.fracture.mode == FractureMode::Thesis)  // the others, less this cut's
    for (std::size_t i = 0; i < vertices.size(); ++i)
      if (!std::binary_search(touched.begin(), touched.end(), vertices[i])) entries.emplace_back(vertices[i], planes[i]);
  for (uint32_t v : touched)
    for (const uint32_t* t = sim.vertexTets.begin(v); t != sim.vertexTets.end(v); ++t)
      for (uint32_t u : sim.mesh.tets[*t]) {
        if (std::binary_search(touched.begin(), touched.end(), u)) continue;
        if (std::abs(plane.distance(sim.mesh.restPos[u].cast<double>())) <= reach) entries.emplace_back(u, planeIndex);
      }
  std::sort(entries.begin(), entries.end());
  entries.erase(std::unique(entries.begin(), entries.end()), entries.end());
  vertices.resize(entries.size());
  planes.resize(entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) std::tie(vertices[i], planes[i]) = entries[i];
}

void World::State::logEvent(const StepContext& ctx, const TopologyChange& change, uint32_t centerVertex,
                            float lambdaMax, const CutPlane& plane, const std::vector<uint32_t>& touched,
                            std::pair<uint32_t, std::vector<uint32_t>> pieces) {
  FractureEvent event;
  event.piece = pieces.first;
  event.newPieces = std::move(pieces.second);
  event.step = ctx.step;
  event.timeSeconds = ctx.tNext;
  event.centerVertex = centerVertex;
  event.lambdaMax = lambdaMax;
  event.restNormal = plane.normal.cast<float>();
  event.restPoint = plane.point.cast<float>();
  event.tetsCut = uint32_t(change.cut.killedTets.size());
  event.tetsAdded = uint32_t(change.cut.newTets.size());
  event.verticesAdded = uint32_t(sim.mesh.vertexCount() - change.firstNewVertex);
  event.crackFaces = uint32_t(change.cut.crackFaces.size());
  event.snappedVertices = uint32_t(change.cut.snappedVertices);
  event.alongFaces = change.followedFaces;
  fracture.log.push_back(std::move(event));
  fracture.crackPlanes.push_back(plane);
  // Where this crack is: a later cluster continues the plane only near it.
  std::array<Vec3f, 2> box{sim.mesh.restPos[centerVertex], sim.mesh.restPos[centerVertex]};
  for (uint32_t v : touched) {
    const Vec3f& x = sim.mesh.restPos[v];
    box[0] = {std::min(box[0].x, x.x), std::min(box[0].y, x.y), std::min(box[0].z, x.z)};
    box[1] = {std::max(box[1].x, x.x), std::max(box[1].y, x.y), std::max(box[1].z, x.z)};
  }
  fracture.crackExtents.push_back(box);
}

void World::State::compactIfDue(TopologyChange& change) {
  if (!(double(sim.deadTets) > kCompactDeadFraction * double(sim.mesh.tetCount()))) return;
  ScopedTimer timer(profile.fractureMs[StepProfile::kCompact]);
  change.compaction = compact();
}

CompactionMap World::State::compact() {
  CompactionMap map = compactMesh(sim.mesh);
  sim.deadTets = 0;
  sim.vertices.remap(map.vertex, sim.mesh.vertexCount());
  sim.work = sim.mesh.pos;
  // The lists keep their order (compaction keeps the vertices'), so the
  // fronts stay sorted; a front entry keeps its crack.
  std::vector<uint32_t>& front = fracture.priorityVertices;
  std::vector<uint32_t>& frontCrack = fracture.priorityPlanes;
  std::size_t n = 0;
  for (std::size_t i = 0; i < front.size(); ++i) {
    if (map.vertex[front[i]] == kInvalidIndex) continue;
    front[n] = map.vertex[front[i]];
    frontCrack[n++] = frontCrack[i];
  }
  front.resize(n);
  frontCrack.resize(n);
  n = 0;
  for (uint32_t v : sim.releaseSeeds)
    if (map.vertex[v] != kInvalidIndex) sim.releaseSeeds[n++] = map.vertex[v];
  sim.releaseSeeds.resize(n);
  // Clusters are rebuilt from the compacted mesh, as after a cut; warm
  // starts and cooldowns follow their centre vertex.
  sim.vertexTets = buildVertexTets(sim.mesh);
  sim.clusters =
      rebuildKeepingState(sim.clusters, sim.mesh, sim.vertexTets, weightModeFor(settings.solver.sweep), map.vertex);
  ++fracture.compactions;
  topologyChanged();
  sim.pieces.remap(map.vertex, sim.mesh.vertexCount());
  return map;
}

}  // namespace csmfrac
