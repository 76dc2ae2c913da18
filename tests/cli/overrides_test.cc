// Command-line overrides and flags, through the binary: every study type
// honours --samples and --seed exactly as if the study file said so, bad
// override values get the file values' validation (exit 2, nothing run), and
// the flags behave as documented.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "support/run_command.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;
using testing::ReadWholeFile;
using testing::RunPosebudget;
using testing::WriteWholeFile;

const std::string kSource = POSEBUDGET_SOURCE_DIR;
const std::string kBaseline = kSource + "/studies/baseline.yaml";

class OverridesTest : public ::testing::Test {
 protected:
  // testing::ShippedStudyText(name) in the temporary folder, with study.samples and
  // study.seed set in the file when given.
  fs::path StudyWithValues(const std::string& name, int samples, const std::string& seed) {
    std::string text = testing::ShippedStudyText(name);
    // The allocation's fresh run has its own count (8000): kept small, and
    // the same in both files, as --samples does not set it.
    text = std::regex_replace(text, std::regex(R"(verification_samples: \d+)"),
                              "verification_samples: 12");
    if (samples > 0) {
      text = std::regex_replace(text, std::regex(R"((\s)samples: \d+)"),
                                "$1samples: " + std::to_string(samples));
    }
    // The study section's seed comes first (a layout search has its own).
    if (!seed.empty()) {
      text = std::regex_replace(text, std::regex(R"(seed: \d+)"), "seed: " + seed,
                                std::regex_constants::format_first_only);
    }
    const fs::path path = directory_ / (name + (samples > 0 ? "_edited" : "_copy") + ".yaml");
    WriteWholeFile(path, text);
    return path;
  }
  static std::vector<std::string> CsvFiles(const fs::path& folder) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder))
      if (entry.path().extension() == ".csv") names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  testing::TempDirectory temp_{"posebudget"};
  const fs::path directory_ = temp_.path();
};

