// The fracture stage of a world step: which clusters break, and on which
// plane (thesis §4.3 selection; the cut itself is fracture_apply.cpp).
//
// Cooldowns tick first: a cluster that broke, or whose break cut nothing,
// waits cooldown_steps steps before it may break again.
//
// Thesis mode: one cut per step, the candidate with the largest stretch,
// except that a cluster ahead of a crack (the priority list of §4.3 step
// 6: the last cut's, or with fracture.run=false every cut's) goes
// first while it is stretched across that crack past the front's threshold
// and at least priority_ratio times as much as the largest candidate
// (selectThesis). A pick that cuts nothing is not the
// end of the step: the next one is tried, kThesisAttempts at most. Multi mode: up to
// max_per_step clusters, largest first, each at least a cluster radius from
// the cracks made earlier in the step, with its stretch and direction
// measured again on the current mesh before it breaks (the thesis's §7.2
// stretching problem is the reason to offer it).
//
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
// centred within its radius of the plane (crackRun).
//
// Which plane (robust-fracture issue). A new crack is normal to the
// largest stretch of the broken cluster's neighbourhood (its own and the
// clusters centred at its members, weighted by mass and by how far each
// is past 1), not of the cluster alone, whose direction depends on how
// the mesh lies around its centre (crackNormal). A cluster near a crack it
// is pulled across continues that crack's plane (crackPlaneFor): cracks
// grow flat instead of turning with every cut. Any other crack starts
// through the cluster's rest centroid, moved along its normal into the
// neck nearest it within fracture.neck cluster radii (weakestSection).
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "core/sym_eigen3.hpp"
#include "fracture/weakest_section.hpp"
#include "sim/colliders.hpp"
#include "sim/shape_match.hpp"
#include "world/world_state.hpp"

namespace csmfrac {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Picks tried in one thesis-mode step before it gives up: a front that has
// stopped costs a few cheap tries, never a pass over every candidate.
constexpr int kThesisAttempts = 4;
// Two cracks are one when their normals are within 25 degrees and the new
// cluster's centroid lies within its radius of the old plane: closer than
// that, two planes would leave slivers between them that never join.
const double kSameCrackCos = std::cos(25.0 * kPi / 180.0);
// A crack runs on through a cluster stretched within 45 degrees of the
// plane's normal: further off, the cluster is being pulled along the crack,
// not across it.
const double kRunCos = std::cos(45.0 * kPi / 180.0);

// Continuing a crack logs its plane again, so two front entries can name
// one plane under two event indices.
bool samePlane(const CutPlane& a, const CutPlane& b) {
  return a.point.x == b.point.x && a.point.y == b.point.y && a.point.z == b.point.z && a.normal.x == b.normal.x &&
         a.normal.y == b.normal.y && a.normal.z == b.normal.z;
}

// Vertex v leaves the front of `plane` (every entry that names it).
void leaveFront(FractureState& fracture, uint32_t v, const CutPlane& plane) {
  std::vector<uint32_t>& vertices = fracture.priorityVertices;
  std::vector<uint32_t>& planes = fracture.priorityPlanes;
  std::size_t at = std::lower_bound(vertices.begin(), vertices.end(), v) - vertices.begin();
  while (at < vertices.size() && vertices[at] == v) {
    if (!samePlane(fracture.crackPlanes[planes[at]], plane)) {
      ++at;
      continue;
    }
    vertices.erase(vertices.begin() + std::ptrdiff_t(at));
    planes.erase(planes.begin() + std::ptrdiff_t(at));
  }
}

// The stretch of cluster c across a plane of unit rest normal n: n^T S n.
float normalStretch(const ClusterSet& clusters, uint32_t c, const Vec3d& n) {
  const std::array<float, 6>& s = clusters.stretch[c];
  return float(s[0] * n.x * n.x + s[1] * n.y * n.y + s[2] * n.z * n.z +
               2.0 * (s[3] * n.x * n.y + s[4] * n.x * n.z + s[5] * n.y * n.z));
}

}  // namespace

