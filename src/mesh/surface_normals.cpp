#include "mesh/surface_normals.hpp"

#include <cmath>
#include <cstring>
#include <unordered_map>

namespace csmfrac {

void cornerNormals(std::span<const Vec3f> pos, const BoundarySurface& surface, float creaseDegrees, bool flatCracks,
                   NormalScratch& k, std::vector<Vec3f>& out) {
  const std::size_t n = surface.triangles.size();
  auto flat = [&](std::size_t i) { return flatCracks && surface.tags[i] == FaceTag::Crack; };
  k.faceNormal.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Tri& t = surface.triangles[i];
    k.faceNormal[i] = cross(pos[t[1]] - pos[t[0]], pos[t[2]] - pos[t[0]]);
  }
  // vertex -> its smooth-shaded faces (counting sort)
  k.offsets.assign(pos.size() + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (!flat(i))
      for (uint32_t v : surface.triangles[i]) ++k.offsets[v + 1];
  for (std::size_t v = 0; v < pos.size(); ++v) k.offsets[v + 1] += k.offsets[v];
  k.faces.resize(k.offsets.back());
  for (std::size_t i = 0; i < n; ++i)
    if (!flat(i))
      for (uint32_t v : surface.triangles[i]) k.faces[k.offsets[v]++] = uint32_t(i);
  for (std::size_t v = pos.size(); v > 0; --v) k.offsets[v] = k.offsets[v - 1];
  k.offsets[0] = 0;

  const float cosCrease = std::cos(creaseDegrees * 3.14159265f / 180.0f);
  auto unit = [](const Vec3f& v) { return squaredNorm(v) > 0.0f ? normalized(v) : Vec3f{}; };
  out.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Tri& t = surface.triangles[i];
    const Vec3f face = unit(k.faceNormal[i]);
    for (int c = 0; c < 3; ++c) {
      Vec3f normal = face;
      if (!flat(i)) {
        Vec3f sum{};
        for (uint32_t e = k.offsets[t[c]]; e < k.offsets[t[c] + 1]; ++e) {
          const Vec3f& other = k.faceNormal[k.faces[e]];
          if (dot(unit(other), face) >= cosCrease) sum += other;
        }
        if (squaredNorm(sum) > 0.0f) normal = normalized(sum);
      }
      out[3 * i + std::size_t(c)] = normal;
    }
  }
}

ShadedCorners distinctCorners(const BoundarySurface& surface, std::span<const Vec3f> normals,
                              std::span<const TexCoord> uv) {
  struct Key {
    uint32_t vertex, bits[5];
    bool operator==(const Key& o) const { return vertex == o.vertex && std::memcmp(bits, o.bits, sizeof bits) == 0; }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      uint64_t h = 1469598103934665603ull;
      h = (h ^ k.vertex) * 1099511628211ull;
      for (uint32_t w : k.bits) h = (h ^ w) * 1099511628211ull;
      return std::size_t(h);
    }
  };
  ShadedCorners out;
  std::unordered_map<Key, uint32_t, Hash> index;
  index.reserve(surface.triangles.size() * 2);
  out.corner.resize(3 * surface.triangles.size());
  const bool withUv = !uv.empty();
  for (std::size_t i = 0; i < surface.triangles.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const std::size_t k = 3 * i + std::size_t(c);
      const Vec3f& n = normals[k];
      Key key{surface.triangles[i][std::size_t(c)], {}};
      std::memcpy(key.bits, &n, 3 * sizeof(uint32_t));
      if (withUv) std::memcpy(key.bits + 3, uv[k].data(), 2 * sizeof(uint32_t));
      const auto [it, added] = index.emplace(key, uint32_t(out.vertex.size()));
      if (added) {
        out.vertex.push_back(key.vertex);
        out.normal.push_back(n);
        if (withUv) out.uv.push_back(uv[k]);
      }
      out.corner[k] = it->second;
    }
  return out;
}

}  // namespace csmfrac
