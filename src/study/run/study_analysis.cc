#include "study/run/study_analysis.h"

#include <cmath>

namespace posebudget {

TargetFigure PanelTargetFigure(
    const std::vector<std::pair<std::string, const RunStatistics*>>& runs,
    const PrecisionTarget& target, double confidence) {
  std::vector<TargetFigure> figures;
  for (const auto& [name, statistics] : runs)
    figures.push_back({EvaluateTarget(*statistics, target, confidence), name});
  return WidestInterval(figures);
}

Estimate EstimateFromInterval(double value, double ci_lo, double ci_hi, double confidence) {
  Estimate e;
  e.value = value;
  if (!std::isfinite(ci_lo) || !std::isfinite(ci_hi)) {
    e.flag = "no_interval";
    return e;
  }
  e.ci_lo = ci_lo;
  e.ci_hi = ci_hi;
  e.u = (ci_hi - ci_lo) / (2.0 * NormalQuantile(0.5 + 0.5 * confidence));
  return e;
}

StudyOutcome RunInRounds(const Study& study, const StudyRunOptions& options,
                         const StudyAnalyser& analyse, const RoundSamples& samples) {
  const StudyTypeEntry& type = StudyTypeOf(study.type);
  const auto round_samples = [&](const Study& s) { return samples.get ? samples.get(s) : s.samples; };
  StudyProgress progress(options, type.samples(study));
  // The study at the round's sample count; the last one's analysis is
  // written (its reports refer to it).
  std::unique_ptr<Study> round = std::make_unique<Study>(study);
  StudyAnalysis analysis = analyse(*round, progress);
  PrecisionRounds rounds(study.precision, analysis.headline, round_samples(study));
  for (;;) {
    std::vector<TargetFigure> figures;
    for (const PrecisionTarget& target : rounds.record().figures())
      figures.push_back(analysis.figure(target));
    const std::int64_t next = rounds.AfterRound(round_samples(*round), figures);
    if (next == 0) break;
    round = std::make_unique<Study>(study);
    if (samples.set) {
      samples.set(round.get(), next);
    } else {
      round->samples = next;
    }
    progress.SetTotal(progress.done() + (samples.set ? next : type.samples(*round)));
    analysis = analyse(*round, progress);
  }
  StudyOutcome outcome;
  outcome.samples_done = progress.done();
  outcome.samples_total = progress.total();
  ReportWriter writer(*round, options.output_directory, options.write_html);
  analysis.write(writer);
  rounds.record().WriteConvergenceCsv(writer.Open("convergence.csv"),
                                      study.uncertainty.full_precision);
  writer.AddManifestSection("precision", rounds.ManifestJson());
  writer.Commit(progress.Total(), analysis.manifest_statistics);
  outcome.directory = writer.directory();
  outcome.reports = writer.names();
  outcome.warnings = writer.warnings();
  outcome.summary = analysis.summary + rounds.record().Summary();
  return outcome;
}

}  // namespace posebudget
