// Files a user names (a study, a piece, a point list). Reading goes through one function, so every
// file gets the same checks and the same plain reasons: a missing file, a directory, a
// symbolic-link loop, no permission, or a file too big to be an input.
#pragma once

#include <string>

#include "io/input_limits.h"

namespace posebudget {

// Reads the whole file into `content`. On failure returns false with
// `problem` set to the reason in plain words ("no such file or directory",
// "is a directory", "too many levels of symbolic links", "permission
// denied", "larger than 64 MiB ..."). Character devices and pipes are read like files
// (/dev/null is an empty file).
bool ReadInputFile(const std::string& path, std::string* content, std::string* problem);
// As ReadInputFile, `path` relative to the open folder `directory_fd`
// (AT_FDCWD: the working folder).
bool ReadInputFileAt(int directory_fd, const std::string& path, std::string* content,
                     std::string* problem);

}  // namespace posebudget
