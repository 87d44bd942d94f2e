#include "csmfrac/error.hpp"

#include <atomic>
#include <cstdio>

namespace csmfrac {

namespace {
// Lock-free, so setting it from a signal handler is safe.
std::atomic<int> g_interrupt{0};
static_assert(std::atomic<int>::is_always_lock_free);
}  // namespace

void requestInterrupt() noexcept { g_interrupt.store(1, std::memory_order_relaxed); }
bool interruptRequested() noexcept { return g_interrupt.load(std::memory_order_relaxed) != 0; }
void clearInterrupt() noexcept { g_interrupt.store(0, std::memory_order_relaxed); }

std::string oneLine(const std::string& text) {
  static constexpr const char* kHex = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const auto u = static_cast<unsigned char>(c);
    // A C1 control (U+0080 to U+009F, e.g. CSI) encoded in UTF-8.
    const bool c1 = u == 0xc2 && i + 1 < text.size() && (static_cast<unsigned char>(text[i + 1]) & 0xe0) == 0x80;
    if (c1) {
      const auto next = static_cast<unsigned char>(text[++i]);
      out += "\\xc2\\x";
      out += kHex[next >> 4];
      out += kHex[next & 15];
    } else if (u >= 0x20 && u != 0x7f) {
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    }
  }
  return out;
}

std::string locate(const std::string& file, std::size_t line, const std::string& message) {
  // Plain appends only: GCC 12 warns falsely (-Wrestrict) on "x" + std::string.
  std::string out(file);
  if (line > 0) {
    char buf[32];
    std::snprintf(buf, sizeof buf, ":%zu", line);
    out.append(buf);
  }
  out.append(": ");
  out.append(message);
  return out;
}

}  // namespace csmfrac
