#include "study/layout_study.h"

#include <cmath>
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

bool On(const Study& study, ErrorSource s) { return study.sources[static_cast<int>(s)]; }

// The study's metrics, per hole and sample: what paired differences need.
std::vector<HoleValue> MetricValues(const Study& study) {
  std::vector<HoleValue> values;
  for (const Metric m : study.layouts.metrics) values.push_back(CompensatedMetric(m));
  return values;
}

// What each layout's own run collects: the metrics, then the
// workpiece-frame error at each hole (3-D and in-plane) for the closed-form
// comparison.
std::vector<HoleValue> LayoutValues(const Study& study) {
  std::vector<HoleValue> values = MetricValues(study);
  values.push_back([](const HoleOutcome& h) { return h.workpiece_frame_error.position_3d_mm; });
  values.push_back(
      [](const HoleOutcome& h) { return h.workpiece_frame_error.position_inplane_mm; });
  return values;
}

double RootMeanSquare(const std::vector<double>& values, int holes, int hole) {
  double sum = 0.0;
  std::int64_t n = 0;
  for (std::size_t i = static_cast<std::size_t>(hole); i < values.size();
       i += static_cast<std::size_t>(holes)) {
    if (std::isnan(values[i])) continue;
    sum += values[i] * values[i];
    ++n;
  }
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

struct LayoutRun {
  CellDesign cell;
  VariantResult result;
};

LayoutRun RunLayout(const Study& study, const InverseKinematics& ik,
                    const std::vector<ReferenceHole>& holes, const std::vector<HoleValue>& values,
                    StudyProgress& progress) {
  CellDesign cell = study.cell;
  cell.workpiece.reference_holes = holes;
  Variant variant = StudyVariant(study);
  variant.cell = &cell;
  VariantResult result = RunVariant(study, variant, ik, study.samples, values, progress);
  return LayoutRun{std::move(cell), std::move(result)};
}

void OptionalCell(CsvWriter& csv, const std::optional<double>& v) {
  if (v) {
    csv.Number(*v);
  } else {
    csv.Empty();
  }
}

}  // namespace

std::vector<Mat3> PredictedWorkpieceFrameCovariance(const Study& study,
                                                    const std::vector<ReferenceHole>& layout) {
  const Mat3 r = study.cell.w_T_o.linear();
  const double ref_sd = On(study, ErrorSource::kReferenceHoles)
                            ? study.errors.reference_hole_mm.ComponentStandardDeviation(2)
                            : 0.0;
  const double adapter_sd = On(study, ErrorSource::kFitting)
                                ? study.errors.hole_adapter_mm.ComponentStandardDeviation(3)
                                : 0.0;
  const TrackerStation& station =
      study.cell.stations[static_cast<std::size_t>(study.cell.plan.workpiece_station)];
  const Tracker tracker(station.w_T_l,
                        On(study, ErrorSource::kTracker) ? study.errors.tracker : TrackerNoise{});
  PointSet design(3, static_cast<Eigen::Index>(layout.size()));
  std::vector<Mat3> point_covariances;
  for (std::size_t i = 0; i < layout.size(); ++i) {
    design.col(static_cast<Eigen::Index>(i)) = layout[i].position_mm;
    const Vec3 n = r * layout[i].normal;
    point_covariances.push_back(ref_sd * ref_sd * (Mat3::Identity() - n * n.transpose()) +
                                adapter_sd * adapter_sd * Mat3::Identity() +
                                tracker.WorldCovariance(study.cell.w_T_o * layout[i].position_mm));
  }
  std::vector<Mat3> covariances;
  for (const DrillHole& hole : study.cell.workpiece.drill_holes) {
    covariances.push_back(
        RigidFitPointCovariance(design, r, point_covariances, hole.o_T_h.translation()));
  }
  return covariances;
}

