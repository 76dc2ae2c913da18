#include <gtest/gtest.h>

#include <filesystem>

#include "io/csv.h"
#include "support/run_command.h"
#include "support/strict_json.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;

// The sweep end to end: the conformance falls with the reference-hole
// tolerance, and the allocation brackets the crossing of the target
// between a value that meets it and one that does not, both run.
TEST(SweepStudy, AllocationBracketsTheCrossing) {
  const fs::path directory = fs::temp_directory_path() / "posebudget_sweep_study";
  fs::remove_all(directory);
  const auto result = testing::RunPosebudget("run " + std::string(POSEBUDGET_SOURCE_DIR) +
                                             "/studies/sweep.yaml --samples 300 --quiet --out " +
                                             directory.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(testing::StrictJsonError(testing::ReadWholeFile(directory / "manifest.json")), "");
  const std::vector<CsvRow> sweep = ReadCsvFile((directory / "sweep.csv").string());
  ASSERT_EQ(sweep.size(), 1u + 6);
  const std::size_t holes_column = sweep[0].fields.size() - 1;
  EXPECT_EQ(sweep[0].fields[holes_column], "holes_conformance_pct");
  for (std::size_t r = 2; r < sweep.size(); ++r) {
    EXPECT_LE(std::stod(sweep[r].fields[holes_column]),
              std::stod(sweep[r - 1].fields[holes_column]))
        << "conformance must not grow with the tolerance";
  }
  const std::vector<CsvRow> allocation = ReadCsvFile((directory / "allocation.csv").string());
  ASSERT_EQ(allocation.size(), 2u);
  const auto& f = allocation[1].fields;
  const double largest = std::stod(f[2]), failing = std::stod(f[3]);
  EXPECT_LT(largest, failing);
  EXPECT_GE(std::stod(f[4]), 99.73);
  EXPECT_LT(std::stod(f[5]), 99.73);
  EXPECT_LE(failing - largest, 0.002 + 1e-12);
  fs::remove_all(directory);
}

}  // namespace
}  // namespace posebudget
