// Scene text -> JSON document, before any schema checks. Kept apart from the
// schema so that syntax errors (file:line:column) and key-path errors come
// from one place each.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace csmfrac::scene_io {

// Parses `text` as JSON. Throws Error(Parse) naming `sourceName`, the line and
// the column for malformed or empty text, and for a key that appears twice in
// one object (nlohmann would silently keep the last, hiding a typo'd edit).
nlohmann::json parseSceneDocument(const std::string& text, const std::string& sourceName);

}  // namespace csmfrac::scene_io