std::int64_t LayoutSamples(const Study& study) {
  std::int64_t runs = 0;
  for (const LayoutVariant& layout : study.layouts.layouts) {
    const std::int64_t m = static_cast<std::int64_t>(layout.holes.size());
    runs +=
        1 + (study.layouts.leave_one_out ? m : 0) + (study.layouts.move_step_mm > 0 ? 4 * m : 0);
  }
  return runs * study.samples;
}

StudyOutcome RunLayoutStudy(const Study& study, const StudyRunOptions& options) {
  const InverseKinematics ik = MakeInverseKinematics(study);
  const LayoutSettings& settings = study.layouts;
  StudyProgress progress(options, LayoutSamples(study));
  const int holes = static_cast<int>(study.cell.workpiece.drill_holes.size());
  const std::size_t metrics = settings.metrics.size();
  const double lo_hi = settings.confidence;
  const int resamples = std::max(1, settings.bootstrap_resamples);

  std::vector<LayoutRun> runs;
  for (const LayoutVariant& layout : settings.layouts) {
    runs.push_back(RunLayout(study, ik, layout.holes, LayoutValues(study), progress));
  }

  StudyOutcome outcome;
  if (progress.interrupted()) {
    outcome.interrupted = true;
    outcome.samples_done = progress.done();
    outcome.samples_total = progress.total();
    return outcome;
  }

  std::ostringstream layouts_csv, holes_csv, loo_csv, sensitivity_csv;
  // p95 differences to the baseline layout, [layout][metric].
  std::vector<std::vector<QuantileDifference>> p95_differences(runs.size());
  // layouts.csv
  {
    CsvWriter csv(layouts_csv);
    csv.Header({"layout",
                "reference_holes",
                "metric",
                "unit",
                "n",
                "mean",
                "p95",
                "p99",
                "max",
                "spec_limit",
                "conformance_pct",
                "holes_conformance_pct",
                "p95_diff",
                "p95_diff_ci_lo",
                "p95_diff_ci_hi",
                "p95_diff_unpaired_ci_lo",
                "p95_diff_unpaired_ci_hi",
                "mean_diff",
                "mean_diff_ci_lo",
                "mean_diff_ci_hi",
                "mean_diff_unpaired_ci_lo",
                "mean_diff_unpaired_ci_hi"});
    for (std::size_t l = 0; l < runs.size(); ++l) {
      const RunStatistics& s = runs[l].result.statistics;
      const HoleCounts counts = s.PanelCounts();
      for (std::size_t m = 0; m < metrics; ++m) {
        const Metric metric = settings.metrics[m];
        const MetricStatistics& stat = s.Panel(Stage::kCompensated, metric);
        csv.Text(settings.layouts[l].name)
            .Integer(static_cast<std::int64_t>(settings.layouts[l].holes.size()));
        csv.Text(MetricName(metric)).Text(MetricUnit(metric)).Integer(stat.count());
        if (stat.count() == 0) {
          for (int k = 0; k < 4; ++k) csv.Empty();
        } else {
          csv.Number(stat.moments().Mean());
          WriteQuantile(csv, stat, 0.95);
          WriteQuantile(csv, stat, 0.99);
          csv.Number(stat.moments().Max());
        }
        OptionalCell(csv, stat.spec_limit());
        OptionalCell(csv, stat.ConformancePct());
        csv.Number(counts.attempts > 0 ? 100.0 * counts.conforming / counts.attempts : 0.0);
        // Paired against the first layout: per (sample, hole) for the p95,
        // bootstrapped by whole samples; per-sample panel means for the mean.
        const std::vector<double>& x = runs[0].result.values[m];
        const std::vector<double>& y = runs[l].result.values[m];
        const QuantileDifference p95 =
            PairedQuantileDifference(x, y, 0.95, resamples, lo_hi, study.seed, holes);
        p95_differences[l].push_back(p95);
        csv.Number(p95.estimate).Number(p95.ci_lo).Number(p95.ci_hi);
        csv.Number(p95.unpaired_ci_lo).Number(p95.unpaired_ci_hi);
        const PairedComparison c = PairedMeanDifference(x, y, holes, lo_hi);
        csv.Number(c.paired.estimate).Number(c.paired.ci_lo).Number(c.paired.ci_hi);
        csv.Number(c.unpaired.ci_lo).Number(c.unpaired.ci_hi);
        csv.EndRow();
      }
    }
  }
  // layout_holes.csv
  {
    CsvWriter csv(holes_csv);
    std::vector<std::string> header = {"layout", "hole_id", "x_mm", "y_mm", "z_mm"};
    for (const Metric m : settings.metrics) {
      header.push_back(std::string(MetricName(m)) + "_p95_" + MetricUnit(m));
    }
    for (const char* c :
         {"frame_error_rms_mc_mm", "frame_error_rms_predicted_mm", "frame_error_inplane_rms_mc_mm",
          "frame_error_inplane_rms_predicted_mm"}) {
      header.push_back(c);
    }
    csv.Header(header);
    for (std::size_t l = 0; l < runs.size(); ++l) {
      const std::vector<Mat3> predicted =
          PredictedWorkpieceFrameCovariance(study, settings.layouts[l].holes);
      const Mat3 r = study.cell.w_T_o.linear();
      for (int h = 0; h < holes; ++h) {
        const DrillHole& hole = study.cell.workpiece.drill_holes[static_cast<std::size_t>(h)];
        const Vec3 p = hole.o_T_h.translation();
        csv.Text(settings.layouts[l].name).Text(hole.id).Number(p.x()).Number(p.y()).Number(p.z());
        for (const Metric m : settings.metrics) {
          const MetricStatistics& s = runs[l].result.statistics.Hole(h, m);
          if (s.count() > 0) {
            WriteQuantile(csv, s, 0.95);
          } else {
            csv.Empty();
          }
        }
        const Vec3 n = r * hole.o_T_h.linear().col(2);
        const Mat3& cov = predicted[static_cast<std::size_t>(h)];
        csv.Number(RootMeanSquare(runs[l].result.values[metrics], holes, h));
        csv.Number(std::sqrt(std::max(0.0, cov.trace())));
        csv.Number(RootMeanSquare(runs[l].result.values[metrics + 1], holes, h));
        csv.Number(std::sqrt(std::max(0.0, cov.trace() - n.dot(cov * n))));
        csv.EndRow();
      }
    }
  }
  // leave_one_out.csv and sensitivity.csv: the effect on panel p95.
  CsvWriter loo(loo_csv), sens(sensitivity_csv);
  loo.Header({"layout", "removed_hole", "metric", "unit", "usable", "p95", "p95_change",
              "p95_change_ci_lo", "p95_change_ci_hi"});
  sens.Header({"layout", "hole_id", "direction", "direction_x", "direction_y", "direction_z",
               "metric", "unit", "step_mm", "p95_minus", "p95_plus", "dp95_per_mm"});
  for (std::size_t l = 0; l < runs.size(); ++l) {
    const LayoutVariant& layout = settings.layouts[l];
    for (std::size_t r = 0; settings.leave_one_out && r < layout.holes.size(); ++r) {
      std::vector<ReferenceHole> remaining = layout.holes;
      remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(r));
      if (!Usable(remaining)) {
        progress.AddToTotal(-study.samples);
        for (const Metric m : settings.metrics) {
          loo.Text(layout.name).Text(layout.holes[r].id).Text(MetricName(m)).Text(MetricUnit(m));
          loo.Text("false").Empty().Empty().Empty().Empty().EndRow();
        }
        continue;
      }
      const LayoutRun run = RunLayout(study, ik, remaining, MetricValues(study), progress);
      for (std::size_t m = 0; m < metrics; ++m) {
        const Metric metric = settings.metrics[m];
        const QuantileDifference d =
            PairedQuantileDifference(runs[l].result.values[m], run.result.values[m], 0.95,
                                     resamples, lo_hi, study.seed, holes);
        loo.Text(layout.name)
            .Text(layout.holes[r].id)
            .Text(MetricName(metric))
            .Text(MetricUnit(metric));
        loo.Text("true")
            .Number(d.quantile_y)
            .Number(d.estimate)
            .Number(d.ci_lo)
            .Number(d.ci_hi)
            .EndRow();
      }
    }
    const double step = settings.move_step_mm;
    for (std::size_t r = 0; step > 0 && r < layout.holes.size(); ++r) {
      Vec3 directions[2];
      OrthonormalBasis(layout.holes[r].normal, &directions[0], &directions[1]);
      for (int d = 0; d < 2; ++d) {
        double p95[2][8] = {};
        for (int sign = 0; sign < 2; ++sign) {
          std::vector<ReferenceHole> moved = layout.holes;
          moved[r].position_mm += (sign ? step : -step) * directions[d];
          const LayoutRun run = RunLayout(study, ik, moved, {}, progress);
          for (std::size_t m = 0; m < metrics && m < 8; ++m) {
            p95[sign][m] = run.result.statistics.Panel(Stage::kCompensated, settings.metrics[m])
                               .Quantile(0.95);
          }
        }
        for (std::size_t m = 0; m < metrics && m < 8; ++m) {
          const Metric metric = settings.metrics[m];
          sens.Text(layout.name).Text(layout.holes[r].id).Text(d == 0 ? "u" : "v");
          sens.Number(directions[d].x()).Number(directions[d].y()).Number(directions[d].z());
          sens.Text(MetricName(metric)).Text(MetricUnit(metric)).Number(step);
          // Histogram quantiles: printed to the resolution they have.
          const double resolution = study.resolution.For(metric).bin_width / 100.0;
          sens.NumberAtResolution(p95[0][m], resolution).NumberAtResolution(p95[1][m], resolution);
          sens.Number((p95[1][m] - p95[0][m]) / (2 * step));
          sens.EndRow();
        }
      }
    }
  }

  outcome.samples_done = progress.done();
  outcome.samples_total = progress.total();
  outcome.interrupted = progress.interrupted();
  if (outcome.interrupted) return outcome;
  ReportWriter writer(study, options.output_directory);
  writer.Open("layouts.csv") << layouts_csv.str();
  writer.Open("layout_holes.csv") << holes_csv.str();
  if (settings.leave_one_out) writer.Open("leave_one_out.csv") << loo_csv.str();
  if (settings.move_step_mm > 0) writer.Open("sensitivity.csv") << sensitivity_csv.str();
  // The usual reports are those of the baseline (first) layout.
  writer.WriteRunReports(runs[0].result.statistics);
  writer.Commit(progress.Total(), &runs[0].result.statistics);
  outcome.directory = writer.directory();
  outcome.reports = writer.names();

  // The terminal summary: each layout's p95 and its paired change.
  std::ostringstream summary;
  summary << progress.done() << " samples simulated (" << study.samples << " per run)\n";
  const Metric first = settings.metrics.front();
  summary << "panel p95 of " << MetricName(first) << " (" << MetricUnit(first)
          << "), paired difference to '" << settings.layouts[0].name << "':\n";
  for (std::size_t l = 0; l < runs.size(); ++l) {
    const MetricStatistics& s = runs[l].result.statistics.Panel(Stage::kCompensated, first);
    const QuantileDifference& d = p95_differences[l][0];
    summary << "  " << settings.layouts[l].name << ": " << FormatFixed(s.Quantile(0.95), 4);
    if (l > 0) {
      summary << " (" << (d.estimate >= 0 ? "+" : "") << FormatFixed(d.estimate, 4) << " ["
              << FormatFixed(d.ci_lo, 4) << ", " << FormatFixed(d.ci_hi, 4) << "])";
    }
    summary << "\n";
  }
  outcome.summary = summary.str();
  return outcome;
}

}  // namespace posebudget
