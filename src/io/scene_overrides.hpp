// Command-line overrides ("--set material.alpha=0.5") applied to the scene's
// JSON document before it is validated, so an override is checked exactly
// like the same value written in the file.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace csmfrac::scene_io {

// Each override is "key.path=value". The value is read as JSON when it parses
// and as a plain string otherwise ("sweep=jacobi" needs no quotes). Numeric
// path segments index arrays and must be in range; a missing object key is
// created, so a misspelt path is then reported by validation as unknown.
// Throws Error(Usage) for a malformed override and Error(Scene) for a path
// that cannot be followed, both naming `sourceName` and the override.
void applySceneOverrides(nlohmann::json& document, const std::vector<std::string>& overrides,
                         const std::string& sourceName);

}  // namespace csmfrac::scene_io
