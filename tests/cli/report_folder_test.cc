// The report folder, end to end: the set is committed all-or-nothing (a
// directory in the way, a kill at any step of the commit, stale
// temporaries), the folder is checked before any sample runs, environment
// errors exit 2 with the system's reason, a failed write to standard output
// is an error, and every manifest is strict JSON.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>

#include "support/run_command.h"
#include "support/strict_json.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;
using testing::ReadWholeFile;
using testing::RunPosebudget;
using testing::StrictJsonError;
using testing::WriteWholeFile;

const std::string kSource = POSEBUDGET_SOURCE_DIR;
const std::string kBaseline = kSource + "/studies/baseline.yaml";
const std::string kBinary = POSEBUDGET_BINARY;
// A sample count no test could finish: a check that passes with it ran
// before the samples.
const std::string kEndless = " --samples 50000000 --quiet";

using ReportSet = std::map<std::string, std::string>;  // file name -> content

// Every entry of `folder`: its files' contents (and "<dir>" for a folder).
ReportSet ReadSet(const fs::path& folder) {
  ReportSet set;
  for (const auto& entry : fs::directory_iterator(folder)) {
    set[entry.path().filename().string()] =
        entry.is_directory() ? std::string("<dir>") : ReadWholeFile(entry.path());
  }
  return set;
}

// The CSV files of a set: manifest.json differs between runs in its run
// fields (wall time, memory) even for the same study and seed.
ReportSet CsvPart(ReportSet set) {
  set.erase("manifest.json");
  return set;
}

std::vector<std::string> Temporaries(const fs::path& parent) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(parent)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".posebudget-") != std::string::npos) names.push_back(name);
  }
  return names;
}

testing::CommandResult RunInShell(const std::string& script) {
  const fs::path base =
      fs::temp_directory_path() / ("posebudget_shell_" + std::to_string(::getpid()) + "_" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
  WriteWholeFile(base.string() + ".sh", script);
  const std::string command =
      "sh '" + base.string() + ".sh' >'" + base.string() + ".out' 2>'" + base.string() + ".err'";
  const int status = std::system(command.c_str());
  testing::CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadWholeFile(base.string() + ".out");
  result.err = ReadWholeFile(base.string() + ".err");
  for (const char* suffix : {".sh", ".out", ".err"}) fs::remove(base.string() + suffix);
  return result;
}

class ReportFolderTest : public ::testing::Test {
 protected:
  testing::TempDirectory temp_{"posebudget"};
  const fs::path directory_ = temp_.path();

  // A small run of the baseline with `seed` into `out`.
  testing::CommandResult Run(const fs::path& out, int seed) {
    return RunPosebudget("run " + kBaseline + " --samples 6 --threads 2 --quiet --seed " +
                         std::to_string(seed) + " --out '" + out.string() + "'");
  }
  // The reference set of `seed`, written into a folder of its own.
  ReportSet Reference(int seed) {
    const fs::path out = directory_ / ("reference_" + std::to_string(seed));
    const auto result = Run(out, seed);
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return ReadSet(out);
  }
};

// An earlier set with summary.csv replaced by a directory: the new run
// replaces the whole set; nothing of the old one survives next to it.
TEST_F(ReportFolderTest, ADirectoryInTheWayIsReplacedWithTheWholeSet) {
  const fs::path out = directory_ / "out";
  ASSERT_EQ(Run(out, 1).exit_code, 0);
  fs::remove(out / "summary.csv");
  fs::create_directories(out / "summary.csv");
  WriteWholeFile(out / "summary.csv" / "inside.txt", "x\n");
  WriteWholeFile(out / "extra_from_old_run.csv", "x\n");
  const auto result = Run(out, 2);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const ReportSet expected = Reference(2);
  const ReportSet written = ReadSet(out);
  EXPECT_EQ(CsvPart(written), CsvPart(expected));
  // The same files as a fresh run writes: nothing of the old set survives.
  std::vector<std::string> written_names, expected_names;
  for (const auto& entry : written) written_names.push_back(entry.first);
  for (const auto& entry : expected) expected_names.push_back(entry.first);
  EXPECT_EQ(written_names, expected_names);
  EXPECT_EQ(StrictJsonError(written.at("manifest.json")), "");
  EXPECT_TRUE(Temporaries(directory_).empty());
}

// A kill (SIGKILL, as by a power cut) at each step of the commit leaves the
// folder with the whole old set or the whole new set, never a mix; the
// temporary it leaves is removed by the next run into the same parent.
TEST_F(ReportFolderTest, AKillDuringTheCommitLeavesOneWholeSet) {
  const ReportSet old_set = Reference(1);
  const ReportSet new_set = Reference(2);
  for (const char* step : {"staged", "swapped"}) {
    SCOPED_TRACE(step);
    const fs::path parent = directory_ / step;
    const fs::path out = parent / "out";
    ASSERT_EQ(Run(out, 1).exit_code, 0);
    ::setenv("POSEBUDGET_FAULT_AT", step, 1);
    const auto killed = Run(out, 2);
    ::unsetenv("POSEBUDGET_FAULT_AT");
    EXPECT_NE(killed.exit_code, 0);
    const ReportSet after = CsvPart(ReadSet(out));
    // Before the swap the old set is in place, after it the new one.
    EXPECT_EQ(after, std::string(step) == "staged" ? CsvPart(old_set) : CsvPart(new_set));
    EXPECT_EQ(StrictJsonError(ReadWholeFile(out / "manifest.json")), "");
    EXPECT_EQ(Temporaries(parent).size(), 1u);  // the killed run's temporary

    const auto next = Run(parent / "another", 3);
    ASSERT_EQ(next.exit_code, 0) << next.err;
    EXPECT_TRUE(Temporaries(parent).empty());
    EXPECT_EQ(CsvPart(ReadSet(out)), after);  // the next run left this set alone
  }
}

// The entries of `folder` named `.report.html.tmp-*`.
std::vector<std::string> PageTemporaries(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(".report.html.tmp-", 0) == 0) names.push_back(name);
  }
  return names;
}

