#include "study/layout_study.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "geometry/pose_math.h"
#include "geometry/rigid_fit.h"
#include "geometry/rigid_fit_covariance.h"
#include "io/number_format.h"
#include "metrology/tracker.h"
#include "statistics/paired_difference.h"
#include "study/reports.h"

namespace posebudget {
namespace {

bool Usable(const std::vector<ReferenceHole>& holes) {
  if (holes.size() < 3) return false;
  PointSet points(3, static_cast<Eigen::Index>(holes.size()));
  for (std::size_t i = 0; i < holes.size(); ++i)
    points.col(static_cast<Eigen::Index>(i)) = holes[i].position_mm;
  return FitRigid(points, points).report.ok();
}

// The study's metrics, per hole and sample: what paired differences need.
std::vector<HoleValue> MetricValues(const Study& study) {
  std::vector<HoleValue> values;
  for (const Metric m : study.layouts.metrics) values.push_back(CompensatedMetric(m));
  return values;
}

void OptionalCell(CsvWriter& csv, const std::optional<double>& v) {
  if (v) {
    csv.Number(*v);
  } else {
    csv.Empty();
  }
}

}  // namespace

std::int64_t LayoutSamples(const Study& study) {
  std::int64_t runs = 0;
  for (const LayoutVariant& layout : study.layouts.layouts) {
    const std::int64_t m = static_cast<std::int64_t>(layout.holes.size());
    runs +=
        1 + (study.layouts.leave_one_out ? m : 0) + (study.layouts.move_step_mm > 0 ? 4 * m : 0);
  }
  return runs * study.samples;
}

namespace {

// What the analysis leaves for writing and for the precision targets.
struct LayoutStudyResults {
  std::vector<LayoutRun> runs;
  // Differences to the baseline layout, [layout][metric].
  std::vector<std::vector<LayoutDifference>> differences;
  std::string layouts_csv, holes_csv, loo_csv, sensitivity_csv;
};

}  // namespace

StudyAnalysis AnalyseLayoutStudy(const Study& study, StudyProgress& progress) {
  const InverseKinematics ik = MakeInverseKinematics(study);
  const LayoutSettings& settings = study.layouts;
  const int holes = static_cast<int>(study.cell.workpiece.drill_holes.size());
  const std::size_t metrics = settings.metrics.size();
  const double lo_hi = settings.confidence;
  const int resamples = std::max(1, settings.bootstrap_resamples);
  const UncertaintySettings& unc = study.uncertainty;

  std::vector<LayoutRun> runs;
  for (const LayoutVariant& layout : settings.layouts) {
    runs.push_back(RunLayout(study, ik, layout.holes, LayoutRunValues(settings.metrics), progress));
  }

  std::ostringstream layouts_csv, holes_csv, loo_csv, sensitivity_csv;
  // Differences to the baseline layout, [layout][metric].
  std::vector<std::vector<LayoutDifference>> differences(runs.size());
  // layouts.csv
  {
    CsvWriter csv(layouts_csv);
    std::vector<std::string> header = {"layout", "reference_holes", "metric", "unit", "n"};
    for (const char* name : {"mean", "p95", "p99"}) AddEstimateColumns(&header, name);
    header.push_back("max");
    header.push_back("spec_limit");
    for (const char* name : {"conformance_pct", "holes_conformance_pct"})
      AddEstimateColumns(&header, name);
    for (const char* name : {"p95_diff", "mean_diff"}) {
      AddEstimateColumns(&header, name);
      header.push_back(std::string(name) + "_unpaired_ci_lo");
      header.push_back(std::string(name) + "_unpaired_ci_hi");
    }
    header.push_back("u_flags");
    csv.Header(header);
    for (std::size_t l = 0; l < runs.size(); ++l) {
      const RunStatistics& s = runs[l].result.statistics;
      const HoleCounts counts = s.PanelCounts();
      for (std::size_t m = 0; m < metrics; ++m) {
        const Metric metric = settings.metrics[m];
        const MetricStatistics& stat = s.Panel(Stage::kCompensated, metric);
        std::vector<std::string> flags;
        csv.Text(settings.layouts[l].name)
            .Integer(static_cast<std::int64_t>(settings.layouts[l].holes.size()));
        csv.Text(MetricName(metric)).Text(MetricUnit(metric)).Integer(stat.count());
        if (stat.count() == 0) {
          for (int k = 0; k < 3 * 4 + 1; ++k) csv.Empty();
        } else {
          // The panel figures with their batch-means uncertainty, as in
          // summary.csv.
          WritePanelMeanAndQuantiles(csv, s, metric, unc, &flags);
          csv.Number(stat.moments().Max());
        }
        OptionalCell(csv, stat.spec_limit());
        if (stat.ConformancePct()) {
          WriteEstimate(csv, PanelConformancePct(s, Stage::kCompensated, metric, unc.confidence),
                        0.0, unc, "conformance_pct", &flags);
        } else {
          csv.Empty().Empty().Empty().Empty();
        }
        if (counts.attempts > 0) {
          WriteEstimate(csv, HolesConformancePct(s, unc.confidence), 0.0, unc,
                        "holes_conformance_pct", &flags);
        } else {
          csv.Empty().Empty().Empty().Empty();
        }
        // Paired against the first layout: per (sample, hole) for the p95,
        // bootstrapped by whole samples (u: the replicates' sd); per-sample
        // panel means for the mean (u: the paired standard error).
        const LayoutDifference d =
            CompareLayouts(runs[0].result.values[m], runs[l].result.values[m], holes, resamples,
                           lo_hi, study.seed);
        const QuantileDifference& p95 = d.p95;
        differences[l].push_back(d);
        csv.Number(p95.estimate).Number(p95.standard_error).Number(p95.ci_lo).Number(p95.ci_hi);
        csv.Number(p95.unpaired_ci_lo).Number(p95.unpaired_ci_hi);
        const PairedComparison& c = d.mean;
        csv.Number(c.paired.estimate).Number(c.paired.standard_error);
        csv.Number(c.paired.ci_lo).Number(c.paired.ci_hi);
        csv.Number(c.unpaired.ci_lo).Number(c.unpaired.ci_hi);
        WriteFlags(csv, flags);
        csv.EndRow();
      }
    }
  }
  // layout_holes.csv
  {
    CsvWriter csv(holes_csv);
    WriteLayoutHolesHeader(csv, settings.metrics);
    for (std::size_t l = 0; l < runs.size(); ++l) {
      WriteLayoutHolesRows(csv, study, settings.layouts[l].name, settings.layouts[l].holes,
                           runs[l].result, settings.metrics);
    }
  }
  // leave_one_out.csv and sensitivity.csv: the effect on panel p95.
  CsvWriter loo(loo_csv), sens(sensitivity_csv);
  {
    std::vector<std::string> header = {"layout", "removed_hole", "metric", "unit", "usable"};
    AddEstimateColumns(&header, "p95");
    AddEstimateColumns(&header, "p95_change");
    header.push_back("u_flags");
    loo.Header(header);
  }
  {
    std::vector<std::string> header = {"layout",      "hole_id",     "direction",
                                       "direction_x", "direction_y", "direction_z",
                                       "metric",      "unit",        "step_mm"};
    AddEstimateColumns(&header, "p95_minus");
    AddEstimateColumns(&header, "p95_plus");
    AddEstimateColumns(&header, "dp95_dmove");
    for (const char* c : {"dp95_dmove_unit", "resolved", "u_flags"}) header.push_back(c);
    sens.Header(header);
  }
  const double z = NormalQuantile(0.5 + 0.5 * unc.confidence);
  for (std::size_t l = 0; l < runs.size(); ++l) {
    const LayoutVariant& layout = settings.layouts[l];
    for (std::size_t r = 0; settings.leave_one_out && r < layout.holes.size(); ++r) {
      std::vector<ReferenceHole> remaining = layout.holes;
      remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(r));
      if (!Usable(remaining)) {
        progress.AddToTotal(-study.samples);
        for (const Metric m : settings.metrics) {
          loo.Text(layout.name).Text(layout.holes[r].id).Text(MetricName(m)).Text(MetricUnit(m));
          loo.Text("false");
          for (int k = 0; k < 2 * 4 + 1; ++k) loo.Empty();
          loo.EndRow();
        }
        continue;
      }
      const LayoutRun run = RunLayout(study, ik, remaining, MetricValues(study), progress);
      for (std::size_t m = 0; m < metrics; ++m) {
        const Metric metric = settings.metrics[m];
        const QuantileDifference d = CompareLayouts(runs[l].result.values[m], run.result.values[m],
                                                    holes, resamples, lo_hi, study.seed)
                                         .p95;
        std::vector<std::string> flags;
        loo.Text(layout.name)
            .Text(layout.holes[r].id)
            .Text(MetricName(metric))
            .Text(MetricUnit(metric));
        loo.Text("true");
        if (run.result.statistics.Panel(Stage::kCompensated, metric).count() > 0) {
          WritePanelQuantile(loo, run.result.statistics, metric, kP95Index, unc, "p95", &flags);
        } else {
          loo.Empty().Empty().Empty().Empty();
        }
        // The change is paired with the full layout on the same samples:
        // its u is the sd of the bootstrap replicates over whole samples.
        loo.Number(d.estimate).Number(d.standard_error).Number(d.ci_lo).Number(d.ci_hi);
        WriteFlags(loo, flags);
        loo.EndRow();
      }
    }
    const double step = settings.move_step_mm;
    for (std::size_t r = 0; step > 0 && r < layout.holes.size(); ++r) {
      Vec3 directions[2];
      OrthonormalBasis(layout.holes[r].normal, &directions[0], &directions[1]);
      for (int d = 0; d < 2; ++d) {
        Estimate p95[2][8] = {};
        double resolution[2][8] = {};
        for (int sign = 0; sign < 2; ++sign) {
          std::vector<ReferenceHole> moved = layout.holes;
          moved[r].position_mm += (sign ? step : -step) * directions[d];
          const LayoutRun run = RunLayout(study, ik, moved, {}, progress);
          for (std::size_t m = 0; m < metrics && m < 8; ++m) {
            const Metric metric = settings.metrics[m];
            const MetricStatistics& s = run.result.statistics.Panel(Stage::kCompensated, metric);
            p95[sign][m] = PanelQuantile(run.result.statistics, Stage::kCompensated, metric,
                                         kP95Index, unc.confidence);
            resolution[sign][m] = s.histogram().ResolutionAt(p95[sign][m].value);
          }
        }
        for (std::size_t m = 0; m < metrics && m < 8; ++m) {
          const Metric metric = settings.metrics[m];
          std::vector<std::string> flags;
          sens.Text(layout.name).Text(layout.holes[r].id).Text(d == 0 ? "u" : "v");
          sens.Number(directions[d].x()).Number(directions[d].y()).Number(directions[d].z());
          sens.Text(MetricName(metric)).Text(MetricUnit(metric)).Number(step);
          // Histogram quantiles are exact to one bin each, printed to 1/100
          // of it. Their difference is resolved only when it exceeds the two
          // bins' error; below that the slope is reported as unresolved.
          WriteEstimate(sens, p95[0][m], resolution[0][m] / 100.0, unc, "p95_minus", &flags);
          WriteEstimate(sens, p95[1][m], resolution[1][m] / 100.0, unc, "p95_plus", &flags);
          const double change = p95[1][m].value - p95[0][m].value;
          const bool resolved = std::abs(change) > resolution[0][m] + resolution[1][m];
          if (resolved) {
            // The two runs share their samples (common random numbers), so
            // their p95 errors are positively correlated and the variance
            // of the difference is at most u-^2 + u+^2: a conservative u.
            Estimate slope;
            slope.value = change / (2 * step);
            if (p95[0][m].u && p95[1][m].u) {
              slope.u = std::hypot(*p95[0][m].u, *p95[1][m].u) / (2 * step);
              slope.ci_lo = slope.value - z * *slope.u;
              slope.ci_hi = slope.value + z * *slope.u;
            } else {
              slope.flag = "no_quantile_uncertainty";
            }
            WriteEstimate(sens, slope,
                          std::min(resolution[0][m], resolution[1][m]) / 100.0 / (2 * step), unc,
                          "dp95_dmove", &flags);
          } else {
            sens.Empty().Empty().Empty().Empty();
          }
          sens.Text(std::string(MetricUnit(metric)) + "/mm").Text(resolved ? "true" : "false");
          WriteFlags(sens, flags);
          sens.EndRow();
        }
      }
    }
  }

