// Line-by-line reading of the text mesh formats (TetGen, Gmsh, OBJ, STL and
// the PLY ascii body). Every reader needs the same three things: the current
// line number for its error messages, whitespace tokens, and numbers parsed
// strictly (a "1.5abc" coordinate is an error, not 1.5), so they share this.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace csmfrac::io {

// The most bytes any reader takes from one file (1 GiB): a larger file is
// refused, not read until memory runs out.
inline constexpr std::uint64_t kMaxInputBytes = std::uint64_t{1} << 30;

// Whole file as bytes. Only a regular file (symlinks followed) of at most
// `maxBytes` is read: a directory, a FIFO (it would block), a device such
// as /dev/zero (it never ends) or a larger file throws Error(Io)
// "<path>: cannot read <noun>: <why>", as does a file that cannot be opened
// ("<path>: cannot open <noun>: <reason>").
std::string readFileBytes(const std::string& path, const std::string& noun = "file",
                          std::uint64_t maxBytes = kMaxInputBytes);

class TextLines {
 public:
  // `text` is kept by value; `comment` starts a comment that runs to the end
  // of the line ('\0' for formats without comments). `firstLine` is the line
  // number of the first line of `text` (for a body that follows a header).
  TextLines(std::string text, std::string path, char comment, std::size_t firstLine = 1);

  // Moves to the next line that has tokens left after comment stripping.
  // Returns false at the end; line() then names the last line of the file.
  bool next();

  const std::vector<std::string_view>& tokens() const { return m_tokens; }
  std::size_t size() const { return m_tokens.size(); }
  std::string_view token(std::size_t i) const { return m_tokens[i]; }
  std::size_t line() const { return m_line; }
  const std::string& path() const { return m_path; }

  // Error(Parse) "<path>:<line>: <message>" at the current line.
  [[noreturn]] void fail(const std::string& message) const;

  // Token i as a number; `what` names the field in the error message.
  double real(std::size_t i, const char* what) const;
  // As real(), and also rejects NaN and infinities.
  double finiteReal(std::size_t i, const char* what) const;
  int64_t integer(std::size_t i, const char* what) const;

 private:
  std::string m_text;
  std::string m_path;
  char m_comment;
  std::size_t m_cursor = 0;
  std::size_t m_line = 0;
  std::vector<std::string_view> m_tokens;
};

// Strict number parsing shared with the binary-header formats. Return false
// unless the whole of `text` is one number.
bool parseReal(std::string_view text, double& value);
bool parseInteger(std::string_view text, int64_t& value);

// Lower-case copy, for keywords and file extensions.
std::string toLower(std::string_view text);

// Lower-case extension with its dot (".msh"), or "" when the file name has none.
std::string fileExtension(const std::string& path);

}  // namespace csmfrac::io
