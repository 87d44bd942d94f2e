// material.youngs_modulus (src/sim/compliance.hpp): clusters as springs of a
// Young's modulus, solved XPBD-style in the sweeps. The material is then
// the modulus's, not the iteration count's or the sweep's: a cantilever
// sags as beam theory says, at any iteration count that converges and with
// any sweep, and a force stretches a bar by about F L / (E A).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "csmfrac/error.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"
#include "mesh/adjacency.hpp"
#include "sim/clusters.hpp"
#include "sim/compliance.hpp"
#include "sim/sweeps.hpp"
#include "test_meshes.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

constexpr double kLength = 2.0, kSide = 0.4, kDensity = 1000.0, kYoungs = 4e6;

// The 2 x 0.4 x 0.4 bar on a 20 x 4 x 4 grid with its x = 0 face held.
WorldSettings barSettings(SweepType sweep, int iterations, double youngs) {
  WorldSettings s = test::heldBarSettings(sweep, iterations);
  s.material.youngsModulus = youngs;
  s.material.density = kDensity;
  s.solver.damping = 2.0;
  return s;
}

TetMesh bar() { return test::gridBox({0, 0, 0}, {kLength, kSide, kSide}, 20, 4, 4, kDensity); }

// Mean of `measure` over the second second of two, from rest.
template <typename Measure>
double settledMean(World& world, Measure measure) {
  double sum = 0.0;
  for (int i = 0; i < 120; ++i) {
    world.step();
    if (i >= 60) sum += measure();
  }
  return sum / 60.0;
}

double tipSag(SweepType sweep, int iterations, double youngs) {
  World world(bar(), barSettings(sweep, iterations, youngs));
  std::vector<uint32_t> tip;
  for (uint32_t v = 0; v < world.mesh().vertexCount(); ++v)
    if (world.restPositions()[v].x > float(kLength) - 0.01f) tip.push_back(v);
  EXPECT_EQ(tip.size(), 25u);
  return settledMean(world, [&] {
    double s = 0.0;
    for (uint32_t v : tip) s += double(world.restPositions()[v].y) - double(world.positions()[v].y);
    return s / double(tip.size());
  });
}

// Euler-Bernoulli: a cantilever under its own weight sags
// rho g A L^4 / (8 E I) at its tip, I = side^4 / 12: 0.368 m at 4 MPa.
// Measured at 100 Gauss-Seidel iterations: 0.314 m, 15% short: this grid
// has 4 cells across the section and bends stiffer than the continuum
// (40 x 8 x 8 cells sag 0.358 m at 600 iterations,
// docs/fracture-quality.md); the thesis's rigid update gives 0.075 m, the
// iteration count's stiffness. The first version of the modulus, with the
// thesis's goals (an anisotropic material, see sim/compliance.hpp), gave
// 0.358 m here but stretched 11% too far under a force.
TEST(Compliance, CantileverSagsAsBeamTheorySays) {
  const double area = kSide * kSide, inertia = std::pow(kSide, 4) / 12.0;
  const double theory = kDensity * 9.81 * area * std::pow(kLength, 4) / (8.0 * kYoungs * inertia);
  const double sag = tipSag(SweepType::GaussSeidel, 100, kYoungs);
  test::measured("beam theory sag", theory);
  test::measured("Gauss-Seidel sag at 4 MPa", sag);
  EXPECT_GT(sag, 0.8 * theory);
  EXPECT_LT(sag, theory);
  // Three times as stiff sags a third as far (0.106 m measured at 300
  // iterations, which 12 MPa needs to converge; 0.330 m at 4 MPa and 300).
  const double sag300 = tipSag(SweepType::GaussSeidel, 300, kYoungs);
  const double stiffer = tipSag(SweepType::GaussSeidel, 300, 3.0 * kYoungs);
  test::measured("Gauss-Seidel sag at 12 MPa", stiffer);
  EXPECT_NEAR(stiffer, sag300 / 3.0, 0.05 * sag300 / 3.0);
}

