// study.precision through the binary: the run stops at a block boundary
// decided from merged statistics (the same for any thread count), or says
// that max_samples was reached.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/csv.h"
#include "support/run_command.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;
using testing::ReadWholeFile;
using testing::RunPosebudget;
using testing::WriteWholeFile;

const std::string kConfigs = std::string(POSEBUDGET_SOURCE_DIR) + "/configs/";

// The baseline cell; a first chunk of 64 samples (blocks of 2) and the
// given targets.
std::string PrecisionStudy(std::int64_t max_samples, const std::string& targets) {
  return "study:\n  name: precision_case\n  samples: 64\n  seed: 11\n  precision:\n"
         "    max_samples: " +
         std::to_string(max_samples) + "\n    targets:\n" + targets + "robot: " + kConfigs +
         "robots/kuka_kr500_r2830.yaml\n" + "tracker: " + kConfigs + "trackers/leica_at500.yaml\n" +
         "end_effector: " + kConfigs + "end_effectors/drilling_end_effector.yaml\n" +
         "workpiece: " + kConfigs + "workpieces/wing_panel.yaml\n" + "cell: " + kConfigs +
         "cells/wing_panel_cell.yaml\n" + "errors: " + kConfigs + "errors/shop_floor.yaml\n";
}

class PrecisionTest : public ::testing::Test {
 protected:
  testing::TempDirectory temp_{"posebudget"};
  const fs::path directory_ = temp_.path();
};

TEST_F(PrecisionTest, StopsAtTheSameBlockWithIdenticalReportsForAnyThreadCount) {
  // The all-limits conformance's 95 % half-width is 0.72 % points after the
  // first chunk of 64 samples at this seed and shrinks about as 1 / sqrt(n):
  // a tolerance of 0.6 is met after the chunk, well before 400 samples.
  const fs::path study = directory_ / "study.yaml";
  WriteWholeFile(study, PrecisionStudy(400,
                                       "      - {metric: holes, statistic: conformance_pct, "
                                       "tolerance: 0.6}\n"));
  std::string reference[6];
  const char* const names[6] = {"summary.csv", "holes.csv", "iterations.csv", "calibration.csv",
                                "convergence.csv"};
  for (int threads : {1, 2, 3}) {
    const fs::path out = directory_ / ("t" + std::to_string(threads));
    const auto result = RunPosebudget("run " + study.string() + " --threads " +
                                      std::to_string(threads) + " --out " + out.string());
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_NE(result.out.find("precision: every target met after"), std::string::npos)
        << result.out;
    const std::string manifest = ReadWholeFile(out / "manifest.json");
    EXPECT_NE(manifest.find("\"stopped_by\": \"targets_met\""), std::string::npos) << manifest;
    for (int f = 0; f < 5; ++f) {
      const std::string text = ReadWholeFile(out / names[f]);
      if (threads == 1) {
        reference[f] = text;
      } else {
        EXPECT_EQ(text, reference[f]) << names[f] << ", " << threads << " threads";
      }
    }
  }
  // The run went past the first chunk and stopped short of max_samples; the
  // last convergence row is the first with the target met after the chunk.
  const std::vector<CsvRow> rows = ParseCsv(reference[4], "convergence.csv");
  const std::int64_t last = std::stoll(rows.back().fields[0]);
  EXPECT_GT(last, 64);
  EXPECT_LT(last, 400);
  EXPECT_EQ(rows.back().fields[7], "true");
  EXPECT_EQ(rows[rows.size() - 2].fields[7], "false");
}

TEST_F(PrecisionTest, MaxSamplesReachedIsReportedAndExitsZero) {
  const fs::path study = directory_ / "study.yaml";
  WriteWholeFile(study, PrecisionStudy(80,
                                       "      - {metric: position_inplane, statistic: p95, "
                                       "tolerance_mm: 0.00001}\n"
                                       "      - {metric: holes, statistic: conformance_pct, "
                                       "tolerance: 50}\n"));
  const fs::path out = directory_ / "out";
  const auto result = RunPosebudget("run " + study.string() + " --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("precision: max_samples (80) reached; not met: position_inplane "
                            "compensated p95;"),
            std::string::npos)
      << result.out;
  const std::string manifest = ReadWholeFile(out / "manifest.json");
  for (const char* key : {"\"all_targets_met\": false", "\"stopped_by\": \"max_samples\"",
                          "\"samples\": 80", "\"met\": false", "\"met\": true"}) {
    EXPECT_NE(manifest.find(key), std::string::npos) << key << "\n" << manifest;
  }
}

TEST_F(PrecisionTest, BadTargetsAreConfigErrors) {
  const fs::path study = directory_ / "study.yaml";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"      - {metric: holes, statistic: p95, tolerance: 0.1}\n",
       "study.precision.targets[0].statistic: metric 'holes' has only the statistic "
       "conformance_pct"},
      {"      - {metric: position_inplane, statistic: p95, tolerance: 0.1}\n",
       "study.precision.targets[0].tolerance: this target's tolerance is 'tolerance_mm'"},
      {"      - {metric: normality_angle, statistic: mean, tolerance_deg: -1}\n",
       "study.precision.targets[0].tolerance_deg: expected a number > 0"},
      {"      - {metric: rotation_angle, statistic: conformance_pct, tolerance: 1}\n",
       "has no spec limit"},
      {"      - {metric: holes, statistic: conformance_pct, tolerance: 1, stage: apparent}\n",
       "study.precision.targets[0].stage"},
  };
  for (const auto& [target, expected] : cases) {
    WriteWholeFile(study, PrecisionStudy(100, target));
    const auto result = RunPosebudget("validate " + study.string());
    EXPECT_EQ(result.exit_code, 2) << target;
    EXPECT_NE(result.err.find("study.yaml:"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find(expected), std::string::npos) << result.err;
  }
  WriteWholeFile(study, PrecisionStudy(10,
                                       "      - {metric: holes, statistic: conformance_pct, "
                                       "tolerance: 1}\n"));
  const auto small = RunPosebudget("validate " + study.string());
  EXPECT_EQ(small.exit_code, 2);
  EXPECT_NE(small.err.find("study.precision.max_samples: must be at least study.samples (64)"),
            std::string::npos)
      << small.err;
}

}  // namespace
}  // namespace posebudget
