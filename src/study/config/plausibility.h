// Values that validation accepts but no cell has: a repeatability of 80 mm
// (80 um written as mm), a tracker constant of 0.015 um (15 um written as
// mm), a panel of 47 x 31 mm. One table lists, per key, the typical range
// of real cells and the unit slip that most likely produced a value outside
// it. They are warnings, not errors: a what-if study may go there on
// purpose; `--strict` makes them errors.
#pragma once

#include <string>
#include <vector>

#include "io/config_tree.h"
#include "simulation/cell_design.h"

namespace posebudget {

// A finding of validation that does not stop the study (an implausible
// value, holes the nominal cell cannot reach), at the value it is about.
struct StudyWarning {
  SourceMark mark;
  std::string key;  // key path: "errors.robot_repeatability.rp_mm"
  std::string message;
  // "file:line:column: <severity>: key: message" (severity "warning" or
  // "error", the latter under --strict).
  std::string Text(const std::string& severity) const;
};

// One row of the table. `path` is a key path of the study tree ("spec.
// position_mm"); a segment "*" matches any key. A distribution at the path
// has each of its parameters checked. Zero (off) is never implausible.
struct PlausibleRange {
  const char* path;
  double low, high;  // typical of real cells, inclusive
  const char* unit;
  const char* typical;  // what the range is typical of
  // The likely slip below `low` and above `high`: the value it gives when
  // multiplied by `factor` (0: no value to suggest), and what it is. An
  // empty `what` names no slip.
  struct Slip {
    double factor = 0.0;
    const char* what = "";
  };
  Slip below, above;
};
const std::vector<PlausibleRange>& PlausibleRanges();

// The warnings of the table on a study tree (pieces merged in), then of the
// workpiece's extent (`workpiece`: the key path's design, read from it).
std::vector<StudyWarning> PlausibilityWarnings(const ConfigNode& tree,
                                               const WorkpieceDesign& workpiece);

}  // namespace posebudget