// Once converged, the material does not depend on the iteration count or
// the sweep. Measured at 4 MPa: Gauss-Seidel 0.314 m at 100 iterations and
// 0.330 at 300; coloured 0.315; Chebyshev Jacobi 0.310.
// The rigid update at 100 / 300 iterations: 0.075 / 0.025 m
// (Gauss-Seidel), 0.053 m (Jacobi).
TEST(Compliance, StiffnessIsTheModulusNotTheIterationsOrTheSweep) {
  const double gs = tipSag(SweepType::GaussSeidel, 100, kYoungs);
  const double gs300 = tipSag(SweepType::GaussSeidel, 300, kYoungs);
  const double colored = tipSag(SweepType::ColoredGaussSeidel, 100, kYoungs);
  const double jacobi = tipSag(SweepType::Jacobi, 100, kYoungs);
  test::measured("sag GS 100", gs);
  test::measured("sag GS 300", gs300);
  test::measured("sag coloured 100", colored);
  test::measured("sag Jacobi 100", jacobi);
  EXPECT_NEAR(gs300, gs, 0.07 * gs);
  EXPECT_NEAR(colored, gs, 0.03 * gs);
  EXPECT_NEAR(jacobi, gs, 0.03 * gs);
  // The rigid update's stiffness is its iteration count's: three times the
  // sweeps, a third of the sag.
  const double rigid = tipSag(SweepType::GaussSeidel, 100, 0.0);
  const double rigid300 = tipSag(SweepType::GaussSeidel, 300, 0.0);
  EXPECT_LT(rigid300, 0.5 * rigid);
}

// A force F along the bar, on its free end, no gravity: the bar stretches
// by about F L' / (E A), L' the length between the held face and the loaded
// layer. With the thesis's rigid update the force acts after the sweeps and
// only drags its own vertices out, by (a - A) dt^2 / alpha a step.
double stretchUnderForce(double youngs, double force, SweepType sweep = SweepType::GaussSeidel, double alpha = 0.9) {
  WorldSettings s = barSettings(sweep, 100, youngs);
  s.material.alpha = alpha;
  s.solver.gravity = {0.0, 0.0, 0.0};
  s.handles.push_back(test::forceBox("load", {kLength - 0.01, -1, -1}, {kLength + 0.01, 2, 2}, {force, 0, 0}, 1e9));
  World world(bar(), s);
  std::vector<uint32_t> mid;
  for (uint32_t v = 0; v < world.mesh().vertexCount(); ++v)
    if (std::abs(world.restPositions()[v].x - 1.9f) < 0.01f) mid.push_back(v);
  EXPECT_EQ(mid.size(), 25u);
  auto meanX = [&](const std::vector<uint32_t>& ids) {
    double sum = 0.0;
    for (uint32_t v : ids) sum += double(world.positions()[v].x) - double(world.restPositions()[v].x);
    return sum / double(ids.size());
  };
  // The layer at x = 1.9, inside the material, not the loaded face itself.
  return settledMean(world, [&] { return meanX(mid); });
}

// Measured at 10% strain: 0.189 m against 0.19; alpha 0.5 0.181 (not quite
// converged at 100 iterations), coloured 0.188, Jacobi 0.190; the rigid
// update: 0.004 m (the material is as stiff as its 100 sweeps make it).
// The first version of the modulus (the thesis's goals, an anisotropic
// material) stretched 0.211 m: this grid's clusters on the faces and edges
// are long along the bar and were soft along it.
TEST(Compliance, AForceStretchesABarByFLOverEA) {
  const double area = kSide * kSide, force = 0.1 * kYoungs * area;  // 10% strain
  const double expected = force * 1.9 / (kYoungs * area);            // 0.19 m at x = 1.9
  const double stretch = stretchUnderForce(kYoungs, force);
  const double rigid = stretchUnderForce(0.0, force);
  test::measured("stretch at x = 1.9 under 0.1 E A", stretch);
  test::measured("the same, rigid update", rigid);
  EXPECT_NEAR(stretch, expected, 0.04 * expected);
  EXPECT_LT(rigid, 0.25 * expected);
  // Twice the force, twice the stretch (linear in F).
  EXPECT_NEAR(stretchUnderForce(kYoungs, 2.0 * force), 2.0 * stretch, 0.1 * stretch);
  // The modulus, not alpha nor the sweep, sets it.
  const double softAlpha = stretchUnderForce(kYoungs, force, SweepType::GaussSeidel, 0.5);
  const double colored = stretchUnderForce(kYoungs, force, SweepType::ColoredGaussSeidel);
  const double jacobi = stretchUnderForce(kYoungs, force, SweepType::Jacobi);
  test::measured("alpha 0.5", softAlpha);
  test::measured("coloured", colored);
  test::measured("Jacobi", jacobi);
  EXPECT_NEAR(softAlpha, stretch, 0.07 * stretch);  // 4.1% measured
  EXPECT_NEAR(colored, stretch, 0.03 * stretch);
  EXPECT_NEAR(jacobi, stretch, 0.03 * stretch);
}

