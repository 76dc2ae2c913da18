// The CSV reports and the manifest of a run. Every report has a header row,
// units in column names (or a unit column where rows mix units), '.'
// decimals and full precision; the files of one run are written as a set,
// atomically (io/atomic_files.h).
#pragma once

#include <string>
#include <vector>

#include "io/atomic_files.h"
#include "io/csv.h"
#include "simulation/monte_carlo.h"
#include "study/study.h"

namespace posebudget {

// The quantiles every summary reports, and their column names.
struct QuantileColumn {
  double p;
  const char* name;
};
extern const std::vector<QuantileColumn> kSummaryQuantiles;  // p50, p95, p99, p9973

// A quantile of `s`, to the resolution its histogram supports.
void WriteQuantile(CsvWriter& csv, const MetricStatistics& s, double p);
// n, mean, std, the summary quantiles, max of `s` (empty cells when n = 0).
void WriteStatisticColumns(CsvWriter& csv, const MetricStatistics& s);

// summary.csv, holes.csv, iterations.csv, calibration.csv for `statistics`.
void WriteSummaryCsv(const RunStatistics& statistics, std::ostream& out);
void WriteHolesCsv(const Study& study, const RunStatistics& statistics, std::ostream& out);
void WriteIterationsCsv(const RunStatistics& statistics, std::ostream& out);
void WriteCalibrationCsv(const RunStatistics& statistics, std::ostream& out);

// manifest.json: tool, commit, the resolved study and its hash, seed,
// samples, threads, wall time, rate, the statistics' methods, and `reports`.
std::string ManifestJson(const Study& study, const RunSummary& run,
                         const std::vector<std::string>& reports, const RunStatistics* statistics);

// The process's peak resident memory so far (MB), for the manifest.
double PeakMemoryMb();

// The default report folder: reports/<study name>/.
std::string DefaultReportDirectory(const Study& study);

// A study's report folder being written: every file goes to a temporary and
// the whole set is renamed into place by Commit(), after manifest.json.
class ReportWriter {
 public:
  // `directory` empty: reports/<study name>/. Creates the folder.
  // `write_html`: Commit() also writes report.html (report/report_page.h),
  // built from the staged files, as part of the same set.
  ReportWriter(const Study& study, const std::string& directory, bool write_html = true);
  std::ostream& Open(const std::string& name);
  // summary.csv, holes.csv, iterations.csv, calibration.csv and histograms.csv.
  void WriteRunReports(const RunStatistics& statistics);
  // Writes manifest.json (listing every file, itself included), then
  // report.html unless disabled, and commits.
  void Commit(const RunSummary& run, const RunStatistics* statistics);

  const std::string& directory() const { return directory_; }
  const std::vector<std::string>& names() const { return names_; }

 private:
  const Study& study_;
  std::string directory_;
  std::vector<std::string> names_;
  AtomicFileSet files_;
  bool write_html_ = true;  // the HTML report hook
};

// Creates `directory` (and parents); throws InputError if it cannot.
void EnsureDirectory(const std::string& directory);

}  // namespace posebudget
