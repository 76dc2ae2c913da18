// Reports are written so that a reader, a crash or Ctrl-C never sees a
// half-written file or a mix of two runs' files under the final name.
//
// AtomicDirectory writes a whole folder (a run's report set) into a fresh
// hidden sibling, `<parent>/.<name>.posebudget-tmp-<pid>`, fsyncs every
// file and the folder, then swaps it in with one atomic operation:
// renameat2(RENAME_EXCHANGE) when the folder exists (the old set is then at
// the temporary name and is removed), a plain rename when it does not. At
// every instant the final name holds either the whole old set or the whole
// new one. A temporary left by a process that died (SIGKILL, power loss)
// is removed by the next run that writes into the same parent folder.
#pragma once

#include <map>
#include <sstream>
#include <string>

namespace posebudget {

class AtomicDirectory {
 public:
  // `folder`: the folder the set replaces as a whole. Nothing touches the
  // disk before Commit().
  explicit AtomicDirectory(std::string folder);
  AtomicDirectory(const AtomicDirectory&) = delete;
  AtomicDirectory& operator=(const AtomicDirectory&) = delete;
  ~AtomicDirectory();

  // The stream that collects the content of file `name` (no '/').
  std::ostream& Open(const std::string& name);
  // What has been written to file `name` so far ("" if never opened).
  std::string Content(const std::string& name) const;

  // Writes the set and swaps it in. On failure (EnvironmentError with the
  // system's reason: read-only file system, no space left, ...) the
  // temporary is removed and the folder is left as it was.
  void Commit();

  const std::string& folder() const { return folder_; }

 private:
  std::string folder_;
  std::map<std::string, std::ostringstream> contents_;
};

// Checks, before any work, that `folder` can later be replaced by an
// AtomicDirectory: creates its parent folders, removes stale temporaries of
// dead processes there, then creates a temporary folder with a real probe
// file (written and fsynced) next to it and removes both. Throws
// EnvironmentError naming `folder` and the reason (not a folder, a path
// through a file, a name too long, no permission, a read-only file system,
// no space left, a mount point).
void ProbeDirectoryReplacement(const std::string& folder);

// A folder held open, for a command that reads files from it and then
// writes one into it (posebudget report: the CSVs in, report.html out).
// Everything goes through the folder's descriptor, so the file written lands
// in the very folder the others were read from even if a run swaps a new
// set in under the same name meanwhile (AtomicDirectory); and the write is
// refused when the name no longer leads to that folder, so the file never
// joins another run's set.
class HeldFolder {
 public:
  // InputError if `path` is not a folder.
  explicit HeldFolder(std::string path);
  HeldFolder(const HeldFolder&) = delete;
  HeldFolder& operator=(const HeldFolder&) = delete;
  ~HeldFolder();

  const std::string& path() const { return path_; }
  // Whether `name` is a regular file (symbolic links followed).
  bool IsRegularFile(const std::string& name) const;
  // The content of `name`, at most kMaxInputFileBytes (input_limits.h):
  // InputError "<path>/<name>: <reason>" otherwise.
  std::string Read(const std::string& name) const;
  // Replaces `name` atomically: a temporary `.<name>.tmp-<pid>` (those
  // left by processes that died are removed first), fsynced, renamed over
  // it. EnvironmentError with the system's reason, or if the folder's name
  // no longer leads to this folder (nothing is written then).
  void WriteFileAtomically(const std::string& name, const std::string& content) const;

 private:
  std::string path_;
  int fd_ = -1;
};

// One file, replaced atomically, as HeldFolder(parent).WriteFileAtomically.
// Throws EnvironmentError.
void WriteFileAtomically(const std::string& path, const std::string& content);

// A test hook at a named step of a write: POSEBUDGET_FAULT_AT=<step> kills
// the process there with SIGKILL, as a power cut or `kill -9` would;
// POSEBUDGET_STOP_AT=<step> stops it (SIGSTOP) until it is continued, so
// that a test can act at that instant without racing it.
void FaultPoint(const char* step);

}  // namespace posebudget
