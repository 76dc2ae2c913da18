// The HTML report of a report folder: one self-contained page (chart
// library, data and chart specs inlined) that opens offline from a file://
// URL. Built from the folder's file contents alone, so that `posebudget run`
// can build it from the set it is about to commit and `posebudget report`
// can rebuild it for an old folder.
#pragma once

#include <string>

#include "report/report_context.h"

namespace posebudget {

// The page for `files` (name -> content; manifest.json and the CSVs).
// `folder` names files in messages. Throws InputError for a folder that is
// not a report (no manifest.json), a CSV cut short or edited so that a
// needed column or number is wrong (naming file and line).
std::string BuildReportHtml(const ReportFiles& files, const std::string& folder);

// Reads manifest.json and every report it lists (report.html excepted),
// each at most kMaxInputFileBytes (io/input_limits.h). Throws InputError if
// `directory` is not a report folder or a listed file is missing,
// unreadable or larger.
ReportFiles ReadReportFolder(const std::string& directory);

// `posebudget report DIR`: reads the folder, builds the page and writes
// DIR/report.html atomically (nothing is written on error), into the folder
// the files were read from: if a run replaces the folder meanwhile, the
// page is not written (EnvironmentError) and never joins the new set.
// Returns its path.
std::string WriteReportHtml(const std::string& directory);

}  // namespace posebudget
