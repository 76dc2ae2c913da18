// Inputs that would grow without bound or cannot be read: YAML aliases that
// expand past the limit, files that are directories, loops or missing, point
// files that are empty or carry coordinates a fit cannot square.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "io/config_tree.h"
#include "io/input_file.h"
#include "io/point_file.h"
#include "support/run_command.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;

template <typename Fn>
std::string ErrorOf(Fn read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Ten lists of ten aliases, each of the previous list: 10^10 values once
// expanded, from about 400 bytes.
std::string AliasBomb() {
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level < 10; ++level) {
    const std::string previous = "*a" + std::to_string(level - 1);
    text += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int i = 0; i < 10; ++i) text += (i ? ", " : "") + previous;
    text += "]\n";
  }
  return text;
}

TEST(InputLimits, AnAliasBombStopsAtTheAliasThatPassesTheLimit) {
  const std::string text = AliasBomb();
  EXPECT_LT(text.size(), 1024u);
  const std::string error = ErrorOf([&] { ParseConfigText(text, "bomb.yaml"); });
  // List k holds 1 + 10 * (size of list k-1) values: 11, 111, ..., and the
  // five lists before a5 about 123 000 in all, so the first alias of a5
  // (111 111 values) passes the limit of 200 000.
  ASSERT_EQ(kMaxConfigValues, 200000u);
  EXPECT_NE(error.find("bomb.yaml:6:10: alias *a4 expands the configuration past " +
                       std::to_string(kMaxConfigValues) + " values"),
            std::string::npos)
      << error;
}

TEST(InputLimits, AliasesBelowTheLimitAreCopiedWhereTheyAreUsed) {
  const ConfigNode root =
      ParseConfigText("base: &b {x: 1, y: [2, 3]}\ncopy: *b\nlists: [*b, *b]\n", "ok.yaml");
  ASSERT_NE(root.Find("copy"), nullptr);
  EXPECT_EQ(root.Find("copy")->Find("y")->items[1].scalar, "3");
  EXPECT_EQ(root.Find("lists")->items.size(), 2u);
  EXPECT_EQ(root.Find("lists")->items[1].Find("x")->scalar, "1");
}

TEST(InputLimits, AnAliasInsideItsOwnAnchorIsACycle) {
  const std::string error = ErrorOf([] { ParseConfigText("a: &x [1, *x]\n", "cycle.yaml"); });
  EXPECT_NE(error.find("cycle.yaml:1:11: alias *x refers to a node that contains it (a cycle)"),
            std::string::npos)
      << error;
}

TEST(InputLimits, TooManyPlainValuesAreRejectedToo) {
  std::string text = "v: [";
  for (std::size_t i = 0; i <= kMaxConfigValues; ++i) text += "0,";
  text += "0]\n";
  const std::string error = ErrorOf([&] { ParseConfigText(text, "big.yaml"); });
  EXPECT_NE(error.find("big.yaml:1:"), std::string::npos) << error;
  EXPECT_NE(error.find("this value expands the configuration past"), std::string::npos) << error;
}

class InputFileTest : public ::testing::Test {
 protected:
  std::string Problem(const fs::path& path) {
    std::string content, problem;
    EXPECT_FALSE(ReadInputFile(path.string(), &content, &problem)) << path;
    EXPECT_TRUE(content.empty());
    return problem;
  }
  testing::TempDirectory temp_{"posebudget"};
  const fs::path dir_ = temp_.path();
};

TEST_F(InputFileTest, NamesTheReasonAFileCannotBeRead) {
  fs::create_symlink(dir_ / "loop_b", dir_ / "loop_a");
  fs::create_symlink(dir_ / "loop_a", dir_ / "loop_b");
  fs::create_symlink(dir_ / "absent", dir_ / "dangling");
  testing::WriteWholeFile(dir_ / "file", "x\n");
  EXPECT_EQ(Problem(dir_ / "absent"), "no such file or directory");
  EXPECT_EQ(Problem(dir_), "is a directory, not a file");
  EXPECT_EQ(Problem(dir_ / "loop_a"), "too many levels of symbolic links (a symbolic-link loop?)");
  EXPECT_EQ(Problem(dir_ / "dangling"), "dangling symbolic link (its target does not exist)");
  EXPECT_EQ(Problem(dir_ / "file" / "below"), "a part of the path is not a directory");
  EXPECT_EQ(Problem(fs::path("")), "the file name is empty");
  EXPECT_EQ(Problem(fs::path("/dev/zero")), "larger than 64 MiB, the limit for an input file");

  std::string content, problem;
  EXPECT_TRUE(ReadInputFile("/dev/null", &content, &problem)) << problem;
  EXPECT_TRUE(content.empty());
  EXPECT_TRUE(ReadInputFile((dir_ / "file").string(), &content, &problem)) << problem;
  EXPECT_EQ(content, "x\n");
}

TEST_F(InputFileTest, PermissionDenied) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: a mode of 000 does not stop reading";
  testing::WriteWholeFile(dir_ / "secret", "x\n");
  fs::permissions(dir_ / "secret", fs::perms::none);
  EXPECT_EQ(Problem(dir_ / "secret"), "permission denied");
}

TEST_F(InputFileTest, ConfigFilesSayWhyTheyCannotBeOpened) {
  const std::string error = ErrorOf([&] { LoadConfigFile(dir_.string()); });
  EXPECT_EQ(error, dir_.string() + ": cannot open file: is a directory, not a file");
}

TEST_F(InputFileTest, PointFilesSkipAByteOrderMark) {
  testing::WriteWholeFile(dir_ / "bom.csv", "\xEF\xBB\xBFid,x,y,z\nP1,1,2,3\n");
  const std::vector<NamedPoint> points = ReadPointFile((dir_ / "bom.csv").string());
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].id, "P1");
  EXPECT_EQ(points[0].position_mm.z(), 3.0);
}

TEST_F(InputFileTest, PointFilesWithoutPointsOrWithHugeCoordinatesAreRejected) {
  testing::WriteWholeFile(dir_ / "empty.csv", "");
  testing::WriteWholeFile(dir_ / "header.csv", "id,x,y,z\n");
  testing::WriteWholeFile(dir_ / "huge.csv", "P1,0,0,0\nP2,1e200,0,0\n");
  EXPECT_EQ(ErrorOf([&] { ReadPointFile((dir_ / "empty.csv").string()); }),
            (dir_ / "empty.csv").string() + ": the file is empty (expected rows id,x,y,z in mm)");
  EXPECT_EQ(ErrorOf([&] { ReadPointFile("/dev/null"); }),
            "/dev/null: the file is empty (expected rows id,x,y,z in mm)");
  EXPECT_NE(ErrorOf([&] {
              ReadPointFile((dir_ / "header.csv").string());
            }).find("the file has a header but no points"),
            std::string::npos);
  EXPECT_EQ(ErrorOf([&] { ReadPointFile((dir_ / "huge.csv").string()); }),
            (dir_ / "huge.csv").string() +
                ":2: x of point 'P2' is 1e200 mm, outside +-1000000 mm (1 km): the best-fit "
                "squares coordinates, and beyond this it loses its precision or overflows");
  EXPECT_EQ(ErrorOf([&] { ReadPointFile(dir_.string()); }),
            dir_.string() + ": cannot open file: is a directory, not a file");
}

}  // namespace
}  // namespace posebudget
