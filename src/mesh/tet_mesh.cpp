// Validation of raw meshes and the volume/mass bookkeeping.
//
// Masses always come from rest volumes (density * vol / 4 per vertex), so the
// total mass equals density times the total rest volume by construction, and
// fracture keeps it so by recomputing masses from the split tets.
#include <algorithm>
#include <limits>
#include <cmath>
#include <cstdio>
#include <unordered_map>
#include <unordered_set>

#include "csmfrac/error.hpp"
#include "csmfrac/tet_mesh.hpp"
#include "mesh/face_key.hpp"

namespace csmfrac {

namespace {

std::string where(const RawTetMesh& raw, std::size_t tet) {
  std::size_t line = tet < raw.tetLine.size() ? raw.tetLine[tet] : 0;
  return locate(raw.source.empty() ? "mesh" : raw.source, line, "tet " + std::to_string(tet) + " ");
}

struct TetKeyHash {
  std::size_t operator()(const Tet& t) const {
    uint64_t h = 1469598103934665603ull;
    for (uint32_t v : t) h = (h ^ v) * 1099511628211ull;
    return std::size_t(h);
  }
};

// A tet mesh is a 3-manifold: a face belongs to at most two tets, and two
// tets that share one lie on opposite sides of it (so they wind it in
// opposite directions). Otherwise tets overlap, and no boundary is closed.
void checkFaces(const RawTetMesh& raw, const std::vector<Tet>& tets) {
  struct Use {
    uint32_t tet;
    bool odd;
    int count;
  };
  std::unordered_map<FaceKey, Use, FaceKeyHash> faces;
  faces.reserve(tets.size() * 3);
  for (std::size_t t = 0; t < tets.size(); ++t) {
    for (const auto& f : kTetFaces) {
      bool odd = false;
      FaceKey key = sortedFaceKey(tets[t][f[0]], tets[t][f[1]], tets[t][f[2]], &odd);
      auto [it, inserted] = faces.try_emplace(key, Use{uint32_t(t), odd, 0});
      Use& use = it->second;
      ++use.count;
      if (inserted) continue;
      char face[80];
      std::snprintf(face, sizeof face, "(%u, %u, %u)", key.a, key.b, key.c);
      if (use.count > 2)
        throw Error(ErrorKind::Mesh, where(raw, t) + "is the third tet on face " + std::string(face) + " (a face joins at most two)");
      if (use.odd == odd)
        throw Error(ErrorKind::Mesh, where(raw, t) + "overlaps tet " + std::to_string(use.tet) +
                                         ": both lie on the same side of their shared face " + std::string(face));
    }
  }
}

}  // namespace

std::size_t TetMesh::validVertexCount() const {
  return std::size_t(std::count(vertexValid.begin(), vertexValid.end(), uint8_t(1)));
}

std::size_t TetMesh::validTetCount() const {
  return std::size_t(std::count(tetValid.begin(), tetValid.end(), uint8_t(1)));
}

double signedTetVolume(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d) {
  return dot(b - a, cross(c - a, d - a)) / 6.0;
}

double signedTetVolume(const Vec3f& a, const Vec3f& b, const Vec3f& c, const Vec3f& d) {
  return signedTetVolume(a.cast<double>(), b.cast<double>(), c.cast<double>(), d.cast<double>());
}

namespace {

// Signed volume of raw tet t; throws when it is degenerate: tiny relative
// to the cube of its longest edge (flat or collapsed).
double checkedVolume(const RawTetMesh& raw, std::size_t t) {
  const Tet& tet = raw.tets[t];
  const Vec3d* p[4] = {&raw.points[tet[0]], &raw.points[tet[1]], &raw.points[tet[2]], &raw.points[tet[3]]};
  double longest = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) longest = std::max(longest, squaredNorm(*p[i] - *p[j]));
  longest = std::sqrt(longest);
  const double vol = signedTetVolume(*p[0], *p[1], *p[2], *p[3]);
  if (std::abs(vol) <= 1e-9 * longest * longest * longest) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", vol);
    throw Error(ErrorKind::Mesh, where(raw, t) + "is degenerate (volume " + buf + ")");
  }
  return vol;
}

}  // namespace

