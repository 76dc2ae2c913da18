// Running variants of one study on common random numbers: a budget switches
// sources on and off or swaps their streams, a layout study changes the
// reference holes, a sweep changes a parameter. Every variant sees the same
// seed, so the same sample index means the same robot, tracker and fitting
// draws, and differences between variants are paired.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "simulation/monte_carlo.h"
#include "statistics/paired_difference.h"
#include "study/config/study.h"
#include "study/run/run_options.h"

namespace posebudget {

// What to simulate: a cell (the study's or a modified copy), its errors and
// the sources that are on.
struct Variant {
  const CellDesign* cell = nullptr;
  const ErrorModel* errors = nullptr;
  SourceMask sources = AllSourcesOn();
  CompensationSettings compensation;
  // Whether each hole's workpiece-frame error is computed (a HoleValue may
  // read it: LayoutRunValues does); the variant studies' runs
  // (RunStudyVariant: scenarios, sweep points, allocation) skip it.
  bool workpiece_frame_error = true;
};
Variant StudyVariant(const Study& study);

// A value per drill hole taken from each sample, e.g. a residual metric.
using HoleValue = std::function<double(const HoleOutcome&)>;
// The compensated (true) residual's `metric`; NaN when the hole was not
// drilled (unreachable, failed fit).
HoleValue CompensatedMetric(Metric metric);

struct VariantResult {
  RunSummary summary;
  RunStatistics statistics;
  // values[v][i * holes + h]: value v of hole h in sample i (NaN if the
  // sample's calibration failed).
  std::vector<std::vector<double>> values;
};

// Thrown when a run of a study was interrupted: the study stops there,
// whatever analysis would come next, and RunStudy reports the interrupt
// (nothing is written).
struct StudyInterrupted {
  std::int64_t samples_done = 0;
  std::int64_t samples_total = 0;
};

// Counts samples across the runs of a study, for one progress line and for
// stopping all of them at an interrupt: Finished() throws StudyInterrupted
// after an interrupted run.
class StudyProgress {
 public:
  StudyProgress(const StudyRunOptions& options, std::int64_t total)
      : options_(options), total_(total) {}
  RunControl Control();
  void Finished(const RunSummary& run);
  // For work between the runs (a bootstrap, a search): the interrupt flag
  // (may be null), and a throw of StudyInterrupted once it is set.
  const std::atomic<bool>* interrupt() const { return options_.interrupt; }
  void ThrowIfInterrupted();
  // Passes `what` to the options' phase report, if any.
  void Phase(const std::string& what) const {
    if (options_.phase) options_.phase(what);
  }
  std::int64_t done() const { return done_; }
  std::int64_t total() const { return total_; }
  void AddToTotal(std::int64_t more) { total_ += more; }
  void SetTotal(std::int64_t total) { total_ = total; }
  // All runs so far: samples, summed wall time, threads.
  RunSummary Total() const { return total_run_; }

 private:
  const StudyRunOptions& options_;
  std::int64_t total_;
  std::int64_t done_ = 0;
  bool interrupted_ = false;
  RunSummary total_run_;
};

// Runs `count` samples of `variant`; sample i uses address_of(i) (default:
// the study seed and sample i for every source). Collects the run's
// statistics and the requested per-hole values.
VariantResult RunVariant(const Study& study, const Variant& variant, const InverseKinematics& ik,
                         std::int64_t count, const std::vector<HoleValue>& values,
                         StudyProgress& progress,
                         const std::function<SampleAddress(std::int64_t)>& address_of = nullptr);

// 100 when the hole was drilled within every spec limit, else 0 (unreachable
// and failed holes count as not conforming, as in HoleCounts).
HoleValue ConformingPct(const SpecLimits& spec);
// Corrections made at the hole; NaN when it was not drilled.
HoleValue Corrections();

// A variant of the study as a plain Monte Carlo study: a copy of
// study.source with the study type's own section dropped, the study's
// samples and seed written in (every variant runs on the same samples),
// `edit` applied, and read again by ReadStudy, so it passes the whole
// validation. Throws ConfigError / InputError as ReadStudy does.
Study ReadVariantStudy(const Study& study, const std::function<void(StudyTree*)>& edit);
// Runs such a variant study on its own cell and settings (its seed: common
// random numbers with every other variant of the same seed).
// Its runs skip the workpiece-frame error: no value of theirs reads it.
VariantResult RunStudyVariant(const Study& variant, std::int64_t count,
                              const std::vector<HoleValue>& values, StudyProgress& progress);

// Paired difference of the per-sample panel means (SampleMeans) of y and x:
// the samples are independent, the holes of one sample are not, so the
// sample is the unit of the normal interval. Samples where either is
// missing are left out.
PairedComparison PairedMeanDifference(const std::vector<double>& x, const std::vector<double>& y,
                                      int holes, double confidence);

// The mean of the per-sample panel means (SampleMeans) and its standard
// error, the sample the unit of independence, from exact moments (the
// same for any order of the samples). Samples without a value are left
// out; NaN when a mean is beyond the exact range.
struct MeanInterval {
  double mean = 0.0;
  double standard_error = 0.0;
  std::int64_t samples = 0;
};
MeanInterval SampleMeanInterval(const std::vector<double>& values, int holes);

// Per-sample panel means of a values array: the mean over the holes of
// sample i (NaN-free holes only); NaN when none.
std::vector<double> SampleMeans(const std::vector<double>& values, int holes);

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

}  // namespace posebudget
