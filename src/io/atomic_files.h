// Reports are written so that a crash or Ctrl-C never leaves a half-written
// file under a final name: each file's content goes to a hidden temporary in
// the same directory, is flushed to disk, and is renamed into place (rename is
// atomic within a file system). The files of one run are renamed together
// with SIGINT/SIGTERM held back, so a run's reports appear as a set.
#pragma once

#include <map>
#include <sstream>
#include <string>

namespace posebudget {

class AtomicFileSet {
 public:
  AtomicFileSet() = default;
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;
  ~AtomicFileSet();

  // The stream that collects `path`'s content. Nothing touches the disk
  // before Commit().
  std::ostream& Open(const std::string& path);
  // What has been written to `path`'s stream so far ("" if never opened).
  std::string Content(const std::string& path) const;

  // Writes every file to its temporary, fsyncs it, then renames all into
  // place. Throws std::runtime_error (naming the file and errno text) if a
  // write fails; temporaries are removed and no final name is touched.
  void Commit();

 private:
  std::map<std::string, std::ostringstream> contents_;
};

// One file, same guarantees.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace posebudget
