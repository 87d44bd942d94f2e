// Rigid motions of the rest shape are fixed points of shape matching: every
// cluster's stretch is 1 and the goals equal the positions (DESIGN §5).
// A uniform stretch, by contrast, must read as that stretch at any scale.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "csmfrac/mesh_io.hpp"
#include "csmfrac/world.hpp"
#include "sim/sweeps.hpp"
#include "test_meshes.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

using test::toEigen;
using test::toVec3f;

struct SweepOutcome {
  double maxStretchError = 0.0;  // max |lambdaMax - 1|
  double maxMove = 0.0;          // max |p_after - p_before| / size
  double maxRotationError = 0.0; // max angle between cluster rotation and the applied one
  double maxCentroidError = 0.0; // max |c - (R c0 + t)| / size
};

SweepOutcome sweepRigidlyMoved(const TetMesh& mesh, SweepType sweep, const Eigen::Matrix3d& rotation,
                               const Eigen::Vector3d& translation, int coldRotationIterations) {
  ClusterSet cs = test::clustersOf(
      mesh, sweep == SweepType::Jacobi ? WeightMode::MassOverClusterCount : WeightMode::Mass);
  EXPECT_GT(cs.validCount(), 0u);
  std::vector<Vec3f> p(mesh.vertexCount());
  for (std::size_t v = 0; v < p.size(); ++v)
    p[v] = toVec3f(rotation * toEigen(mesh.restPos[v]) + translation);
  const std::vector<Vec3f> before = p;
  std::vector<uint8_t> pinned(p.size(), 0);
  SweepParams params;  // one sweep, cold rotations, analysis on
  params.coldRotationIterations = coldRotationIterations;
  JacobiScratch scratch;
  if (sweep == SweepType::GaussSeidel)
    sweepGaussSeidel(cs, p, pinned, params);
  else
    sweepJacobi(cs, p, pinned, params, scratch);

  const double size = test::restDiagonal(mesh);
  SweepOutcome out;
  for (std::size_t v = 0; v < p.size(); ++v)
    out.maxMove = std::max(out.maxMove, (toEigen(p[v]) - toEigen(before[v])).norm() / size);
  for (std::size_t c = 0; c < cs.size(); ++c) {
    if (!cs.valid[c]) continue;
    out.maxStretchError = std::max(out.maxStretchError, std::abs(double(cs.lambdaMax[c]) - 1.0));
    Quatf q = {cs.rotation[c].w, cs.rotation[c].x, cs.rotation[c].y, cs.rotation[c].z};
    Eigen::Matrix3d r;
    Mat3f m = q.toMatrix();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r(i, j) = m(i, j);
    out.maxRotationError = std::max(out.maxRotationError, test::rotationAngle(r, rotation));
    Eigen::Vector3d expected = rotation * toEigen(cs.restCentroid[c]) + translation;
    out.maxCentroidError = std::max(out.maxCentroidError, (toEigen(cs.centroid[c]) - expected).norm() / size);
  }
  return out;
}

struct RigidLimits {
  double stretch, move, rotation, centroid;
};

// Enough cold iterations for every cluster to converge: the worst clusters of
// a Kuhn grid (on the box edges, Aqq condition ~9.5) contract the rotation
// error by only ~0.73 per Müller update and need ~43 updates from the
// quaternion of Apq.
constexpr int kConvergedColdIterations = 100;
// Measured worst over both sweeps, three rotations, the grid at three
// scales and the TetGen cube: stretch 6.9e-6 (cube494, Gauss-Seidel; grids
// 5.2e-6), move 3.4e-6, rotation 1.0e-5 rad, centroid 2.1e-6 (relative to
// the box diagonal; positions sit up to 2.6 diagonals from the origin, so
// float resolution there is ~3e-7).
constexpr RigidLimits kConvergedLimits{1e-5, 1e-5, 3e-5, 5e-6};

