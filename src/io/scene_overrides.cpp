// Overrides edit the document, not the parsed structs: that way there is one
// set of rules (scene_json.cpp) and one message style for a bad value
// whether it came from the file or from the command line.

#include "io/scene_overrides.hpp"

#include <charconv>
#include <optional>

#include "csmfrac/error.hpp"
#include "io/scene_node.hpp"

namespace csmfrac::scene_io {
namespace {

using Json = nlohmann::json;

std::vector<std::string> splitPath(const std::string& path) {
  std::vector<std::string> segments;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    segments.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return segments;
}

std::optional<std::size_t> parseIndex(const std::string& segment) {
  std::size_t value = 0;
  const char* end = segment.data() + segment.size();
  const auto [stop, error] = std::from_chars(segment.data(), end, value);
  if (segment.empty() || error != std::errc() || stop != end) return std::nullopt;
  return value;
}

std::string joined(const std::vector<std::string>& segments, std::size_t count) {
  std::string out;
  for (std::size_t i = 0; i < count; ++i) out += (i ? "." : "") + segments[i];
  return out;
}

// Plain words become strings so that "--set solver.sweep=jacobi" works in a
// shell without nested quotes.
Json parseValue(const std::string& text) {
  Json value = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) return Json(text);
  return value;
}

class OverrideApplier {
 public:
  OverrideApplier(const std::string& source, const std::string& text) : m_source(source), m_text(text) {}

  void apply(Json& document) const {
    const std::size_t equals = m_text.find('=');
    if (equals == std::string::npos) usage("expected key.path=value");
    const std::string path = m_text.substr(0, equals);
    const std::vector<std::string> segments = splitPath(path);
    for (const std::string& segment : segments) {
      if (segment.empty()) usage("the key path has an empty part");
    }
    // A document that is not an object is rejected by validation; editing it
    // here could turn a "null" file into a valid scene.
    if (!document.is_object()) return;
    Json* node = &document;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const bool last = i + 1 == segments.size();
      node = step(*node, segments, i);
      if (last) *node = parseValue(m_text.substr(equals + 1));
    }
  }

 private:
  // Returns the child named by segments[i] of `parent`, creating a missing
  // object key (as null, to be filled by the next step or the value).
  Json* step(Json& parent, const std::vector<std::string>& segments, std::size_t i) const {
    const std::string& segment = segments[i];
    if (parent.is_null()) parent = Json::object();  // a key created one step earlier
    if (parent.is_object()) {
      if (!parent.contains(segment) && i + 1 < segments.size() && parseIndex(segments[i + 1])) {
        scene(joined(segments, i + 2), "index " + segments[i + 1] + " is out of range (\"" +
                                           joined(segments, i + 1) + "\" does not exist)");
      }
      return &parent[segment];
    }
    if (parent.is_array()) {
      const std::optional<std::size_t> index = parseIndex(segment);
      if (!index) scene(joined(segments, i + 1), "expected an array index, got \"" + segment + "\"");
      if (*index >= parent.size()) {
        const std::string valid = parent.empty() ? "the array is empty"
                                                 : "valid: 0 to " + std::to_string(parent.size() - 1);
        scene(joined(segments, i + 1), "index " + segment + " is out of range (" + valid + ")");
      }
      return &parent[*index];
    }
    scene(joined(segments, i), "is " + describeJsonValue(parent) + ", not an object or array, so it has no \"" +
                                   segment + "\"");
  }

  [[noreturn]] void usage(const std::string& problem) const {
    throw Error(ErrorKind::Usage, m_source + ": --set \"" + m_text + "\": " + problem);
  }
  [[noreturn]] void scene(const std::string& path, const std::string& problem) const {
    throw Error(ErrorKind::Scene, m_source + ": --set \"" + m_text + "\": " + path + ": " + problem);
  }

  const std::string& m_source;
  const std::string& m_text;
};

}  // namespace

void applySceneOverrides(Json& document, const std::vector<std::string>& overrides,
                         const std::string& sourceName) {
  for (const std::string& text : overrides) OverrideApplier(sourceName, text).apply(document);
}

}  // namespace csmfrac::scene_io
