#include "io/atomic_files.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>  // renameat2, RENAME_EXCHANGE (glibc >= 2.28)
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>

#include "io/input_error.h"
#include "io/input_file.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;

constexpr const char* kStagingTag = ".posebudget-tmp-";  // the new set, or the old after a swap
constexpr const char* kOldTag = ".posebudget-old-";      // the old set (no RENAME_EXCHANGE)

// `what` names the thing written: "the report folder reports/x", or a path.
[[noreturn]] void Fail(const std::string& what, const std::string& reason) {
  throw EnvironmentError("cannot write " + what + ": " + reason);
}
[[noreturn]] void FailErrno(const std::string& what, int error) {
  Fail(what, std::strerror(error));
}

std::string ReportFolder(const std::string& folder) { return "the report folder " + folder; }

// Temporaries of this process that are in use (a commit or a probe in
// progress), so that the stale-temporary sweep never removes them.
std::mutex active_mutex;
std::set<std::string> active;

class ActiveTemporary {
 public:
  explicit ActiveTemporary(std::string path) : path_(std::move(path)) {
    std::lock_guard<std::mutex> lock(active_mutex);
    active.insert(path_);
  }
  ~ActiveTemporary() {
    std::lock_guard<std::mutex> lock(active_mutex);
    active.erase(path_);
  }
  ActiveTemporary(const ActiveTemporary&) = delete;
  ActiveTemporary& operator=(const ActiveTemporary&) = delete;

 private:
  std::string path_;
};

bool IsActive(const std::string& path) {
  std::lock_guard<std::mutex> lock(active_mutex);
  return active.count(path) > 0;
}

struct FolderPaths {
  fs::path target;  // absolute, symlinks resolved
  fs::path parent;
  std::string name;
};

// Resolves `.`, `..` and symlinks, so that the swap acts on the real folder
// (a symlinked report folder stays a symlink to the new set) and `--out .`
// has a parent to stage in.
FolderPaths Resolve(const std::string& folder, const std::string& what) {
  if (folder.empty()) Fail(what, "empty path");
  std::error_code error;
  fs::path path = fs::absolute(fs::path(folder), error);
  if (error) FailErrno(what, error.value());
  fs::path resolved = fs::weakly_canonical(path, error);
  if (error) resolved = path.lexically_normal();
  if (resolved.filename().empty()) resolved = resolved.parent_path();
  if (resolved == resolved.root_path() || resolved.filename() == "." ||
      resolved.filename() == "..") {
    Fail(what, "not a folder that can be replaced as a whole");
  }
  return {resolved, resolved.parent_path(), resolved.filename().string()};
}

fs::path TemporaryPath(const FolderPaths& paths, const char* tag) {
  // Short enough for NAME_MAX whatever the folder's name.
  return paths.parent / ("." + paths.name.substr(0, 64) + tag + std::to_string(::getpid()));
}

// Whether `digits`, the pid a temporary at `path` is named after, is that
// of a process that no longer runs (or of an earlier process that had this
// pid: this one, when the temporary is not one it is using).
bool IsOfDeadProcess(const std::string& digits, const std::string& path) {
  if (digits.empty() || digits.size() > 9 ||
      digits.find_first_not_of("0123456789") != std::string::npos) {
    return false;
  }
  const pid_t pid = static_cast<pid_t>(std::stol(digits));
  if (pid == ::getpid()) return !IsActive(path);
  return ::kill(pid, 0) != 0 && errno == ESRCH;
}

// `.X.posebudget-tmp-<pid>` or `.X.posebudget-old-<pid>` of a process that
// no longer runs (or of an earlier process that had this pid).
bool IsStaleTemporary(const fs::path& path) {
  const std::string name = path.filename().string();
  if (name.empty() || name[0] != '.') return false;
  std::size_t tag = name.rfind(kStagingTag);
  if (tag == std::string::npos) tag = name.rfind(kOldTag);
  if (tag == std::string::npos) return false;
  return IsOfDeadProcess(name.substr(tag + std::strlen(kStagingTag)), path.string());
}

void RemoveStaleTemporaries(const fs::path& parent) {
  std::error_code error;
  for (fs::directory_iterator it(parent, error), end; !error && it != end; it.increment(error)) {
    std::error_code status_error;
    if (!it->is_directory(status_error) || it->is_symlink(status_error)) continue;
    if (!IsStaleTemporary(it->path())) continue;
    std::error_code ignored;  // best effort: the next run tries again
    fs::remove_all(it->path(), ignored);
  }
}