// beta = alpha rho tr(A) / (3 E dt^2 V), V the cluster's share of the
// volume; the shares of all clusters add up to the mesh's volume. The
// cluster counts are counted here again, from the member lists.
TEST(Compliance, BetaFollowsTheModulusAndTheClusterShape) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {1.0, 1.0, 1.0}, 2, 2, 2, kDensity);
  const ClusterSet cs = buildClusters(mesh, buildOneRing(mesh, buildVertexTets(mesh)), WeightMode::Mass);
  const double dt = 1.0 / 60.0, alpha = 0.9;
  ClusterCompliance a, b, off;
  prepareCompliance(cs, mesh.mass, {kYoungs, kDensity, dt, alpha}, a);
  prepareCompliance(cs, mesh.mass, {2.0 * kYoungs, kDensity, dt, alpha}, b);
  prepareCompliance(cs, mesh.mass, {0.0, kDensity, dt, alpha}, off);
  ASSERT_TRUE(a.enabled());
  EXPECT_FALSE(off.enabled());
  EXPECT_EQ(a.lambda.size(), cs.memberCount());
  std::vector<int> holders(mesh.vertexCount(), 0);
  for (uint32_t v : cs.memberVertex) ++holders[v];
  double shares = 0.0;
  for (uint32_t c = 0; c < cs.size(); ++c) {
    double trA = 0.0, share = 0.0;
    for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) {
      const Vec3f q = cs.memberRestOffset[s];
      const uint32_t v = cs.memberVertex[s];
      trA += double(mesh.mass[v]) * double(q.x * q.x + q.y * q.y + q.z * q.z);
      share += double(mesh.mass[v]) / double(holders[v]);
    }
    shares += share / kDensity;
    EXPECT_NEAR(a.beta[c], alpha * kDensity * trA / (3.0 * kYoungs * dt * dt * share), 1e-6 * a.beta[c]) << c;
    EXPECT_NEAR(b.beta[c], 0.5 * a.beta[c], 1e-6 * a.beta[c]) << c;
  }
  EXPECT_NEAR(shares, 1.0, 1e-6);
}