void expectRigidFixedPoint(const TetMesh& mesh, const std::string& what, int coldIterations = kConvergedColdIterations,
                           RigidLimits limits = kConvergedLimits) {
  std::mt19937 rng(2019);
  const double size = test::restDiagonal(mesh);
  for (SweepType sweep : {SweepType::GaussSeidel, SweepType::Jacobi}) {
    for (int trial = 0; trial < 3; ++trial) {
      // Large rotations included: 2.5 rad and a half turn.
      double angle = trial == 0 ? 0.3 : (trial == 1 ? 2.5 : M_PI);
      Eigen::Matrix3d r = Eigen::AngleAxisd(angle, test::randomUnit(rng)).toRotationMatrix();
      Eigen::Vector3d t = Eigen::Vector3d(0.7, -1.3, 2.1) * size;
      SweepOutcome o = sweepRigidlyMoved(mesh, sweep, r, t, coldIterations);
      std::string label = what + " " + toString(sweep) + " angle " + testing::PrintToString(angle);
      test::measured(label + " stretch error", o.maxStretchError);
      test::measured(label + " relative move", o.maxMove);
      test::measured(label + " rotation error", o.maxRotationError);
      test::measured(label + " relative centroid error", o.maxCentroidError);
      EXPECT_LT(o.maxStretchError, limits.stretch) << label;
      EXPECT_LT(o.maxMove, limits.move) << label;
      EXPECT_LT(o.maxRotationError, limits.rotation) << label;
      EXPECT_LT(o.maxCentroidError, limits.centroid) << label;
    }
  }
}

TEST(SimSweeps, RigidMotionIsFixedPointGridBox) {
  expectRigidFixedPoint(test::gridBox({0, 0, 0}, {1.0, 0.5, 0.75}, 4, 2, 3), "grid 1 m");
}

// The same box at 1 cm and 1 mm: cluster matrices scale with mass * length^2
// (~5e-10 and ~5e-15 here), which must not change the answer. (Before the
// relative guard in extractRotation, the 1 mm box failed by up to 1.5 rad.)
TEST(SimSweeps, RigidMotionIsFixedPointSmallScale) {
  expectRigidFixedPoint(test::gridBox({0, 0, 0}, {0.01, 0.005, 0.0075}, 4, 2, 3), "grid 1 cm");
  expectRigidFixedPoint(test::gridBox({0, 0, 0}, {0.001, 0.0005, 0.00075}, 4, 2, 3), "grid 1 mm");
}

// With the default cap of 30 cold updates the slowest clusters stop up to
// 2e-4 rad short. Jacobi is unaffected (each cluster's stretch is second
// order in its own rotation error), but Gauss-Seidel writes those goals back
// and later clusters read a slightly deformed shape.
TEST(SimSweeps, RigidMotionDefaultColdIterations) {
  expectRigidFixedPoint(test::gridBox({0, 0, 0}, {1.0, 0.5, 0.75}, 4, 2, 3), "grid 1 m, 30 cold", 30,
                        RigidLimits{1.5e-4, 4e-5, 3e-4, 2e-5});  // measured 4.4e-5, 1.0e-5, 7.8e-5, 6.9e-6
}

TEST(SimSweeps, RigidMotionIsFixedPointCube494) {
  if (!test::hasCube494()) GTEST_SKIP() << test::cube494Path() << " not present";
  TetMesh mesh = buildTetMesh(readTetGen(test::cube494Path()), 1000.0);
  ASSERT_EQ(mesh.vertexCount(), 495u);  // data/README.md: 495 vertices, 1944 tets
  expectRigidFixedPoint(mesh, "cube494");
}

// Uniform stretch by 1.3 along a rest-frame axis, then a rotation. With the
// Jacobi sweep's analysis (every vertex pinned, so the sweep's result,
// which the analysis reads, is the deformed mesh: this checks the analysis,
// not the sweep) every cluster reads the same affine deformation F = R D.
// sym(R_c^T F) has its largest eigenvalue at most the largest singular value
// of F (1.3), with equality when the cluster's polar rotation R_c is R; R_c
// differs from R by the small angle the anisotropy of Aqq causes.
TEST(SimSweeps, UniformStretchReadsAsPrincipalStretch) {
  for (double scale : {1.0, 0.001}) {
    TetMesh mesh = test::gridBox({0, 0, 0}, {scale, scale, scale}, 3, 3, 3);
    ClusterSet cs = test::clustersOf(mesh, WeightMode::MassOverClusterCount);
    Eigen::Matrix3d r = Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    Eigen::Matrix3d stretch = Eigen::Vector3d(1.0, 1.3, 1.0).asDiagonal();
    std::vector<Vec3f> p(mesh.vertexCount());
    for (std::size_t v = 0; v < p.size(); ++v) p[v] = toVec3f(r * stretch * toEigen(mesh.restPos[v]));
    std::vector<uint8_t> pinned(p.size(), 1);
    SweepParams params;
    JacobiScratch scratch;
    sweepJacobi(cs, p, pinned, params, scratch);
    double lo = 1e9, hi = 0.0, worstNormal = 1.0;
    for (std::size_t c = 0; c < cs.size(); ++c) {
      ASSERT_TRUE(cs.valid[c]);
      lo = std::min(lo, double(cs.lambdaMax[c]));
      hi = std::max(hi, double(cs.lambdaMax[c]));
      worstNormal = std::min(worstNormal, double(std::abs(cs.crackNormalRest[c].y)));
    }
    test::measured("scale " + testing::PrintToString(scale) + " lambda min", lo);
    test::measured("scale " + testing::PrintToString(scale) + " lambda max", hi);
    test::measured("scale " + testing::PrintToString(scale) + " min |n.y|", worstNormal);
    // Measured at both scales: 1.2961 .. 1.3000, |n.y| >= 0.9991.
    EXPECT_LT(hi, 1.3 + 1e-5) << "scale " << scale;
    EXPECT_GT(lo, 1.29) << "scale " << scale;
    EXPECT_GT(worstNormal, 0.998) << "scale " << scale;
  }
}