void SyncDirectory(const fs::path& directory, const std::string& what) {
  const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) FailErrno(what, errno);
  // Some file systems cannot fsync a directory (EINVAL); the data is safe.
  const int result = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (result != 0 && error != EINVAL) FailErrno(what, error);
}

// Writes `path` (relative to the open folder `directory`, or AT_FDCWD).
void WriteAndSync(int directory, const fs::path& path, const std::string& content,
                  const std::string& what) {
  const int fd = ::openat(directory, path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) FailErrno(what, errno);
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      FailErrno(what, error);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    FailErrno(what, error);
  }
  if (::close(fd) != 0) FailErrno(what, errno);
}

// The checks that need no work done: the parent exists (created if need
// be), the name fits, the folder is a folder on the parent's file system.
void CheckTarget(const FolderPaths& paths, const std::string& what) {
  std::error_code error;
  fs::create_directories(paths.parent, error);
  if (error) FailErrno(what, error.value());
  if (!fs::is_directory(paths.parent, error)) FailErrno(what, ENOTDIR);
  const long name_max = ::pathconf(paths.parent.c_str(), _PC_NAME_MAX);
  if (name_max > 0 && static_cast<long>(paths.name.size()) > name_max) {
    FailErrno(what, ENAMETOOLONG);
  }
  struct stat target {};
  if (::lstat(paths.target.c_str(), &target) != 0) {
    if (errno == ENOENT) return;
    FailErrno(what, errno);
  }
  if (!S_ISDIR(target.st_mode)) Fail(what, "it exists and is not a folder");
  struct stat parent {};
  if (::stat(paths.parent.c_str(), &parent) != 0) FailErrno(what, errno);
  if (parent.st_dev != target.st_dev) {
    Fail(what, "it is a mount point, which cannot be replaced as a whole; use a folder inside it");
  }
}

bool Exists(const fs::path& path) {
  struct stat s {};
  return ::lstat(path.c_str(), &s) == 0;
}

// Creates the temporary folder, removing an earlier one of this pid.
void MakeTemporaryFolder(const fs::path& temporary, const std::string& what) {
  if (::mkdir(temporary.c_str(), 0755) == 0) return;
  if (errno != EEXIST) FailErrno(what, errno);
  std::error_code error;
  fs::remove_all(temporary, error);
  if (::mkdir(temporary.c_str(), 0755) != 0) FailErrno(what, errno);
}

}  // namespace

AtomicDirectory::AtomicDirectory(std::string folder) : folder_(std::move(folder)) {}

AtomicDirectory::~AtomicDirectory() = default;

std::ostream& AtomicDirectory::Open(const std::string& name) { return contents_[name]; }

std::string AtomicDirectory::Content(const std::string& name) const {
  const auto it = contents_.find(name);
  return it == contents_.end() ? std::string() : it->second.str();
}

void AtomicDirectory::Commit() {
  const std::string what = ReportFolder(folder_);
  const FolderPaths paths = Resolve(folder_, what);
  CheckTarget(paths, what);
  RemoveStaleTemporaries(paths.parent);
  const fs::path temporary = TemporaryPath(paths, kStagingTag);
  const ActiveTemporary in_use(temporary.string());
  bool swapped = false;
  try {
    MakeTemporaryFolder(temporary, what);
    for (auto& [name, content] : contents_) {
      if (name.empty() || name.find('/') != std::string::npos) Fail(what, "bad file name");
      WriteAndSync(AT_FDCWD, temporary / name, content.str(), what);
    }
    SyncDirectory(temporary, what);
    FaultPoint("staged");

    bool existed = Exists(paths.target);
    int result = existed ? ::renameat2(AT_FDCWD, temporary.c_str(), AT_FDCWD, paths.target.c_str(),
                                       RENAME_EXCHANGE)
                         : ::renameat2(AT_FDCWD, temporary.c_str(), AT_FDCWD, paths.target.c_str(),
                                       RENAME_NOREPLACE);
    if (result != 0 && !existed && (errno == EEXIST || errno == ENOTEMPTY)) {
      existed = true;  // another run created it meanwhile
      result =
          ::renameat2(AT_FDCWD, temporary.c_str(), AT_FDCWD, paths.target.c_str(), RENAME_EXCHANGE);
    }
    fs::path old = temporary;  // where the old set ends up
    if (result != 0 && (errno == EINVAL || errno == ENOSYS || errno == EOPNOTSUPP)) {
      // A file system without renameat2 flags: move the old set aside, then
      // the new one in. Never mixed; for an instant the name is absent.
      old = TemporaryPath(paths, kOldTag);
      const ActiveTemporary old_in_use(old.string());
      result = 0;
      if (existed && ::rename(paths.target.c_str(), old.c_str()) != 0) result = -1;
      if (result == 0 && ::rename(temporary.c_str(), paths.target.c_str()) != 0) {
        const int error = errno;
        if (existed) ::rename(old.c_str(), paths.target.c_str());
        errno = error;
        result = -1;
      }
    }
    if (result != 0) FailErrno(what, errno);
    swapped = true;
    FaultPoint("swapped");
    SyncDirectory(paths.parent, what);
    if (existed) {
      std::error_code ignored;  // a leftover is removed by the next run
      fs::remove_all(old, ignored);
    }
  } catch (...) {
    if (!swapped) {
      std::error_code ignored;
      fs::remove_all(temporary, ignored);
    }
    contents_.clear();
    throw;
  }
  contents_.clear();
}

