// Every class of bad study input stops `validate` and `run` with exit
// status 2 before any work, naming the file, line, column and key.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "support/run_command.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;
using testing::RunPosebudget;
using testing::WriteWholeFile;

const std::string kConfigs = std::string(POSEBUDGET_SOURCE_DIR) + "/configs/";

// The baseline study with every piece by absolute path. `study_extra` is
// added to the study section, `extra` after the pieces; `replace` maps a
// piece name to the text that replaces its line.
std::string Study(const std::string& study_extra = "", const std::string& extra = "",
                  const std::map<std::string, std::string>& replace = {}) {
  const std::vector<std::pair<std::string, std::string>> pieces = {
      {"robot", "robots/kuka_kr500_r2830.yaml"},
      {"tracker", "trackers/leica_at500.yaml"},
      {"end_effector", "end_effectors/drilling_end_effector.yaml"},
      {"workpiece", "workpieces/wing_panel.yaml"},
      {"cell", "cells/wing_panel_cell.yaml"},
      {"errors", "errors/shop_floor.yaml"}};
  std::string text = "study:\n  name: validation_case\n  samples: 10\n" + study_extra;
  for (const auto& [name, file] : pieces) {
    const auto it = replace.find(name);
    text += it != replace.end() ? it->second : name + ": " + kConfigs + file + "\n";
  }
  return text + extra;
}

std::map<std::string, std::string> InlineWorkpiece(const std::string& reference_holes) {
  return {{"workpiece",
           "workpiece:\n  name: test\n  reference_holes:\n" + reference_holes +
               "  drill_holes:\n"
               "    - {id: H1, position_mm: [0, 0, 0], normal: [0, 0, -1], x_axis: [0, -1, "
               "0]}\n"}};
}

class StudyValidationTest : public ::testing::Test {
 protected:
  // Writes `content` as study.yaml and checks both commands fail with exit
  // 2 and every one of `expected` in stderr, writing no report.
  void ExpectRejected(const std::string& content, const std::vector<std::string>& expected) {
    testing::ExpectStudyRejected(directory_, content, expected);
  }
  testing::TempDirectory temp_{"posebudget"};
  const fs::path directory_ = temp_.path();
};

TEST_F(StudyValidationTest, TheBaselineIsValid) {
  const fs::path study = directory_ / "study.yaml";
  WriteWholeFile(study, Study());
  const auto result = RunPosebudget("validate " + study.string());
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("55 drill holes, 4 reference holes"), std::string::npos) << result.out;
}

TEST_F(StudyValidationTest, UnknownKeySuggestsTheIntendedOne) {
  ExpectRejected(Study("  sampels: 10\n"),
                 {"study.yaml:4:3: study.sampels: unknown key; did you mean 'samples'?"});
  ExpectRejected(Study("", "compensaton: {max_iterations: 3}\n"),
                 {"study.yaml:10:1: compensaton: unknown key; did you mean 'compensation'?"});
}

TEST_F(StudyValidationTest, UnknownKeyInsideAPieceNamesThePieceFile) {
  const fs::path errors = directory_ / "my_errors.yaml";
  WriteWholeFile(errors, "reference_holes: {enabled: true, positon_mm: {max: 0.1}}\n");
  ExpectRejected(Study("", "", {{"errors", "errors: " + errors.string() + "\n"}}),
                 {"my_errors.yaml:1:34: errors.reference_holes.positon_mm: unknown key; did "
                  "you mean 'position_mm'?"});
}

TEST_F(StudyValidationTest, WrongTypesAndChoices) {
  const std::string base = Study();
  std::string bad_samples = base;
  bad_samples.replace(bad_samples.find("samples: 10"), 11, "samples: abc");
  ExpectRejected(bad_samples,
                 {"study.yaml:3:12: study.samples: expected an integer >= 1, got 'abc'"});
  ExpectRejected(Study("  type: montecarlo\n"),
                 {"study.type: expected one of monte_carlo, budget, layouts, sweep, "
                  "layout_optimisation, scenarios, allocation, got 'montecarlo' (did you mean "
                  "'monte_carlo'?)"});
  ExpectRejected(Study("", "compensation: {max_iterations: 2.5}\n"),
                 {"compensation.max_iterations: expected an integer in [0, 15], got '2.5'"});
}

