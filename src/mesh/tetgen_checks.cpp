// See the header. The switches in one pass over the string: a letter, then
// its number if it takes one.
#include "mesh/tetgen_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string_view>

#include <unistd.h>

#include "csmfrac/error.hpp"
#include "mesh/surface_edges.hpp"

namespace csmfrac {

namespace {

// TetGen 1.5 reads a number after a letter only when the next character is
// a digit or '.', and then takes these characters: digits and '.' for q
// (ratio and angle); also 'e', '+' and '-' for a and T. O and its mask
// take one digit each, S plain digits here. The checks below read exactly
// what TetGen will, so a number is never seen one way here and another
// way there ("q.5e1" is 0.5 to TetGen, not 5).
bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool startsNumber(char c) { return isDigit(c) || c == '.'; }
bool inNumber(char c, bool exponent) { return startsNumber(c) || (exponent && (c == 'e' || c == '+' || c == '-')); }

// Longest number accepted (TetGen copies each into a 1024-byte buffer).
constexpr std::size_t kMaxNumberLength = 32;

// The whole of `text` as a finite number.
bool parseNumber(std::string_view text, double& value) {
  if (text.empty()) return false;
  const std::string s(text);
  char* end = nullptr;
  value = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(value);
}

std::string at(char letter, std::size_t position) {
  return std::string("'") + letter + "' at position " + std::to_string(position + 1);
}

// Reads the number TetGen would read at s[i] (none unless s[i] starts one).
std::string_view numberAt(const std::string& s, std::size_t& i, bool exponent) {
  const std::size_t start = i;
  if (i < s.size() && startsNumber(s[i]))
    while (i < s.size() && inNumber(s[i], exponent)) ++i;
  return std::string_view(s).substr(start, i - start);
}

// Checks the number(s) after `letter` at s[i] and moves i past them; ""
// when they are valid.
std::string readNumbers(char letter, std::size_t position, const std::string& s, std::size_t& i,
                        TetGenSwitchInfo& info) {
  const std::string where = at(letter, position);
  double value = 0.0;
  const auto tooLong = [&](std::string_view n) { return n.size() > kMaxNumberLength; };
  switch (letter) {
    case 'q': {
      info.radiusEdge = 2.0;  // TetGen's default bound
      const std::string_view ratio = numberAt(s, i, false);
      if (!ratio.empty()) {
        if (tooLong(ratio) || !parseNumber(ratio, value)) return where + ": \"" + std::string(ratio) + "\" is not a number";
        if (!(value >= 1.0)) return where + ": radius-edge ratio " + std::string(ratio) + " is below 1 (TetGen may never finish)";
        info.radiusEdge = value;
      }
      if (i < s.size() && s[i] == '/') {
        const std::string_view angle = numberAt(s, ++i, false);
        if (tooLong(angle) || !parseNumber(angle, value)) return where + ": needs a dihedral angle after '/', e.g. q1.414/10";
        if (!(value <= 20.0)) {
          return where + ": minimum dihedral angle " + std::string(angle) + " is outside 0 to 20 degrees (TetGen may never finish)";
        }
      }
      return "";
    }
    case 'a':
    case 'T': {
      const bool volume = letter == 'a';
      const std::string_view number = numberAt(s, i, true);
      const bool valid = !tooLong(number) && parseNumber(number, value) && value > 0.0 && (volume || value < 1.0);
      if (valid) {
        if (volume) info.maxVolume = value;
        return "";
      }
      if (volume && number.empty() && (i >= s.size() || (s[i] != '-' && s[i] != '+')))
        return where + ": needs a volume bound, e.g. a0.001 (csmfrac has no region volumes)";
      std::size_t end = i;
      while (end < s.size() && inNumber(s[end], true)) ++end;  // what was meant, for the message
      const std::string got(std::string_view(s).substr(i - number.size(), end - i + number.size()));
      if (volume) return where + ": volume bound \"" + got + "\" is not a positive number";
      return where + ": needs a tolerance between 0 and 1, e.g. T1e-8 (got \"" + got + "\")";
    }
    case 'S': {
      const std::size_t start = i;
      while (i < s.size() && isDigit(s[i])) ++i;
      if (i == start || i - start > 9 || (i < s.size() && inNumber(s[i], true)))
        return where + ": needs a whole number of Steiner points, e.g. S1000";
      // TetGen reads it as C does, so a leading 0 would make it octal ("S09" is 0).
      if (s[start] == '0' && i - start > 1) return where + ": the number of Steiner points has a leading 0";
      return "";
    }
    case 'O':
      if (i < s.size() && isDigit(s[i])) ++i;
      if (i < s.size() && s[i] == '/') {
        ++i;
        if (i >= s.size() || s[i] < '0' || s[i] > '7') return where + ": needs an optimization mask from 0 to 7 after '/'";
        ++i;
      }
      if (i < s.size() && inNumber(s[i], false))
        return where + ": optimization level and mask are one digit each (level 0-9, mask 0-7), e.g. O2/7";
      return "";
    default:
      if (i < s.size() && inNumber(s[i], true)) return where + " takes no number";
      return "";
  }
}

}  // namespace

std::string printableSwitches(const std::string& switches) {
  static constexpr const char* kHex = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < switches.size() && i < 64; ++i) {
    const auto u = static_cast<unsigned char>(switches[i]);
    if (u >= 0x20 && u < 0x7f && u != '"' && u != '\\') {
      out += char(u);
    } else {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    }
  }
  if (switches.size() > 64) out += "...";
  return out;
}