void World::State::stageFracture(const StepContext& ctx) {
  ClusterSet& clusters = sim.clusters;
  for (uint32_t c = 0; c < clusters.size(); ++c)
    if (clusters.valid[c] && clusters.cooldown[c] > 0) --clusters.cooldown[c];
  if (!settings.fracture.enabled) return;
  const std::size_t eventsBefore = fracture.log.size();
  if (settings.fracture.mode == FractureMode::Thesis)
    selectThesis(ctx);
  else if (!fracture.candidates.empty())
    selectMulti(ctx);
  if (fracture.log.size() > eventsBefore) pushOutAfterCuts(ctx);
}

// A cut puts its new vertices on the edges it crosses and snaps some old
// ones onto its plane, after the contact stage; a straight edge of a piece
// bent around a collider's corner runs inside it (measured: a vertex 4.6
// cm inside a post a slab folded over). Every free vertex goes back out as
// the contact stage put them (from where it would have been at the step's
// start), so no vertex ends a step inside a collider. Not by its path: a
// start guessed from a velocity the contact impulses turned round (a
// bounce) lies inside or past what it bounced off, and a path from there
// would carry the vertex through a thin collider.
void World::State::pushOutAfterCuts(const StepContext& ctx) {
  TetMesh& mesh = sim.mesh;
  if (sim.colliders.empty()) return;
  ContactSolve& cs = sim.contactSolve;
  cs.start.resize(mesh.vertexCount());
  cs.near.clear();
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    cs.start[v] = mesh.pos[v] - mesh.vel[v] * ctx.dt;
    if (mesh.vertexValid[v] && !sim.vertices.pinned[v]) cs.near.push_back(uint32_t(v));
  }
  pushOut(sim.colliders, sim.colliderEnd, sim.colliderStart, cs.near, cs.start, mesh.pos, false);
}