TEST_F(StudyValidationTest, OutOfRangeValues) {
  ExpectRejected(Study("", "",
                       {{"errors", "errors:\n  file: " + kConfigs +
                                       "errors/shop_floor.yaml\n  reference_holes: {position_mm: "
                                       "{normal: -0.1}}\n"}}),
                 {"study.yaml:11:43: errors.reference_holes.position_mm.normal: expected a "
                  "number in [0, 1000000], got '-0.1'"});
  ExpectRejected(Study("", "spec: {position_mm: 0}\n"),
                 {"spec.position_mm: expected a number > 0, got '0'"});
}

TEST_F(StudyValidationTest, ZeroLengthNormal) {
  ExpectRejected(
      Study("", "",
            InlineWorkpiece("    - {id: P1, position_mm: [0, 0, 0], normal: [0, 0, 0]}\n"
                            "    - {id: P2, position_mm: [100, 0, 0], normal: [0, 0, 1]}\n"
                            "    - {id: P3, position_mm: [0, 100, 0], normal: [0, 0, 1]}\n")),
      {"workpiece.reference_holes[0].normal: a direction must not have zero length"});
}

TEST_F(StudyValidationTest, TooFewAndCollinearReferenceHoles) {
  ExpectRejected(
      Study("", "",
            InlineWorkpiece("    - {id: P1, position_mm: [0, 0, 0], normal: [0, 0, 1]}\n"
                            "    - {id: P2, position_mm: [100, 0, 0], normal: [0, 0, 1]}\n")),
      {"workpiece.reference_holes: a workpiece frame needs at least 3 reference "
       "holes, got 2"});
  ExpectRejected(
      Study("", "",
            InlineWorkpiece("    - {id: P1, position_mm: [0, 0, 0], normal: [0, 0, 1]}\n"
                            "    - {id: P2, position_mm: [100, 0, 0], normal: [0, 0, 1]}\n"
                            "    - {id: P3, position_mm: [250, 0, 0], normal: [0, 0, 1]}\n")),
      {"workpiece.reference_holes: the reference holes cannot define the workpiece "
       "frame: points are (nearly) collinear: condition number"});
}

TEST_F(StudyValidationTest, DuplicateIds) {
  ExpectRejected(
      Study("", "",
            InlineWorkpiece("    - {id: P1, position_mm: [0, 0, 0], normal: [0, 0, 1]}\n"
                            "    - {id: P1, position_mm: [100, 0, 0], normal: [0, 0, 1]}\n"
                            "    - {id: P3, position_mm: [0, 100, 0], normal: [0, 0, 1]}\n")),
      {"duplicate reference hole id 'P1'"});
  ExpectRejected("study: {name: d, samples: 1}\nstudy: {name: e}\n",
                 {"study.yaml:2:1: study: duplicate key (first at line 1)"});
}

TEST_F(StudyValidationTest, MissingFilesAndKeys) {
  std::string missing = Study();
  missing.replace(missing.find("trackers/leica_at500.yaml"), 25, "trackers/no_such_tracker.yaml");
  ExpectRejected(missing, {"study.yaml:5:10: tracker: file not found: ", "no_such_tracker.yaml"});
  std::string no_cell = Study();
  no_cell.erase(no_cell.find("cell: "),
                no_cell.find('\n', no_cell.find("cell: ")) - no_cell.find("cell: ") + 1);
  ExpectRejected(no_cell, {"cell: missing required piece"});
  ExpectRejected("study: {name: x}\nrobot: [unclosed\n", {"study.yaml:", "YAML syntax error"});
  const auto result = RunPosebudget("validate " + (directory_ / "absent.yaml").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("absent.yaml: cannot open file"), std::string::npos) << result.err;
}

