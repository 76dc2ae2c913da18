#include "io/atomic_files.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace posebudget {
namespace {

std::string TemporaryPathFor(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::string directory = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  return directory + "." + name + ".tmp-" + std::to_string(::getpid());
}

[[noreturn]] void ThrowErrno(const std::string& what, const std::string& path) {
  throw std::runtime_error("cannot " + what + " " + path + ": " + std::strerror(errno));
}

void WriteAndSync(const std::string& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) ThrowErrno("create", path);
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int saved = errno;
      ::close(fd);
      errno = saved;
      ThrowErrno("write", path);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) ThrowErrno("flush", path);
}

}  // namespace

AtomicFileSet::~AtomicFileSet() = default;

std::ostream& AtomicFileSet::Open(const std::string& path) { return contents_[path]; }

std::string AtomicFileSet::Content(const std::string& path) const {
  const auto it = contents_.find(path);
  return it == contents_.end() ? std::string() : it->second.str();
}

void AtomicFileSet::Commit() {
  std::vector<std::pair<std::string, std::string>> staged;  // temporary, final
  try {
    for (auto& [path, content] : contents_) {
      const std::string temporary = TemporaryPathFor(path);
      staged.emplace_back(temporary, path);
      WriteAndSync(temporary, content.str());
    }
  } catch (...) {
    for (const auto& [temporary, path] : staged) ::unlink(temporary.c_str());
    throw;
  }
  // Hold back interruption while the set is renamed, so that the set
  // appears whole.
  sigset_t block, previous;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &block, &previous);
  std::string failure;
  for (const auto& [temporary, path] : staged) {
    if (failure.empty() && ::rename(temporary.c_str(), path.c_str()) != 0) {
      failure = "cannot rename " + temporary + " to " + path + ": " + std::strerror(errno);
    }
    if (!failure.empty()) ::unlink(temporary.c_str());
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  contents_.clear();
  if (!failure.empty()) throw std::runtime_error(failure);
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  AtomicFileSet set;
  set.Open(path) << content;
  set.Commit();
}

}  // namespace posebudget