  const auto results = std::make_shared<LayoutStudyResults>();
  results->runs = std::move(runs);
  results->differences = std::move(differences);
  results->layouts_csv = layouts_csv.str();
  results->holes_csv = holes_csv.str();
  results->loo_csv = loo_csv.str();
  results->sensitivity_csv = sensitivity_csv.str();
  const LayoutStudyResults& r = *results;
  StudyAnalysis analysis;
  analysis.state = results;
  analysis.manifest_statistics = &r.runs[0].result.statistics;
  analysis.write = [&study, results](ReportWriter& writer) {
    writer.Open("layouts.csv") << results->layouts_csv;
    writer.Open("layout_holes.csv") << results->holes_csv;
    if (study.layouts.leave_one_out) writer.Open("leave_one_out.csv") << results->loo_csv;
    if (study.layouts.move_step_mm > 0) writer.Open("sensitivity.csv") << results->sensitivity_csv;
    // The usual reports are those of the baseline (first) layout.
    writer.WriteRunReports(results->runs[0].result.statistics);
  };
  // Precision: a panel figure of every layout, or the widest paired
  // difference to the first layout.
  analysis.figure = [&study, results](const PrecisionTarget& t) {
    const LayoutSettings& settings = study.layouts;
    if (t.IsPanelFigure()) {
      std::vector<std::pair<std::string, const RunStatistics*>> runs;
      for (std::size_t l = 0; l < results->runs.size(); ++l)
        runs.emplace_back("layout " + settings.layouts[l].name,
                          &results->runs[l].result.statistics);
      return PanelTargetFigure(runs, t, study.uncertainty.confidence);
    }
    const std::size_t m = static_cast<std::size_t>(
        std::find(settings.metrics.begin(), settings.metrics.end(), *t.metric) -
        settings.metrics.begin());
    std::vector<TargetFigure> figures;
    for (std::size_t l = 1; l < results->runs.size(); ++l) {
      const LayoutDifference& d = results->differences[l][m];
      // As layouts.csv reports it: u is the difference's standard error.
      const Estimate e = t.statistic == "p95_difference" ? DifferenceEstimate(d.p95)
                                                         : DifferenceEstimate(d.mean.paired);
      figures.push_back({e, "layout " + settings.layouts[l].name});
    }
    return WidestInterval(figures);
  };
  PrecisionTarget headline;
  headline.metric = settings.metrics.front();
  headline.statistic = r.runs.size() > 1 ? "p95_difference" : "p95";
  analysis.headline = {headline};
  // The terminal summary: each layout's p95 and its paired change.
  std::ostringstream summary;
  summary << progress.done() << " samples simulated (" << study.samples << " per run)\n";
  const Metric first = settings.metrics.front();
  summary << "panel p95 of " << MetricName(first) << " (" << MetricUnit(first)
          << "), paired difference to '" << settings.layouts[0].name << "':\n";
  for (std::size_t l = 0; l < r.runs.size(); ++l) {
    const MetricStatistics& s = r.runs[l].result.statistics.Panel(Stage::kCompensated, first);
    const QuantileDifference& d = r.differences[l][0].p95;
    summary << "  " << settings.layouts[l].name << ": "
            << (s.count() > 0 ? ShownStatistic(s.Quantile(0.95)) : "no hole drilled");
    if (l > 0) {
      summary << " (" << (d.estimate >= 0 ? "+" : "") << ShownStatistic(d.estimate) << " ["
              << ShownStatistic(d.ci_lo) << ", " << ShownStatistic(d.ci_hi) << "])";
    }
    summary << "\n";
  }
  analysis.summary = summary.str();
  return analysis;
}

}  // namespace posebudget
