#include "study/precision.h"

#include <algorithm>
#include <sstream>

#include "io/csv.h"
#include "io/json_writer.h"
#include "io/number_format.h"

namespace posebudget {
namespace {

const std::vector<std::string> kStatistics = {"mean", "p50",   "p95",
                                              "p99",  "p9973", "conformance_pct"};

std::vector<std::string> MetricChoices() {
  std::vector<std::string> choices = {"holes"};
  for (int m = 0; m < kMetricCount; ++m) choices.push_back(MetricName(static_cast<Metric>(m)));
  return choices;
}

std::vector<std::string> StageChoices() {
  std::vector<std::string> choices;
  for (int s = 0; s < kStageCount; ++s) choices.push_back(StageName(static_cast<Stage>(s)));
  return choices;
}

}  // namespace

std::string PrecisionTarget::Label() const {
  if (!metric) return "holes " + statistic;
  return std::string(MetricName(*metric)) + " " + StageName(stage) + " " + statistic;
}

std::string PrecisionTarget::Unit() const {
  if (statistic == "conformance_pct") return "pct";
  return MetricUnit(*metric);
}

PrecisionSettings ReadPrecision(const ConfigReader& p, std::int64_t samples, bool rotation_limit) {
  PrecisionSettings settings;
  settings.max_samples = p.Integer("max_samples", IntegerAtLeast(1));
  if (settings.max_samples < samples) {
    p.Fail("max_samples", "must be at least study.samples (" + std::to_string(samples) +
                              "), the first chunk of the run");
  }
  if (p.SequenceSize("targets") == 0) p.Fail("targets", "expected at least one target");
  p.ForEachMap("targets", [&](const ConfigReader& t, int) {
    PrecisionTarget target;
    const std::vector<std::string> metrics = MetricChoices();
    const std::string metric = t.Choice("metric", metrics);
    if (metric != "holes") {
      for (int m = 0; m < kMetricCount; ++m)
        if (metric == MetricName(static_cast<Metric>(m))) target.metric = static_cast<Metric>(m);
      const std::vector<std::string> stages = StageChoices();
      const std::string stage = t.Choice("stage", stages, "compensated");
      for (int s = 0; s < kStageCount; ++s)
        if (stage == StageName(static_cast<Stage>(s))) target.stage = static_cast<Stage>(s);
    } else if (t.Has("stage")) {
      t.Fail("stage", "the all-limits conformance ('holes') is of the compensated stage only");
    }
    target.statistic = t.Choice("statistic", kStatistics);
    if (!target.metric && target.statistic != "conformance_pct") {
      t.Fail("statistic", "metric 'holes' has only the statistic conformance_pct");
    }
    if (target.metric && target.statistic == "conformance_pct" &&
        *target.metric == Metric::kRotation && !rotation_limit) {
      t.Fail("statistic", std::string("metric ") + MetricName(*target.metric) +
                              " has no spec limit, so no conformance (set spec.rotation_deg)");
    }
    // The tolerance names its unit: % points for a conformance, mm or deg
    // for a position or angle figure.
    const std::string unit_key = target.statistic == "conformance_pct" ? "tolerance"
                                 : MetricIsAngle(*target.metric)       ? "tolerance_deg"
                                                                       : "tolerance_mm";
    for (const char* key : {"tolerance", "tolerance_mm", "tolerance_deg"}) {
      if (key != unit_key && t.Has(key)) {
        t.Fail(key, "this target's tolerance is '" + unit_key + "' (" +
                        (unit_key == "tolerance" ? "in % points" : "in the metric's unit") + ")");
      }
    }
    target.tolerance = t.Number(unit_key, GreaterThan(0));
    settings.targets.push_back(target);
  });
  return settings;
}

Estimate EvaluateTarget(const RunStatistics& s, const PrecisionTarget& target, double confidence) {
  if (!target.metric) return HolesConformancePct(s, confidence);
  if (target.statistic == "mean") return PanelMean(s, target.stage, *target.metric, confidence);
  if (target.statistic == "conformance_pct") {
    return PanelConformancePct(s, target.stage, *target.metric, confidence);
  }
  const std::size_t q = target.statistic == "p50"   ? 0
                        : target.statistic == "p95" ? 1
                        : target.statistic == "p99" ? 2
                                                    : 3;
  return PanelQuantile(s, target.stage, *target.metric, q, confidence);
}

std::vector<PrecisionTarget> HeadlineFigures() {
  std::vector<PrecisionTarget> figures(1);  // holes conformance_pct
  for (const Metric m : {Metric::kPositionInplane, Metric::kPositionNormal, Metric::kNormality}) {
    PrecisionTarget f;
    f.metric = m;
    f.statistic = "p95";
    figures.push_back(f);
  }
  return figures;
}

PrecisionRun::PrecisionRun(const PrecisionSettings& settings, std::int64_t samples,
                           double confidence)
    : settings_(settings),
      figures_(settings.enabled() ? settings.targets : HeadlineFigures()),
      samples_(samples),
      block_size_((samples + kFixedBatches - 1) / kFixedBatches),
      confidence_(confidence),
      met_(figures_.size(), false) {}

std::int64_t PrecisionRun::samples_limit() const {
  return adaptive() ? settings_.max_samples : samples_;
}

BlockSchedule PrecisionRun::Schedule() {
  if (!adaptive()) return FixedBlocks(samples_);
  return [this](std::int64_t begin) -> std::int64_t {
    if (stop_ || begin >= settings_.max_samples) return begin;
    return std::min(begin + block_size_, settings_.max_samples);
  };
}

void PrecisionRun::AfterBlock(const RunStatistics& total, std::int64_t end) {
  ++blocks_;
  samples_done_ = end;
  bool all = true;
  for (std::size_t f = 0; f < figures_.size(); ++f) {
    const Estimate e = EvaluateTarget(total, figures_[f], confidence_);
    rows_.push_back(Row{end, f, e});
    const std::optional<double> half = e.HalfWidth();
    met_[f] = adaptive() && half && *half <= figures_[f].tolerance;
    all = all && met_[f];
  }
  // The first chunk (32 blocks) always runs: batch means need their
  // batches before a stopping decision means anything.
  if (adaptive() && blocks_ >= kFixedBatches && all) stop_ = true;
}

bool PrecisionRun::all_met() const {
  return std::all_of(met_.begin(), met_.end(), [](bool m) { return m; });
}

std::vector<std::string> PrecisionRun::UnmetTargets() const {
  std::vector<std::string> unmet;
  for (std::size_t f = 0; f < figures_.size(); ++f)
    if (!met_[f]) unmet.push_back(figures_[f].Label());
  return unmet;
}

void PrecisionRun::WriteConvergenceCsv(std::ostream& out) const {
  CsvWriter csv(out);
  csv.Header({"samples", "figure", "unit", "estimate", "u", "ci_half_width", "tolerance", "met",
              "u_flag"});
  for (const Row& row : rows_) {
    const PrecisionTarget& f = figures_[row.figure];
    csv.Integer(row.samples).Text(f.Label()).Text(f.Unit()).Number(row.estimate.value);
    if (row.estimate.u) {
      csv.Number(*row.estimate.u).Number(*row.estimate.HalfWidth());
    } else {
      csv.Empty().Empty();
    }
    if (adaptive()) {
      const std::optional<double> half = row.estimate.HalfWidth();
      csv.Number(f.tolerance).Text(half && *half <= f.tolerance ? "true" : "false");
    } else {
      csv.Empty().Empty();
    }
    csv.Text(row.estimate.flag).EndRow();
  }
}

std::string PrecisionRun::ManifestJson() const {
  JsonWriter json;
  json.BeginObject();
  json.Boolean("adaptive", adaptive());
  json.Integer("block_samples", adaptive() ? block_size_ : 0);
  json.Integer("blocks", blocks_).Integer("samples", samples_done_);
  if (adaptive()) {
    json.Integer("max_samples", settings_.max_samples);
    json.Boolean("all_targets_met", all_met());
    json.String("stopped_by", all_met() ? "targets_met" : "max_samples");
  }
  json.BeginArray("targets");
  for (std::size_t f = 0; f < figures_.size() && adaptive(); ++f) {
    const Estimate e =
        rows_.empty() ? Estimate{} : rows_[rows_.size() - figures_.size() + f].estimate;
    json.BeginObject();
    json.String("figure", figures_[f].Label()).String("unit", figures_[f].Unit());
    json.Number("tolerance", figures_[f].tolerance).Number("estimate", e.value);
    if (e.HalfWidth()) json.Number("ci_half_width", *e.HalfWidth());
    json.Boolean("met", met_[f]);
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
  return json.str();
}

std::string PrecisionRun::Summary() const {
  if (!adaptive()) return "";
  std::ostringstream out;
  if (all_met()) {
    out << "precision: every target met after " << samples_done_ << " samples\n";
  } else {
    out << "precision: max_samples (" << settings_.max_samples << ") reached; not met:";
    for (const std::string& t : UnmetTargets()) out << " " << t << ";";
    out << "\n";
  }
  return out.str();
}

}  // namespace posebudget
