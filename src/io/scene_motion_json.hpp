// Scene keys for where things are and how they move (docs/scenes.md):
// "transform", "initial", "colliders" and "contact", and the keyframe lists handles
// and colliders share.
#pragma once

#include <vector>

#include "csmfrac/scene.hpp"
#include "io/scene_node.hpp"

namespace csmfrac::scene_io {

// A keyframe list: "t" (increasing) and "offset", and "angle" where
// `angles` (handles; colliders move by offsets only).
std::vector<Keyframe> readKeyframes(const SceneNode& node, bool angles);

Placement readPlacement(const SceneNode& node);        // "transform"
InitialMotion readInitialMotion(const SceneNode& node);  // "initial"
std::vector<ColliderSpec> readColliders(const SceneNode& node);  // "colliders"
ContactSettings readContact(const SceneNode& node);              // "contact"
// "handles" (names unique); an unnamed handle is `defaultPrefix` + "handle<i>".
std::vector<HandleSpec> readHandles(const SceneNode& node, const std::string& defaultPrefix = "");

}  // namespace csmfrac::scene_io
