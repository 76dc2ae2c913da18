#include "io/atomic_files.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/input_error.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;

class AtomicFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = fs::temp_directory_path() /
                 ("posebudget_atomic_" + std::to_string(::getpid()) + "_" +
                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }

  static std::string Read(const fs::path& path) {
    std::ifstream in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static int EntryCount(const fs::path& folder) {
    return static_cast<int>(std::distance(fs::directory_iterator(folder), {}));
  }
  void Commit(const fs::path& folder, const std::map<std::string, std::string>& files) {
    AtomicDirectory set(folder.string());
    for (const auto& [name, content] : files) set.Open(name) << content;
    set.Commit();
  }
  fs::path directory_;
};

TEST_F(AtomicFilesTest, NothingAppearsBeforeCommitAndNoTemporaryAfter) {
  const fs::path out = directory_ / "out";
  AtomicDirectory set(out.string());
  set.Open("a.csv") << "x\n1\n";
  set.Open("b.csv") << "y\n2\n";
  EXPECT_EQ(EntryCount(directory_), 0);
  set.Commit();
  EXPECT_EQ(Read(out / "a.csv"), "x\n1\n");
  EXPECT_EQ(Read(out / "b.csv"), "y\n2\n");
  EXPECT_EQ(EntryCount(out), 2);
  EXPECT_EQ(EntryCount(directory_), 1);  // the folder, no temporary beside it
}

// The new set replaces the old one whole: files of the old set that the new
// one does not have are gone, and whatever was in the way (a directory
// where a file goes) does not matter, because the new set is written into
// a fresh folder.
TEST_F(AtomicFilesTest, ReplacesTheWholeSet) {
  const fs::path out = directory_ / "out";
  Commit(out, {{"a.csv", "old a\n"}, {"b.csv", "old b\n"}, {"c.csv", "old c\n"}});
  fs::remove(out / "a.csv");
  fs::create_directories(out / "a.csv" / "inner");
  Commit(out, {{"a.csv", "new a\n"}, {"b.csv", "new b\n"}});
  EXPECT_EQ(Read(out / "a.csv"), "new a\n");
  EXPECT_EQ(Read(out / "b.csv"), "new b\n");
  EXPECT_FALSE(fs::exists(out / "c.csv"));
  EXPECT_EQ(EntryCount(out), 2);
  EXPECT_EQ(EntryCount(directory_), 1);
}

TEST_F(AtomicFilesTest, AFailedCommitLeavesTheOldSetWhole) {
  const fs::path out = directory_ / "out";
  Commit(out, {{"a.csv", "old a\n"}, {"b.csv", "old b\n"}});
  AtomicDirectory set(out.string());
  set.Open("a.csv") << "new a\n";
  set.Open("sub/bad.csv") << "a name the set cannot hold\n";
  EXPECT_THROW(set.Commit(), EnvironmentError);
  EXPECT_EQ(Read(out / "a.csv"), "old a\n");
  EXPECT_EQ(Read(out / "b.csv"), "old b\n");
  EXPECT_EQ(EntryCount(out), 2);
  EXPECT_EQ(EntryCount(directory_), 1);  // the temporary was removed
}

TEST_F(AtomicFilesTest, ARegularFileInTheWayIsAnEnvironmentError) {
  const fs::path file = directory_ / "file";
  std::ofstream(file) << "data\n";
  for (const fs::path& out : {file, file / "under"}) {
    EXPECT_THROW(ProbeDirectoryReplacement(out.string()), EnvironmentError) << out;
    AtomicDirectory set(out.string());
    set.Open("a.csv") << "x\n";
    EXPECT_THROW(set.Commit(), EnvironmentError) << out;
  }
  EXPECT_EQ(Read(file), "data\n");
  EXPECT_EQ(EntryCount(directory_), 1);
}

TEST_F(AtomicFilesTest, ProbeLeavesNothingBehindButTheParents) {
  const fs::path out = directory_ / "a" / "b" / "out";
  ProbeDirectoryReplacement(out.string());
  EXPECT_TRUE(fs::is_directory(directory_ / "a" / "b"));
  EXPECT_EQ(EntryCount(directory_ / "a" / "b"), 0);
  try {
    ProbeDirectoryReplacement((directory_ / std::string(300, 'x')).string());
    ADD_FAILURE() << "a 300-character name was accepted";
  } catch (const EnvironmentError& e) {
    EXPECT_NE(std::string(e.what()).find("File name too long"), std::string::npos) << e.what();
  }
}

// Temporaries of processes that died are removed by the next commit or probe
// in the same parent; those of a live process are not.
TEST_F(AtomicFilesTest, StaleTemporariesOfDeadProcessesAreRemoved) {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);  // reaped: the pid is free
  const std::string dead = std::to_string(child);
  const fs::path stale_new = directory_ / (".out.posebudget-tmp-" + dead);
  const fs::path stale_old = directory_ / (".other.posebudget-old-" + dead);
  const fs::path live = directory_ / (".out.posebudget-tmp-" + std::to_string(::getppid()));
  const fs::path unrelated = directory_ / ".out.tmp-notapid";
  for (const fs::path& p : {stale_new, stale_old, live, unrelated}) {
    fs::create_directories(p);
    std::ofstream(p / "summary.csv") << "x\n";
  }
  Commit(directory_ / "out", {{"a.csv", "a\n"}});
  EXPECT_FALSE(fs::exists(stale_new));
  EXPECT_FALSE(fs::exists(stale_old));
  EXPECT_TRUE(fs::exists(live / "summary.csv"));
  EXPECT_TRUE(fs::exists(unrelated / "summary.csv"));
}

TEST_F(AtomicFilesTest, OneFileIsReplacedWhole) {
  const std::string path = (directory_ / "summary.csv").string();
  WriteFileAtomically(path, "old\n");
  WriteFileAtomically(path, "new content\n");
  EXPECT_EQ(Read(path), "new content\n");
  EXPECT_EQ(EntryCount(directory_), 1);
}

}  // namespace
}  // namespace posebudget
