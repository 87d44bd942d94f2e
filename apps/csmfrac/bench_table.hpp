// The tables `csmfrac bench` prints: a plain-text table whose column widths
// come from its content (header, units and every cell, counted in code
// points, so "×" and "µ" take one column each), and the comparison of a
// time with a reference ("faster by 2.50×", "slower by 1.25×", "same").
// Header-only and free of the CLI, so the tests include it directly
// (tests/apps/bench_table_test.cpp) and feed it made-up numbers.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "csmfrac/run.hpp"

namespace csmfrac::cli {

// Columns a UTF-8 string takes on a terminal: its code points (every
// character the bench tables use is one column wide).
inline std::size_t displayWidth(std::string_view text) {
  std::size_t width = 0;
  for (unsigned char c : text)
    if ((c & 0xC0) != 0x80) ++width;  // not a continuation byte
  return width;
}

struct TableColumn {
  std::string header;
  std::string unit;  // printed on a second header line; "" for counts and names
  bool alignRight = false;
};

// The table: the header line, the units line (when a column has a unit), a
// rule of dashes under each column, then one line per row. Each cell is
// padded to its column's width (the widest of header, unit and cells), left-
// or right-aligned, and columns are two spaces apart, so every column starts
// at the same place on every line; trailing spaces are left off, so no line
// is wider than the rule.
inline std::string formatTable(const std::vector<TableColumn>& columns, const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width(columns.size(), 0);
  bool units = false;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    width[c] = std::max(displayWidth(columns[c].header), displayWidth(columns[c].unit));
    units = units || !columns[c].unit.empty();
  }
  for (const auto& row : rows)
    for (std::size_t c = 0; c < columns.size() && c < row.size(); ++c) width[c] = std::max(width[c], displayWidth(row[c]));

  std::string out;
  auto line = [&](auto cellOf) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const std::string cell = cellOf(c);
      const std::string pad(width[c] - displayWidth(cell), ' ');
      if (c > 0) out += "  ";
      out += columns[c].alignRight ? pad + cell : cell + pad;
    }
    out.erase(out.find_last_not_of(' ') + 1);
    out += '\n';
  };
  line([&](std::size_t c) { return columns[c].header; });
  if (units) line([&](std::size_t c) { return columns[c].unit; });
  line([&](std::size_t c) { return std::string(width[c], '-'); });
  for (const auto& row : rows) line([&](std::size_t c) { return c < row.size() ? row[c] : std::string(); });
  return out;
}

// How `ours` compares with `reference` (both times, lower is better):
// "faster by N×" with N = reference / ours > 1, "slower by N×" with
// N = ours / reference > 1, "same" when they are within 1%, and "—" when
// either is missing (not positive, or not finite).
inline std::string comparisonText(double reference, double ours) {
  if (!(reference > 0.0) || !(ours > 0.0) || !std::isfinite(reference) || !std::isfinite(ours)) return "—";
  const bool faster = reference > ours;
  const double n = faster ? reference / ours : ours / reference;
  if (n < 1.01) return "same";
  const int decimals = n < 9.995 ? 2 : n < 99.95 ? 1 : 0;
  char text[64];
  std::snprintf(text, sizeof text, "%s by %.*f×", faster ? "faster" : "slower", decimals, n);
  return text;
}

inline std::string msText(double ms) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", ms);
  return text;
}

// The thesis's figures for a scene, ms/frame (0: not reported).
struct BenchThesis {
  double beforeFirstCut = 0.0, mean = 0.0, max = 0.0;
  std::string source;
};

// One benchmark run, as the tables show it.
struct BenchRun {
  std::string scene, sweep;
  int threads = 1;
  unsigned long long cuts = 0;
  unsigned pieces = 0;
  double beforeFirstCut = 0.0;  // ms/frame
  TimingStats frame;            // ms/frame over the whole run
  std::vector<std::pair<std::string, TimingStats>> stages, fractureParts;  // ms/frame
  std::string stateHash;
  std::optional<BenchThesis> thesis;
};

// Every run's ms/frame, then a row per stage and per part of the fracture
// stage (indented under the run), and its state hash.
inline std::string benchTableText(const std::vector<BenchRun>& runs) {
  const std::vector<TableColumn> columns = {
      {"scene / stage", "", false},  {"sweep", "", false},      {"threads", "", true},  {"cuts", "", true},
      {"pieces", "", true},          {"before cut", "ms/frame", true}, {"mean", "ms/frame", true},
      {"p95", "ms/frame", true},     {"max", "ms/frame", true}, {"state hash", "", false}};
  std::vector<std::vector<std::string>> rows;
  for (const BenchRun& r : runs) {
    rows.push_back({r.scene, r.sweep, std::to_string(r.threads), std::to_string(r.cuts), std::to_string(r.pieces),
                    msText(r.beforeFirstCut), msText(r.frame.mean), msText(r.frame.p95), msText(r.frame.max),
                    r.stateHash});
    auto stageRow = [&](const std::string& name, const TimingStats& t) {
      rows.push_back({name, "", "", "", "", "", msText(t.mean), msText(t.p95), msText(t.max), ""});
    };
    for (const auto& [name, stats] : r.stages) stageRow("  " + name, stats);
    for (const auto& [name, stats] : r.fractureParts) stageRow("    fracture " + name, stats);
  }
  return formatTable(columns, rows);
}

// Each run beside the thesis's figures for its scene: before the first cut,
// mean and max, ours, the thesis's and how they compare. "" when no run's
// scene has thesis figures.
inline std::string thesisTableText(const std::vector<BenchRun>& runs) {
  const std::vector<TableColumn> columns = {{"scene", "", false},          {"sweep", "", false},
                                            {"figure", "", false},         {"this run", "ms/frame", true},
                                            {"thesis", "ms/frame", true}, {"this run vs thesis", "", false}};
  std::vector<std::vector<std::string>> rows;
  for (const BenchRun& r : runs) {
    if (!r.thesis) continue;
    const std::pair<const char*, std::pair<double, double>> figures[] = {
        {"before cut", {r.beforeFirstCut, r.thesis->beforeFirstCut}},
        {"mean", {r.frame.mean, r.thesis->mean}},
        {"max", {r.frame.max, r.thesis->max}}};
    bool first = true;
    for (const auto& [figure, values] : figures) {
      if (!(values.second > 0.0)) continue;  // not reported by the thesis
      rows.push_back({first ? r.scene : "", first ? r.sweep : "", figure, msText(values.first), msText(values.second),
                      comparisonText(values.second, values.first)});
      first = false;
    }
  }
  return rows.empty() ? std::string() : formatTable(columns, rows);
}

}  // namespace csmfrac::cli
