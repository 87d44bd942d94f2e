// Handle selection and keyframe paths. Selections are made once, in the
// rest frame, so they mean the same thing however the object has moved.
#include <algorithm>

#include "csmfrac/error.hpp"
#include "sim/handles.hpp"

namespace csmfrac {

std::vector<uint32_t> selectVertices(const TetMesh& mesh, const Selection& sel, const std::string& handleName) {
  std::vector<uint32_t> out;
  const std::size_t n = mesh.vertexCount();
  switch (sel.kind) {
    case Selection::Kind::Box:
      for (std::size_t v = 0; v < n; ++v) {
        if (!mesh.vertexValid[v]) continue;
        Vec3d x = mesh.restPos[v].cast<double>();
        bool inside = true;
        for (int k = 0; k < 3; ++k) inside = inside && x[k] >= sel.boxMin[k] && x[k] <= sel.boxMax[k];
        if (inside) out.push_back(uint32_t(v));
      }
      break;
    case Selection::Kind::Sphere:
      for (std::size_t v = 0; v < n; ++v) {
        if (!mesh.vertexValid[v]) continue;
        if (norm(mesh.restPos[v].cast<double>() - sel.center) <= sel.radius) out.push_back(uint32_t(v));
      }
      break;
    case Selection::Kind::Ids:
      for (uint32_t id : sel.ids) {
        if (id >= n || !mesh.vertexValid[id])
          throw Error(ErrorKind::Scene, "handle \"" + handleName + "\": vertex id " + std::to_string(id) +
                                            " does not exist (mesh has " + std::to_string(n) + " vertices)");
        out.push_back(id);
      }
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
      break;
  }
  if (out.empty())
    throw Error(ErrorKind::Scene, "handle \"" + handleName + "\" selects no vertex of the mesh");
  return out;
}

Vec3d keyframeOffset(const std::vector<Keyframe>& keys, double t) {
  if (keys.empty()) return {};
  if (t <= keys.front().timeSeconds) return keys.front().offset;
  if (t >= keys.back().timeSeconds) return keys.back().offset;
  auto it = std::upper_bound(keys.begin(), keys.end(), t,
                             [](double value, const Keyframe& k) { return value < k.timeSeconds; });
  const Keyframe& b = *it;
  const Keyframe& a = *(it - 1);
  double s = (t - a.timeSeconds) / (b.timeSeconds - a.timeSeconds);
  return a.offset + (b.offset - a.offset) * s;
}

}  // namespace csmfrac