std::string checkTetGenSwitches(const std::string& switches, TetGenSwitchInfo* out) {
  TetGenSwitchInfo info;
  const std::string_view supported = "pqaYMTOSCzQV";
  if (switches.size() > kMaxTetGenSwitchLength) {
    return "longer than " + std::to_string(kMaxTetGenSwitchLength) + " characters";
  }
  std::string seen;
  std::size_t i = 0;
  while (i < switches.size()) {
    const char letter = switches[i];
    if (letter == '-') return "'-' at position " + std::to_string(i + 1) + ": give the switches without a leading -";
    if (supported.find(letter) == std::string_view::npos) {
      const bool printable = letter >= 0x21 && letter <= 0x7e;
      return (printable ? at(letter, i) : "byte at position " + std::to_string(i + 1)) +
             " is not a TetGen switch csmfrac supports (supported: " + kTetGenSwitchHelp + ")";
    }
    const std::size_t position = i++;
    if (seen.find(letter) != std::string::npos) return at(letter, position) + ": given twice";
    seen += letter;
    const std::string why = readNumbers(letter, position, switches, i, info);
    if (!why.empty()) return why;
    if (letter == 'p') info.plc = true;
  }
  if (!info.plc) return "needs 'p': the input is a closed surface (e.g. \"pq1.414\")";
  if (out) *out = info;
  return "";
}

namespace {

[[noreturn]] void failMesh(const std::string& source, const std::string& message) {
  throw Error(ErrorKind::Mesh, locate(source, 0, message));
}

// Facets are rings of point indices, which TetGen takes running either way
// (a box's rings here do). Turned so that each connected sheet runs
// consistently (a shared edge runs opposite ways in its two facets), they
// give a signed volume per sheet; unturned, the signs can cancel to 0 (a
// box centred on the origin did, and slipped past the size check).
struct Sheets {
  std::vector<int> turn;           // +1 or -1 per facet
  std::vector<std::size_t> sheet;  // per facet: the first facet of its sheet
};

Sheets orientSheets(const std::vector<std::vector<uint32_t>>& facets) {
  auto edgeAt = [&](std::size_t f, std::size_t k) {
    return std::pair{facets[f][k], facets[f][(k + 1) % facets[f].size()]};
  };
  std::map<std::pair<uint32_t, uint32_t>, std::vector<std::size_t>> byEdge;  // facets around each edge
  for (std::size_t f = 0; f < facets.size(); ++f)
    for (std::size_t k = 0; k < facets[f].size(); ++k) {
      const auto [a, b] = edgeAt(f, k);
      byEdge[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  Sheets out{std::vector<int>(facets.size(), 0), std::vector<std::size_t>(facets.size(), 0)};
  for (std::size_t seed = 0; seed < facets.size(); ++seed) {
    if (out.turn[seed] != 0) continue;
    out.turn[seed] = 1;
    std::vector<std::size_t> stack{seed};
    while (!stack.empty()) {
      const std::size_t f = stack.back();
      stack.pop_back();
      out.sheet[f] = seed;
      for (std::size_t k = 0; k < facets[f].size(); ++k) {
        const auto [a, b] = edgeAt(f, k);
        for (std::size_t g : byEdge[{std::min(a, b), std::max(a, b)}]) {
          if (out.turn[g] != 0) continue;
          // g's own ring runs a -> b or b -> a; turned, it must run b -> a.
          bool gForward = false;
          for (std::size_t j = 0; j < facets[g].size(); ++j) gForward = gForward || edgeAt(g, j) == std::pair{a, b};
          out.turn[g] = gForward ? -out.turn[f] : out.turn[f];
          stack.push_back(g);
        }
      }
    }
  }
  return out;
}

// The volume the facets enclose (each polygon fanned into triangles), each
// sheet counted by its size: a cavity adds to the volume instead of taking
// it away, so the tet count it implies is overestimated, never under.
double enclosedVolume(const std::vector<Vec3d>& points, const std::vector<std::vector<uint32_t>>& facets) {
  const Sheets sheets = orientSheets(facets);
  std::map<std::size_t, double> six;  // six times the signed volume of each sheet
  for (std::size_t fi = 0; fi < facets.size(); ++fi) {
    const std::vector<uint32_t>& f = facets[fi];
    for (std::size_t k = 1; k + 1 < f.size(); ++k)
      if (f[0] < points.size() && f[k] < points.size() && f[k + 1] < points.size())
        six[sheets.sheet[fi]] += sheets.turn[fi] * dot(points[f[0]], cross(points[f[k]], points[f[k + 1]]));
  }
  double total = 0.0;
  for (const auto& [seed, value] : six) total += std::abs(value);
  return total / 6.0;
}

// A cgroup's memory limit (a container's), or 0 when there is none.
double cgroupMemoryBytes() {
  for (const char* path : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::FILE* file = std::fopen(path, "r");
    if (!file) continue;
    double bytes = 0.0;
    const int read = std::fscanf(file, "%lf", &bytes);
    std::fclose(file);
    if (read == 1 && bytes > 0.0 && bytes < 1e18) return bytes;
  }
  return 0.0;
}

}  // namespace

// Half of the memory this machine (or container) has: TetGen's default budget.
double defaultTetGenMemoryBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGE_SIZE);
  double bytes = pages > 0 && pageSize > 0 ? double(pages) * double(pageSize) : 0.0;
  if (const double cgroup = cgroupMemoryBytes(); cgroup > 0.0 && (bytes == 0.0 || cgroup < bytes)) bytes = cgroup;
  return 0.5 * bytes;
}

