// The tables `csmfrac bench` prints (apps/csmfrac/bench_table.hpp), fed
// made-up numbers: units in the header, "faster by" only when faster and
// "slower by" when slower, and columns that line up with non-ASCII text.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "../../apps/csmfrac/bench_table.hpp"

namespace {

using csmfrac::TimingStats;
using csmfrac::cli::BenchRun;
using csmfrac::cli::BenchThesis;
using csmfrac::cli::comparisonText;
using csmfrac::cli::displayWidth;

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The line's code points, one string each (so a column is an index).
std::vector<std::string> codePoints(const std::string& line) {
  std::vector<std::string> out;
  for (unsigned char c : line) {
    if ((c & 0xC0) != 0x80 || out.empty()) out.emplace_back();
    out.back() += char(c);
  }
  return out;
}

// The columns of a table, as [first, end) display columns, from its rule
// line (dashes under each column, two spaces apart).
std::vector<std::pair<std::size_t, std::size_t>> columnsOf(const std::vector<std::string>& lines) {
  std::vector<std::pair<std::size_t, std::size_t>> columns;
  for (const std::string& line : lines) {
    if (line.empty() || line.find_first_not_of("- ") != std::string::npos) continue;
    for (std::size_t i = 0; i < line.size();) {
      if (line[i] != '-') { ++i; continue; }
      const std::size_t end = line.find(' ', i) == std::string::npos ? line.size() : line.find(' ', i);
      columns.push_back({i, end});
      i = end;
    }
    break;
  }
  return columns;
}

// Every line of the table keeps to its columns: no line is wider than the
// rule, and nothing but spaces falls between two columns.
void expectAligned(const std::string& table) {
  const std::vector<std::string> lines = linesOf(table);
  const auto columns = columnsOf(lines);
  ASSERT_GE(columns.size(), 2u) << table;
  const std::size_t width = columns.back().second;
  for (const std::string& line : lines) {
    const std::vector<std::string> cps = codePoints(line);
    EXPECT_EQ(cps.size(), displayWidth(line));
    EXPECT_LE(cps.size(), width) << "wider than the rule: \"" << line << "\"\n" << table;
    for (std::size_t c = 0; c + 1 < columns.size(); ++c)
      for (std::size_t i = columns[c].second; i < columns[c + 1].first && i < cps.size(); ++i)
        EXPECT_EQ(cps[i], " ") << "column " << c << " spills into the gap at " << i << ": \"" << line << "\"\n" << table;
  }
}

BenchRun madeUpRun(const std::string& scene, const std::string& sweep, double mean) {
  BenchRun run;
  run.scene = scene;
  run.sweep = sweep;
  run.threads = sweep == "jacobi" ? 2 : 1;
  run.cuts = 6;
  run.pieces = 3;
  run.beforeFirstCut = mean / 3.0;
  run.frame = TimingStats{mean, mean * 2.0, mean * 4.0};
  run.stages = {{"sweeps", TimingStats{mean * 0.9, mean * 1.5, mean * 3.5}}, {"fracture", TimingStats{0.25, 0.0, 12.5}}};
  run.fractureParts = {{"select", TimingStats{0.05, 0.0, 3.25}}, {"rebuild", TimingStats{0.125, 0.0, 1234.5}}};
  run.stateHash = "0123456789abcdef";
  return run;
}

TEST(BenchTable, ComparisonSaysFasterOnlyWhenFasterAndSlowerWhenSlower) {
  // The thesis's 10 ms against our 4 ms: we are faster, by 2.5.
  EXPECT_EQ(comparisonText(10.0, 4.0), "faster by 2.50×");
  // The thesis's 4 ms against our 5 ms: slower by 1.25 (it used to say "faster by 0.8x").
  EXPECT_EQ(comparisonText(4.0, 5.0), "slower by 1.25×");
  EXPECT_EQ(comparisonText(1.0, 30.0), "slower by 30.0×");
  EXPECT_EQ(comparisonText(270.0, 1.0), "faster by 270×");
  // Within 1% either way: the same.
  EXPECT_EQ(comparisonText(100.0, 100.0), "same");
  EXPECT_EQ(comparisonText(100.0, 99.5), "same");
  EXPECT_EQ(comparisonText(100.0, 100.5), "same");
  EXPECT_EQ(comparisonText(100.0, 102.0), "slower by 1.02×");
  EXPECT_EQ(comparisonText(102.0, 100.0), "faster by 1.02×");
  // Nothing to compare with.
  EXPECT_EQ(comparisonText(0.0, 3.0), "—");
  EXPECT_EQ(comparisonText(3.0, 0.0), "—");
}

TEST(BenchTable, WidthCountsCodePointsNotBytes) {
  EXPECT_EQ(displayWidth("faster by 2.50×"), 15u);
  EXPECT_EQ(std::string("faster by 2.50×").size(), 16u);  // × is two bytes
  EXPECT_EQ(displayWidth("µs/vertex"), 9u);
  EXPECT_EQ(displayWidth("—"), 1u);
  EXPECT_EQ(displayWidth(""), 0u);
}

TEST(BenchTable, FormatTableAlignsNonAsciiCells) {
  const std::string table = csmfrac::cli::formatTable(
      {{"name", "", false}, {"time", "µs", true}, {"vs", "", false}, {"n", "", true}},
      {{"a", "1.5", "faster by 2.50×", "7"}, {"µ-long-name", "123.25", "—", "12345"}, {"b", "", "same", ""}});
  const std::vector<std::string> lines = linesOf(table);
  ASSERT_EQ(lines.size(), 6u) << table;  // header, units, rule, 3 rows
  EXPECT_EQ(lines[0], "name           time  vs                   n");
  EXPECT_EQ(lines[1], "                 µs");
  EXPECT_EQ(lines[2], "-----------  ------  ---------------  -----");
  EXPECT_EQ(lines[3], "a               1.5  faster by 2.50×      7");
  EXPECT_EQ(lines[4], "µ-long-name  123.25  —                12345");
  EXPECT_EQ(lines[5], "b                    same");
  expectAligned(table);
}

TEST(BenchTable, HeaderCarriesTheUnitOfEveryTimeColumn) {
  const std::vector<std::string> lines = linesOf(csmfrac::cli::benchTableText({madeUpRun("cube_pull", "gauss_seidel", 18.5)}));
  ASSERT_GE(lines.size(), 3u);
  EXPECT_NE(lines[0].find("before cut"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("mean"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("p95"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("max"), std::string::npos) << lines[0];
  // One ms/frame under each of the four time columns, right above it.
  std::size_t units = 0;
  for (std::size_t at = lines[1].find("ms/frame"); at != std::string::npos; at = lines[1].find("ms/frame", at + 1)) ++units;
  EXPECT_EQ(units, 4u) << lines[1];
  for (const char* header : {"before cut", "mean", "p95", "max"}) {
    const std::size_t end = lines[0].find(header) + std::string(header).size();
    EXPECT_EQ(lines[1].substr(end - 8, 8), "ms/frame") << header << " has no unit under it:\n" << lines[0] << "\n" << lines[1];
  }
  const std::vector<std::string> thesis = linesOf(csmfrac::cli::thesisTableText({[] {
    BenchRun run = madeUpRun("cube_pull", "gauss_seidel", 18.5);
    run.thesis = BenchThesis{26.38, 34.55, 137.729, "thesis §7.1.2"};
    return run;
  }()}));
  ASSERT_GE(thesis.size(), 2u);
  EXPECT_NE(thesis[1].find("ms/frame"), std::string::npos) << thesis[1];
}

TEST(BenchTable, AComparisonWithTheThesisSaysSlowerWhenSlower) {
  BenchRun slow = madeUpRun("cube_pull", "jacobi", 69.1);  // the thesis's 34.55 mean: slower by 2
  slow.thesis = BenchThesis{26.38, 34.55, 137.729, "thesis §7.1.2"};
  BenchRun fast = madeUpRun("cube_pull", "gauss_seidel", 6.91);  // faster by 5
  fast.thesis = slow.thesis;
  BenchRun none = madeUpRun("bar", "gauss_seidel", 1.0);  // no thesis figures: no rows
  const std::string table = csmfrac::cli::thesisTableText({slow, fast, none});
  const std::vector<std::string> lines = linesOf(table);
  ASSERT_EQ(lines.size(), 3u + 6u) << table;  // header, units, rule; 3 figures x 2 runs
  EXPECT_NE(lines[4].find("mean"), std::string::npos) << table;
  EXPECT_NE(lines[4].find("slower by 2.00×"), std::string::npos) << table;
  EXPECT_EQ(lines[4].find("faster"), std::string::npos) << table;
  EXPECT_NE(lines[7].find("faster by 5.00×"), std::string::npos) << table;
  EXPECT_EQ(table.find("bar"), std::string::npos) << table;
  EXPECT_EQ(table.find("x/"), std::string::npos) << table;  // no "4.1x/5.2x" any more
  expectAligned(table);
  EXPECT_EQ(csmfrac::cli::thesisTableText({none}), "");
}

TEST(BenchTable, EveryRowOfTheTimingsTableLinesUp) {
  std::vector<BenchRun> runs = {madeUpRun("single_tet", "gauss_seidel", 0.013),
                                madeUpRun("cube_pull_side_long_name", "gauss_seidel_colored", 1234.5678),
                                madeUpRun("µ-scene", "jacobi", 8.0)};
  const std::string table = csmfrac::cli::benchTableText(runs);
  expectAligned(table);
  const std::vector<std::string> lines = linesOf(table);
  ASSERT_EQ(lines.size(), 3u + 3u * 5u) << table;  // per run: its row, 2 stages, 2 fracture parts
  // The decimal points of the mean column (right-aligned, 3 decimals) are
  // in one display column, on run and stage rows alike.
  const auto columns = columnsOf(lines);
  ASSERT_EQ(columns.size(), 10u) << table;
  for (std::size_t i = 3; i < lines.size(); ++i) {
    const std::vector<std::string> cps = codePoints(lines[i]);
    ASSERT_GE(cps.size(), columns[6].second) << lines[i];
    EXPECT_EQ(cps[columns[6].second - 4], ".") << lines[i] << "\n" << table;
  }
  EXPECT_NE(lines[3].find("0123456789abcdef"), std::string::npos) << lines[3];
  EXPECT_EQ(lines[4].rfind("  sweeps", 0), 0u) << lines[4];
  EXPECT_EQ(lines[6].rfind("    fracture select", 0), 0u) << lines[6];
}

}  // namespace
