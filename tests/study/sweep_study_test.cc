#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "io/csv.h"
#include "support/estimate_columns.h"
#include "support/run_command.h"
#include "support/strict_json.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;

// The sweep end to end: the conformance falls with the reference-hole
// tolerance, and the allocation brackets the crossing of the target
// between a value that meets it and one that does not, both run and listed
// in sweep.csv. Bisection stops once the bracket is narrower than the
// tolerance or than the Monte Carlo uncertainty of the crossing; every
// figure carries a consistent u and CI, identical for 1 and 2 threads.
TEST(SweepStudy, AllocationBracketsTheCrossingWithItsUncertainty) {
  const testing::TempDirectory temp("posebudget");
  const fs::path directory = temp.path();
  for (const int threads : {1, 2}) {
    const auto result = testing::RunPosebudget(
        "run " + std::string(POSEBUDGET_SOURCE_DIR) +
        "/studies/sweep.yaml --samples 64 --quiet --no-html --threads " + std::to_string(threads) +
        " --out " + (directory / ("t" + std::to_string(threads))).string());
    ASSERT_EQ(result.exit_code, 0) << result.err;
  }
  for (const char* name : {"sweep.csv", "allocation.csv"}) {
    EXPECT_EQ(testing::ReadWholeFile(directory / "t1" / name),
              testing::ReadWholeFile(directory / "t2" / name))
        << name;
  }
  const fs::path out = directory / "t1";
  EXPECT_EQ(testing::StrictJsonError(testing::ReadWholeFile(out / "manifest.json")), "");
  const std::vector<CsvRow> sweep = ReadCsvFile((out / "sweep.csv").string());
  const std::vector<std::string>& h = sweep[0].fields;
  const auto at = [&](const std::vector<std::string>& header, const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t holes = at(h, "holes_conformance_pct"), kind = at(h, "kind");
  EXPECT_GT(testing::CheckEstimateColumns(sweep, "sweep.csv"), 0);
  std::size_t grid = 0;
  std::vector<double> bisected;
  for (std::size_t r = 1; r < sweep.size(); ++r) {
    const std::vector<std::string>& f = sweep[r].fields;
    EXPECT_FALSE(f[at(h, "holes_conformance_pct_u")].empty()) << "row " << r;
    if (f[kind] == "grid") {
      EXPECT_EQ(r, grid + 1) << "grid rows come first";
      ++grid;
      if (grid > 1) {
        EXPECT_LE(std::stod(f[holes]), std::stod(sweep[r - 1].fields[holes]))
            << "conformance must not grow with the tolerance";
      }
    } else {
      EXPECT_EQ(f[kind], "bisection");
      bisected.push_back(std::stod(f[0]));
    }
  }
  EXPECT_EQ(grid, 6u);
  const std::vector<CsvRow> allocation = ReadCsvFile((out / "allocation.csv").string());
  ASSERT_EQ(allocation.size(), 2u);
  const std::vector<std::string>& a = allocation[0].fields;
  const auto& f = allocation[1].fields;
  const auto number = [&](const char* name) { return std::stod(f[at(a, name)]); };
  const double largest = number("largest_meeting_errors_reference_holes_position_mm_max");
  const double failing = number("first_failing_errors_reference_holes_position_mm_max");
  EXPECT_LT(largest, failing);
  EXPECT_GE(number("conformance_at_largest_pct"), 99.73);
  EXPECT_LT(number("conformance_at_failing_pct"), 99.73);
  EXPECT_EQ(std::stoul(f[at(a, "refinement_runs")]), bisected.size());
  // Both bracket ends were run: a grid point or a bisection point.
  for (const double end : {largest, failing}) {
    bool listed = std::find(bisected.begin(), bisected.end(), end) != bisected.end();
    for (std::size_t r = 1; r <= grid; ++r) listed |= std::stod(sweep[r].fields[0]) == end;
    EXPECT_TRUE(listed) << end;
  }
  const std::string status = f[at(a, "status")];
  const double width = failing - largest, crossing_u = number("crossing_u");
  if (status == "bracketed to the tolerance") {
    EXPECT_LE(width, 0.002 + 1e-12);
  } else {
    EXPECT_EQ(status, "bracketed to the Monte Carlo uncertainty");
    EXPECT_LE(width, crossing_u);
  }
  const double value = number("allocated_value"), u = number("allocated_value_u");
  // Printed to the decimal of u's second digit (>= 0.001 here).
  EXPECT_GE(value, largest - 0.001);
  EXPECT_LE(value, failing + 0.001);
  EXPECT_GE(u, crossing_u - 0.001);
  EXPECT_LE(number("allocated_value_ci_lo"), value);
  EXPECT_GE(number("allocated_value_ci_hi"), value);
}

}  // namespace
}  // namespace posebudget
