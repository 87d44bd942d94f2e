#include "csmfrac/error.hpp"

#include <cstdio>

namespace csmfrac {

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