// A `report` killed while writing the page leaves its temporary; the next
// `report` into the folder removes it (and one of any dead process), and
// leaves a live process's alone.
TEST_F(ReportFolderTest, TheNextReportRemovesATemporaryAKilledReportLeft) {
  const fs::path out = directory_ / "out";
  ASSERT_EQ(Run(out, 1).exit_code, 0);
  const std::string live = ".report.html.tmp-" + std::to_string(::getpid());
  WriteWholeFile(out / live, "being written");
  ::setenv("POSEBUDGET_FAULT_AT", "file_staged", 1);
  const auto killed = RunPosebudget("report '" + out.string() + "'");
  ::unsetenv("POSEBUDGET_FAULT_AT");
  EXPECT_NE(killed.exit_code, 0) << "not killed: " << killed.err;
  EXPECT_EQ(PageTemporaries(out).size(), 2u);  // the live one and the killed report's
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);  // reaped: the pid is free
  WriteWholeFile(out / (".report.html.tmp-" + std::to_string(child)), "half a page");
  const auto next = RunPosebudget("report '" + out.string() + "'");
  ASSERT_EQ(next.exit_code, 0) << next.err;
  EXPECT_EQ(PageTemporaries(out), std::vector<std::string>{live});
}

// A `report` racing a `run` into the same folder. The report stops just
// after reading the folder (POSEBUDGET_STOP_AT=report_read: no sleep races
// it), a run replaces the set, then the report goes on. Its page, built
// from the old CSVs, must not join the new set: it did, 1 in 12-25 tries of
// a free race. The report writes nothing and says why (exit 2).
TEST_F(ReportFolderTest, AReportRacingARunNeverJoinsTheNewSet) {
  const fs::path out = directory_ / "out";
  ASSERT_EQ(Run(out, 1).exit_code, 0);
  const fs::path err = directory_ / "report.err";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setenv("POSEBUDGET_STOP_AT", "report_read", 1);
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, STDERR_FILENO);
    ::execl(kBinary.c_str(), kBinary.c_str(), "report", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ASSERT_GT(pid, 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, WUNTRACED), pid);
  ASSERT_TRUE(WIFSTOPPED(status)) << "the report did not stop after reading the folder";
  const auto run = Run(out, 2);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const ReportSet new_set = ReadSet(out);
  ::kill(pid, SIGCONT);
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(ReadWholeFile(err).find("the folder was replaced while it was read"),
            std::string::npos)
      << ReadWholeFile(err);
  // The run's whole set, its own page with it.
  EXPECT_TRUE(ReadSet(out) == new_set) << "the folder holds a page not built from its files";
}