// The shape offsets make every cluster's affine energy isotropic: with
// M q = q - d, M A = sum w (q - d) q^T is tr(A) / 3 I, save along a
// direction whose spread is under a third of the mean, which M stiffens by
// kMaxShapeScale only; the per-cluster metric is that M; each slot's moment
// is Aqq^-1 d, its gain 1 / max(1, 1 - w q^T Aqq^-1 d) and its step
// -gain / (1 + gain beta). The cells are long along x, so the 1-rings are
// not isotropic (16 of the 45 are within the limit, 29 past it).
TEST(Compliance, ShapeOffsetsMakeTheAffineEnergyIsotropic) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {2.0, 0.6, 0.6}, 4, 2, 2, kDensity);
  const ClusterSet cs = buildClusters(mesh, buildOneRing(mesh, buildVertexTets(mesh)), WeightMode::Mass);
  ClusterCompliance comp;
  prepareCompliance(cs, mesh.mass, {kYoungs, kDensity, 1.0 / 60.0, 0.9}, comp);
  ASSERT_EQ(comp.shapeRest.size(), cs.memberCount());
  ASSERT_EQ(comp.metric.size(), cs.size());
  int isotropic = 0, flat = 0, geared = 0;
  for (uint32_t c = 0; c < cs.size(); ++c) {
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero(), ma = Eigen::Matrix3d::Zero(), metric, invAqq;
    for (int k = 0; k < 9; ++k) {
      metric(k % 3, k / 3) = double(comp.metric[c][std::size_t(k)]);
      invAqq(k % 3, k / 3) = double(cs.invAqq[c][std::size_t(k)]);
    }
    for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) {
      const Eigen::Vector3d q = test::toEigen(cs.memberRestOffset[s]);
      const Eigen::Vector3d mq = test::toEigen(comp.shapeRest[s]);
      const Eigen::Vector3d d = q - mq;
      const double w = double(cs.memberWeight[s]);
      a += w * q * q.transpose();
      ma += w * mq * q.transpose();
      EXPECT_LE((metric * q - mq).norm(), 1e-5 * q.norm()) << c;  // a centre vertex at the centroid has q = 0
      EXPECT_LT((test::toEigen(comp.shapeMoment[s]) - invAqq * d).norm(), 1e-4 * (invAqq * d).norm() + 1e-9) << c;
      const double gain = 1.0 / std::max(1.0, 1.0 - w * q.dot(invAqq * d));
      EXPECT_NEAR(comp.gain[s], gain, 1e-5) << c;
      EXPECT_NEAR(comp.step[s], -gain / (1.0 + gain * comp.beta[c]), 1e-5) << c;
      geared += gain < 0.999 ? 1 : 0;
    }
    const double mean = a.trace() / 3.0;
    const Eigen::Vector3d spread = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(a).eigenvalues();
    if (spread(0) * kMaxShapeScale >= mean * 1.001) {
      ++isotropic;
      EXPECT_LT((ma - mean * Eigen::Matrix3d::Identity()).norm(), 1e-4 * mean) << c;
    } else if (spread(0) * kMaxShapeScale < mean * 0.999) {
      ++flat;  // M A's smallest eigenvalue is 3 spread(0), under the mean
      const Eigen::Vector3d held = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (ma + ma.transpose())).eigenvalues();
      EXPECT_NEAR(held(0), kMaxShapeScale * spread(0), 1e-4 * mean) << c;
      EXPECT_NEAR(held(2), mean, 1e-4 * mean) << c;
    }
  }
  EXPECT_GT(isotropic, 0);
  EXPECT_GT(flat, 0);
  EXPECT_GT(geared, 0);  // some steps are divided by h > 1
}

// The coarse TetGen bar pulled along x with fracture off: every cluster
// reads about the same stretch, on the held face too. Measured at step 105
// (0.7 m of pull), the largest over the mean: Gauss-Seidel 1.049, coloured
// 1.048, Jacobi 1.046, and the largest on the held face over the mean
// 1.037, 1.035, 1.008; with the thesis's goals (the first version of the
// modulus) 1.097, 1.098, 1.088, all on the held face, where the bar tore.
TEST(Compliance, AHeldFaceReadsNoMoreThanTheBar) {
  for (const char* sweep : {"gauss_seidel", "gauss_seidel_colored", "jacobi"}) {
    const Scene scene = loadScene(std::string(CSMFRAC_SOURCE_DIR) + "/scenes/stress/bar_tetgen_coarse.json",
                                  {"material.youngs_modulus=4e6", "fracture.enabled=false",
                                   std::string("solver.sweep=") + sweep});
    World world = makeSceneWorld(scene);
    for (int i = 0; i < 105; ++i) world.step();
    const ClusterView view = world.clusters();
    double sum = 0.0, largest = 0.0, face = 0.0;
    int count = 0, onFace = 0;
    for (uint32_t c = 0; c < view.size(); ++c) {
      if (!view.valid(c)) continue;
      const double l = view.lambdaMax(c);
      sum += l;
      ++count;
      largest = std::max(largest, l);
      if (world.restPositions()[view.centerVertex(c)].x < 0.1f) {
        face = std::max(face, l);
        ++onFace;
      }
    }
    ASSERT_GT(onFace, 0);
    const double mean = sum / count;
    test::measured(std::string(sweep) + ": largest stretch over the mean", largest / mean);
    test::measured(std::string(sweep) + ": largest on the held face over the mean", face / mean);
    EXPECT_GT(mean, 1.25) << sweep;  // the bar is stretched
    EXPECT_LT(largest / mean, 1.07) << sweep;
    EXPECT_LT(face / mean, 1.06) << sweep;
  }
}

