#include "study/types/monte_carlo.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "io/number_format.h"
#include "simulation/figure_uncertainty.h"
#include "simulation/monte_carlo.h"
#include "study/reports/reports.h"
#include "study/run/precision.h"

namespace posebudget {
namespace {

// "0.1735 ± 0.0039": the estimate to the digits its u justifies (two
// significant digits of u), as the page shows it; without a u, four
// significant digits and why there is none.
std::string WithU(const Estimate& e, const std::string& unit) {
  const std::string suffix = unit.empty() ? "" : " " + unit;
  if (!e.u || !(*e.u > 0)) {
    const std::string value = unit == "%" ? FormatFixed(e.value, 2) : ShownStatistic(e.value);
    return value + suffix + (e.flag.empty() ? "" : " (no u: " + e.flag + ")");
  }
  const int decimals = std::clamp(1 - static_cast<int>(std::floor(std::log10(*e.u))), 0, 8);
  return FormatFixed(e.value, decimals) + " ± " + FormatFixed(*e.u, decimals) + suffix;
}

std::string PanelSummary(const RunStatistics& s, double confidence) {
  std::ostringstream out;
  const HoleCounts total = s.PanelCounts();
  out << "compensated (true) residual over " << total.drilled << " drilled holes (± u; p99 and max"
      << " without, " << FormatFixed(100 * confidence, 0) << " % intervals in summary.csv):\n";
  for (const Metric m : {Metric::kPositionInplane, Metric::kPositionNormal, Metric::kNormality}) {
    const MetricStatistics& stat = s.Panel(Stage::kCompensated, m);
    if (stat.count() == 0) continue;
    out << "  " << MetricName(m) << ": p95 "
        << WithU(PanelQuantile(s, Stage::kCompensated, m, kP95Index, confidence), MetricUnit(m))
        << ", p99 " << ShownStatistic(stat.Quantile(0.99)) << ", max " << ShownStatistic(stat.moments().Max());
    if (stat.ConformancePct()) {
      out << ", within " << FormatNumber(*stat.spec_limit()) << " " << MetricUnit(m) << ": "
          << WithU(PanelConformancePct(s, Stage::kCompensated, m, confidence), "%");
    }
    out << "\n";
  }
  if (total.attempts > 0) {
    out << "holes within every spec limit: " << WithU(HolesConformancePct(s, confidence), "%");
    if (total.unreachable > 0) out << " (" << total.unreachable << " unreachable)";
    out << "\n";
  }
  if (s.calibration_failures() > 0) {
    out << "calibration failed in " << s.calibration_failures() << " samples\n";
  }
  return out.str();
}

}  // namespace

std::int64_t MonteCarloSamples(const Study& study) {
  return study.precision.enabled() ? study.precision.max_samples : study.samples;
}

StudyOutcome RunMonteCarloStudy(const Study& study, const StudyRunOptions& options) {
  const InverseKinematics ik = MakeInverseKinematics(study);
  SimulationInputs inputs;
  inputs.cell = &study.cell;
  inputs.errors = &study.errors;
  inputs.ik = &ik;
  inputs.sources = study.sources;
  inputs.compensation = study.compensation;
  inputs.workpiece_frame_error = false;  // no report of this study reads it
  const std::int64_t limit =
      study.precision.enabled() ? study.precision.max_samples : study.samples;
  RunControl control;
  control.threads = options.threads;
  control.interrupt = options.interrupt;
  if (options.progress) {
    control.progress = [&](std::int64_t done) { options.progress(done, limit); };
  }
  // Fixed or to a precision, the run goes block by block (batch means);
  // the record of each block boundary gives convergence.csv.
  PrecisionRun precision(study.precision, study.samples, study.uncertainty.confidence);
  const int holes = static_cast<int>(study.cell.workpiece.drill_holes.size());
  const int max_corrections = study.compensation.max_corrections;
  MonteCarloResult result{{}, RunStatistics(holes, study.spec, study.resolution, max_corrections)};
  const std::uint64_t seed = study.seed;
  result.summary = RunStatisticsInBlocks(
      inputs, precision.Schedule(),
      [seed](std::int64_t i) { return SampleAddress::ForSample(seed, i); },
      [&](int) {
        return std::make_unique<StatisticsSink>(holes, study.spec, study.resolution,
                                                max_corrections);
      },
      control, &result.statistics,
      [&](std::int64_t end) { precision.AfterBlock(result.statistics, end); });
  StudyOutcome outcome;
  outcome.samples_done = result.summary.samples_done;
  outcome.samples_total = precision.adaptive() ? result.summary.samples_done : study.samples;
  outcome.interrupted = result.summary.interrupted;
  if (outcome.interrupted) return outcome;
  ReportWriter writer(study, options.output_directory, options.write_html);
  writer.WriteRunReports(result.statistics);
  precision.record().WriteConvergenceCsv(writer.Open("convergence.csv"),
                                         study.uncertainty.full_precision);
  writer.AddManifestSection("precision", precision.ManifestJson());
  writer.Commit(result.summary, &result.statistics);
  outcome.directory = writer.directory();
  outcome.reports = writer.names();
  outcome.warnings = writer.warnings();
  std::ostringstream summary;
  summary << result.summary.samples_done << " samples in "
          << FormatFixed(result.summary.wall_seconds, 2) << " s ("
          << FormatFixed(result.summary.samples_done / result.summary.wall_seconds, 0)
          << " samples/s, " << result.summary.threads
          << (result.summary.threads == 1 ? " thread)\n" : " threads)\n")
          << PanelSummary(result.statistics, study.uncertainty.confidence) << precision.record().Summary();
  outcome.summary = summary.str();
  return outcome;
}

}  // namespace posebudget
