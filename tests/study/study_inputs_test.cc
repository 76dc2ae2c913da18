// Inputs a study names that cannot be read or would not fit: a piece path
// that is a directory, a symbolic-link loop, a dangling link or unreadable;
// a YAML alias bomb; magnitudes no cell has; directions of any finite length;
// alternative keys given by a piece and by an override. Each goes through
// the real binary: exit status 2 and file:line:column before any work.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "io/config_tree.h"
#include "study/config/piece_configs.h"
#include "support/run_command.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;
using testing::RunPosebudget;
using testing::WriteWholeFile;

const std::string kConfigs = std::string(POSEBUDGET_SOURCE_DIR) + "/configs/";

class StudyInputsTest : public ::testing::Test {
 protected:
  // The baseline study: `errors` and `tracker` are the text of those
  // pieces' entries (a path or a map), `workpiece` the workpiece's.
  std::string Study(const std::string& errors = "", const std::string& workpiece = "",
                    const std::string& tracker = "") const {
    return "study:\n  name: inputs_case\n  samples: 10\n"
           "robot: " +
           kConfigs +
           "robots/kuka_kr500_r2830.yaml\n"
           "tracker: " +
           (tracker.empty() ? kConfigs + "trackers/leica_at500.yaml\n" : tracker) +
           "end_effector: " + kConfigs +
           "end_effectors/drilling_end_effector.yaml\n"
           "workpiece: " +
           (workpiece.empty() ? kConfigs + "workpieces/wing_panel.yaml\n" : workpiece) +
           "cell: " + kConfigs +
           "cells/wing_panel_cell.yaml\n"
           "errors: " +
           (errors.empty() ? kConfigs + "errors/shop_floor.yaml\n" : errors);
  }
  testing::CommandResult Validate(const std::string& content) {
    WriteWholeFile(dir_ / "study.yaml", content);
    return RunPosebudget("validate " + (dir_ / "study.yaml").string(), dir_.string());
  }
  void ExpectRejected(const std::string& content, const std::vector<std::string>& expected) {
    testing::ExpectStudyRejected(dir_, content, expected);
  }
  testing::TempDirectory temp_{"posebudget"};
  const fs::path dir_ = temp_.path();
};

TEST_F(StudyInputsTest, APiecePathThatCannotBeReadIsReportedAtItsKey) {
  fs::create_symlink(dir_ / "loop_b.yaml", dir_ / "loop_a.yaml");
  fs::create_symlink(dir_ / "loop_a.yaml", dir_ / "loop_b.yaml");
  fs::create_symlink(dir_ / "gone.yaml", dir_ / "dangling.yaml");
  fs::create_directory(dir_ / "folder.yaml");
  // errors is the last piece: line 9, its value at column 9.
  ExpectRejected(Study("loop_a.yaml\n"),
                 {"study.yaml:9:9: errors: cannot read " + (dir_ / "loop_a.yaml").string() +
                  ": too many levels of symbolic links"});
  ExpectRejected(Study("dangling.yaml\n"),
                 {"study.yaml:9:9: errors: cannot read " + (dir_ / "dangling.yaml").string() +
                  ": dangling symbolic link"});
  ExpectRejected(Study("folder.yaml\n"),
                 {"study.yaml:9:9: errors: cannot read " + (dir_ / "folder.yaml").string() +
                  ": is a directory, not a file"});
  // The `file:` of a piece with overrides, at the file key's value.
  ExpectRejected(
      Study("\n  file: loop_b.yaml\n  tracker: {enabled: false}\n"),
      {"study.yaml:10:9: errors.file: cannot read", "too many levels of symbolic links"});
}

TEST_F(StudyInputsTest, AnUnreadablePieceSaysPermissionDenied) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: a mode of 000 does not stop reading";
  WriteWholeFile(dir_ / "secret.yaml", "reference_holes: {enabled: false}\n");
  fs::permissions(dir_ / "secret.yaml", fs::perms::none);
  ExpectRejected(Study("secret.yaml\n"),
                 {"study.yaml:9:9: errors: cannot read", "secret.yaml: permission denied"});
}