// A compliant sweep needs all of the compliance: beta alone is refused
// (the Gauss-Seidel sweeps would read no step, Jacobi would mix models).
TEST(Compliance, ASweepRefusesBetaWithoutTheRest) {
  TetMesh mesh = bar();
  ClusterSet cs = buildClusters(mesh, buildOneRing(mesh, buildVertexTets(mesh)), WeightMode::Mass);
  ClusterCompliance compliance;
  prepareCompliance(cs, mesh.mass, {kYoungs, kDensity, 1.0 / 60.0, 0.9}, compliance);
  std::vector<Vec3f> p = mesh.pos;
  const std::vector<uint8_t> pinned(p.size(), 0);
  SweepParams params;
  params.iterations = 1;
  params.beta = compliance.beta.data();
  params.lambda = compliance.lambda.data();
  EXPECT_THROW(sweepGaussSeidel(cs, p, pinned, params), Error);
  JacobiScratch scratch;
  EXPECT_THROW(sweepJacobi(cs, p, pinned, params, scratch), Error);
  ClusterColoring coloring;
  EXPECT_THROW(sweepColoredGaussSeidel(cs, p, pinned, params, coloring), Error);
  useCompliance(params, compliance);
  EXPECT_NO_THROW(sweepGaussSeidel(cs, p, pinned, params));
}

// The library refuses a modulus the scene reader would (NaN included).
TEST(Compliance, TheWorldRefusesAModulusOutOfRange) {
  for (double bad : {0.5, -1.0, 2e12, std::nan("")}) {
    try {
      World world(bar(), barSettings(SweepType::GaussSeidel, 10, bad));
      ADD_FAILURE() << bad << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("material.youngs_modulus"), std::string::npos) << e.what();
    }
  }
}

// The compliant sweeps give the same bits on 1 and 2 threads (the
// threshold lowered so that the 2 x 0.4 x 0.4 bar's clusters split).
TEST(Compliance, ThreadCountDoesNotChangeTheResult) {
  for (SweepType sweep : {SweepType::Jacobi, SweepType::ColoredGaussSeidel}) {
    std::vector<Vec3f> result[2];
    for (int threads : {1, 2}) {
      ClusterSet cs = buildClusters(bar(), buildOneRing(bar(), buildVertexTets(bar())),
                                    sweep == SweepType::Jacobi ? WeightMode::MassOverClusterCount : WeightMode::Mass);
      TetMesh mesh = bar();
      std::vector<Vec3f> p = mesh.pos;
      for (Vec3f& x : p) x = {x.x * 1.2f, x.y, x.z + 0.1f * x.x * x.x};  // stretched and bent
      std::vector<uint8_t> pinned(p.size(), 0);
      for (std::size_t v = 0; v < p.size(); ++v) pinned[v] = mesh.restPos[v].x < 0.01f;
      ClusterCompliance compliance;
      prepareCompliance(cs, mesh.mass, {kYoungs, kDensity, 1.0 / 60.0, 0.9}, compliance);
      SweepParams params;
      params.iterations = 13;
      params.threads = threads;
      params.minClustersPerThread = 1;
      params.chebyshevRho = sweep == SweepType::Jacobi ? 0.99f : 0.0f;
      useCompliance(params, compliance);
      if (sweep == SweepType::Jacobi) {
        JacobiScratch scratch;
        sweepJacobi(cs, p, pinned, params, scratch);
      } else {
        ClusterColoring coloring;
        sweepColoredGaussSeidel(cs, p, pinned, params, coloring);
      }
      result[threads - 1] = p;
    }
    for (std::size_t v = 0; v < result[0].size(); ++v) {
      ASSERT_EQ(result[0][v].x, result[1][v].x) << toString(sweep) << " vertex " << v;
      ASSERT_EQ(result[0][v].y, result[1][v].y) << toString(sweep) << " vertex " << v;
      ASSERT_EQ(result[0][v].z, result[1][v].z) << toString(sweep) << " vertex " << v;
    }
  }
}

}  // namespace
}  // namespace csmfrac
