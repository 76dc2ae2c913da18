// Inputs that pass validation but are absurd (reference holes off by a
// kilometre, every error source thousands of times its default) must not lose the
// run at the end: every study type runs to the end, exits 0, writes reports
// without a NaN or an inf, and its manifest says what fell outside the
// statistics' range or diverged.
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

// Every source at thousands of times its default (kilometre-scale robot
// errors, 1000 K of temperature swing: the largest accepted).
const char* const kHugeErrors = R"(errors:
  file: CONFIGS/errors/shop_floor.yaml
  reference_holes: {position_mm: {max: 1500}}
  tracker: {in_situ_sigma_mm: 100}
  fitting: {gauge_form_mm: {max: 500}, end_face_form_mm: {max: 500}, hole_adapter_mm: {max: 500}}
  ers_survey: {position_mm: {normal: 100}}
  robot_kinematics: {a_mm: {normal: 6000}, d_mm: {normal: 6000}, alpha_deg: {normal: 400},
                     theta_offset_deg: {normal: 400}, beta_deg: {normal: 400}}
  robot_repeatability: {rp_mm: 800, orientation_deg: {normal: 20}}
  flange_seats: {position_mm: {normal: 100}, reseat_mm: {normal: 30}}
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

// Reference holes a kilometre off (the largest bound accepted): the run
// ends, and what fell outside the statistics is counted, never a NaN. A
// bound that is not physically representable (1e300 mm) is refused at
// validation instead.
TEST_F(ExtremeValuesTest, ReferenceHolesAKilometreOffRunToTheEnd) {
  const auto [manifest, err] = RunToTheEnd(Study("baseline", kFarReferenceHoles, 8));
  EXPECT_NE(manifest.find("\"values_beyond_range\""), std::string::npos) << manifest;
  std::string far = kFarReferenceHoles;
  far.replace(far.find("1e6"), 3, "1e300");
  const auto refused = RunPosebudget("validate '" + Study("baseline", far, 8).string() + "'");
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("errors.reference_holes.position_mm.max"), std::string::npos)
      << refused.err;
}

// Frame errors beyond 16 m: counted, reported in the manifest and on stderr.
TEST_F(ExtremeValuesTest, HugeErrorsAreCountedBeyondTheRange) {
  const auto [manifest, err] = RunToTheEnd(Study("baseline", kHugeErrors, 20));
  const std::size_t beyond = manifest.find("\"values_beyond_range\": [\n");
  ASSERT_NE(beyond, std::string::npos) << manifest;
  EXPECT_NE(manifest.find("\"range_limit\": 16384", beyond), std::string::npos);
  EXPECT_NE(err.find("values are beyond the statistics' range (16384 mm)"), std::string::npos)
      << err;
}

// The other study types, on the same absurd inputs: the paired differences
// of a layout without a drilled hole are unknown (empty), a sweep point of
// a kilometre is a point with nothing drilled.
TEST_F(ExtremeValuesTest, EveryStudyTypeRunsToTheEnd) {
  RunToTheEnd(Study("budget", kHugeErrors, 6));
  RunToTheEnd(Study(
      "layouts", kHugeErrors, 6,
      {{"leave_one_out: true", "leave_one_out: false"}, {"move_step_mm: 5", "move_step_mm: 0"}}));
  RunToTheEnd(Study("sweep", "errors: CONFIGS/errors/shop_floor.yaml\n", 6,
                    {{"values: \\[.*\\]", "values: [0.1, 1e6]"},
                     {"tolerance: 0.002", "tolerance: 0.002\n    max_refinements: 1"}}));
}

}  // namespace
}  // namespace posebudget
