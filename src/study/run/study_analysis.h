// A study made of several runs (budget, layouts, sweep), seen by the runner:
// one analysis of the whole study at a sample count, which says how to write
// its reports and gives the figures a precision target asks for. The runner
// (RunInRounds) runs the analysis once for a fixed study, or in rounds of
// growing sample counts until the study.precision targets are met, and
// writes the reports of the last round, convergence.csv and the manifest:
// one mechanism for every such study type.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "study/config/study.h"
#include "study/reports/reports.h"
#include "study/run/precision.h"
#include "study/run/run_options.h"
#include "study/run/variant_runs.h"

namespace posebudget {

struct StudyAnalysis {
  // What the functions below refer to (the analysis' results).
  std::shared_ptr<const void> state;
  // Writes the study type's files into the report folder (the usual run
  // reports included, when the type has a reference run).
  std::function<void(ReportWriter&)> write;
  // The run whose statistics the manifest describes (nullptr: none).
  const RunStatistics* manifest_statistics = nullptr;
  // The figure a target asks for in this study (see PrecisionTarget).
  std::function<TargetFigure(const PrecisionTarget&)> figure;
  // What convergence.csv follows when no target is set.
  std::vector<PrecisionTarget> headline;
  std::string summary;  // for the terminal
};

// Analyses the study at its `samples` (a copy of the study with the round's
// count), counting its runs in `progress`.
using StudyAnalyser = std::function<StudyAnalysis(const Study&, StudyProgress&)>;

// Which sample count the rounds grow, for a type whose precision figures
// rest on one run of the study rather than on all of them (allocation: its
// fresh verification run), so that a round after the first simulates that
// run alone. Left empty: study.samples, and a round simulates the whole
// study (StudyTypeEntry::samples).
struct RoundSamples {
  std::function<std::int64_t(const Study&)> get;
  std::function<void(Study*, std::int64_t)> set;
};

StudyOutcome RunInRounds(const Study& study, const StudyRunOptions& options,
                         const StudyAnalyser& analyse, const RoundSamples& samples = {});

// A panel target (PrecisionTarget::IsPanelFigure) over named runs: the
// widest interval among them.
TargetFigure PanelTargetFigure(
    const std::vector<std::pair<std::string, const RunStatistics*>>& runs,
    const PrecisionTarget& target, double confidence);

// An interval from its bounds: u = half the width / z (z of `confidence`).
Estimate EstimateFromInterval(double value, double ci_lo, double ci_hi, double confidence);

}  // namespace posebudget
