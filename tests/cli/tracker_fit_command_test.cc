// posebudget tracker-fit as a user runs it.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "support/run_command.h"

namespace posebudget {
namespace {

using testing::CommandResult;
using testing::RunPosebudget;
using testing::TempDirectory;
using testing::WriteWholeFile;

const std::string kSource = POSEBUDGET_SOURCE_DIR;

// The example's measurement file gives a piece that a study can name, with
// the fit in its comments.
TEST(TrackerFitCommand, WritesAPieceAStudyCanName) {
  TempDirectory dir("tracker_fit_cmd");
  const std::string piece = (dir.path() / "fitted.yaml").string();
  const CommandResult fit = RunPosebudget("tracker-fit " + kSource +
                                          "/configs/own_cell/tracker_measurements.csv --out '" +
                                          piece + "' --name 'shop tracker: fitted'");
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  EXPECT_NE(fit.out.find("2000 measurements of 20 fixed points, 1.5 to 30.0 m"), std::string::npos)
      << fit.out;
  EXPECT_NE(fit.out.find("in situ, per axis (um)"), std::string::npos) << fit.out;
  const std::string yaml = testing::ReadWholeFile(piece);
  EXPECT_NE(yaml.find("name: \"shop tracker: fitted\""), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("errors: {tracker: {in_situ_sigma_mm: "), std::string::npos) << yaml;

  std::string study = testing::ShippedStudyText("baseline");
  study = std::regex_replace(study, std::regex(R"(tracker: .*\n)"), "tracker: " + piece + "\n");
  WriteWholeFile(dir.path() / "study.yaml", study);
  const CommandResult check = RunPosebudget("validate " + (dir.path() / "study.yaml").string());
  EXPECT_EQ(check.exit_code, 0) << check.err;
}

// Bad input: exit 2, the file:line:column, and no piece written.
TEST(TrackerFitCommand, BadInputExitsTwoAndWritesNothing) {
  TempDirectory dir("tracker_fit_cmd");
  const std::string measurements = (dir.path() / "m.csv").string();
  const std::string piece = (dir.path() / "fitted.yaml").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"station,point,x,y,z\nS1,F1,1000,0,0\nS1,F1,1000,0,x\n",
       measurements + ":3:14: column 'z': expected a finite number"},
      {"station,point,x,y,z\nS1,F1,1000,0,0\nS1,F1,1000.01,0.01,0.01\nS1,F2,1050,0,0\n"
       "S1,F2,1050.01,0.01,-0.01\n",
       "1 distinct distances (10 % apart)"},
      {"station,point,x,y,z\nS1,F1,1000,0,0\nS1,F1,1000,0,0\n", "do not scatter"},
  };
  for (const auto& [content, reason] : cases) {
    WriteWholeFile(measurements, content);
    const CommandResult r = RunPosebudget("tracker-fit '" + measurements + "' --out '" + piece + "'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(piece));
  }
}

}  // namespace
}  // namespace posebudget
