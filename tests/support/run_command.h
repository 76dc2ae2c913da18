// Runs the real posebudget binary, as a user would, and captures what it
// prints and its exit status. Header-only.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace posebudget::testing {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// A fresh, empty folder for one test, named after it, removed afterwards.
class TempDirectory {
 public:
  explicit TempDirectory(const std::string& prefix) {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ =
        std::filesystem::temp_directory_path() / (prefix + "_" + test->test_suite_name() + "_" +
                                                  test->name() + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDirectory() { std::filesystem::remove_all(path_); }
  TempDirectory(const TempDirectory&) = delete;
  TempDirectory& operator=(const TempDirectory&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string ReadWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteWholeFile(const std::filesystem::path& path, const std::string& content) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << content;
}

// `arguments` is appended to the binary's path as shell words; callers quote
// as needed. Runs in `directory` if given.
// The shipped studies/<name>.yaml with its pieces by absolute path (so it
// runs from any folder); a layouts study without its leave-one-out and move
// runs (80 of its 86 runs, read like any other).
inline std::string ShippedStudyText(const std::string& name) {
  const std::string source = POSEBUDGET_SOURCE_DIR;
  std::string text = ReadWholeFile(source + "/studies/" + name + ".yaml");
  text = std::regex_replace(text, std::regex(R"(\.\./configs/)"), source + "/configs/");
  text = std::regex_replace(text, std::regex(R"(leave_one_out: true)"), "leave_one_out: false");
  text = std::regex_replace(text, std::regex(R"(move_step_mm: \d+)"), "move_step_mm: 0");
  return text;
}

inline CommandResult RunPosebudget(const std::string& arguments,
                                   const std::string& directory = "") {
  static int counter = 0;
  const std::filesystem::path base =
      std::filesystem::temp_directory_path() /
      ("posebudget_cmd_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  const std::string out_file = base.string() + ".out";
  const std::string err_file = base.string() + ".err";
  std::string command;
  if (!directory.empty()) command += "cd '" + directory + "' && ";
  command += std::string("'") + POSEBUDGET_BINARY + "' " + arguments + " >'" + out_file + "' 2>'" +
             err_file + "'";
  const int status = std::system(command.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadWholeFile(out_file);
  result.err = ReadWholeFile(err_file);
  std::filesystem::remove(out_file);
  std::filesystem::remove(err_file);
  return result;
}

// Writes `content` as `directory`/study.yaml and checks that both
// `validate` and `run` reject it with exit 2 and every one of `expected` in
// stderr, before any work (no reports/ folder appears).
inline void ExpectStudyRejected(const std::filesystem::path& directory, const std::string& content,
                                const std::vector<std::string>& expected) {
  const std::filesystem::path study = directory / "study.yaml";
  WriteWholeFile(study, content);
  for (const std::string command : {"validate ", "run --quiet "}) {
    const CommandResult result = RunPosebudget(command + study.string(), directory.string());
    EXPECT_EQ(result.exit_code, 2) << command << "\n" << result.err;
    for (const std::string& text : expected) {
      EXPECT_NE(result.err.find(text), std::string::npos)
          << command << ": expected '" << text << "' in:\n"
          << result.err;
    }
    EXPECT_FALSE(std::filesystem::exists(directory / "reports"))
        << "work was done before validation";
  }
}

// Starts posebudget with `arguments` (no shell), waits until its stderr
// shows `marker` (e.g. the start line of `run --progress`), then sends
// `signal` once, to that pid only, and collects the rest. No sleep races the
// start: the signal goes only after the process said it is running.
// exit_code is the exit status, or 128 + the signal if it was killed.
inline CommandResult RunAndSignalWhen(const std::vector<std::string>& arguments,
                                      const std::string& marker, int signal) {
  int err_pipe[2];
  if (::pipe(err_pipe) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(err_pipe[1], STDERR_FILENO);
    ::close(err_pipe[0]);
    ::close(err_pipe[1]);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(POSEBUDGET_BINARY));
    for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(POSEBUDGET_BINARY, argv.data());
    ::_exit(127);
  }
  ::close(err_pipe[1]);
  CommandResult result;
  bool signalled = false;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(err_pipe[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    result.err.append(buffer, static_cast<std::size_t>(n));
    if (!signalled && result.err.find(marker) != std::string::npos) {
      ::kill(pid, signal);
      signalled = true;
    }
  }
  ::close(err_pipe[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  result.exit_code = WIFEXITED(status)     ? WEXITSTATUS(status)
                     : WIFSIGNALED(status) ? 128 + WTERMSIG(status)
                                           : -1;
  if (!signalled) result.err += "\n[test: the marker never appeared; no signal was sent]";
  return result;
}

}  // namespace posebudget::testing
