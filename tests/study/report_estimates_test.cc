// An estimate among values beyond the statistics' range (a quantile, or an
// end of its interval, at +infinity) is written as far as it is known and
// flagged, never as a non-finite number: before, it stopped a whole run at
// its end with "internal error: a non-finite number reached a report".
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "io/csv.h"
#include "study/reports/reports.h"

namespace posebudget {
namespace {

// The cells WriteEstimate gives `e` (value, u, ci_lo, ci_hi), and its flags.
std::pair<std::string, std::vector<std::string>> Cells(const Estimate& e, bool full_precision) {
  std::ostringstream out;
  CsvWriter csv(out);
  std::vector<std::string> flags;
  UncertaintySettings settings;
  settings.full_precision = full_precision;
  WriteEstimate(csv, e, 0.0, settings, "p99", &flags);
  csv.EndRow();
  return {out.str(), flags};
}

Estimate WithInterval(double value, double u, double lo, double hi) {
  Estimate e;
  e.value = value;
  e.u = u;
  e.ci_lo = lo;
  e.ci_hi = hi;
  return e;
}

TEST(ReportEstimates, AnIntervalEndBeyondTheRangeLeavesTheIntervalEmpty) {
  for (const bool full : {false, true}) {
    const auto [cells, flags] = Cells(WithInterval(12.5, HUGE_VAL, 10.0, HUGE_VAL), full);
    EXPECT_EQ(cells, "12.5,,,\n");
    ASSERT_EQ(flags.size(), 1u);
    EXPECT_EQ(flags[0], "p99_u:beyond_statistics_range");
  }
}

TEST(ReportEstimates, AValueBeyondTheRangeIsAnEmptyCell) {
  for (const bool full : {false, true}) {
    const auto [cells, flags] = Cells(WithInterval(HUGE_VAL, HUGE_VAL, 10.0, HUGE_VAL), full);
    EXPECT_EQ(cells, ",,,\n");
    ASSERT_EQ(flags.size(), 1u);
    EXPECT_EQ(flags[0], "p99_u:beyond_statistics_range");
  }
}

TEST(ReportEstimates, AFiniteEstimateIsRoundedToItsUncertainty) {
  const auto [cells, flags] = Cells(WithInterval(12.3456, 0.0123, 12.32, 12.37), false);
  EXPECT_EQ(cells, "12.346,0.012,12.320,12.370\n");
  EXPECT_TRUE(flags.empty());
}

}  // namespace
}  // namespace posebudget