TetMesh buildTetMesh(const RawTetMesh& raw, double density, BuildReport* report) {
  const std::string source = raw.source.empty() ? "mesh" : raw.source;
  if (raw.points.empty()) throw Error(ErrorKind::Mesh, source + ": mesh has no vertices");
  if (raw.tets.empty()) throw Error(ErrorKind::Mesh, source + ": mesh has no tetrahedra");
  if (!(density > 0.0) || !std::isfinite(density))
    throw Error(ErrorKind::Usage, source + ": density must be positive and finite");

  for (std::size_t i = 0; i < raw.points.size(); ++i) {
    if (!isFinite(raw.points[i]))
      throw Error(ErrorKind::Mesh, source + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
    // The simulation is in single precision: a larger coordinate would turn
    // infinite, and its tets would be reported as degenerate instead.
    for (int k = 0; k < 3; ++k)
      if (std::abs(raw.points[i][k]) > double(std::numeric_limits<float>::max())) {
        char value[64];
        std::snprintf(value, sizeof value, " (%c = %g)", "xyz"[k], raw.points[i][k]);
        throw Error(ErrorKind::Mesh, source + ": vertex " + std::to_string(i) +
                                         " has a coordinate beyond single-precision range" + value);
      }
  }

  BuildReport localReport;
  TetMesh mesh;
  mesh.source = source;
  mesh.tets.reserve(raw.tets.size());
  std::unordered_set<Tet, TetKeyHash> seen;
  seen.reserve(raw.tets.size() * 2);
  const std::size_t n = raw.points.size();
  for (std::size_t t = 0; t < raw.tets.size(); ++t) {
    Tet tet = raw.tets[t];
    for (uint32_t v : tet) {
      if (v >= n)
        throw Error(ErrorKind::Mesh, where(raw, t) + "references vertex " + std::to_string(v) +
                                         " but the mesh has " + std::to_string(n) + " vertices");
    }
    Tet sorted = tet;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      throw Error(ErrorKind::Mesh, where(raw, t) + "repeats a vertex (degenerate)");
    if (!seen.insert(sorted).second)
      throw Error(ErrorKind::Mesh, where(raw, t) + "duplicates an earlier tet");

    if (checkedVolume(raw, t) < 0.0) {
      std::swap(tet[2], tet[3]);
      ++localReport.reorientedTets;
    }
    mesh.tets.push_back(tet);
  }

  mesh.restPos.resize(n);
  for (std::size_t i = 0; i < n; ++i) mesh.restPos[i] = raw.points[i].cast<float>();
  mesh.pos = mesh.restPos;
  mesh.vel.assign(n, Vec3f{});
  mesh.tetValid.assign(mesh.tets.size(), 1);
  mesh.faceTag.assign(mesh.tets.size(), {FaceTag::Surface, FaceTag::Surface, FaceTag::Surface, FaceTag::Surface});

  // Float rounding of coordinates can flip a barely valid tet; check again.
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    const Tet& tet = mesh.tets[t];
    double vol = signedTetVolume(mesh.restPos[tet[0]], mesh.restPos[tet[1]], mesh.restPos[tet[2]], mesh.restPos[tet[3]]);
    if (!(vol > 0.0)) throw Error(ErrorKind::Mesh, where(raw, t) + "is degenerate in single precision");
  }
  checkFaces(raw, mesh.tets);

  computeRestVolumesAndMasses(mesh, density);
  localReport.unusedVertices = n - mesh.validVertexCount();
  if (report) *report = localReport;
  return mesh;
}

void computeRestVolumesAndMasses(TetMesh& mesh, std::span<const double> tetDensity, double density) {
  const std::size_t nv = mesh.vertexCount();
  std::vector<double> mass(nv, 0.0);
  mesh.tetRestVolume.resize(mesh.tets.size());
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    const Tet& tet = mesh.tets[t];
    double vol = signedTetVolume(mesh.restPos[tet[0]], mesh.restPos[tet[1]], mesh.restPos[tet[2]], mesh.restPos[tet[3]]);
    mesh.tetRestVolume[t] = vol;
    if (!mesh.tetValid[t]) continue;
    const double rho = tetDensity.empty() ? density : tetDensity[t];
    for (uint32_t v : tet) mass[v] += rho * vol * 0.25;
  }
  mesh.mass.resize(nv);
  mesh.vertexValid.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    mesh.mass[v] = float(mass[v]);
    mesh.vertexValid[v] = mass[v] > 0.0 ? 1 : 0;
  }
}

void computeRestVolumesAndMasses(TetMesh& mesh, double density) { computeRestVolumesAndMasses(mesh, {}, density); }

double totalRestVolume(const TetMesh& mesh) {
  double sum = 0.0;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    if (mesh.tetValid[t]) sum += mesh.tetRestVolume[t];
  return sum;
}

double totalMass(const TetMesh& mesh) {
  double sum = 0.0;
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
    if (mesh.vertexValid[v]) sum += mesh.mass[v];
  return sum;
}

}  // namespace csmfrac
