// Handle selection and keyframe paths. Selections are made once, in the
// rest frame, so they mean the same thing however the object has moved.
#include <algorithm>

#include "csmfrac/error.hpp"
#include "sim/handles.hpp"

namespace csmfrac {

std::vector<uint32_t> selectVertices(const TetMesh& mesh, const Selection& sel, const std::string& handleName) {
  std::vector<uint32_t> out;
  const std::size_t n = std::min<std::size_t>(mesh.vertexCount(), sel.endVertex);
  switch (sel.kind) {
    case Selection::Kind::Box:
      for (std::size_t v = sel.firstVertex; v < n; ++v) {
        if (!mesh.vertexValid[v]) continue;
        // Compared in float, as positions are stored: a bound written at a
        // vertex layer (0.1) includes that layer (0.1f > 0.1), as documented.
        const Vec3f& x = mesh.restPos[v];
        bool inside = true;
        for (int k = 0; k < 3; ++k) inside = inside && x[k] >= float(sel.boxMin[k]) && x[k] <= float(sel.boxMax[k]);
        if (inside) out.push_back(uint32_t(v));
      }
      break;
    case Selection::Kind::Sphere:
      for (std::size_t v = sel.firstVertex; v < n; ++v) {
        if (!mesh.vertexValid[v]) continue;
        if (norm(mesh.restPos[v].cast<double>() - sel.center) <= sel.radius) out.push_back(uint32_t(v));
      }
      break;
    case Selection::Kind::Ids:
      // Ids count from the selection's first vertex (an object's own numbering).
      for (uint32_t id : sel.ids) {
        const std::size_t count = n > sel.firstVertex ? n - sel.firstVertex : 0;
        if (id >= count || !mesh.vertexValid[sel.firstVertex + id])
          throw Error(ErrorKind::Scene, "handle \"" + handleName + "\": vertex id " + std::to_string(id) +
                                            " does not exist (mesh has " + std::to_string(count) + " vertices)");
        out.push_back(sel.firstVertex + id);
      }
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
      break;
  }
  if (out.empty())
    throw Error(ErrorKind::Scene, "handle \"" + handleName + "\" selects no vertex of the mesh");
  return out;
}

HandlePose keyframePose(const std::vector<Keyframe>& keys, double t) {
  HandlePose pose;
  if (keys.empty()) return pose;
  const Keyframe* a = &keys.front();
  const Keyframe* b = a;  // the segment [a, b] holding t, or one end twice
  double s = 0.0;
  if (t >= keys.back().timeSeconds) {
    a = b = &keys.back();
  } else if (t > keys.front().timeSeconds) {
    auto it = std::upper_bound(keys.begin(), keys.end(), t,
                               [](double value, const Keyframe& k) { return value < k.timeSeconds; });
    b = &*it;
    a = &*(it - 1);
    s = (t - a->timeSeconds) / (b->timeSeconds - a->timeSeconds);
  }
  if (a == b) {
    pose.offset = a->offset;
    pose.angleRadians = a->angleDegrees * kRadiansPerDegree;
    return pose;
  }
  pose.offset = a->offset + (b->offset - a->offset) * s;
  pose.angleRadians = (a->angleDegrees + (b->angleDegrees - a->angleDegrees) * s) * kRadiansPerDegree;
  return pose;
}

Vec3d keyframeOffset(const std::vector<Keyframe>& keys, double t) { return keyframePose(keys, t).offset; }

Vec3f handleTarget(const Vec3f& rest, const HandlePose& pose, const Vec3d& axis, const Vec3d& pivot) {
  if (pose.angleRadians == 0.0) return rest + pose.offset.cast<float>();
  // Rodrigues: r cos a + (k x r) sin a + k (k . r)(1 - cos a), r from the pivot.
  const Vec3d r = rest.cast<double>() - pivot;
  const double c = std::cos(pose.angleRadians), s = std::sin(pose.angleRadians);
  const Vec3d turned = r * c + cross(axis, r) * s + axis * (dot(axis, r) * (1.0 - c));
  return (pivot + turned + pose.offset).cast<float>();
}

}  // namespace csmfrac