TEST_F(StudyInputsTest, TheStudyFileItselfThatCannotBeRead) {
  fs::create_directory(dir_ / "folder.yaml");
  fs::create_symlink(dir_ / "loop_b.yaml", dir_ / "loop_a.yaml");
  fs::create_symlink(dir_ / "loop_a.yaml", dir_ / "loop_b.yaml");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"folder.yaml", "is a directory, not a file"},
      {"loop_a.yaml", "too many levels of symbolic links"},
      {"missing.yaml", "no such file or directory"}};
  for (const auto& [name, reason] : cases) {
    for (const std::string command : {"validate ", "run --quiet "}) {
      const auto result = RunPosebudget(command + (dir_ / name).string(), dir_.string());
      EXPECT_EQ(result.exit_code, 2) << command << name << "\n" << result.err;
      EXPECT_NE(result.err.find((dir_ / name).string() + ": cannot open file: " + reason),
                std::string::npos)
          << result.err;
    }
  }
}

TEST_F(StudyInputsTest, AnAliasBombInAPieceFailsAtTheAlias) {
  // Ten lists of ten aliases of the previous list: 10^10 values if copied.
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level < 10; ++level) {
    const std::string previous = "*a" + std::to_string(level - 1);
    bomb += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int i = 0; i < 10; ++i) bomb += (i ? ", " : "") + previous;
    bomb += "]\n";
  }
  ASSERT_LT(bomb.size(), 1024u);
  WriteWholeFile(dir_ / "bomb.yaml", bomb);
  ExpectRejected(Study("bomb.yaml\n"),
                 {"bomb.yaml:6:10: alias *a4 expands the configuration past 200000 values"});
  // And as the study file itself.
  WriteWholeFile(dir_ / "study_bomb.yaml", bomb);
  const auto result = RunPosebudget("validate " + (dir_ / "study_bomb.yaml").string());
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("study_bomb.yaml:6:10: alias *a4 expands"), std::string::npos)
      << result.err;
}

std::string Workpiece(const std::string& normal, const std::string& position) {
  return "\n  name: test\n  reference_holes:\n"
         "    - {id: P1, position_mm: " +
         position + ", normal: " + normal +
         "}\n"
         "    - {id: P2, position_mm: [300, 0, 0], normal: [0, 0, 1]}\n"
         "    - {id: P3, position_mm: [0, 300, 0], normal: [0, 0, 1]}\n"
         "  drill_holes:\n"
         "    - {id: H1, position_mm: [100, 100, 0], normal: [0, 0, -1], x_axis: [0, -1, 0]}\n";
}

TEST_F(StudyInputsTest, DirectionsOfAnyFiniteLengthAreNormalisedAndHugePositionsRejected) {
  for (const std::string normal :
       {"[1e300, 1e300, 1e300]", "[1e-300, 1e-300, 1e-300]", "[1, 1, 1]"}) {
    const auto result = Validate(Study("", Workpiece(normal, "[0, 0, 0]")));
    EXPECT_EQ(result.exit_code, 0) << normal << "\n" << result.err;
  }
  ExpectRejected(Study("", Workpiece("[0, 0, 0]", "[0, 0, 0]")),
                 {"workpiece.reference_holes[0].normal: a direction must not have zero length"});
  ExpectRejected(Study("", Workpiece("[0, 0, 1]", "[1e300, 0, 0]")),
                 {"study.yaml:10:30: workpiece.reference_holes[0].position_mm[0]: expected a "
                  "number in [-1000000, 1000000], got '1e300'"});
  ExpectRejected(Study("\n  file: " + kConfigs +
                       "errors/shop_floor.yaml\n  reference_holes: {position_mm: {max: 1e300}}\n"),
                 {"study.yaml:11:40: errors.reference_holes.position_mm.max: expected a number in "
                  "[0, 1000], got '1e300'"});
  ExpectRejected(Study("\n  file: " + kConfigs +
                       "errors/shop_floor.yaml\n  temperature: {frame_expansion_per_k: 1e300}\n"),
                 {"errors.temperature.frame_expansion_per_k: expected a number in [0, 0.001]"});
}

