#include "study/sweep_study.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "io/number_format.h"
#include "study/reports.h"

namespace posebudget {
namespace {

struct SweepPoint {
  std::vector<double> values;  // one per parameter
  RunStatistics statistics;
};

// The target's conformance with its batch-means uncertainty.
Estimate ConformanceEstimate(const RunStatistics& s, const SweepTarget& target, double confidence) {
  if (target.metric) return PanelConformancePct(s, Stage::kCompensated, *target.metric, confidence);
  return HolesConformancePct(s, confidence);
}

// The Monte Carlo standard uncertainty of the crossing of the target within
// the bracket [lo, hi] (conformance c_lo >= target > c_hi, uncertainties
// u_lo, u_hi): the conformance curve, locally linear, is known only to u_c
// (interpolated between the ends at the crossing), and an error of u_c in
// the level moves the crossing by u_c / slope. Empty without both u's.
struct Crossing {
  double value = 0.0;       // linear interpolation of the target level
  std::optional<double> u;  // u_c / slope
};
Crossing CrossingOf(double lo, double hi, const Estimate& c_lo, const Estimate& c_hi,
                    double target) {
  Crossing x;
  const double drop = c_lo.value - c_hi.value;  // > 0 in a bracket
  const double w = drop > 0 ? std::clamp((c_lo.value - target) / drop, 0.0, 1.0) : 0.5;
  x.value = lo + w * (hi - lo);
  if (c_lo.u && c_hi.u && drop > 0) {
    const double u_level = (1.0 - w) * *c_lo.u + w * *c_hi.u;
    x.u = u_level / (drop / (hi - lo));
  }
  return x;
}

// Reads the study with the parameters set (full validation), and runs it.
RunStatistics RunPoint(const Study& study, const std::vector<double>& values,
                       StudyProgress& progress) {
  const Study point = ReadVariantStudy(study, [&](StudyTree* tree) {
    for (std::size_t p = 0; p < values.size(); ++p) {
      SetTreeNumber(&tree->tree, study.sweep.parameters[p].path, values[p]);
    }
  });
  return RunStudyVariant(point, point.samples, {}, progress).statistics;
}

const Metric kSweepMetrics[] = {Metric::kPosition3d, Metric::kPositionInplane,
                                Metric::kPositionNormal, Metric::kNormality};

}  // namespace

std::int64_t SweepSamples(const Study& study) {
  std::int64_t points = 1;
  for (const SweepParameter& p : study.sweep.parameters)
    points *= static_cast<std::int64_t>(p.values.size());
  std::int64_t rows = study.sweep.parameters.size() > 1
                          ? static_cast<std::int64_t>(study.sweep.parameters[1].values.size())
                          : 1;
  const std::int64_t refinements =
      study.sweep.target ? study.sweep.target->max_refinements * rows : 0;
  return (points + refinements) * study.samples;
}

namespace {

// What the analysis leaves for writing and for the precision targets.
struct SweepResults {
  std::vector<std::vector<SweepPoint>> grid;  // [second][first]
  std::vector<SweepPoint> bisection;          // the refinement runs, in run order
  std::vector<TargetFigure> allocated;        // each allocation's value, with its CI
  std::string sweep_csv, allocation_csv;
  std::vector<std::string> warnings;
};

}  // namespace

StudyAnalysis AnalyseSweepStudy(const Study& study, StudyProgress& progress) {
  const SweepSettings& sweep = study.sweep;
  const auto results = std::make_shared<SweepResults>();
  const std::vector<double>& first = sweep.parameters[0].values;
  const std::vector<double> second =
      sweep.parameters.size() > 1 ? sweep.parameters[1].values : std::vector<double>{0.0};
  const bool two = sweep.parameters.size() > 1;

  std::vector<std::vector<SweepPoint>>& grid = results->grid;
  for (const double b : second) {
    grid.emplace_back();
    for (const double a : first) {
      std::vector<double> values = {a};
      if (two) values.push_back(b);
      grid.back().push_back({values, RunPoint(study, values, progress)});
    }
  }

  // The allocation: per value of the second parameter, bracket and bisect.
  const double confidence = study.uncertainty.confidence;
  struct Allocation {
    double second = 0.0;
    std::string status;
    std::optional<double> largest_meeting, first_failing;
    std::optional<Estimate> conformance_meeting, conformance_failing;
    // The crossing within the final bracket, with u^2 = u_crossing^2 +
    // width^2 / 12 (the bracket's own, uniform, uncertainty).
    std::optional<Crossing> crossing;
    std::optional<double> allocated_u;
    double grid_step = 0.0;  // the decimal grid of the bisection's values
    int refinement_runs = 0;
  };
  std::vector<Allocation> allocations;
  std::vector<SweepPoint>& bisection = results->bisection;
  if (sweep.target) {
    const SweepTarget& target = *sweep.target;
    for (std::size_t row = 0; row < grid.size(); ++row) {
      Allocation a;
      a.second = second[row];
      // Points ordered by the first parameter's value.
      std::vector<std::pair<double, Estimate>> curve;  // (value, conformance)
      for (const SweepPoint& p : grid[row])
        curve.push_back({p.values[0], ConformanceEstimate(p.statistics, target, confidence)});
      std::stable_sort(curve.begin(), curve.end(),
                       [](const auto& x, const auto& y) { return x.first < y.first; });
      std::size_t k = 0;
      while (k < curve.size() && curve[k].second.value >= target.conformance_pct) ++k;
      if (k == 0) {
        a.status = "no swept value meets the target";
        a.first_failing = curve[0].first;
        a.conformance_failing = curve[0].second;
      } else if (k == curve.size()) {
        a.status = "every swept value meets the target; extend the range";
        a.largest_meeting = curve.back().first;
        a.conformance_meeting = curve.back().second;
      } else {
        double lo = curve[k - 1].first, hi = curve[k].first;
        Estimate c_lo = curve[k - 1].second, c_hi = curve[k].second;
        // `tolerance` is a lower bound on the bracket; 0: 1 % of the first.
        const double tolerance = target.tolerance > 0 ? target.tolerance : 0.01 * (hi - lo);
        // Midpoints on a decimal grid ten times finer than the tolerance,
        // so that every value run is a decimal a user can type again.
        const double grid_step = std::pow(10.0, std::floor(std::log10(tolerance)) - 1);
        a.grid_step = grid_step;
        // Bisection stops once the bracket is narrower than the Monte Carlo
        // uncertainty of the crossing: finer brackets would only locate the
        // crossing of these samples' curve, not of the true one.
        const auto resolved = [&] {
          const Crossing x = CrossingOf(lo, hi, c_lo, c_hi, target.conformance_pct);
          return x.u && hi - lo <= *x.u;
        };
        while (hi - lo > tolerance && !resolved() && a.refinement_runs < target.max_refinements) {
          const double mid = RoundToResolution(0.5 * (lo + hi), grid_step);
          if (mid <= lo || mid >= hi) break;
          std::vector<double> values = {mid};
          if (two) values.push_back(second[row]);
          bisection.push_back({values, RunPoint(study, values, progress)});
          const Estimate c = ConformanceEstimate(bisection.back().statistics, target, confidence);
          ++a.refinement_runs;
          if (c.value >= target.conformance_pct) {
            lo = mid;
            c_lo = c;
          } else {
            hi = mid;
            c_hi = c;
          }
        }
        a.status = hi - lo <= tolerance ? "bracketed to the tolerance"
                   : resolved()         ? "bracketed to the Monte Carlo uncertainty"
                                        : "bracketed (refinement limit)";
        a.largest_meeting = lo;
        a.first_failing = hi;
        a.conformance_meeting = c_lo;
        a.conformance_failing = c_hi;
        a.crossing = CrossingOf(lo, hi, c_lo, c_hi, target.conformance_pct);
        if (a.crossing->u) a.allocated_u = std::hypot(*a.crossing->u, (hi - lo) / std::sqrt(12.0));
      }
      // Unused refinement budget leaves the progress total.
      progress.AddToTotal(-(target.max_refinements - a.refinement_runs) * study.samples);
      allocations.push_back(a);
    }
  }

  std::ostringstream sweep_csv, allocation_csv;
  {
    CsvWriter csv(sweep_csv);
    std::vector<std::string> header;
    for (const SweepParameter& p : sweep.parameters) header.push_back(PathColumnName(p.path));
    header.push_back("n_drilled");
    header.push_back("kind");
    for (const Metric m : kSweepMetrics) {
      const std::string name = MetricName(m), unit = MetricUnit(m);
      AddEstimateColumns(&header, name + "_p95_" + unit);
      AddEstimateColumns(&header, name + "_p99_" + unit);
      header.push_back(name + "_max_" + unit);
      AddEstimateColumns(&header, name + "_conformance_pct");
    }
    AddEstimateColumns(&header, "holes_conformance_pct");
    header.push_back("u_flags");
    csv.Header(header);
    const UncertaintySettings& unc = study.uncertainty;
    const auto write_point = [&](const SweepPoint& p, const char* kind) {
      std::vector<std::string> flags;
      for (const double v : p.values) csv.Number(v);
      const HoleCounts counts = p.statistics.PanelCounts();
      csv.Integer(counts.drilled).Text(kind);
      for (const Metric m : kSweepMetrics) {
        const MetricStatistics& s = p.statistics.Panel(Stage::kCompensated, m);
        const std::string name = std::string(MetricName(m)) + "_";
        const std::string unit = std::string("_") + MetricUnit(m);
        if (s.count() == 0) {
          for (int k = 0; k < 4 * 3 + 1; ++k) csv.Empty();
          continue;
        }
        for (const std::size_t q : {kP95Index, kP99Index}) {
          WritePanelQuantile(csv, p.statistics, m, q, unc,
                             name + (q == kP95Index ? "p95" : "p99") + unit, &flags);
        }
        csv.Number(s.moments().Max());
        if (s.ConformancePct()) {
          WriteEstimate(csv,
                        PanelConformancePct(p.statistics, Stage::kCompensated, m, unc.confidence),
                        0.0, unc, name + "conformance_pct", &flags);
        } else {
          csv.Number(0.0).Empty().Empty().Empty();
        }
      }
      if (counts.attempts > 0) {
        WriteEstimate(csv, HolesConformancePct(p.statistics, unc.confidence), 0.0, unc,
                      "holes_conformance_pct", &flags);
      } else {
        csv.Number(0.0).Empty().Empty().Empty();
      }
      WriteFlags(csv, flags);
      csv.EndRow();
    };
    for (const auto& row : grid) {
      for (const SweepPoint& p : row) write_point(p, "grid");
    }
    for (const SweepPoint& p : bisection) write_point(p, "bisection");
  }
  std::ostringstream summary;
  summary << progress.done() << " samples simulated (" << study.samples << " per point)\n";
  if (sweep.target) {
    const SweepTarget& target = *sweep.target;
    const std::string column = PathColumnName(sweep.parameters[0].path);
    CsvWriter csv(allocation_csv);
    std::vector<std::string> header;
    if (two) header.push_back(PathColumnName(sweep.parameters[1].path));
    for (const char* c : {"target", "required_conformance_pct"}) header.push_back(c);
    header.push_back("largest_meeting_" + column);
    header.push_back("first_failing_" + column);
    for (const char* c :
         {"conformance_at_largest_pct", "conformance_at_largest_pct_u",
          "conformance_at_failing_pct", "conformance_at_failing_pct_u", "allocated_value",
          "allocated_value_u", "allocated_value_ci_lo", "allocated_value_ci_hi", "crossing_u",
          "refinement_runs", "status", "u_flags"}) {
      header.push_back(c);
    }
    csv.Header(header);
    const double z = NormalQuantile(0.5 + 0.5 * study.uncertainty.confidence);
    const auto optional_cell = [&](const std::optional<double>& v) {
      if (v) {
        csv.Number(*v);
      } else {
        csv.Empty();
      }
    };
    const std::string what = target.metric ? MetricName(*target.metric) : "holes";
    for (const Allocation& a : allocations) {
      if (two) csv.Number(a.second);
      csv.Text(what).Number(target.conformance_pct);
      optional_cell(a.largest_meeting);
      optional_cell(a.first_failing);
      // A conformance to the digits of its u, but never so that it reads
      // equal to the target it met or failed (FormatAgainst); its u to two
      // digits (every digit with statistics.full_precision).
      const bool full = study.uncertainty.full_precision;
      for (const auto* c : {&a.conformance_meeting, &a.conformance_failing}) {
        if (!*c) {
          csv.Empty().Empty();
        } else if (!(*c)->u || *(*c)->u <= 0 || full) {
          csv.Number((*c)->value);
          optional_cell((*c)->u);
        } else {
          const int decimals = TwoSignificantDecimals(*(*c)->u);
          csv.Text(FormatAgainst((*c)->value, target.conformance_pct, decimals));
          csv.Text(FormatFixed(*(*c)->u, decimals));
        }
      }
      std::vector<std::string> flags;
      if (a.crossing) {
        // Printed to two significant digits of its u, never finer than the
        // bisection's decimal grid.
        Estimate allocated;
        allocated.value = a.crossing->value;
        if (a.allocated_u) {
          allocated.u = a.allocated_u;
          allocated.ci_lo = allocated.value - z * *a.allocated_u;
          allocated.ci_hi = allocated.value + z * *a.allocated_u;
        } else {
          allocated.flag = "no_conformance_uncertainty";
        }
        WriteEstimate(csv, allocated, a.grid_step, study.uncertainty, "allocated_value", &flags);
        if (a.crossing->u && *a.crossing->u > 0 && !full) {
          csv.Text(FormatFixed(*a.crossing->u, TwoSignificantDecimals(*a.crossing->u)));
        } else {
          optional_cell(a.crossing->u);
        }
        results->allocated.push_back({allocated, two ? "at " + FormatNumber(a.second) : ""});
      } else {
        csv.Empty().Empty().Empty().Empty().Empty();
        Estimate none;
        none.flag = "no_crossing";
        results->allocated.push_back({none, two ? "at " + FormatNumber(a.second) : ""});
      }
      csv.Integer(a.refinement_runs).Text(a.status);
      WriteFlags(csv, flags);
      csv.EndRow();
      summary << "largest " << sweep.parameters[0].path;
      if (two) summary << " at " << sweep.parameters[1].path << " = " << FormatNumber(a.second);
      summary << " with " << what << " conformance >= " << FormatNumber(target.conformance_pct)
              << " %: ";
      if (a.largest_meeting) {
        summary << FormatNumber(*a.largest_meeting) << " ("
                << FormatAgainst(a.conformance_meeting->value, target.conformance_pct, 2) << " %)";
        if (a.first_failing) {
          summary << ", fails at " << FormatNumber(*a.first_failing) << " ("
                  << FormatAgainst(a.conformance_failing->value, target.conformance_pct, 2)
                  << " %)";
        }
        if (a.crossing && a.allocated_u) {
          summary << "; allocated " << ShownStatistic(a.crossing->value) << " ± "
                  << ShownStatistic(*a.allocated_u) << " (u)";
        }
      } else {
        summary << "none";
      }
      summary << " — " << a.status << "\n";
    }
  }
  std::vector<const SweepPoint*> points;
  for (const auto& row : grid) {
    for (const SweepPoint& p : row) points.push_back(&p);
  }
  for (const SweepPoint& p : bisection) points.push_back(&p);
  for (const SweepPoint* point : points) {
    {
      const SweepPoint& p = *point;
      std::string at;
      for (std::size_t k = 0; k < p.values.size(); ++k) {
        at += (k ? ", " : "") + sweep.parameters[k].path + " = " + FormatNumber(p.values[k]);
      }
      for (const std::string& w : OutOfRangeWarnings(p.statistics)) {
        results->warnings.push_back("at " + at + ": " + w);
      }
    }
  }
  results->sweep_csv = sweep_csv.str();
  results->allocation_csv = allocation_csv.str();
  StudyAnalysis analysis;
  analysis.state = results;
  analysis.write = [&study, results](ReportWriter& writer) {
    writer.Open("sweep.csv") << results->sweep_csv;
    if (study.sweep.target) writer.Open("allocation.csv") << results->allocation_csv;
    for (const std::string& w : results->warnings) writer.AddWarning(w);
  };
  // Precision: a panel figure of every point, or the widest allocation
  // interval.
  analysis.figure = [&study, results](const PrecisionTarget& t) {
    if (t.statistic == "allocated_value") return WidestInterval(results->allocated);
    std::vector<std::pair<std::string, const RunStatistics*>> runs;
    const auto add = [&](const SweepPoint& p) {
      std::string at;
      for (std::size_t k = 0; k < p.values.size(); ++k) {
        at += (k ? ", " : "") + study.sweep.parameters[k].path + " = " + FormatNumber(p.values[k]);
      }
      runs.emplace_back(at, &p.statistics);
    };
    for (const auto& row : results->grid)
      for (const SweepPoint& p : row) add(p);
    for (const SweepPoint& p : results->bisection) add(p);
    return PanelTargetFigure(runs, t, study.uncertainty.confidence);
  };
  PrecisionTarget headline;
  if (sweep.target) headline.statistic = "allocated_value";
  analysis.headline = {headline};
  analysis.summary = summary.str();
  return analysis;
}

}  // namespace posebudget