void ProbeDirectoryReplacement(const std::string& folder) {
  const std::string what = ReportFolder(folder);
  const FolderPaths paths = Resolve(folder, what);
  CheckTarget(paths, what);
  RemoveStaleTemporaries(paths.parent);
  const fs::path temporary = TemporaryPath(paths, kStagingTag);
  const ActiveTemporary in_use(temporary.string());
  try {
    MakeTemporaryFolder(temporary, what);
    // One block, written and synced: a full disk or quota shows here.
    WriteAndSync(AT_FDCWD, temporary / "probe", std::string(4096, '\0'), what);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(temporary, ignored);
    throw;
  }
  std::error_code error;
  fs::remove_all(temporary, error);
  if (error) FailErrno(what, error.value());
}

void FaultPoint(const char* step) {
  const char* kill_at = std::getenv("POSEBUDGET_FAULT_AT");
  if (kill_at && std::strcmp(kill_at, step) == 0) ::raise(SIGKILL);
  const char* stop_at = std::getenv("POSEBUDGET_STOP_AT");
  if (stop_at && std::strcmp(stop_at, step) == 0) ::raise(SIGSTOP);
}

HeldFolder::HeldFolder(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw InputError(path_ + ": not a folder (" + std::strerror(errno) + ")");
}

HeldFolder::~HeldFolder() { ::close(fd_); }

bool HeldFolder::IsRegularFile(const std::string& name) const {
  struct stat s {};
  return ::fstatat(fd_, name.c_str(), &s, 0) == 0 && S_ISREG(s.st_mode);
}

std::string HeldFolder::Read(const std::string& name) const {
  std::string content, problem;
  if (!ReadInputFileAt(fd_, name, &content, &problem)) {
    throw InputError(path_ + "/" + name + ": " + problem);
  }
  return content;
}

void HeldFolder::WriteFileAtomically(const std::string& name, const std::string& content) const {
  const std::string what = path_ + "/" + name;
  const std::string prefix = "." + name + ".tmp-";
  const std::string temporary = prefix + std::to_string(::getpid());
  const ActiveTemporary in_use(path_ + "/" + temporary);
  // Temporaries of this file left by processes that died (a killed report).
  if (DIR* listing = ::fdopendir(::dup(fd_))) {
    ::rewinddir(listing);  // the copy shares the folder's read offset
    while (const dirent* entry = ::readdir(listing)) {
      const std::string other = entry->d_name;
      if (other.compare(0, prefix.size(), prefix) == 0 &&
          IsOfDeadProcess(other.substr(prefix.size()), path_ + "/" + other)) {
        ::unlinkat(fd_, other.c_str(), 0);  // best effort: the next write tries again
      }
    }
    ::closedir(listing);
  }
  // The name must still lead here, or the file would join another set.
  auto check_held = [&] {
    struct stat held {}, named {};
    if (::fstat(fd_, &held) != 0 || ::stat(path_.c_str(), &named) != 0 ||
        held.st_dev != named.st_dev || held.st_ino != named.st_ino) {
      Fail(what, "the folder was replaced while it was read (by a posebudget run?); nothing was "
                 "written: run the command again");
    }
  };
  check_held();
  try {
    WriteAndSync(fd_, temporary, content, what);
    FaultPoint("file_staged");
    check_held();
    if (::renameat(fd_, temporary.c_str(), fd_, name.c_str()) != 0) FailErrno(what, errno);
  } catch (...) {
    ::unlinkat(fd_, temporary.c_str(), 0);
    throw;
  }
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  const fs::path final_path(path);
  const fs::path parent = final_path.parent_path().empty() ? "." : final_path.parent_path();
  HeldFolder(parent.string()).WriteFileAtomically(final_path.filename().string(), content);
}

}  // namespace posebudget