// A run replaces its folder whole, so a folder that holds anything but an
// earlier report set is refused before any work, and left untouched.
TEST_F(ReportFolderTest, AFolderThatIsNotAReportFolderIsRefused) {
  const fs::path data = directory_ / "data";
  WriteWholeFile(data / "notes.txt", "mine\n");
  WriteWholeFile(data / "manifest.json", "{\"tool\": \"something else\"}\n");
  for (const std::string& out : {data.string(), std::string(".")}) {
    const auto result =
        RunPosebudget("run " + kBaseline + kEndless + " --out '" + out + "'", data.string());
    EXPECT_EQ(result.exit_code, 2) << out;
    EXPECT_NE(result.err.find("is not a posebudget report folder"), std::string::npos)
        << result.err;
  }
  EXPECT_EQ(ReadWholeFile(data / "notes.txt"), "mine\n");
  EXPECT_EQ(ReadSet(data).size(), 2u);
  EXPECT_TRUE(Temporaries(directory_).empty());
  // An empty folder is fine.
  fs::create_directories(directory_ / "empty");
  EXPECT_EQ(Run(directory_ / "empty", 1).exit_code, 0);
}

// Output folders that cannot be written are found before the first sample
// (the run asks for more samples than any test could wait for) and exit 2
// with the system's reason.
TEST_F(ReportFolderTest, AnUnwritableOutputIsFoundBeforeAnyWork) {
  const fs::path file = directory_ / "file";
  WriteWholeFile(file, "data\n");
  const std::map<std::string, std::string> cases = {
      {file.string(), "it exists and is not a folder"},
      {(file / "sub").string(), "Not a directory"},
      {(directory_ / std::string(300, 'n')).string(), "File name too long"},
  };
  for (const auto& [out, reason] : cases) {
    const auto result = RunPosebudget("run " + kBaseline + kEndless + " --out '" + out + "'");
    EXPECT_EQ(result.exit_code, 2) << out;
    EXPECT_NE(result.err.find("error: cannot write the report folder " + out + ": " + reason),
              std::string::npos)
        << result.err;
    EXPECT_EQ(result.err.find("internal error"), std::string::npos) << result.err;
  }
  EXPECT_EQ(ReadWholeFile(file), "data\n");
}

// A read-only folder. Root writes anywhere, so as root the run drops to
// `nobody` (setpriv) when it can, else the test is skipped.
TEST_F(ReportFolderTest, AReadOnlyFolderIsAnEnvironmentError) {
  std::string prefix;
  if (::geteuid() == 0) {
    if (std::system("setpriv --reuid=65534 --regid=65534 --clear-groups true 2>/dev/null") != 0) {
      GTEST_SKIP() << "running as root without setpriv: a read-only folder cannot be made";
    }
    prefix = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
  }
  const fs::path locked = directory_ / "locked";
  fs::create_directories(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                              fs::perms::group_exec | fs::perms::others_read |
                              fs::perms::others_exec);
  const auto result = RunInShell(prefix + "'" + kBinary + "' run " + kBaseline + kEndless +
                                 " --out '" + (locked / "out").string() + "'");
  fs::permissions(locked, fs::perms::owner_all);
  if (result.err.find("cannot open") != std::string::npos) {
    GTEST_SKIP() << "the unprivileged user cannot read the study: " << result.err;
  }
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("cannot write the report folder " + (locked / "out").string() +
                            ": Permission denied"),
            std::string::npos)
      << result.err;
}

