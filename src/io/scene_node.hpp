// A JSON value that knows its key path in the scene ("handles.1.select.box"),
// so every check can say exactly where the problem is. All failures throw
// Error(Scene) as "<source>: <path>: <problem>".
#pragma once

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "csmfrac/vec3.hpp"

namespace csmfrac::scene_io {

// An interval of reals, each end open or closed; an infinite end is written
// "inf". Values must also be finite.
struct RealRange {
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  bool lowOpen = true;
  bool highOpen = true;

  bool contains(double value) const;
  std::string text() const;  // "(0, 1]", "[0, inf)"
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr RealRange kAnyReal{-kInf, kInf, true, true};
inline constexpr RealRange kPositive{0.0, kInf, true, true};
inline constexpr RealRange kNonNegative{0.0, kInf, false, true};

class SceneNode {
 public:
  SceneNode(const nlohmann::json& value, std::string path, const std::string& source)
      : m_value(&value), m_path(std::move(path)), m_source(&source) {}

  const std::string& path() const { return m_path; }
  const nlohmann::json& json() const { return *m_value; }
  std::string childPath(const std::string& key) const;

  [[noreturn]] void fail(const std::string& problem) const;
  [[noreturn]] void failAt(const std::string& key, const std::string& problem) const;

  // This must be an object whose keys all come from `allowed`.
  void expectObject(std::initializer_list<const char*> allowed) const;
  // Fails at `key` with `why` when this object has that key.
  void rejectKey(const char* key, const std::string& why) const;

  bool has(const char* key) const;
  std::optional<SceneNode> find(const char* key) const;
  SceneNode required(const char* key, const std::string& hint = "") const;

  // This must be an array; returns its elements with index paths.
  std::vector<SceneNode> elements() const;

  double real(const RealRange& range = kAnyReal) const;
  // 0, or a number in `range` ("out of range 0 or [1, 1e+12]").
  double realOrZero(const RealRange& range) const;
  int integer(std::int64_t low, std::int64_t high) const;
  std::uint32_t index() const;  // a non-negative integer that fits 32 bits
  bool boolean() const;
  std::string string() const;
  std::string nonEmptyString() const;
  Vec3d vec3(const RealRange& range = kAnyReal) const;

  // One of the named options; `options` pairs each spelling with its value.
  template <typename T>
  T choice(std::initializer_list<std::pair<const char*, T>> options) const {
    const std::string word = string();
    for (const auto& [name, value] : options) {
      if (word == name) return value;
    }
    std::vector<const char*> names;
    for (const auto& option : options) names.push_back(option.first);
    failNotOneOf(word, names);
  }

 private:
  [[noreturn]] void failType(const char* expected) const;
  [[noreturn]] void failNotOneOf(const std::string& word, const std::vector<const char*>& names) const;

  const nlohmann::json* m_value;
  std::string m_path;
  const std::string* m_source;
};

// Shortest exact text of a number for messages ("1000", "0.9", "inf").
std::string formatNumber(double value);

// "an object", "an array", or the value itself (shortened) for messages.
std::string describeJsonValue(const nlohmann::json& value);

}  // namespace csmfrac::scene_io