void World::State::selectThesis(const StepContext& ctx) {
  // A front cluster continues its crack on the same plane, so one crack
  // grows into one flat surface instead of a staircase of facets (the
  // thesis reuses the broken cluster's direction for its neighbours).
  // The front is the priority list (thesis §4.3 step 6, which keeps the
  // last cut's; with fracture.run=false every cut's here:
  // updatePriorityList). A front cluster breaks once it is stretched
  // across its crack's plane past the
  // threshold, and with fracture.run=false (no running crack to carry the
  // front) already past the running crack's threshold, 1 + run_fraction
  // (threshold - 1), not only past the threshold: the stress at a crack's tip is far above what the coarse
  // clusters there measure, and a front that waits for the full threshold
  // lets the ligament ahead of it stretch into taffy and the grips start
  // cracks of their own. It wins while that stretch is at least
  // priority_ratio times the largest candidate's; past that the largest
  // goes first (the thesis's §7.1.2 clusters that stretch on while the
  // front is served). A front pick that cuts nothing has stopped there, so
  // its vertex leaves the front of that plane; any other pick that cuts
  // nothing cools down.
  const FractureSettings& fs = settings.fracture;
  const std::vector<FractureCandidate>& candidates = fracture.candidates;
  std::vector<uint32_t>& priority = fracture.priorityVertices;
  const float strongest = candidates.empty() ? 0.0f : candidates.front().lambdaMax;
  struct Pick {
    uint32_t cluster;
    float stretch;
    uint32_t crack;  // the crack a front pick continues (its plane's index); kInvalidIndex: a candidate
    Vec3f normal;    // a candidate's crack normal (a front pick takes the crack's plane)
  };
  std::vector<Pick> order;
  const std::vector<uint32_t>& priorityPlane = fracture.priorityPlanes;
  {
    const ClusterSet& clusters = sim.clusters;
    for (std::size_t i = 0; i < priority.size(); ++i) {
      const uint32_t v = priority[i];
      const uint32_t k = v < clusters.clusterOfVertex.size() ? clusters.clusterOfVertex[v] : kInvalidIndex;
      if (k == kInvalidIndex || clusters.cooldown[k] > 0) continue;
      const float front = fs.run ? float(clusterThreshold(k)) : runThreshold(k);
      const float across = std::max(front, float(fs.priorityRatio) * strongest);
      const float stretch = normalStretch(clusters, k, fracture.crackPlanes[priorityPlane[i]].normal);
      if (stretch >= across) order.push_back({k, stretch, priorityPlane[i], Vec3f{}});
    }
    std::sort(order.begin(), order.end(), [](const Pick& a, const Pick& b) {
      if (a.stretch != b.stretch) return a.stretch > b.stretch;
      return a.cluster != b.cluster ? a.cluster < b.cluster : a.crack < b.crack;
    });
    // One try per cluster and plane (the same plane gives the same stretch,
    // so its entries are next to each other).
    const std::vector<CutPlane>& planes = fracture.crackPlanes;
    order.erase(std::unique(order.begin(), order.end(),
                            [&](const Pick& a, const Pick& b) {
                              return a.cluster == b.cluster && samePlane(planes[a.crack], planes[b.crack]);
                            }),
                order.end());
  }
  for (const FractureCandidate& c : candidates) order.push_back({c.cluster, c.lambdaMax, kInvalidIndex, c.restNormal});
  const std::size_t tries = std::min(order.size(), std::size_t(kThesisAttempts));
  for (std::size_t i = 0; i < tries; ++i) {
    const Pick& pick = order[i];
    const bool continuesCrack = pick.crack != kInvalidIndex;
    const uint32_t center = sim.clusters.centerVertex[pick.cluster];
    const CutPlane plane =
        continuesCrack ? fracture.crackPlanes[pick.crack] : crackPlaneFor(pick.cluster, pick.normal);
    const CutOutcome outcome =
        applyFracture(ctx, pick.cluster, sim.clusters.lambdaMax[pick.cluster], plane,
                      continuesCrack ? FaceFallback::Never : FaceFallback::Follow)
            .outcome;
    const bool stopped = outcome == CutOutcome::Stopped;
    // Cut nothing, or made a crack that cannot open: a front pick leaves its
    // front; any other cools down (a stopped one's region already has). A
    // stopped pick ends the step's tries, as a cut does.
    if (continuesCrack && (outcome == CutOutcome::Nothing || stopped)) leaveFront(fracture, center, plane);
    if (outcome != CutOutcome::Nothing && !stopped) return;  // cut, or cluster ids changed
    if (!continuesCrack && !stopped) sim.clusters.cooldown[pick.cluster] = fs.cooldownSteps;
    if (stopped) return;
  }
}

void World::State::selectMulti(const StepContext& ctx) {
  const FractureSettings& fs = settings.fracture;
  ClusterSet& clusters = sim.clusters;
  // Candidates by centre vertex, since cluster ids change with every rebuild.
  struct Pending {
    uint32_t center;
    Vec3f restCentroid;
    float radius;
  };
  std::vector<Pending> pending;
  for (const FractureCandidate& c : fracture.candidates)
    pending.push_back({clusters.centerVertex[c.cluster], c.restCentroid, clusterRadius(clusters, c.cluster)});
  std::vector<std::pair<Vec3f, float>> cracks;  // rest centroid and radius of the cuts made this step
  int made = 0;
  for (const Pending& p : pending) {
    if (made >= fs.maxPerStep) break;
    bool near = false;
    for (const auto& [point, radius] : cracks) near = near || norm(point - p.restCentroid) < std::max(radius, p.radius);
    if (near) continue;
    // The cluster around this vertex now (it may have been rebuilt, and a
    // compaction may have renumbered the vertices: then stop for this step).
    if (p.center >= clusters.clusterOfVertex.size()) break;
    const uint32_t c = clusters.clusterOfVertex[p.center];
    if (c == kInvalidIndex || clusters.cooldown[c] > 0) continue;
    // Measured again on the mesh as the earlier cuts left it. The fit is
    // the cluster's newest, so it also becomes its warm start. With a
    // modulus its rotation is the compliant sweeps' (sim/compliance.hpp),
    // for the clusters the step's compliance was prepared for; a cluster
    // an earlier cut of this step rebuilt has none yet and takes Apq's.
    const std::vector<RotationMetric>& metric = sim.compliance.metric;
    const bool measured = c < metric.size();  // empty without a modulus
    ClusterFit fit = fitCluster(clusters, c, sim.mesh.pos.data(), settings.solver.rotationIterations,
                                settings.solver.coldRotationIterations, false, measured ? metric.data() : nullptr);
    analyzeStretch(clusters, c, fit);
    if (!(clusters.lambdaMax[c] > float(clusterThreshold(c)))) continue;
    cracks.emplace_back(clusters.restCentroid[c], p.radius);
    const CutReport report =
        applyFracture(ctx, c, clusters.lambdaMax[c], crackPlaneFor(c, crackNormal(c)), FaceFallback::Follow);
    if (report.outcome == CutOutcome::Nothing) {
      clusters.cooldown[c] = fs.cooldownSteps;
      continue;
    }
    made += report.outcome == CutOutcome::Cut;
    if (report.compacted) break;  // vertex ids in `pending` are stale
  }
}

