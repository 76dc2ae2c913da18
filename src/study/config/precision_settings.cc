#include "study/config/precision_settings.h"

#include <algorithm>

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

bool PrecisionTarget::IsPanelFigure() const {
  return std::find(kStatistics.begin(), kStatistics.end(), statistic) != kStatistics.end();
}

std::string PrecisionTarget::Label() const {
  if (statistic == "allocated_value") return statistic;
  if (!metric) return (statistic == "conformance_pct" ? "holes " : "") + statistic;
  if (!IsPanelFigure()) return std::string(MetricName(*metric)) + " " + statistic;
  return std::string(MetricName(*metric)) + " " + StageName(stage) + " " + statistic;
}

std::string PrecisionTarget::Unit() const {
  if (statistic == "conformance_pct") return "pct";
  if (statistic == "total_index" || statistic == "first_order_index") return "1";
  if (statistic == "allocated_value") return "parameter";
  return MetricUnit(*metric);
}

PrecisionSettings ReadPrecision(const ConfigReader& p, const StudyTypeEntry& study_type,
                                std::int64_t samples, bool rotation_limit) {
  std::vector<std::string> statistics = kStatistics;
  // The figures of several runs that the study type can follow besides the
  // panel statistics.
  statistics.insert(statistics.end(), study_type.precision_statistics.begin(),
                    study_type.precision_statistics.end());

  PrecisionSettings settings;
  settings.max_samples = p.Integer("max_samples", IntegerAtLeast(1));
  if (settings.max_samples < samples) {
    p.Fail("max_samples", "must be at least study.samples (" + std::to_string(samples) +
                              "), the first chunk of the run");
  }
  if (p.SequenceSize("targets") == 0) p.Fail("targets", "expected at least one target");
  p.ForEachMap("targets", [&](const ConfigReader& t, int) {
    PrecisionTarget target;
    target.mark = t.node().mark;
    target.path = t.path();
    target.statistic = t.Choice("statistic", statistics);
    const bool panel = target.IsPanelFigure();
    const bool index = target.statistic == "total_index" || target.statistic == "first_order_index";
    // A panel figure names a metric or 'holes'; a budget index may leave
    // it out (every budget metric); a difference needs one (its unit); an
    // allocation has none.
    if (target.statistic == "allocated_value") {
      if (t.Has("metric")) t.Fail("metric", "allocated_value is of the sweep's target; no metric");
    } else if (!index || t.Has("metric")) {
      std::vector<std::string> metrics = MetricChoices();
      if (!panel) metrics.erase(metrics.begin());  // no 'holes'
      const std::string metric = t.Choice("metric", metrics);
      for (int m = 0; m < kMetricCount; ++m)
        if (metric == MetricName(static_cast<Metric>(m))) target.metric = static_cast<Metric>(m);
    }
    if (panel && target.metric) {
      const std::vector<std::string> stages = StageChoices();
      const std::string stage = t.Choice("stage", stages, "compensated");
      for (int s = 0; s < kStageCount; ++s)
        if (stage == StageName(static_cast<Stage>(s))) target.stage = static_cast<Stage>(s);
    } else if (t.Has("stage")) {
      t.Fail("stage", panel
                          ? "the all-limits conformance ('holes') is of the compensated stage only"
                          : target.statistic + " is of the compensated stage only");
    }
    if (panel && !target.metric && target.statistic != "conformance_pct") {
      t.Fail("statistic", "metric 'holes' has only the statistic conformance_pct");
    }
    if (target.metric && target.statistic == "conformance_pct" &&
        *target.metric == Metric::kRotation && !rotation_limit) {
      t.Fail("statistic", std::string("metric ") + MetricName(*target.metric) +
                              " has no spec limit, so no conformance (set spec.rotation_deg)");
    }
    // The tolerance names its unit: % points for a conformance, none for an
    // index or an allocation (the swept parameter's unit), mm or deg for a
    // position or angle figure.
    const std::string unit_key = target.statistic == "conformance_pct" || index || !target.metric
                                     ? "tolerance"
                                 : MetricIsAngle(*target.metric) ? "tolerance_deg"
                                                                 : "tolerance_mm";
    const std::string unit_name = target.statistic == "conformance_pct" ? "in % points"
                                  : index                               ? "an index, no unit"
                                  : !target.metric ? "in the swept parameter's unit"
                                                   : "in the metric's unit";
    for (const char* key : {"tolerance", "tolerance_mm", "tolerance_deg"}) {
      if (key != unit_key && t.Has(key)) {
        t.Fail(key, "this target's tolerance is '" + unit_key + "' (" + unit_name + ")");
      }
    }
    target.tolerance = t.Number(unit_key, GreaterThan(0));
    settings.targets.push_back(target);
  });
  return settings;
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

}  // namespace posebudget
