#include "io/text_lines.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <iterator>

#include "csmfrac/error.hpp"

namespace csmfrac::io {

namespace {

const char* fileKind(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes the file on every path out of readFileBytes.
struct FileDescriptor {
  int fd;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string readFileBytes(const std::string& path, const std::string& noun, std::uint64_t maxBytes) {
  const auto fail = [&](const std::string& why) { throw Error(ErrorKind::Io, locate(path, 0, why)); };
  // Non-blocking, so that opening a FIFO does not wait for a writer.
  FileDescriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC)};
  if (file.fd < 0) fail("cannot open " + noun + ": " + std::strerror(errno));
  struct stat info {};
  if (::fstat(file.fd, &info) != 0) fail("cannot read " + noun + ": " + std::strerror(errno));
  if (S_ISDIR(info.st_mode)) fail("cannot read " + noun + ": it is a directory");
  if (!S_ISREG(info.st_mode)) fail("cannot read " + noun + ": it is " + fileKind(info.st_mode) + ", not a regular file");
  const auto tooBig = [&](std::uint64_t size) {
    fail("cannot read " + noun + ": it is " + std::to_string(size) + " bytes, over the limit of " +
         std::to_string(maxBytes) + " bytes");
  };
  if (std::uint64_t(info.st_size) > maxBytes) tooBig(std::uint64_t(info.st_size));
  ::fcntl(file.fd, F_SETFL, ::fcntl(file.fd, F_GETFL) & ~O_NONBLOCK);
  std::string bytes;
  bytes.reserve(std::size_t(info.st_size));
  char buffer[1 << 16];
  while (true) {
    const ssize_t got = ::read(file.fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) fail("cannot read " + noun + ": " + std::strerror(errno));
    if (got == 0) break;
    bytes.append(buffer, std::size_t(got));
    if (bytes.size() > maxBytes) tooBig(bytes.size());  // it grew while being read
  }
  return bytes;
}

TextLines::TextLines(std::string text, std::string path, char comment, std::size_t firstLine)
    : m_text(std::move(text)), m_path(std::move(path)), m_comment(comment), m_line(firstLine - 1) {
  // Editors on some systems start UTF-8 files with a byte-order mark; left
  // in place it would glue itself to the first keyword ("\xEF\xBB\xBFv").
  if (m_text.starts_with("\xEF\xBB\xBF")) m_cursor = 3;
}

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Control bytes never occur in the text formats; finding one means the file
// is binary (or corrupt), which deserves its own message rather than a
// confusing "malformed number".
bool isBinaryByte(char c) {
  const auto u = static_cast<unsigned char>(c);
  return (u < 0x20 && !isSpace(c) && c != '\n') || u == 0x7f;
}

std::string hexByte(char c) {
  static constexpr const char* kHex = "0123456789abcdef";
  const auto u = static_cast<unsigned char>(c);
  return std::string("0x") + kHex[u >> 4] + kHex[u & 15];
}

}  // namespace

bool TextLines::next() {
  m_tokens.clear();
  while (m_cursor < m_text.size()) {
    std::size_t end = m_text.find('\n', m_cursor);
    if (end == std::string::npos) end = m_text.size();
    const std::string_view lineText(m_text.data() + m_cursor, end - m_cursor);
    m_cursor = end + 1;
    ++m_line;

    for (char c : lineText) {
      if (isBinaryByte(c)) fail("binary data in a text file (byte " + hexByte(c) + ")");
    }
    std::size_t i = 0;
    while (i < lineText.size()) {
      if (m_comment != '\0' && lineText[i] == m_comment) break;
      if (isSpace(lineText[i])) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < lineText.size() && !isSpace(lineText[j]) &&
             !(m_comment != '\0' && lineText[j] == m_comment)) {
        ++j;
      }
      m_tokens.push_back(lineText.substr(i, j - i));
      i = j;
    }
    if (!m_tokens.empty()) return true;
  }
  // An empty file still gets a line to point at.
  if (m_line == 0) m_line = 1;
  return false;
}

void TextLines::fail(const std::string& message) const {
  throw Error(ErrorKind::Parse, locate(m_path, m_line, message));
}

double TextLines::real(std::size_t i, const char* what) const {
  if (i >= m_tokens.size()) fail(std::string("missing ") + what);
  double value = 0.0;
  if (!parseReal(m_tokens[i], value)) {
    fail(std::string("malformed number '") + std::string(m_tokens[i]) + "' for " + what);
  }
  return value;
}

double TextLines::finiteReal(std::size_t i, const char* what) const {
  const double value = real(i, what);
  if (!std::isfinite(value)) {
    fail(std::string("non-finite ") + what + " '" + std::string(m_tokens[i]) + "'");
  }
  return value;
}

int64_t TextLines::integer(std::size_t i, const char* what) const {
  if (i >= m_tokens.size()) fail(std::string("missing ") + what);
  int64_t value = 0;
  if (!parseInteger(m_tokens[i], value)) {
    fail(std::string("malformed integer '") + std::string(m_tokens[i]) + "' for " + what);
  }
  return value;
}

bool parseReal(std::string_view text, double& value) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size();
}

bool parseInteger(std::string_view text, int64_t& value) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size();
}

std::string toLower(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return lower;
}

std::string fileExtension(const std::string& path) {
  const std::size_t slash = path.find_last_of("/\\");
  const std::size_t dot = path.rfind('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return toLower(path.substr(dot));
}

}  // namespace csmfrac::io
