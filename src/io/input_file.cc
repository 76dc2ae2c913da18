#include "io/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>

namespace posebudget {
namespace {

std::string ErrnoText(int error) {
  switch (error) {
    case ENOENT:
      return "no such file or directory";
    case ELOOP:
      return "too many levels of symbolic links (a symbolic-link loop?)";
    case EACCES:
      return "permission denied";
    case ENOTDIR:
      return "a part of the path is not a directory";
    case EISDIR:
      return "is a directory";
    case ENAMETOOLONG:
      return "file name too long";
    default: {
      std::string text = std::strerror(error);
      if (!text.empty())
        text[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
      return text;
    }
  }
}

}  // namespace

bool ReadInputFile(const std::string& path, std::string* content, std::string* problem) {
  return ReadInputFileAt(AT_FDCWD, path, content, problem);
}

bool ReadInputFileAt(int directory_fd, const std::string& path, std::string* content,
                     std::string* problem) {
  content->clear();
  if (path.empty()) {
    *problem = "the file name is empty";
    return false;
  }
  const int fd = ::openat(directory_fd, path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    struct stat link {};
    if (error == ENOENT && ::fstatat(directory_fd, path.c_str(), &link, AT_SYMLINK_NOFOLLOW) == 0 &&
        S_ISLNK(link.st_mode)) {
      *problem = "dangling symbolic link (its target does not exist)";
    } else {
      *problem = ErrnoText(error);
    }
    return false;
  }
  struct stat info {};
  bool ok = true;
  if (::fstat(fd, &info) != 0) {
    *problem = ErrnoText(errno);
    ok = false;
  } else if (S_ISDIR(info.st_mode)) {
    *problem = "is a directory, not a file";
    ok = false;
  }
  char buffer[1 << 16];
  while (ok) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0) {
      if (errno == EINTR) continue;
      *problem = "read error: " + ErrnoText(errno);
      ok = false;
    } else if (got == 0) {
      break;
    } else if (content->size() + static_cast<std::size_t>(got) > kMaxInputFileBytes) {
      *problem = "larger than " + std::to_string(kMaxInputFileBytes >> 20) +
                 " MiB, the limit for an input file";
      ok = false;
    } else {
      content->append(buffer, static_cast<std::size_t>(got));
    }
  }
  ::close(fd);
  if (!ok) content->clear();
  return ok;
}

}  // namespace posebudget
