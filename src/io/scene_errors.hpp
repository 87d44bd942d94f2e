// Errors raised after a scene has been parsed (by the readers, the
// generators, the mesh build and the world) name the scene file and the key
// whose value led to them, as the parser's own errors do.
#pragma once

#include <string>
#include <utility>

#include "csmfrac/error.hpp"
#include "csmfrac/scene.hpp"

namespace csmfrac {

// Runs `work`; an Error it throws is thrown again as "SCENE: KEY: what".
// A library usage error there is the scene's value, not the caller's code,
// so it becomes ErrorKind::Scene (exit status 1, not the CLI's usage 2).
// Without a scene file (a scene built in code) the error passes unchanged.
template <typename Work>
decltype(auto) withSceneKey(const Scene& scene, const std::string& key, Work&& work) {
  if (scene.path.empty()) return std::forward<Work>(work)();
  try {
    return std::forward<Work>(work)();
  } catch (const Error& e) {
    const ErrorKind kind = e.kind() == ErrorKind::Usage ? ErrorKind::Scene : e.kind();
    throw Error(kind, scene.path + ": " + key + ": " + e.what());
  }
}

// The key a scene's mesh comes from: "mesh.file", or "mesh" for a generator.
inline const char* sceneMeshKey(const Scene& scene) {
  return scene.mesh.kind == MeshSource::Kind::File ? "mesh.file" : "mesh";
}

}  // namespace csmfrac
