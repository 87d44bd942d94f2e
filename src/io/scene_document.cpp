// JSON syntax layer of the scene reader. nlohmann reports the failing byte;
// people fix files by line and column, so we convert. Duplicate keys are
// caught with the parser callback, which sees every key as it is read.

#include "io/scene_document.hpp"

#include <algorithm>
#include <set>
#include <vector>

#include "csmfrac/error.hpp"

namespace csmfrac::scene_io {
namespace {

using Json = nlohmann::json;

struct TextPosition {
  std::size_t line = 1;
  std::size_t column = 1;
};

// `byteIndex` is 0-based; the column counts bytes from 1 like most editors'
// "col" for ASCII text.
TextPosition positionOf(const std::string& text, std::size_t byteIndex) {
  byteIndex = std::min(byteIndex, text.size());
  TextPosition where;
  std::size_t lineStart = 0;
  for (std::size_t i = 0; i < byteIndex; ++i) {
    if (text[i] == '\n') {
      ++where.line;
      lineStart = i + 1;
    }
  }
  where.column = byteIndex - lineStart + 1;
  return where;
}

std::string located(const std::string& source, const TextPosition& where, const std::string& message) {
  return source + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) + ": " + message;
}

// nlohmann's what() is "[json.exception.parse_error.101] parse error at line
// L, column C: <reason>"; we keep only <reason> because we print our own
// position in front of it.
std::string reasonOf(const Json::exception& e) {
  std::string what = e.what();
  const std::size_t bracket = what.find("] ");
  if (bracket != std::string::npos) what = what.substr(bracket + 2);
  const std::size_t colon = what.find(": ");
  if (what.rfind("parse error", 0) == 0 && colon != std::string::npos) what = what.substr(colon + 2);
  return what;
}

// Tracks where the parser is (the key path) and which keys each open object
// already holds. Array indices advance when an element finishes.
class DuplicateKeyGuard {
 public:
  explicit DuplicateKeyGuard(const std::string& source) : m_source(source) {}

  bool onEvent(Json::parse_event_t event, const Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        m_frames.push_back(Frame{false, 0, {}, {}});
        break;
      case Json::parse_event_t::array_start:
        m_frames.push_back(Frame{true, 0, {}, {}});
        break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        m_frames.pop_back();
        finishElement();
        break;
      case Json::parse_event_t::key: {
        Frame& top = m_frames.back();
        top.key = parsed.get<std::string>();
        if (!top.seen.insert(top.key).second) {
          throw Error(ErrorKind::Parse, m_source + ": duplicate key \"" + currentPath() + "\"");
        }
        break;
      }
      case Json::parse_event_t::value:
        finishElement();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool isArray;
    std::size_t index;
    std::string key;
    std::set<std::string> seen;
  };

  void finishElement() {
    if (!m_frames.empty() && m_frames.back().isArray) ++m_frames.back().index;
  }

  std::string currentPath() const {
    std::string path;
    for (const Frame& frame : m_frames) {
      if (!path.empty()) path += '.';
      path += frame.isArray ? std::to_string(frame.index) : frame.key;
    }
    return path;
  }

  std::string m_source;
  std::vector<Frame> m_frames;
};

}  // namespace

Json parseSceneDocument(const std::string& text, const std::string& sourceName) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw Error(ErrorKind::Parse, sourceName + ": the scene file is empty (expected a JSON object)");
  }
  DuplicateKeyGuard guard(sourceName);
  Json::parser_callback_t callback = [&guard](int, Json::parse_event_t event, Json& parsed) {
    return guard.onEvent(event, parsed);
  };
  try {
    return Json::parse(text, callback);
  } catch (const Json::parse_error& e) {
    // e.byte is 1-based: the byte the parser stopped at.
    const std::size_t index = e.byte > 0 ? e.byte - 1 : 0;
    throw Error(ErrorKind::Parse, located(sourceName, positionOf(text, index), reasonOf(e)));
  } catch (const Json::exception& e) {
    // Number overflow (e.g. 1e400) carries no position; find the literal.
    std::string reason = reasonOf(e);
    const std::size_t open = reason.find('\'');
    const std::size_t close = reason.rfind('\'');
    if (open != std::string::npos && close > open) {
      const std::size_t at = text.find(reason.substr(open + 1, close - open - 1));
      if (at != std::string::npos) {
        throw Error(ErrorKind::Parse, located(sourceName, positionOf(text, at), reason));
      }
    }
    throw Error(ErrorKind::Parse, sourceName + ": " + reason);
  }
}

}  // namespace csmfrac::scene_io
