// Absurd inputs: an error past what any cell has (reference holes off by a
// kilometre) is refused at its key before any work; inputs that pass
// validation but are extreme (every error source a hundred times its
// figure, or at the largest accepted) must not lose the run at the end:
// every study type runs to the end, exits 0, writes reports without a NaN
// or an inf, and its manifest says what fell outside the statistics' range
// or diverged.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "io/csv.h"
#include "support/run_command.h"
#include "support/strict_json.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;
using testing::ReadWholeFile;
using testing::RunPosebudget;

const std::string kSource = POSEBUDGET_SOURCE_DIR;

// Every source at 100 times its shop-floor figure (the issue's case:
// decimetres of robot error, 200 K of temperature swing).
const char* const kHundredfoldErrors = R"(errors:
  file: CONFIGS/errors/shop_floor.yaml
  reference_holes: {position_mm: {max: 15}}
  tracker: {in_situ_sigma_mm: 1}
  fitting: {gauge_form_mm: {max: 5}, end_face_form_mm: {max: 5}, hole_adapter_mm: {max: 5}}
  ers_survey: {position_mm: {normal: 1}}
  robot_kinematics: {a_mm: {normal: 60}, d_mm: {normal: 60}, alpha_deg: {normal: 4},
                     theta_offset_deg: {normal: 4}, beta_deg: {normal: 4}}
  robot_repeatability: {rp_mm: 8, orientation_deg: {normal: 0.2}}
  flange_seats: {position_mm: {normal: 1}, reseat_mm: {normal: 0.3}}
  temperature: {delta_k: {uniform: 200}}
)";
// Every source at the largest error accepted (io/input_limits.h: a metre,
// half a turn, 1000 K).
const char* const kLargestErrors = R"(errors:
  file: CONFIGS/errors/shop_floor.yaml
  reference_holes: {position_mm: {max: 1000}}
  tracker: {in_situ_sigma_mm: 1000}
  fitting: {gauge_form_mm: {max: 1000}, end_face_form_mm: {max: 1000}, hole_adapter_mm: {max: 1000}}
  ers_survey: {position_mm: {normal: 1000}}
  robot_kinematics: {a_mm: {normal: 1000}, d_mm: {normal: 1000}, alpha_deg: {normal: 180},
                     theta_offset_deg: {normal: 180}, beta_deg: {normal: 180}}
  robot_repeatability: {rp_mm: 1000, orientation_deg: {normal: 180}}
  flange_seats: {position_mm: {normal: 1000}, reseat_mm: {normal: 1000}}
  temperature: {delta_k: {uniform: 1000}}
)";
const char* const kFarReferenceHoles = R"(errors:
  file: CONFIGS/errors/shop_floor.yaml
  reference_holes: {position_mm: {max: 1e6}}
)";

class ExtremeValuesTest : public ::testing::Test {
 protected:
  testing::TempDirectory temp_{"posebudget"};
  const fs::path directory_ = temp_.path();

  // The shipped study `name` with `errors` (and `extra` replacements: regex
  // -> text), `samples` samples, its pieces found by absolute paths.
  fs::path Study(const std::string& name, const std::string& errors, int samples,
                 const std::vector<std::pair<std::string, std::string>>& extra = {}) {
    std::string text = ReadWholeFile(kSource + "/studies/" + name + ".yaml");
    text = std::regex_replace(text, std::regex("errors: \\S+\\n"),
                              std::regex_replace(errors, std::regex("CONFIGS"), "../configs"));
    text = std::regex_replace(text, std::regex("\\.\\./configs/"), kSource + "/configs/");
    text = std::regex_replace(text, std::regex("(\\s)samples: \\d+"),
                              "$1samples: " + std::to_string(samples));
    for (const auto& [pattern, replacement] : extra) {
      text = std::regex_replace(text, std::regex(pattern), replacement);
    }
    const fs::path path = directory_ / (name + ".yaml");
    testing::WriteWholeFile(path, text);
    return path;
  }

