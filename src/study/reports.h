// The CSV reports and the manifest of a run. Every report has a header row,
// units in column names (or a unit column where rows mix units), '.'
// decimals and full precision; the files of one run are written as a set,
// atomically (io/atomic_files.h).
#pragma once

#include <string>
#include <vector>

#include "io/atomic_files.h"
#include "io/csv.h"
#include "simulation/figure_uncertainty.h"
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

// The column names of a figure with its uncertainty: `name`, `name_u`,
// `name_ci_lo`, `name_ci_hi`.
void AddEstimateColumns(std::vector<std::string>* header, const std::string& name);
// The four cells of `e`. Without full precision the value and the interval
// are rounded to the decimal of the second significant digit of u (u itself
// to two significant digits), never finer than `resolution` (> 0: the value
// is known only to it, e.g. a histogram quantile; 0: exact). A u below
// `resolution` is not resolved by the statistics: its cells stay empty and
// "unresolved" is noted. Notes ("column:why") go to `flags`.
void WriteEstimate(CsvWriter& csv, const Estimate& e, double resolution,
                   const UncertaintySettings& settings, const std::string& column,
                   std::vector<std::string>* flags);
// The flags of a row as one cell ("a:why;b:why"), empty when none.
void WriteFlags(CsvWriter& csv, const std::vector<std::string>& flags);

// summary.csv, holes.csv, iterations.csv, calibration.csv for `statistics`.
void WriteSummaryCsv(const RunStatistics& statistics, std::ostream& out,
                     const UncertaintySettings& settings = {});
void WriteHolesCsv(const Study& study, const RunStatistics& statistics, std::ostream& out);
void WriteIterationsCsv(const RunStatistics& statistics, std::ostream& out);
void WriteCalibrationCsv(const RunStatistics& statistics, std::ostream& out,
                         const UncertaintySettings& settings = {});

// manifest.json: tool, commit, the resolved study and its hash, seed,
// samples, threads, wall time, rate, the statistics' methods, and `reports`.
// `sections`: further (key, JSON text) entries, e.g. "precision".
std::string ManifestJson(const Study& study, const RunSummary& run,
                         const std::vector<std::string>& reports, const RunStatistics* statistics,
                         const std::vector<std::pair<std::string, std::string>>& sections = {});

// The process's peak resident memory so far (MB), for the manifest.
double PeakMemoryMb();

// The default report folder: reports/<study name>/.
std::string DefaultReportDirectory(const Study& study);

// A study's report folder being written: every file goes to a temporary and
// the whole set is renamed into place by Commit(), after manifest.json.
class ReportWriter {
 public:
  // `directory` empty: reports/<study name>/. Creates the folder.
  ReportWriter(const Study& study, const std::string& directory);
  std::ostream& Open(const std::string& name);
  // summary.csv, holes.csv, iterations.csv and calibration.csv.
  void WriteRunReports(const RunStatistics& statistics);
  // A further manifest entry (key, JSON text), written by Commit.
  void AddManifestSection(const std::string& key, const std::string& json) {
    manifest_sections_.emplace_back(key, json);
  }
  // Writes manifest.json (listing every file, itself included) and commits.
  void Commit(const RunSummary& run, const RunStatistics* statistics);

  const std::string& directory() const { return directory_; }
  const std::vector<std::string>& names() const { return names_; }

 private:
  const Study& study_;
  std::string directory_;
  std::vector<std::string> names_;
  AtomicFileSet files_;
  std::vector<std::pair<std::string, std::string>> manifest_sections_;
};

// Creates `directory` (and parents); throws InputError if it cannot.
void EnsureDirectory(const std::string& directory);

}  // namespace posebudget