CutPlane World::State::crackPlaneFor(uint32_t c, const Vec3f& restNormal) const {
  // A crack grows in its own plane while the material at its front is
  // pulled across it (mode I): a cluster within its radius of an existing
  // crack plane, stretched across that plane past the running crack's
  // threshold, continues it, whatever its own stretch direction. Otherwise
  // cracks that start a little apart would leave parallel slivers between
  // them that never join, and a front would turn with every cut (the
  // clusters there are pulled in every direction by the crack beside
  // them). Only a cluster that is not pulled across any nearby crack
  // starts a plane of its own.
  const ClusterSet& clusters = sim.clusters;
  const Vec3d point = clusters.restCentroid[c].cast<double>();
  const Vec3d normal = normalized(restNormal.cast<double>());
  const float across = runThreshold(c);
  const CutPlane* best = nullptr;
  const double radius = clusterRadius(clusters, c);
  double bestDistance = radius;
  for (std::size_t i = 0; i < fracture.crackPlanes.size(); ++i) {
    const CutPlane& p = fracture.crackPlanes[i];
    // Only a crack near the cluster (its cut's region, grown by the
    // cluster's radius): a plane is not a crack beyond where it was cut.
    if (!nearCrack(i, point, radius)) continue;
    const bool sameDirection = std::abs(dot(p.normal, normal)) >= kSameCrackCos;
    if (!sameDirection && !(normalStretch(clusters, c, p.normal) > across)) continue;
    const double d = std::abs(dot(point - p.point, p.normal));
    if (d < bestDistance) {
      bestDistance = d;
      best = &p;
    }
  }
  if (best) return *best;
  // A new crack, through the neck nearest the cluster within neck radii
  // (fracture/weakest_section.hpp): the cluster that reads the most is
  // often on a notch's flank, not at its root. Not beside another crack:
  // a section there stops at that crack, and shrinks as it nears it as if
  // the material necked (a second crack 2 cm from the first, measured on
  // clamped_beam_side_pull). Nearer than the cluster's radius plus the
  // reach, a moved plane could land against it.
  const double reach = settings.fracture.neck * radius;
  if (!(reach > 0.0)) return CutPlane{point, normal};
  for (std::size_t i = 0; i < fracture.crackPlanes.size(); ++i)
    if (nearCrack(i, point, radius + reach)) return CutPlane{point, normal};
  std::vector<uint32_t> seeds;
  for (uint32_t s = clusters.offsets[c]; s < clusters.offsets[c + 1]; ++s) {
    const uint32_t v = clusters.memberVertex[s];
    seeds.insert(seeds.end(), sim.vertexTets.begin(v), sim.vertexTets.end(v));
  }
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  // Four tries per cluster radius each way, at most a quarter radius apart:
  // finer than a notch's flank is long on the meshes measured.
  const int steps = std::max(1, int(std::ceil(4.0 * settings.fracture.neck)));
  return weakestSection(sim.mesh, sim.vertexTets, seeds, CutPlane{point, normal}, reach, steps);
}

