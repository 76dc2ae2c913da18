// histograms.csv against summary.csv of the same run: the merged bins are
// exact (counts sum to n, edges ordered, the spec-limit count brackets the
// conformance) and few enough to chart.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "report/csv_table.h"
#include "study/reports/histogram_report.h"
#include "support/run_command.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;

TEST(HistogramsCsvTest, MergedBinsAreExactAndChartSized) {
  testing::TempDirectory temp("posebudget_histograms");
  const fs::path out = temp.path() / "run";
  const auto result = testing::RunPosebudget(std::string("run ") + POSEBUDGET_SOURCE_DIR +
                                             "/studies/baseline.yaml --samples 30 --quiet "
                                             "--no-html --out " +
                                             out.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const CsvTable summary("summary.csv", testing::ReadWholeFile(out / "summary.csv"));
  const CsvTable histograms("histograms.csv", testing::ReadWholeFile(out / "histograms.csv"));
  ASSERT_EQ(histograms.header(), (std::vector<std::string>{"metric", "stage", "unit", "bin_lo",
                                                           "bin_hi", "count", "overflow"}));
  struct Seen {
    std::int64_t count = 0;
    int rows = 0;
    double last_hi = 0;
    bool overflow = false;
    std::int64_t below_limit = 0;     // bins entirely at or below the limit
    std::int64_t touching_limit = 0;  // bins starting at or below it
  };
  std::map<std::pair<std::string, std::string>, Seen> seen;
  for (std::size_t r = 0; r < histograms.row_count(); ++r) {
    const auto key = std::make_pair(histograms.Cell(r, 0), histograms.Cell(r, 1));
    Seen& s = seen[key];
    const double lo = histograms.Number(r, 3), hi = histograms.Number(r, 4);
    const auto count = static_cast<std::int64_t>(histograms.Number(r, 5));
    EXPECT_FALSE(s.overflow) << "a row after the overflow row, line " << histograms.Line(r);
    EXPECT_GE(lo, s.last_hi) << "line " << histograms.Line(r);
    EXPECT_GT(hi, lo);
    EXPECT_GT(count, 0) << "only non-empty bins are written";
    s.overflow = histograms.Cell(r, 6) == "1";
    s.last_hi = hi;
    s.count += count;
    ++s.rows;
    const auto row = summary.FindRow({{"metric", key.first}, {"stage", key.second}});
    ASSERT_TRUE(row);
    if (const auto limit = summary.OptionalNumber(*row, summary.RequireColumn("spec_limit"))) {
      if (hi <= *limit) s.below_limit += count;
      if (lo <= *limit) s.touching_limit += count;
    }
  }
  EXPECT_EQ(seen.size(), 15u);  // 5 metrics x 3 stages
  for (const auto& [key, s] : seen) {
    SCOPED_TRACE(key.first + " " + key.second);
    const std::size_t row = *summary.FindRow({{"metric", key.first}, {"stage", key.second}});
    const double n = summary.Number(row, summary.RequireColumn("n"));
    EXPECT_EQ(s.count, static_cast<std::int64_t>(n));
    EXPECT_LE(s.rows, kHistogramChartBins + 2);
    // The maximum lies in the last bin.
    const double max = summary.Number(row, summary.RequireColumn("max"));
    EXPECT_LE(max, s.last_hi);
    if (const auto pct = summary.OptionalNumber(row, summary.RequireColumn("conformance_pct"))) {
      // The percentage is printed to the digits its uncertainty justifies:
      // half a unit of its last printed decimal, in values.
      const std::string text = summary.Cell(row, summary.RequireColumn("conformance_pct"));
      const std::size_t point = text.find('.');
      const int decimals =
          point == std::string::npos ? 0 : static_cast<int>(text.size() - point - 1);
      const double rounding = 0.5 * std::pow(10.0, -decimals) * n / 100.0;
      const double within = *pct * n / 100.0;
      EXPECT_LE(static_cast<double>(s.below_limit), within + rounding + 1e-6);
      EXPECT_GE(static_cast<double>(s.touching_limit), within - rounding - 1e-6);
    }
  }
}

}  // namespace
}  // namespace posebudget
