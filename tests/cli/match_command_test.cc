// The match command end to end: the binary, real files, exit statuses.
#include <gtest/gtest.h>

#include "io/csv.h"
#include "support/run_command.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;
using testing::RunPosebudget;
using testing::WriteWholeFile;

class MatchCommandTest : public ::testing::Test {
 protected:
  std::string File(const std::string& name, const std::string& content) {
    const fs::path path = temp_.path() / name;
    WriteWholeFile(path, content);
    return path.string();
  }
  testing::TempDirectory temp_{"posebudget"};
};

const char* const kNominal = "id,x_mm,y_mm,z_mm\nP1,0,0,0\nP2,1000,0,0\nP3,0,800,0\nP4,0,0,600\n";
// P* shifted by (0.1, -0.2, 0.3) mm.
const char* const kMeasured =
    "P4,0.1,-0.2,600.3\nP3,0.1,799.8,0.3\nP2,1000.1,-0.2,0.3\nP1,0.1,-0.2,0.3\n";

TEST_F(MatchCommandTest, PrintsTheDeviationAndCsvParses) {
  const std::string nominal = File("n.csv", kNominal), measured = File("m.csv", kMeasured);
  const auto text =
      RunPosebudget("match --nominal " + nominal + " --measured " + measured + " --at 500,0,0");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("0.1000    -0.2000     0.3000"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("rms 0.0000 mm, max 0.0000 mm"), std::string::npos) << text.out;

  const auto csv =
      RunPosebudget("match --format csv --nominal " + nominal + " --measured " + measured);
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const std::vector<CsvRow> rows = ParseCsv(csv.out, "stdout");
  ASSERT_GT(rows.size(), 10u);
  EXPECT_EQ(rows[0].fields,
            (std::vector<std::string>{"quantity", "point_id", "axis", "value", "unit"}));
  bool found = false;
  for (const CsvRow& row : rows) {
    if (row.fields[0] == "translation_at_centroid" && row.fields[2] == "z") {
      EXPECT_NEAR(std::stod(row.fields[3]), 0.3, 1e-9);
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

TEST_F(MatchCommandTest, BadInputExitsWithStatusTwoAndNamesFileAndLine) {
  const std::string nominal = File("n.csv", kNominal);
  struct Case {
    std::string measured;
    std::string expected_message;
  };
  const std::vector<Case> cases = {
      {"P1,0,0,0\nP2,1000,abc,0\nP3,0,800,0\nP4,0,0,600\n",
       "bad.csv:2: y of point 'P2' is not a number: 'abc'"},
      {"P1,0,0,0\nP2,1000,0\n", "bad.csv:2: expected 4 fields (id,x,y,z in mm), found 3"},
      {"P1,0,0,0\nP2,1000,0,0\nP3,0,800,0\nP9,0,0,600\n",
       "point ids do not match: only in " + nominal + ": P4; only in "},
      {"P1,0,0,0\nP1,1,0,0\n", "bad.csv:2: duplicate point id 'P1' (first on line 1)"},
  };
  for (const Case& c : cases) {
    const std::string measured = File("bad.csv", c.measured);
    const auto result = RunPosebudget("match --nominal " + nominal + " --measured " + measured);
    EXPECT_EQ(result.exit_code, 2) << c.measured;
    EXPECT_NE(result.err.find(c.expected_message), std::string::npos) << result.err;
    EXPECT_TRUE(result.out.empty());
  }
  const std::string two = File("two.csv", "A,0,0,0\nB,1,0,0\n");
  auto result = RunPosebudget("match --nominal " + two + " --measured " + two);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("at least 3 paired points, found 2"), std::string::npos);
  const std::string line = File("line.csv", "A,0,0,0\nB,1,0,0\nC,2,0,0\n");
  result = RunPosebudget("match --nominal " + line + " --measured " + line);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("collinear: condition number"), std::string::npos) << result.err;
  result = RunPosebudget("match --nominal " + nominal + " --measured /nonexistent.csv");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("/nonexistent.csv: cannot open file"), std::string::npos);
  result = RunPosebudget("match --nominal " + nominal + " --measured " + nominal + " --at 1,2");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("--at: expected three comma-separated numbers"), std::string::npos);
}

TEST_F(MatchCommandTest, AByteOrderMarkIsSkipped) {
  const std::string nominal = File("n.csv", std::string("\xEF\xBB\xBF") + kNominal);
  const std::string measured = File("m.csv", std::string("\xEF\xBB\xBF") + kMeasured);
  const auto result = RunPosebudget("match --nominal " + nominal + " --measured " + measured);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("0.1000    -0.2000     0.3000"), std::string::npos) << result.out;
}

TEST_F(MatchCommandTest, EmptyFilesFoldersAndHugeCoordinatesAreNamed) {
  const std::string nominal = File("n.csv", kNominal);
  const std::string empty = File("empty.csv", "");
  const std::string folder = temp_.path().string();
  const std::string huge = File("huge.csv", "P1,0,0,0\nP2,1e200,0,0\nP3,0,1e200,0\nP4,0,0,1e200\n");
  struct Case {
    std::string arguments;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"--nominal " + empty + " --measured " + nominal, empty + ": the file is empty"},
      {"--nominal /dev/null --measured " + nominal, "/dev/null: the file is empty"},
      {"--nominal " + nominal + " --measured /dev/null", "/dev/null: the file is empty"},
      {"--nominal " + folder + " --measured " + nominal,
       folder + ": cannot open file: is a directory, not a file"},
      {"--nominal " + huge + " --measured " + nominal,
       huge + ":2: x of point 'P2' is 1e200 mm, outside +-1000000 mm (1 km)"},
      {"--nominal " + nominal + " --measured " + nominal + " --at 1e300,0,0",
       "--at: '1e300' is outside +-1000000 mm (1 km)"},
  };
  for (const Case& c : cases) {
    const auto result = RunPosebudget("match " + c.arguments);
    EXPECT_EQ(result.exit_code, 2) << c.arguments << "\n" << result.err;
    EXPECT_NE(result.err.find(c.expected), std::string::npos) << result.err;
    EXPECT_EQ(result.err.find("point ids do not match"), std::string::npos) << result.err;
    EXPECT_TRUE(result.out.empty());
  }
}

TEST_F(MatchCommandTest, HelpAndUsageErrors) {
  EXPECT_EQ(RunPosebudget("match --help").exit_code, 0);
  EXPECT_EQ(RunPosebudget("match --nominal x.csv").exit_code, 2);  // --measured missing
  EXPECT_EQ(RunPosebudget("").exit_code, 2);                       // no subcommand
}

}  // namespace
}  // namespace posebudget
