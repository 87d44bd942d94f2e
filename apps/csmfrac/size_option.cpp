// --size WIDTHxHEIGHT, shared by `render` and `view`.
#include <cstdio>

#include "commands.hpp"
#include "csmfrac/error.hpp"

namespace csmfrac::cli {

void parseSizeOption(const std::string& text, int minSide, const char* example, int& width, int& height) {
  char x = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &width, &x, &height, &rest) != 3 || (x != 'x' && x != 'X') ||
      width < minSide || height < minSide || width > 8192 || height > 8192)
    throw Error(ErrorKind::Usage, "--size: \"" + text + "\" is not WIDTHxHEIGHT with each in [" +
                                      std::to_string(minSide) + ", 8192] (e.g. " + example + ")");
}

}  // namespace csmfrac::cli
