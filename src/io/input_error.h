// Bad input from the user (a config, a point file, a flag): the command
// stops before any work, prints the message and exits with status 2.
// Everything else that goes wrong is an internal error (status 1).
#pragma once

#include <stdexcept>
#include <string>

namespace posebudget {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// The environment cannot do what was asked: a report folder that cannot be
// written (read-only file system, full disk, no permission, a name too
// long, a path through a file). Not a bug in posebudget: exit status 2,
// like bad input, with the system's reason in the message.
class EnvironmentError : public InputError {
 public:
  explicit EnvironmentError(const std::string& message) : InputError(message) {}
};

}  // namespace posebudget
