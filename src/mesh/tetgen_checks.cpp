// See the header. The switches in one pass over the string: a letter, then
// its number if it takes one.
#include "mesh/tetgen_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "csmfrac/error.hpp"

namespace csmfrac {

namespace {

bool isNumberChar(char c, bool slash) {
  return (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-' || (slash && c == '/');
}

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

// The number after letter (empty: none given): "" when allowed, else why not.
std::string checkNumber(char letter, std::size_t position, std::string_view text, TetGenSwitchInfo& info) {
  const std::string where = at(letter, position);
  double value = 0.0;
  switch (letter) {
    case 'q': {
      info.radiusEdge = 2.0;  // TetGen's default bound
      if (text.empty()) return "";
      const std::size_t slash = text.find('/');
      const std::string_view ratio = text.substr(0, slash);
      if (!ratio.empty()) {
        if (!parseNumber(ratio, value)) return where + ": \"" + std::string(ratio) + "\" is not a number";
        if (!(value >= 1.0)) return where + ": radius-edge ratio " + std::string(ratio) + " is below 1 (TetGen may never finish)";
        info.radiusEdge = value;
      }
      if (slash != std::string_view::npos) {
        const std::string_view angle = text.substr(slash + 1);
        if (!parseNumber(angle, value)) return where + ": dihedral angle \"" + std::string(angle) + "\" is not a number";
        if (!(value >= 0.0 && value <= 20.0)) {
          return where + ": minimum dihedral angle " + std::string(angle) + " is outside 0 to 20 degrees (TetGen may never finish)";
        }
      }
      return "";
    }
    case 'a':
      if (text.empty()) return where + ": needs a volume bound, e.g. a0.001 (csmfrac has no region volumes)";
      if (!parseNumber(text, value) || !(value > 0.0)) return where + ": volume bound \"" + std::string(text) + "\" is not a positive number";
      info.maxVolume = value;
      return "";
    case 'T':
      if (!parseNumber(text, value) || !(value > 0.0 && value < 1.0)) {
        return where + ": needs a tolerance between 0 and 1, e.g. T1e-8 (got \"" + std::string(text) + "\")";
      }
      return "";
    case 'S':
      if (!parseNumber(text, value) || !(value >= 0.0) || value != std::floor(value)) {
        return where + ": needs a whole number of Steiner points, e.g. S1000 (got \"" + std::string(text) + "\")";
      }
      return "";
    case 'O': {
      if (text.empty()) return "";
      const std::size_t slash = text.find('/');
      const std::string_view level = text.substr(0, slash);
      if (!level.empty() && (!parseNumber(level, value) || value != std::floor(value) || value < 0.0 || value > 10.0)) {
        return where + ": optimization level \"" + std::string(level) + "\" is not a whole number from 0 to 10";
      }
      if (slash != std::string_view::npos) {
        const std::string_view mask = text.substr(slash + 1);
        if (!parseNumber(mask, value) || value != std::floor(value) || value < 0.0 || value > 7.0) {
          return where + ": optimization mask \"" + std::string(mask) + "\" is not a whole number from 0 to 7";
        }
      }
      return "";
    }
    default:
      if (!text.empty()) return where + " takes no number (got \"" + std::string(text) + "\")";
      return "";
  }
}

}  // namespace

std::string checkTetGenSwitches(const std::string& switches, TetGenSwitchInfo* out) {
  TetGenSwitchInfo info;
  const std::string_view supported = "pqaYMTOSCjzQV";
  const std::string_view withNumber = "qaTOS";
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
    if (letter == 'Y' && i < switches.size() && switches[i] == 'Y') ++i;  // YY
    if (seen.find(letter) != std::string::npos) return at(letter, position) + ": given twice";
    seen += letter;
    std::size_t end = i;
    if (withNumber.find(letter) != std::string_view::npos)
      while (end < switches.size() && isNumberChar(switches[end], letter == 'q' || letter == 'O')) ++end;
    else
      while (end < switches.size() && isNumberChar(switches[end], false)) ++end;
    const std::string why = checkNumber(letter, position, std::string_view(switches).substr(i, end - i), info);
    if (!why.empty()) return why;
    if (letter == 'p') info.plc = true;
    i = end;
  }
  if (!info.plc) return "needs 'p': the input is a closed surface (e.g. \"pq1.414\")";
  if (out) *out = info;
  return "";
}

namespace {

[[noreturn]] void failMesh(const std::string& source, const std::string& message) {
  throw Error(ErrorKind::Mesh, locate(source, 0, message));
}

// The volume the facets enclose (each polygon fanned into triangles).
double enclosedVolume(const std::vector<Vec3d>& points, const std::vector<std::vector<uint32_t>>& facets) {
  double six = 0.0;
  for (const std::vector<uint32_t>& f : facets)
    for (std::size_t k = 1; k + 1 < f.size(); ++k)
      if (f[0] < points.size() && f[k] < points.size() && f[k + 1] < points.size())
        six += dot(points[f[0]], cross(points[f[k]], points[f[k + 1]]));
  return std::abs(six) / 6.0;
}

}  // namespace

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

// A volume bound that alone means more tets than anyone can simulate is
// refused before TetGen starts, instead of running for hours.
void refuseHugeMesh(const std::vector<Vec3d>& points, const std::vector<std::vector<uint32_t>>& facets,
                    const TetGenSwitchInfo& info, const std::string& switches, const std::string& source) {
  const double volume = enclosedVolume(points, facets);
  const double fewest = tetCountLowerBound(volume, info.maxVolume);
  if (fewest <= kMaxTetGenTets) return;
  char text[320];
  std::snprintf(text, sizeof text,
                "TetGen switches \"%s\": the volume bound a%g on a volume of %g means at least %.3g tets, over the "
                "limit of %.0f; use a larger bound",
                switches.c_str(), info.maxVolume, volume, fewest, kMaxTetGenTets);
  failMesh(source, text);
}

}  // namespace csmfrac
