// posebudget run end to end, as a user runs it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "io/csv.h"
#include "support/run_command.h"
#include "support/strict_json.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;
using testing::ReadWholeFile;
using testing::RunPosebudget;

const std::string kBaseline = std::string(POSEBUDGET_SOURCE_DIR) + "/studies/baseline.yaml";
const std::vector<std::string> kCsvReports = {"summary.csv", "holes.csv", "iterations.csv",
                                              "calibration.csv", "convergence.csv"};

class RunCommandTest : public ::testing::Test {
 protected:
  testing::TempDirectory temp_{"posebudget"};
  const fs::path directory_ = temp_.path();
};

TEST_F(RunCommandTest, WritesEveryReportWithHeadersAndUnits) {
  const fs::path out = directory_ / "out";
  const auto result =
      RunPosebudget("run " + kBaseline + " --samples 40 --quiet --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out, "");  // --quiet: nothing on success
  EXPECT_EQ(result.err, "");
  for (const std::string& name : kCsvReports) {
    const std::vector<CsvRow> rows = ReadCsvFile((out / name).string());
    ASSERT_GT(rows.size(), 1u) << name;
    for (const CsvRow& row : rows) EXPECT_EQ(row.fields.size(), rows[0].fields.size()) << name;
    for (const std::string& cell : rows[1].fields) {
      EXPECT_EQ(cell.find("nan"), std::string::npos) << name;
      EXPECT_EQ(cell.find("inf"), std::string::npos) << name;
    }
  }
  const std::vector<CsvRow> summary = ReadCsvFile((out / "summary.csv").string());
  std::vector<std::string> expected = {"metric", "stage", "unit", "n"};
  for (const char* figure :
       {"mean", "std", "p50", "p95", "p99", "p9973", "max", "spec_limit", "conformance_pct"}) {
    expected.push_back(figure);
    if (std::string(figure) == "max" || std::string(figure) == "spec_limit") {
      continue;
    }
    for (const char* suffix : {"_u", "_ci_lo", "_ci_hi"})
      expected.push_back(figure + std::string(suffix));
  }
  expected.push_back("u_flags");
  EXPECT_EQ(summary[0].fields, expected);
  EXPECT_EQ(summary.size(), 1u + 5 * 3 + 1);  // 5 metrics x 3 stages, and all limits
  EXPECT_EQ(summary.back().fields[0], "holes");
  const std::vector<CsvRow> holes = ReadCsvFile((out / "holes.csv").string());
  EXPECT_EQ(holes.size(), 1u + 55);
  EXPECT_EQ(holes[0].fields[1], "x_mm");
  const std::string manifest = ReadWholeFile(out / "manifest.json");
  EXPECT_EQ(testing::StrictJsonError(manifest), "");
  for (const char* key :
       {"\"git_commit\"", "\"study_sha256\"", "\"seed\": 20261213", "\"samples\": 40",
        "\"threads\"", "\"wall_time_s\"", "\"samples_per_s\"", "\"quantile_method\"",
        "\"position_bin_mm\": 0.0001", "\"peak_memory_mb\"", "\"resolved_study\""}) {
    EXPECT_NE(manifest.find(key), std::string::npos) << key;
  }
}

// The terminal gives each panel figure with its u, as summary.csv and the
// page do (it printed the bare figures: "p95 0.1735 mm", "97.73 %").
TEST_F(RunCommandTest, TerminalSummaryGivesEachFigureWithItsU) {
  const fs::path out = directory_ / "out";
  const auto result = RunPosebudget("run " + kBaseline + " --samples 100 --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::vector<CsvRow> rows = ReadCsvFile((out / "summary.csv").string());
  auto cell = [&](const std::string& metric, const std::string& column) {
    const auto c = std::find(rows[0].fields.begin(), rows[0].fields.end(), column) - rows[0].fields.begin();
    for (const CsvRow& row : rows) {
      if (row.fields[0] == metric && row.fields[1] == "compensated") return row.fields[c];
    }
    return std::string("?");
  };
  const std::string p95 = "position_inplane: p95 " + cell("position_inplane", "p95") + " ± " +
                          cell("position_inplane", "p95_u") + " mm";
  EXPECT_NE(result.out.find(p95), std::string::npos) << p95 << "\n" << result.out;
  const std::string holes = "holes within every spec limit: " + cell("holes", "conformance_pct") +
                            " ± " + cell("holes", "conformance_pct_u") + " %";
  EXPECT_NE(result.out.find(holes), std::string::npos) << holes << "\n" << result.out;
}

TEST_F(RunCommandTest, OneAndTwoThreadsGiveIdenticalBytes) {
  const fs::path a = directory_ / "a", b = directory_ / "b";
  ASSERT_EQ(
      RunPosebudget("run " + kBaseline + " --samples 60 --quiet --threads 1 --out " + a.string())
          .exit_code,
      0);
  ASSERT_EQ(
      RunPosebudget("run " + kBaseline + " --samples 60 --quiet --threads 2 --out " + b.string())
          .exit_code,
      0);
  for (const std::string& name : kCsvReports) {
    EXPECT_EQ(ReadWholeFile(a / name), ReadWholeFile(b / name)) << name;
  }
}

TEST_F(RunCommandTest, DefaultFolderIsReportsStudyName) {
  const auto result =
      RunPosebudget("run " + kBaseline + " --samples 5 --quiet", directory_.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(fs::exists(directory_ / "reports" / "baseline" / "summary.csv"));
}

// SIGINT or SIGTERM mid-run: the run stops, says so, exits 128 + signal
// and leaves the folder as it was (an earlier run's reports are not
// touched, nothing new appears). The signal goes to the pid itself, once
// the run has printed its start line. 50 million samples would take hours:
// the run must stop promptly, however many are left.
TEST_F(RunCommandTest, InterruptedRunWritesNothing) {
  for (const int signal : {SIGINT, SIGTERM}) {
    const fs::path out = directory_ / ("out" + std::to_string(signal));
    fs::create_directories(out);
    testing::WriteWholeFile(out / "summary.csv", "earlier run\n");
    testing::WriteWholeFile(out / "manifest.json", "{\"tool\": \"posebudget\"}\n");
    const auto result = testing::RunAndSignalWhen(
        {"run", kBaseline, "--samples", "50000000", "--progress", "--out", out.string()},
        "running monte_carlo study", signal);
    EXPECT_EQ(result.exit_code, 128 + signal) << result.err;
    EXPECT_NE(result.err.find("interrupted after"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("no reports were written"), std::string::npos) << result.err;
    EXPECT_EQ(ReadWholeFile(out / "summary.csv"), "earlier run\n");
    EXPECT_EQ(std::distance(fs::directory_iterator(out), {}), 2);
  }
}

TEST_F(RunCommandTest, HelpOnEverySubcommand) {
  for (const char* command : {"run --help", "validate --help", "match --help", "--help"}) {
    const auto result = RunPosebudget(command);
    EXPECT_EQ(result.exit_code, 0) << command;
    EXPECT_NE(result.out.find("Usage"), std::string::npos) << command;
  }
  EXPECT_EQ(RunPosebudget("run").exit_code, 2);  // study missing
  EXPECT_EQ(RunPosebudget("run " + kBaseline + " --threads 0").exit_code, 2);
}

}  // namespace
}  // namespace posebudget