// A read-only file system and a full one, each a small tmpfs mounted in a
// private mount namespace (nothing leaks if the test dies). Skipped where
// mounting is not allowed.
TEST_F(ReportFolderTest, AReadOnlyOrFullFileSystemIsAnEnvironmentError) {
  if (std::system("unshare -m sh -c 'mount -t tmpfs -o size=64k none /mnt' 2>/dev/null") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs in a private mount namespace here (needs root)";
  }
  const std::string mount = (directory_ / "mnt").string();
  fs::create_directories(mount);
  const std::string run = "'" + kBinary + "' run " + kBaseline + " --quiet --threads 2";
  const std::string script =
      "set -u\n"
      "M='" +
      mount +
      "'\n"
      // Read-only: refused before any work.
      "mount -t tmpfs -o ro,size=4m none \"$M\"\n" +
      run +
      " --samples 50000000 --out \"$M/out\" 2>&1; echo \"ro=$?\"\n"
      "umount \"$M\"\n"
      // Full: refused before any work.
      "mount -t tmpfs -o size=4m none \"$M\"\n"
      "dd if=/dev/zero of=\"$M/fill\" bs=4k 2>/dev/null\n" +
      run +
      " --samples 50000000 --out \"$M/out\" 2>&1; echo \"full=$?\"\n"
      "ls -A \"$M\" | tr '\\n' ' '; echo\n"
      "umount \"$M\"\n"
      // Almost full: the probe passes, the commit runs out of space. The
      // earlier set must stay whole.
      "mount -t tmpfs -o size=4m none \"$M\"\n" +
      run +
      " --samples 4 --seed 11 --out \"$M/out\" >/dev/null 2>&1; echo \"first=$?\"\n"
      "cp -r \"$M/out\" '" +
      (directory_ / "before").string() +
      "'\n"
      "free=$(df -k --output=avail \"$M\" | tail -1)\n"
      "dd if=/dev/zero of=\"$M/fill\" bs=1k count=$((free - 12)) 2>/dev/null\n" +
      run +
      " --samples 4 --seed 22 --out \"$M/out\" 2>&1; echo \"commit=$?\"\n"
      "diff -r \"$M/out\" '" +
      (directory_ / "before").string() +
      "' && echo same\n"
      "ls -A \"$M\" | tr '\\n' ' '; echo\n"
      "umount \"$M\"\n";
  const auto result =
      RunInShell("unshare -m sh -c '" + std::regex_replace(script, std::regex("'"), "'\\''") + "'");
  const std::string& out = result.out;
  EXPECT_NE(out.find("cannot write the report folder " + mount + "/out: Read-only file system"),
            std::string::npos)
      << out << result.err;
  EXPECT_NE(out.find("ro=2"), std::string::npos) << out;
  EXPECT_NE(out.find("cannot write the report folder " + mount +
                     "/out: No space left on device\nfull=2\nfill \n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("first=0"), std::string::npos) << out;
  EXPECT_NE(out.find("No space left on device\ncommit=2\nsame\nfill out \n"), std::string::npos)
      << out << result.err;
  EXPECT_EQ(out.find("internal error"), std::string::npos) << out;
}

// What a command prints must reach standard output.
TEST_F(ReportFolderTest, AFailedWriteToStandardOutputIsAnError) {
  const std::string examples = kSource + "/configs/examples/";
  for (const std::string& command :
       {"run " + kBaseline + " --samples 4 --out '" + (directory_ / "out").string() + "'",
        "match --nominal " + examples + "paper_table1_theoretical.csv --measured " + examples +
            "paper_table1_measured.csv"}) {
    const auto result = RunInShell("'" + kBinary + "' " + command + " >/dev/full");
    EXPECT_EQ(result.exit_code, 1) << command;
    EXPECT_NE(result.err.find("error: cannot write to standard output: No space left on device"),
              std::string::npos)
        << result.err;
  }
}

// A piece file named 0123: its path is text, and the manifest is strict JSON.
TEST_F(ReportFolderTest, TheManifestIsStrictJsonWhateverThePieceNames) {
  fs::copy_file(kSource + "/configs/robots/kuka_kr500_r2830.yaml", directory_ / "0123");
  std::string study = ReadWholeFile(kBaseline);
  study = std::regex_replace(study, std::regex("robot: \\S+"), "robot: 0123");
  study = std::regex_replace(study, std::regex("\\.\\./configs/"), kSource + "/configs/");
  // A text with quotes, a backslash, a tab and UTF-8.
  study = std::regex_replace(study, std::regex("description: .*"),
                             "description: \"a\\tb \\\"q\\\" \\\\ caf\xc3\xa9\"");
  WriteWholeFile(directory_ / "study.yaml", study);
  const auto result =
      RunPosebudget("run study.yaml --samples 4 --quiet --out out", directory_.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string manifest = ReadWholeFile(directory_ / "out" / "manifest.json");
  EXPECT_EQ(StrictJsonError(manifest), "") << manifest;
  EXPECT_NE(manifest.find("\"robot\": \"0123\""), std::string::npos);
}

}  // namespace
}  // namespace posebudget