  // Runs the study; checks exit 0, every report free of NaN and inf, the
  // manifest strict JSON; returns the manifest and stderr.
  std::pair<std::string, std::string> RunToTheEnd(const fs::path& study) {
    const fs::path out = directory_ / ("out_" + study.stem().string());
    const auto result = RunPosebudget("run '" + study.string() + "' --quiet --threads 2 --out '" +
                                      out.string() + "'");
    EXPECT_EQ(result.exit_code, 0) << result.err;
    EXPECT_EQ(result.err.find("internal error"), std::string::npos) << result.err;
    int reports = 0;
    for (const auto& entry : fs::directory_iterator(out)) {
      if (entry.path().extension() != ".csv") continue;
      ++reports;
      for (const CsvRow& row : ReadCsvFile(entry.path().string())) {
        for (const std::string& cell : row.fields) {
          EXPECT_EQ(cell.find("nan"), std::string::npos) << entry.path() << ":" << row.line;
          EXPECT_EQ(cell.find("inf"), std::string::npos) << entry.path() << ":" << row.line;
        }
      }
    }
    EXPECT_GT(reports, 0);
    const std::string manifest = ReadWholeFile(out / "manifest.json");
    EXPECT_EQ(testing::StrictJsonError(manifest), "");
    return {manifest, result.err};
  }
};

// Reference holes a kilometre off (the issue's case: it ended the whole
// run with "internal error: a non-finite number reached a report"): an
// error past a metre calibrates no cell, and is refused at the key, before
// any work, by `validate` and `run`.
TEST_F(ExtremeValuesTest, ReferenceHolesAKilometreOffAreRefusedAtTheKey) {
  const fs::path study = Study("baseline", kFarReferenceHoles, 40);
  for (const std::string command : {"validate '", "run --quiet --out 'out' '"}) {
    const auto refused = RunPosebudget(command + study.string() + "'", directory_.string());
    EXPECT_EQ(refused.exit_code, 2) << refused.err;
    EXPECT_NE(refused.err.find("baseline.yaml:16:40: errors.reference_holes.position_mm.max: "
                               "expected a number in [0, 1000], got '1e6'"),
              std::string::npos)
        << refused.err;
    EXPECT_FALSE(fs::exists(directory_ / "out"));
  }
}

// Every source at 100 times its figure (the issue's other case), and at the
// largest error accepted: the run ends, exit 0, what failed to calibrate
// counted by step in the manifest, never a NaN. 40 samples: enough for
// every quantile to have its interval (20 at least).
TEST_F(ExtremeValuesTest, EverySourceAtAHundredTimesOrTheLargestRunsToTheEnd) {
  RunToTheEnd(Study("baseline", kHundredfoldErrors, 40));
  const std::string manifest = RunToTheEnd(Study("baseline", kLargestErrors, 40)).first;
  EXPECT_NE(manifest.find("\"calibration_failures_by_step\": [\n"), std::string::npos) << manifest;
}

// The other study types, on the same large inputs: the paired differences
// of a layout without a drilled hole are unknown (empty), a sweep point of
// a metre is a point with little drilled.
TEST_F(ExtremeValuesTest, EveryStudyTypeRunsToTheEnd) {
  RunToTheEnd(Study("budget", kHundredfoldErrors, 6));
  RunToTheEnd(Study(
      "layouts", kLargestErrors, 6,
      {{"leave_one_out: true", "leave_one_out: false"}, {"move_step_mm: 5", "move_step_mm: 0"}}));
  RunToTheEnd(Study("sweep", "errors: CONFIGS/errors/shop_floor.yaml\n", 6,
                    {{"values: \\[.*\\]", "values: [0.1, 1000]"},
                     {"tolerance: 0.002", "tolerance: 0.002\n    max_refinements: 1"}}));
}

}  // namespace
}  // namespace posebudget
