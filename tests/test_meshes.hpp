// Meshes and measurements shared by the core and sim tests: grid boxes, the
// optional TetGen cube from data/, rigid transforms, edge lengths, momenta
// and the best rigid fit (Kabsch, in double) of a deformed configuration.
// The settings of the scenes the tests run are in test_scenes.hpp.
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "sim/clusters.hpp"
#include "csmfrac/mesh_io.hpp"
#include "csmfrac/tet_mesh.hpp"
#include "mesh/adjacency.hpp"

namespace csmfrac::test {

// Records a measured quantity with the test (in the XML report) and prints it
// when CSMFRAC_TEST_VERBOSE is set, so tolerances can be re-measured.
inline void measured(const std::string& name, double value) {
  ::testing::Test::RecordProperty(name, std::to_string(value));
  if (std::getenv("CSMFRAC_TEST_VERBOSE")) std::printf("  [measured] %s = %.3e\n", name.c_str(), value);
}

inline TetMesh gridBox(const Vec3d& origin, const Vec3d& size, int nx, int ny, int nz, double density = 1000.0) {
  return buildTetMesh(makeGridBox(origin, size, nx, ny, nz), density);
}

inline ClusterSet clustersOf(const TetMesh& mesh, WeightMode mode) {
  Csr vertexTets = buildVertexTets(mesh);
  return buildClusters(mesh, buildOneRing(mesh, vertexTets), mode);
}

// The TetGen cube another part of the project ships in data/ (may be absent).
inline std::string cube494Path() { return std::string(CSMFRAC_SOURCE_DIR) + "/data/cube494.node"; }
inline bool hasCube494() { return std::filesystem::exists(cube494Path()); }

inline Eigen::Vector3d toEigen(const Vec3f& v) { return {double(v.x), double(v.y), double(v.z)}; }
inline Eigen::Vector3d toEigen(const Vec3d& v) { return {v.x, v.y, v.z}; }
inline Vec3f toVec3f(const Eigen::Vector3d& v) { return {float(v.x()), float(v.y()), float(v.z())}; }

inline Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

inline Eigen::Vector3d randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n;
  Eigen::Vector3d v(n(rng), n(rng), n(rng));
  return v.normalized();
}

// Angle of the rotation that takes a to b (robust near 0 and near pi).
inline double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  Eigen::Quaterniond q(Eigen::Matrix3d(a.transpose() * b));
  q.normalize();
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

// Bounding-box diagonal of the rest shape: the length scale of tolerances.
inline double restDiagonal(const TetMesh& mesh) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const Vec3f& p : mesh.restPos) {
    lo = lo.cwiseMin(toEigen(p));
    hi = hi.cwiseMax(toEigen(p));
  }
  return (hi - lo).norm();
}

// Unique edges of the valid tets, as sorted vertex pairs.
inline std::vector<std::pair<uint32_t, uint32_t>> tetEdges(const TetMesh& mesh) {
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    const Tet& tet = mesh.tets[t];
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) edges.emplace_back(std::min(tet[i], tet[j]), std::max(tet[i], tet[j]));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

// Largest |l - l0| / l0 over the tet edges.
inline double maxEdgeStrain(const TetMesh& mesh, std::span<const Vec3f> pos) {
  double worst = 0.0;
  for (auto [a, b] : tetEdges(mesh)) {
    double l0 = (toEigen(mesh.restPos[a]) - toEigen(mesh.restPos[b])).norm();
    double l = (toEigen(pos[a]) - toEigen(pos[b])).norm();
    worst = std::max(worst, std::abs(l - l0) / l0);
  }
  return worst;
}

struct RigidFit {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // x ~ R x0 + t
  double maxResidual = 0.0;                               // max |R x0 + t - x|
};

// Mass-weighted best rigid fit of `pos` to the rest shape (Kabsch via SVD).
inline RigidFit fitRigid(const TetMesh& mesh, std::span<const Vec3f> pos) {
  double m = 0.0;
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero(), c = Eigen::Vector3d::Zero();
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (!mesh.vertexValid[v]) continue;
    m += mesh.mass[v];
    c0 += mesh.mass[v] * toEigen(mesh.restPos[v]);
    c += mesh.mass[v] * toEigen(pos[v]);
  }
  c0 /= m;
  c /= m;
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (!mesh.vertexValid[v]) continue;
    h += mesh.mass[v] * (toEigen(pos[v]) - c) * (toEigen(mesh.restPos[v]) - c0).transpose();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  if ((u * svd.matrixV().transpose()).determinant() < 0) u.col(2) *= -1.0;
  RigidFit fit;
  fit.rotation = u * svd.matrixV().transpose();
  fit.translation = c - fit.rotation * c0;
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (!mesh.vertexValid[v]) continue;
    Eigen::Vector3d r = fit.rotation * toEigen(mesh.restPos[v]) + fit.translation - toEigen(pos[v]);
    fit.maxResidual = std::max(fit.maxResidual, r.norm());
  }
  return fit;
}

struct Momentum {
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();   // sum m v
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();  // sum m x cross v, about the origin
};

inline Momentum momentum(const TetMesh& mesh, std::span<const Vec3f> pos, std::span<const Vec3f> vel) {
  Momentum out;
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (!mesh.vertexValid[v]) continue;
    Eigen::Vector3d mv = double(mesh.mass[v]) * toEigen(vel[v]);
    out.linear += mv;
    out.angular += toEigen(pos[v]).cross(mv);
  }
  return out;
}

// Mass-weighted rest centroid.
inline Eigen::Vector3d restCentroid(const TetMesh& mesh) {
  double m = 0.0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (!mesh.vertexValid[v]) continue;
    m += mesh.mass[v];
    c += mesh.mass[v] * toEigen(mesh.restPos[v]);
  }
  return c / m;
}

// Velocity field of a rigid motion: v = linear + omega x (x0 - centre).
inline void setRigidVelocity(TetMesh& mesh, const Eigen::Vector3d& linear, const Eigen::Vector3d& omega,
                             const Eigen::Vector3d& centre) {
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
    mesh.vel[v] = toVec3f(linear + omega.cross(toEigen(mesh.pos[v]) - centre));
}

}  // namespace csmfrac::test