// The sweep used to re-read the study file for each point and drop both
// flags. For every study type: the flags give byte-identical CSV reports to
// the same values written in the file, and the manifest records them.
class EveryStudyType : public OverridesTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(EveryStudyType, HonoursSamplesAndSeedAsTheFileWould) {
  const std::string type = GetParam();
  const fs::path by_flag = directory_ / (type + "_flag");
  const fs::path by_file = directory_ / (type + "_file");
  const auto flagged = RunPosebudget("run " + StudyWithValues(type, 0, "").string() +
                                     " --samples 6 --seed 77 --quiet --out " + by_flag.string());
  ASSERT_EQ(flagged.exit_code, 0) << flagged.err;
  const auto edited = RunPosebudget("run " + StudyWithValues(type, 6, "77").string() +
                                    " --quiet --out " + by_file.string());
  ASSERT_EQ(edited.exit_code, 0) << edited.err;
  const std::vector<std::string> files = CsvFiles(by_flag);
  ASSERT_FALSE(files.empty());
  EXPECT_EQ(files, CsvFiles(by_file));
  for (const std::string& name : files) {
    EXPECT_TRUE(ReadWholeFile(by_flag / name) == ReadWholeFile(by_file / name)) << name;
  }
  const std::string manifest = ReadWholeFile(by_flag / "manifest.json");
  EXPECT_NE(manifest.find("\"seed\": 77"), std::string::npos);
  EXPECT_NE(manifest.find("\"samples_requested\": 6"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Overrides, EveryStudyType,
                         ::testing::Values("baseline", "budget", "layouts", "sweep", "scenarios",
                                           "allocation", "layout_optimisation"));

TEST_F(OverridesTest, SweepPointsRunTheRequestedSamples) {
  const fs::path out = directory_ / "sweep";
  const auto result =
      RunPosebudget("run " + kSource + "/studies/sweep.yaml --samples 4 --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("(4 per point)"), std::string::npos) << result.out;
  // n_drilled per point: at most 4 samples x 55 holes.
  const std::string sweep = ReadWholeFile(out / "sweep.csv");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(sweep, match, std::regex(R"(\n[^,]+,(\d+),)")));
  EXPECT_LE(std::stoi(match[1]), 4 * 55);
  EXPECT_GT(std::stoi(match[1]), 0);
}

TEST_F(OverridesTest, BadOverridesAreRejectedBeforeAnyWork) {
  const fs::path out = directory_ / "out";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--samples 0", "--samples (command line)"},
      {"--samples abc", "expected an integer"},
      {"--samples 9223372036854775808", "--samples (command line)"},
      {"--samples 80000000", "exceeds"},  // x 55 holes > 2^32 - 1
      {"--seed -1", "--seed (command line)"},
      {"--seed 18446744073709551616", "18446744073709551615"},
      {"--seed 1.5", "--seed (command line)"},
      {"--threads 0", "--threads"},
      {"--threads 100000", "--threads"},
  };
  for (const auto& [flags, message] : cases) {
    const auto result = RunPosebudget("run " + kBaseline + " " + flags + " --out " + out.string());
    EXPECT_EQ(result.exit_code, 2) << flags << "\n" << result.err;
    EXPECT_NE(result.err.find(message), std::string::npos) << flags << "\n" << result.err;
    EXPECT_FALSE(fs::exists(out)) << flags;
  }
}

TEST_F(OverridesTest, TheWholeSeedRangeIsAccepted) {
  const fs::path out = directory_ / "out";
  const auto result =
      RunPosebudget("run " + kBaseline + " --samples 2 --seed 18446744073709551615 --quiet --out " +
                    out.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(ReadWholeFile(out / "manifest.json").find("\"seed\": 18446744073709551615"),
            std::string::npos);
}

TEST_F(OverridesTest, StudyNamesThatAreNotFolderNamesAreRejected) {
  for (const std::string& name : std::vector<std::string>{"'..'", "'.'", "a/b", "'.hidden'",
                                                          "'a\\\\b'", std::string(256, 'n')}) {
    std::string text = testing::ShippedStudyText("baseline");
    text = std::regex_replace(text, std::regex(R"(name: baseline)"), "name: " + name);
    WriteWholeFile(directory_ / "study.yaml", text);
    const auto result =
        RunPosebudget("run " + (directory_ / "study.yaml").string() + " --samples 2 --quiet",
                      directory_.string());
    EXPECT_EQ(result.exit_code, 2) << name << "\n" << result.err;
    EXPECT_NE(result.err.find("study.name"), std::string::npos) << result.err;
    EXPECT_FALSE(fs::exists(directory_ / "reports")) << name;
    EXPECT_FALSE(fs::exists(directory_ / "summary.csv")) << name;
  }
}

TEST_F(OverridesTest, ABudgetNeedsTwoSamples) {
  const auto by_flag = RunPosebudget("run " + kSource + "/studies/budget.yaml --samples 1");
  EXPECT_EQ(by_flag.exit_code, 2) << by_flag.err;
  EXPECT_NE(by_flag.err.find("at least 2 samples"), std::string::npos) << by_flag.err;
  const auto by_file = RunPosebudget("validate " + StudyWithValues("budget", 1, "3").string());
  EXPECT_EQ(by_file.exit_code, 2) << by_file.err;
  EXPECT_NE(by_file.err.find("budget_edited.yaml:"), std::string::npos) << by_file.err;
}

TEST_F(OverridesTest, VersionQuietProgressAndThreadCount) {
  const auto version = RunPosebudget("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("posebudget 0."), std::string::npos) << version.out;

  const fs::path out = directory_ / "out";
  const auto quiet =
      RunPosebudget("run " + kBaseline + " --samples 3 --quiet --out " + out.string());
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_EQ(quiet.out, "");
  EXPECT_EQ(quiet.err, "");

  // Without a terminal, --progress prints a start line and a final line.
  const auto progress = RunPosebudget("run " + kBaseline +
                                      " --samples 3 --threads 1 --progress --out " + out.string());
  EXPECT_EQ(progress.exit_code, 0) << progress.err;
  EXPECT_NE(progress.err.find("running monte_carlo study 'baseline': 3 samples, 1 thread\n"),
            std::string::npos)
      << progress.err;
  EXPECT_NE(progress.out.find("1 thread)"), std::string::npos) << progress.out;
  EXPECT_EQ(progress.out.find("1 threads"), std::string::npos) << progress.out;
  EXPECT_EQ(RunPosebudget("run " + kBaseline + " --quiet --progress").exit_code, 2);
}

// An interrupt during a study made of several runs (here the layouts'
// leave-one-out and sensitivity runs) stops it with 130, not with an
// analysis of half-run variants.
TEST_F(OverridesTest, InterruptingAMultiRunStudy) {
  for (const std::string type : {"layouts", "budget", "sweep"}) {
    const fs::path out = directory_ / type;
    const auto result = testing::RunAndSignalWhen(
        {"run", kSource + "/studies/" + type + ".yaml", "--samples", "20000", "--progress", "--out",
         out.string()},
        "running " + (type == "layouts" ? std::string("layouts") : type) + " study", SIGINT);
    EXPECT_EQ(result.exit_code, 130) << type << "\n" << result.err;
    EXPECT_NE(result.err.find("no reports were written"), std::string::npos) << result.err;
    EXPECT_FALSE(fs::exists(out / "manifest.json")) << type;
  }
}

}  // namespace
}  // namespace posebudget