// A closed surface around a volume needs at least 4 points that do not all
// lie in one axis plane. TetGen aborts on a zero bounding-box extent (an
// assert in its exact predicates) instead of reporting it, so it is caught
// here; a flat but tilted surface TetGen does report (code 10).
void requireVolume(const std::vector<Vec3d>& points, const std::string& source) {
  if (points.size() < 4) {
    failMesh(source, "surface is flat: " + std::to_string(points.size()) +
                         " points cannot enclose a volume (at least 4 needed)");
  }
  Vec3d low = points[0];
  Vec3d high = points[0];
  for (const Vec3d& p : points) {
    for (int axis = 0; axis < 3; ++axis) {
      low[axis] = std::min(low[axis], p[axis]);
      high[axis] = std::max(high[axis], p[axis]);
    }
  }
  const Vec3d extent = high - low;
  const double diagonal = norm(extent);
  if (!(diagonal > 0.0)) {
    failMesh(source, "surface is flat: all " + std::to_string(points.size()) +
                         " points are at the same place, so it encloses no volume");
  }
  // Relative, so the check does not depend on the units of the model.
  constexpr double kFlatTolerance = 1e-9;
  for (int axis = 0; axis < 3; ++axis) {
    if (extent[axis] <= kFlatTolerance * diagonal) {
      char size[128];
      std::snprintf(size, sizeof size, "%g x %g x %g", extent.x, extent.y, extent.z);
      failMesh(source, std::string("surface is flat: its bounding box is ") + size + " (no extent in " +
                           "xyz"[axis] + "), so it encloses no volume");
    }
  }
}

void requireClosedSurface(const std::vector<std::vector<uint32_t>>& facets, const std::string& source) {
  const std::string problem = surfaceEdgeProblem(countEdgeKeys(polygonEdgeKeys(facets)));
  if (!problem.empty()) failMesh(source, "the surface is " + problem);
}

// A volume bound that alone means more tets than anyone can simulate is
// refused before TetGen starts, instead of running for hours.
void refuseHugeMesh(const std::vector<Vec3d>& points, const std::vector<std::vector<uint32_t>>& facets,
                    const TetGenSwitchInfo& info, const std::string& switches, const std::string& source) {
  const double volume = enclosedVolume(points, facets);
  const double fewest = tetCountLowerBound(volume, info.maxVolume);
  if (fewest <= kMaxTetGenTets) return;
  char numbers[160];
  std::snprintf(numbers, sizeof numbers, "the volume bound a%g on a volume of %g means at least %.3g tets, over the limit of %.0f",
                info.maxVolume, volume, fewest, kMaxTetGenTets);
  failMesh(source, "TetGen switches \"" + printableSwitches(switches) + "\": " + numbers + "; use a larger bound");
}

}  // namespace csmfrac
