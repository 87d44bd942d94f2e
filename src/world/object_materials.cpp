// Objects' own materials (scene "objects[i].material" and
// "objects[i].fracture"): every vertex knows its object (VertexData::object,
// which a cut's new vertices inherit from their first parent), a tet reads
// its object's density through its first vertex, and a cluster its
// modulus, density and threshold through its centre vertex. An object
// that gives none of them has the world's.
#include <cmath>
#include <limits>
#include <string>

#include "csmfrac/error.hpp"

#include "world/world_state.hpp"

namespace csmfrac {

void World::State::checkObjectMaterials() const {
  const std::vector<ObjectMotion>& objects = settings.objectMotions;
  if (objects.size() > 65536) throw Error(ErrorKind::Usage, "objects: at most 65536 objects (" + std::to_string(objects.size()) + " given)");
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const ObjectMaterial& m = objects[i].material;
    const std::string key = "objects." + std::to_string(i) + ".";
    if (!(m.density < 0.0 || (m.density > 0.0 && std::isfinite(m.density))))
      throw Error(ErrorKind::Usage, key + "material.density: " + formatGeneral(m.density) + " must be positive and finite");
    if (!(m.youngsModulus < 0.0 || m.youngsModulus == 0.0 || (m.youngsModulus >= 1.0 && m.youngsModulus <= 1e12)))
      throw Error(ErrorKind::Usage,
                  key + "material.youngs_modulus: " + formatGeneral(m.youngsModulus) + " is not 0 or in [1, 1e12] Pa");
    if (!(m.threshold < 0.0 || (m.threshold > 1.0 && std::isfinite(m.threshold))))
      throw Error(ErrorKind::Usage, key + "fracture.threshold: " + formatGeneral(m.threshold) + " is not above 1");
  }
}

// The density named is the one the vertex's mass came from (its object's,
// where it has its own).
void World::State::checkMasses() const {
  const TetMesh& mesh = sim.mesh;
  if (mesh.validTetCount() == 0) throw Error(ErrorKind::Mesh, mesh.source + ": mesh has no valid tetrahedra");
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (!mesh.vertexValid[v] || std::isnormal(mesh.mass[v])) continue;
    const ObjectMaterial* own = objectOf(uint32_t(v));
    const double density = own && own->density >= 0.0 ? own->density : settings.material.density;
    throw Error(ErrorKind::Mesh, mesh.source + ": density " + std::to_string(density) +
                                     " gives vertex masses outside single-precision range");
  }
}

bool World::State::objectMaterials() const {
  for (const ObjectMotion& object : settings.objectMotions)
    if (object.material.overrides()) return true;
  return false;
}

const ObjectMaterial* World::State::objectOf(uint32_t vertex) const {
  const std::vector<ObjectMotion>& objects = settings.objectMotions;
  if (objects.empty() || vertex >= sim.vertices.object.size()) return nullptr;
  return &objects[sim.vertices.object[vertex]].material;
}

void World::State::tetDensities(std::vector<double>& out) const {
  out.clear();
  bool own = false;
  for (const ObjectMotion& object : settings.objectMotions) own = own || object.material.density >= 0.0;
  if (!own) return;
  const TetMesh& mesh = sim.mesh;
  out.resize(mesh.tetCount());
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    const ObjectMaterial* m = objectOf(mesh.tets[t][0]);
    out[t] = m && m->density >= 0.0 ? m->density : settings.material.density;
  }
}

double World::State::clusterThreshold(uint32_t c) const {
  const ObjectMaterial* m = objectOf(sim.clusters.centerVertex[c]);
  if (m && !m->breakable) return std::numeric_limits<double>::infinity();
  return m && m->threshold >= 0.0 ? m->threshold : settings.fracture.threshold;
}

ComplianceInputs World::State::complianceInputs() {
  ComplianceInputs in;
  in.youngs = settings.material.youngsModulus;
  in.density = settings.material.density;
  in.dt = settings.solver.dtSeconds;
  in.alpha = settings.material.alpha;
  bool own = false;
  for (const ObjectMotion& object : settings.objectMotions)
    own = own || object.material.density >= 0.0 || object.material.youngsModulus >= 0.0;
  sim.clusterYoungs.clear();
  sim.clusterDensity.clear();
  if (!own) return in;
  const ClusterSet& clusters = sim.clusters;
  sim.clusterYoungs.resize(clusters.size());
  sim.clusterDensity.resize(clusters.size());
  double largest = 0.0;
  for (uint32_t c = 0; c < clusters.size(); ++c) {
    const ObjectMaterial* m = objectOf(clusters.centerVertex[c]);
    sim.clusterYoungs[c] = m && m->youngsModulus >= 0.0 ? m->youngsModulus : settings.material.youngsModulus;
    sim.clusterDensity[c] = m && m->density >= 0.0 ? m->density : settings.material.density;
    if (clusters.valid[c]) largest = std::max(largest, sim.clusterYoungs[c]);
  }
  in.youngs = largest;
  return in;
}

}  // namespace csmfrac
