// Typed, path-aware reading of scene JSON. The schema in scene_json.cpp is
// written against this so that it reads as a list of keys and their rules,
// with the message wording decided here once.

#include "io/scene_node.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "csmfrac/error.hpp"

namespace csmfrac::scene_io {
namespace {

using Json = nlohmann::json;

std::string quotedList(const std::vector<const char*>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += (i + 1 == names.size()) ? " or " : ", ";
    out += '"';
    out += names[i];
    out += '"';
  }
  return out;
}

}  // namespace

std::string formatNumber(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  // Shortest text that reads back exactly: 1000 stays "1000", not "1000.0".
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

bool RealRange::contains(double value) const {
  if (!std::isfinite(value)) return false;
  const bool aboveLow = lowOpen ? value > low : value >= low;
  const bool belowHigh = highOpen ? value < high : value <= high;
  return aboveLow && belowHigh;
}

std::string RealRange::text() const {
  return std::string(lowOpen ? "(" : "[") + formatNumber(low) + ", " + formatNumber(high) +
         (highOpen ? ")" : "]");
}

std::string describeJsonValue(const Json& value) {
  if (value.is_object()) return "an object";
  if (value.is_array()) {
    if (value.empty()) return "an empty array";
    return "an array of " + std::to_string(value.size()) + (value.size() == 1 ? " element" : " elements");
  }
  // `replace`: an override can carry bytes that are not UTF-8, and the
  // message about them must not throw.
  std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
  constexpr std::size_t kMaxShown = 40;
  if (text.size() > kMaxShown) text = text.substr(0, kMaxShown) + "...";
  return text;
}

std::string SceneNode::childPath(const std::string& key) const {
  return m_path.empty() ? key : m_path + "." + key;
}

void SceneNode::fail(const std::string& problem) const {
  const std::string where = m_path.empty() ? "" : m_path + ": ";
  throw Error(ErrorKind::Scene, *m_source + ": " + where + problem);
}

void SceneNode::failAt(const std::string& key, const std::string& problem) const {
  throw Error(ErrorKind::Scene, *m_source + ": " + childPath(key) + ": " + problem);
}

void SceneNode::failType(const char* expected) const {
  fail(std::string("expected ") + expected + ", got " + describeJsonValue(*m_value));
}

void SceneNode::failNotOneOf(const std::string& word, const std::vector<const char*>& names) const {
  fail("\"" + word + "\" is not one of " + quotedList(names));
}

void SceneNode::expectObject(std::initializer_list<const char*> allowed) const {
  if (!m_value->is_object()) failType("an object");
  for (const auto& item : m_value->items()) {
    const bool known = std::any_of(allowed.begin(), allowed.end(),
                                   [&](const char* name) { return item.key() == name; });
    if (!known) {
      std::string names;
      for (const char* name : allowed) names += (names.empty() ? "" : ", ") + std::string(name);
      throw Error(ErrorKind::Scene, *m_source + ": unknown key \"" + childPath(item.key()) +
                                        "\" (allowed here: " + names + ")");
    }
  }
}

void SceneNode::rejectKey(const char* key, const std::string& why) const {
  if (has(key)) failAt(key, why);
}

bool SceneNode::has(const char* key) const {
  return m_value->is_object() && m_value->contains(key);
}

std::optional<SceneNode> SceneNode::find(const char* key) const {
  if (!has(key)) return std::nullopt;
  return SceneNode(m_value->at(key), childPath(key), *m_source);
}

SceneNode SceneNode::required(const char* key, const std::string& hint) const {
  if (!has(key)) failAt(key, "missing required key" + (hint.empty() ? "" : " (" + hint + ")"));
  return SceneNode(m_value->at(key), childPath(key), *m_source);
}

std::vector<SceneNode> SceneNode::elements() const {
  if (!m_value->is_array()) failType("an array");
  std::vector<SceneNode> out;
  out.reserve(m_value->size());
  for (std::size_t i = 0; i < m_value->size(); ++i) {
    out.emplace_back((*m_value)[i], childPath(std::to_string(i)), *m_source);
  }
  return out;
}

double SceneNode::real(const RealRange& range) const {
  if (!m_value->is_number()) failType("a number");
  const double value = m_value->get<double>();
  if (!range.contains(value)) fail(describeJsonValue(*m_value) + " is out of range " + range.text());
  // Positions, offsets, forces and gravity end in single precision, where
  // 1e39 is infinite: refused here, naming the key, rather than met later
  // as a run that "diverged at step 0".
  if (std::abs(value) > double(std::numeric_limits<float>::max()))
    fail(describeJsonValue(*m_value) + " does not fit in single precision (largest 3.4e+38)");
  return value;
}

double SceneNode::realOrZero(const RealRange& range) const {
  if (m_value->is_number() && m_value->get<double>() == 0.0) return 0.0;
  if (m_value->is_number() && !range.contains(m_value->get<double>()))
    fail(describeJsonValue(*m_value) + " is out of range 0 or " + range.text());
  return real(range);
}

int SceneNode::integer(std::int64_t low, std::int64_t high) const {
  if (!m_value->is_number_integer()) failType("an integer");
  // Unsigned values above INT64_MAX are out of every range we use.
  const bool tooBig = m_value->is_number_unsigned() &&
                      m_value->get<std::uint64_t>() > std::uint64_t(std::numeric_limits<std::int64_t>::max());
  const std::int64_t value = tooBig ? 0 : m_value->get<std::int64_t>();
  if (tooBig || value < low || value > high) {
    fail(describeJsonValue(*m_value) + " is out of range [" + std::to_string(low) + ", " +
         std::to_string(high) + "]");
  }
  return static_cast<int>(value);
}

std::uint32_t SceneNode::index() const {
  if (!m_value->is_number_integer()) failType("a non-negative integer");
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint32_t>::max();
  const bool negative = !m_value->is_number_unsigned() && m_value->get<std::int64_t>() < 0;
  if (negative || m_value->get<std::uint64_t>() > kMax) {
    fail(describeJsonValue(*m_value) + " is out of range [0, " + std::to_string(kMax) + "]");
  }
  return static_cast<std::uint32_t>(m_value->get<std::uint64_t>());
}

bool SceneNode::boolean() const {
  if (!m_value->is_boolean()) failType("true or false");
  return m_value->get<bool>();
}

std::string SceneNode::string() const {
  if (!m_value->is_string()) failType("a string");
  return m_value->get<std::string>();
}

std::string SceneNode::nonEmptyString() const {
  std::string text = string();
  if (text.empty()) fail("must not be empty");
  return text;
}

Vec3d SceneNode::vec3(const RealRange& range) const {
  if (!m_value->is_array() || m_value->size() != 3) failType("an array of 3 numbers");
  const std::vector<SceneNode> parts = elements();
  return {parts[0].real(range), parts[1].real(range), parts[2].real(range)};
}

}  // namespace csmfrac::scene_io