TEST_F(StudyValidationTest, LayoutsWithTooFewOrCollinearHolesAreRejectedByName) {
  const std::string good = "    - name: corners\n      reference_holes: workpiece\n";
  ExpectRejected(Study("  type: layouts\n",
                       "layouts:\n  variants:\n" + good +
                           "    - name: two_holes\n      reference_holes:\n"
                           "        - {id: A, position_mm: [0, 0, 0], normal: [0, 0, 1]}\n"
                           "        - {id: B, position_mm: [100, 0, 0], normal: [0, 0, 1]}\n"),
                 {"layouts.variants[1].reference_holes: a workpiece frame needs at least 3 "
                  "reference holes, got 2 (layout 'two_holes')"});
  ExpectRejected(Study("  type: layouts\n",
                       "layouts:\n  variants:\n" + good +
                           "    - name: in_a_row\n      reference_holes:\n"
                           "        - {id: A, position_mm: [0, 0, 0], normal: [0, 0, 1]}\n"
                           "        - {id: B, position_mm: [100, 0, 0], normal: [0, 0, 1]}\n"
                           "        - {id: C, position_mm: [300, 0, 0], normal: [0, 0, 1]}\n"),
                 {"the reference holes cannot define the workpiece frame: points are (nearly) "
                  "collinear",
                  "(layout 'in_a_row')"});
  ExpectRejected(Study("  type: layouts\n", "layouts:\n  variants:\n" + good + good),
                 {"layouts.variants[1].name: duplicate layout name"});
}

TEST_F(StudyValidationTest, BudgetGroupsAndSweepPathsAreChecked) {
  ExpectRejected(
      Study("  type: budget\n", "budget:\n  groups:\n    robot: [robot_kinematics, trackr]\n"),
      {"budget.groups.robot[1].source: expected one of", "(did you mean 'tracker'?)"});
  ExpectRejected(Study("  type: budget\n",
                       "budget:\n  groups:\n    a: [tracker]\n    b: [tracker, fitting]\n"),
                 {"budget.groups.b: error source 'tracker' is already in another group"});
  ExpectRejected(Study("  type: sweep\n",
                       "sweep:\n  parameters:\n    - {path: "
                       "errors.reference_holes.position_mm.sigma, values: [0.1]}\n"),
                 {"sweep.parameters[0].path: the path 'errors.reference_holes.position_mm.sigma' "
                  "does not exist: no 'sigma' (here: max)"});
  ExpectRejected(Study("  type: sweep\n"), {"sweep: a sweep study needs a 'sweep' section"});
  ExpectRejected(Study("", "budget: {metrics: [position_3d]}\n"),
                 {"budget: this section belongs to a study of type budget; this study is "
                  "monte_carlo"});
}

}  // namespace
}  // namespace posebudget

namespace posebudget {
namespace {

TEST_F(StudyValidationTest, SpecZonesAndPrecisionSections) {
  ExpectRejected(Study("", "spec: {position_x_mm: 0.1}\n"),
                 {"spec.position_x_mm: a per-axis zone needs both position_x_mm and "
                  "position_y_mm"});
  ExpectRejected(Study("", "spec: {countersink_depth_mm: {min: 0.1, max: -0.1}}\n"),
                 {"spec.countersink_depth_mm.max: must be greater than min"});
  ExpectRejected(Study("  type: scenarios\n  precision:\n    max_samples: 100\n    targets:\n"
                       "      - {metric: holes, statistic: conformance_pct, tolerance: 1}\n"),
                 {"study.precision.targets: running to a precision is implemented for "
                  "monte_carlo, budget, layouts and sweep studies; this study is scenarios"});
  ExpectRejected(Study("", "statistics: {confidence: 1.5}\n"),
                 {"statistics.confidence: expected a number in [0.5, 0.9999]"});
}

}  // namespace
}  // namespace posebudget
