// The shape of src/study: four wings included one way (the runner ->
// types/ -> run/ -> reports/ -> config/), one file per study type named
// after the type, and one table that lists the types.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "study/config/study_types.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;

const fs::path kStudyDir = fs::path(POSEBUDGET_SOURCE_DIR) / "src" / "study";

// Higher wings may include lower ones, never the reverse.
int WingRank(const std::string& wing) {
  static const std::map<std::string, int> kRank = {
      {"config", 0}, {"reports", 1}, {"run", 2}, {"types", 3}, {"", 4}};
  const auto it = kRank.find(wing);
  return it == kRank.end() ? -1 : it->second;
}

// "study/run/precision.h" -> "run"; "study/study_runner.h" -> "".
std::string WingOf(const std::string& path_below_study) {
  const std::size_t slash = path_below_study.find('/');
  return slash == std::string::npos ? "" : path_below_study.substr(0, slash);
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(StudyWings, EveryFileIsInAWing) {
  for (const auto& entry : fs::recursive_directory_iterator(kStudyDir)) {
    if (!entry.is_regular_file() || entry.path().filename() == "CMakeLists.txt") continue;
    const std::string below = fs::relative(entry.path(), kStudyDir).generic_string();
    EXPECT_GE(WingRank(WingOf(below)), 0) << below << " is in no wing of src/study";
  }
}

TEST(StudyWings, IncludesRunFromHigherWingsToLowerOnly) {
  const std::regex include(R"re(#include "study/([a-z_/]+\.h)")re");
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kStudyDir)) {
    const std::string ext = entry.path().extension().string();
    if (!entry.is_regular_file() || (ext != ".h" && ext != ".cc")) continue;
    ++files;
    const std::string below = fs::relative(entry.path(), kStudyDir).generic_string();
    const std::string text = ReadFile(entry.path());
    for (std::sregex_iterator it(text.begin(), text.end(), include), end; it != end; ++it) {
      const std::string target = (*it)[1];
      EXPECT_TRUE(fs::exists(kStudyDir / target)) << below << " includes a missing " << target;
      EXPECT_LE(WingRank(WingOf(target)), WingRank(WingOf(below)))
          << below << " includes study/" << target << ", a higher wing";
    }
  }
  EXPECT_GT(files, 30);  // the walk found the tree
}

TEST(StudyTypes, OneRowPerTypeAndOneFileNamedAfterIt) {
  const std::vector<std::string> names = StudyTypeNames();
  ASSERT_EQ(names.size(), StudyTypeEntries().size());
  for (const StudyTypeEntry* entry : StudyTypeEntries()) {
    EXPECT_EQ(&StudyTypeOf(entry->type), entry) << entry->name;
    EXPECT_EQ(FindStudyType(entry->name), entry) << entry->name;
    EXPECT_NE(entry->samples, nullptr) << entry->name;
    EXPECT_NE(entry->run, nullptr) << entry->name;
    EXPECT_EQ(entry->section == nullptr, entry->read_settings == nullptr) << entry->name;
    EXPECT_TRUE(fs::exists(kStudyDir / "types" / (std::string(entry->name) + ".cc")))
        << "study type " << entry->name << " has no file types/" << entry->name << ".cc";
  }
  EXPECT_EQ(FindStudyType("no_such_type"), nullptr);
  // Every value of the enum has its row: the last one names the count.
  EXPECT_EQ(static_cast<std::size_t>(StudyType::kAllocation) + 1, names.size());
}

}  // namespace
}  // namespace posebudget