// With alpha = 1 a free, undeformed, spinning and translating object moves
// rigidly (DESIGN §5). What is not rigid is the explicit position update
// x += dt v of a rotating velocity field, which stretches radii by about
// (|omega| dt)^2 / 2 each step before the next step's matching removes it.
TEST(WorldRigid, AlphaOneSpinningObjectStaysRigid) {
  for (SweepType sweep : {SweepType::GaussSeidel, SweepType::Jacobi}) {
    TetMesh mesh = test::gridBox({-0.5, -0.5, -0.5}, {1.0, 1.0, 1.0}, 3, 3, 3);
    // About the grid's 3-fold axis (1, 1, 1), a principal axis of the Kuhn
    // mesh's inertia, so the exact motion is a steady spin.
    const Eigen::Vector3d omega = Eigen::Vector3d(1, 1, 1).normalized() * 1.5, linear(0.3, 0.0, 0.1);
    const Eigen::Vector3d c0 = test::restCentroid(mesh);
    test::setRigidVelocity(mesh, linear, omega, c0);
    World world(std::move(mesh), test::freeSettings(sweep, 10, 1.0));
    const int steps = 120;
    double worstStrain = 0.0, worstLambda = 0.0;
    for (int i = 0; i < steps; ++i) {
      world.step();
      worstStrain = std::max(worstStrain, test::maxEdgeStrain(world.mesh(), world.positions()));
      for (std::size_t c = 0; c < world.clusters().size(); ++c)
        if (world.clusters().valid(c)) worstLambda = std::max(worstLambda, double(world.clusters().lambdaMax(c)));
    }
    const double seconds = world.time();
    test::RigidFit fit = test::fitRigid(world.mesh(), world.positions());
    Eigen::Matrix3d expected = Eigen::AngleAxisd(omega.norm() * seconds, omega.normalized()).toRotationMatrix();
    const double rotationError = test::rotationAngle(fit.rotation, expected);
    const Eigen::Vector3d centroid = fit.rotation * c0 + fit.translation;
    const double centroidError = (centroid - (c0 + linear * seconds)).norm();
    const std::string label = toString(sweep);
    test::measured(label + " max edge strain", worstStrain);
    test::measured(label + " max lambdaMax - 1", worstLambda - 1.0);
    test::measured(label + " rigid fit residual", fit.maxResidual);
    test::measured(label + " rotation error (rad)", rotationError);
    test::measured(label + " centroid error (m)", centroidError);
    // Measured (GS / Jacobi): strain 8.5e-4 / 1.2e-3 (the per-step
    // extrapolation alone is (|omega| dt)^2 / 2 = 3.1e-4 radially),
    // lambdaMax - 1 1.1e-5 / 1.1e-4 (10 Jacobi sweeps remove less of it),
    // final rigid-fit residual 1.3e-5 m / 1.0e-3 m on the 1 m cube.
    EXPECT_LT(worstStrain, 2e-3) << label;
    EXPECT_LT(worstLambda, 1.0 + 3e-4) << label;
    EXPECT_LT(fit.maxResidual, 2e-3) << label;
    // It did spin (by |omega| t = 3 rad) and translate, at the right rate.
    // Measured: 1.7e-2 / 9.3e-3 rad (see WorldMomentum.FreeSpinKeepsAngularMomentum
    // for the small remaining spin loss) and 4.5e-4 / 3.7e-4 m over 0.63 m
    // of travel (float round-off drift of the linear momentum).
    EXPECT_LT(rotationError, 0.03) << label;
    EXPECT_LT(centroidError, 1e-3) << label;
  }
}

}  // namespace
}  // namespace csmfrac