TEST_F(StudyInputsTest, EverySweptValueIsValidatedBeforeAnyPointRuns) {
  const std::string sweep =
      "sweep:\n  parameters:\n    - path: errors.reference_holes.position_mm.max\n"
      "      values: [0.1, 0.2, 1e300]\n";
  std::string study = Study() + sweep;
  study.replace(study.find("samples: 10"), 11, "samples: 10\n  type: sweep");
  ExpectRejected(study, {"study.yaml:14:15: sweep.parameters[0]: the swept value 1e+300 of "
                         "'errors.reference_holes.position_mm.max' makes the study invalid: ",
                         "errors.reference_holes.position_mm.max: expected a number in [0, "
                         "1000], got '1e+300'"});
  study.replace(study.find("1e300"), 5, "0.3");
  EXPECT_EQ(Validate(study).exit_code, 0);
}

TEST_F(StudyInputsTest, ASecondYamlDocumentIsRejected) {
  ExpectRejected(Study() + "---\nstudy: {name: other}\n",
                 {"study.yaml:10:1: a second YAML document ('---'): a configuration file holds "
                  "one"});
}

TEST(ReadDirection, ScalesBeforeNormalisingSoNoLengthOverflows) {
  const ConfigNode node = ParseConfigText(
      "unit: [1, 1, 1]\nhuge: [1e300, 1e300, 1e300]\ntiny: [1e-300, 1e-300, 1e-300]\n"
      "subnormal: [0, -4e-320, 0]\nmixed: [3e200, -4e200, 0]\n",
      "directions.yaml");
  const ConfigReader reader(node, "");
  const Vec3 unit = ReadDirection(reader, "unit");
  // The same direction, to the last bit, whatever its written length.
  EXPECT_EQ(ReadDirection(reader, "huge"), unit);
  EXPECT_EQ(ReadDirection(reader, "tiny"), unit);
  EXPECT_EQ(ReadDirection(reader, "subnormal"), Vec3(0, -1, 0));
  const Vec3 mixed = ReadDirection(reader, "mixed");
  EXPECT_NEAR(mixed.x(), 0.6, 1e-15);
  EXPECT_NEAR(mixed.y(), -0.8, 1e-15);
  EXPECT_TRUE(mixed.allFinite());
}

TEST_F(StudyInputsTest, AnOverrideNamingAnAlternativeKeyReplacesThePiecesOne) {
  // all_off.yaml gives robot_repeatability.position_mm; rp_mm replaces it.
  auto result = Validate(Study("\n  file: " + kConfigs +
                               "errors/all_off.yaml\n  robot_repeatability: {enabled: true, "
                               "rp_mm: 0.08}\n"));
  EXPECT_EQ(result.exit_code, 0) << result.err;
  // shop_floor.yaml gives rp_mm; position_mm replaces it.
  result = Validate(Study("\n  file: " + kConfigs +
                          "errors/shop_floor.yaml\n  robot_repeatability: {position_mm: "
                          "{normal: 0.02}}\n"));
  EXPECT_EQ(result.exit_code, 0) << result.err;
  // The tracker piece gives transverse; horizontal with vertical replace it,
  // and given_as: sigma drops the piece's sigma_per_mpe.
  result = Validate(Study("", "",
                          "\n  file: " + kConfigs +
                              "trackers/leica_at500.yaml\n  noise: {given_as: sigma, "
                              "horizontal: {constant_um: 8}, vertical: {constant_um: 9}}\n"));
  EXPECT_EQ(result.exit_code, 0) << result.err;
  // Both in one map is a mistake, named at the second key.
  ExpectRejected(Study("\n  file: " + kConfigs +
                       "errors/all_off.yaml\n  robot_repeatability: {rp_mm: 0.08, position_mm: "
                       "off}\n"),
                 {"study.yaml:11:51: errors.robot_repeatability.position_mm: 'position_mm' and "
                  "'rp_mm' are alternatives: give one of them"});
  ExpectRejected(Study("", "",
                       "\n  name: t\n  noise:\n    given_as: sigma\n    sigma_per_mpe: 0.5\n"
                       "    range: {constant_um: 1}\n    transverse: {constant_um: 1}\n"),
                 {"tracker.noise.sigma_per_mpe: applies only with given_as: mpe"});
}

}  // namespace
}  // namespace posebudget