bool World::State::nearCrack(std::size_t crack, const Vec3d& point, double margin) const {
  const std::array<Vec3f, 2>& box = fracture.crackExtents[crack];
  return point.x >= box[0].x - margin && point.y >= box[0].y - margin && point.z >= box[0].z - margin &&
         point.x <= box[1].x + margin && point.y <= box[1].y + margin && point.z <= box[1].z + margin;
}

float World::State::runThreshold(uint32_t c) const {
  const double threshold = clusterThreshold(c);
  if (std::isinf(threshold)) return std::numeric_limits<float>::infinity();  // an object that does not break
  return float(1.0 + settings.fracture.runFraction * (threshold - 1.0));
}

Vec3f World::State::crackNormal(uint32_t c) const {
  // The stretch of the cluster and of the clusters centred at its members,
  // averaged by mass and by how far each is stretched past 1 (relaxed
  // clusters beside an open crack say nothing of the load): one cluster's
  // direction depends on how the mesh
  // happens to lie around its centre (a corner tet, a sliver), the
  // neighbourhood's on the load. The crack starts where one cluster
  // passes the threshold, across the direction its neighbourhood is
  // pulled in.
  const ClusterSet& clusters = sim.clusters;
  std::array<double, 6> sum{};
  double total = 0.0;
  for (uint32_t s = clusters.offsets[c]; s < clusters.offsets[c + 1]; ++s) {
    const uint32_t v = clusters.memberVertex[s];
    const uint32_t k = v < clusters.clusterOfVertex.size() ? clusters.clusterOfVertex[v] : kInvalidIndex;
    if (k == kInvalidIndex || !clusters.valid[k]) continue;
    const double w = std::max(0.0, double(clusters.lambdaMax[k]) - 1.0) / double(clusters.invTotalWeight[k]);
    for (int i = 0; i < 6; ++i) sum[i] += w * double(clusters.stretch[k][i]);
    total += w;
  }
  if (!(total > 0.0)) return clusters.crackNormalRest[c];
  for (double& x : sum) x /= total;
  const Mat3d mean{{sum[0], sum[3], sum[4]}, {sum[3], sum[1], sum[5]}, {sum[4], sum[5], sum[2]}};
  return symmetricEigen(mean).maxVector.cast<float>();
}

std::vector<uint32_t> World::State::crackRun(uint32_t c, const CutPlane& plane) const {
  std::vector<uint32_t> run{c};
  if (!settings.fracture.run) return run;
  const ClusterSet& clusters = sim.clusters;
  const std::vector<uint32_t>& clusterOf = clusters.clusterOfVertex;
  const float threshold = runThreshold(c);  // its neighbours are of its object
  std::unordered_set<uint32_t> seen{c};
  for (std::size_t i = 0; i < run.size(); ++i) {
    const uint32_t k = run[i];
    for (uint32_t s = clusters.offsets[k]; s < clusters.offsets[k + 1]; ++s) {
      const uint32_t v = clusters.memberVertex[s];
      const uint32_t n = v < clusterOf.size() ? clusterOf[v] : kInvalidIndex;
      if (n == kInvalidIndex || !seen.insert(n).second) continue;
      if (clusters.cooldown[n] > 0 || !(clusters.lambdaMax[n] > threshold)) continue;
      if (std::abs(dot(normalized(clusters.crackNormalRest[n].cast<double>()), plane.normal)) < kRunCos) continue;
      if (std::abs(plane.distance(clusters.restCentroid[n].cast<double>())) > clusterRadius(clusters, n)) continue;
      run.push_back(n);
    }
  }
  return run;
}

}  // namespace csmfrac
