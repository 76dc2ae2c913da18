#include "study/types/sweep.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "io/number_format.h"
#include "study/reports/reports.h"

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

// "errors.a = 0.1, errors.b = 2": where a point lies, for messages and items.
std::string PointLabel(const SweepSettings& sweep, const SweepPoint& p) {
  std::string at;
  for (std::size_t k = 0; k < p.values.size(); ++k) {
    at += (k ? ", " : "") + sweep.parameters[k].path + " = " + FormatNumber(p.values[k]);
  }
  return at;
}

// One allocation: for one value of the second parameter, the bracket of the
// target's crossing along the first, refined by bisection.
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
  std::vector<Allocation> allocations;        // one per row of the grid (with a target)
  std::vector<TargetFigure> allocated;        // each allocation's value, with its CI
  std::int64_t samples_simulated = 0;
};

// The second parameter's values ({0} for a one-parameter sweep).
std::vector<double> SecondValues(const SweepSettings& sweep) {
  return sweep.parameters.size() > 1 ? sweep.parameters[1].values : std::vector<double>{0.0};
}

// A point's parameter values: the first, and the second when there is one.
std::vector<double> PointValues(const SweepSettings& sweep, double first, double second) {
  std::vector<double> values = {first};
  if (sweep.parameters.size() > 1) values.push_back(second);
  return values;
}

// Every grid point, row by row of the second parameter.
std::vector<std::vector<SweepPoint>> RunGrid(const Study& study, StudyProgress& progress) {
  std::vector<std::vector<SweepPoint>> grid;
  for (const double b : SecondValues(study.sweep)) {
    grid.emplace_back();
    for (const double a : study.sweep.parameters[0].values) {
      const std::vector<double> values = PointValues(study.sweep, a, b);
      grid.back().push_back({values, RunPoint(study, values, progress)});
    }
  }
  return grid;
}

// Brackets the target's crossing along one row (points ordered by the first
// parameter) and bisects the bracket, each probe a run appended to
// `bisection`.
Allocation AllocateRow(const Study& study, double second, const std::vector<SweepPoint>& row,
                       std::vector<SweepPoint>* bisection, StudyProgress& progress) {
  const SweepTarget& target = *study.sweep.target;
  const double confidence = study.uncertainty.confidence;
  Allocation a;
  a.second = second;
  std::vector<std::pair<double, Estimate>> curve;  // (value, conformance)
  for (const SweepPoint& p : row)
    curve.push_back({p.values[0], ConformanceEstimate(p.statistics, target, confidence)});
  std::stable_sort(curve.begin(), curve.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::size_t k = 0;
  while (k < curve.size() && curve[k].second.value >= target.conformance_pct) ++k;
  if (k == 0) {
    a.status = "no swept value meets the target";
    a.first_failing = curve[0].first;
    a.conformance_failing = curve[0].second;
    return a;
  }
  if (k == curve.size()) {
    a.status = "every swept value meets the target; extend the range";
    a.largest_meeting = curve.back().first;
    a.conformance_meeting = curve.back().second;
    return a;
  }
  double lo = curve[k - 1].first, hi = curve[k].first;
  Estimate c_lo = curve[k - 1].second, c_hi = curve[k].second;
  // `tolerance` is a lower bound on the bracket; 0: 1 % of the first.
  const double tolerance = target.tolerance > 0 ? target.tolerance : 0.01 * (hi - lo);
  // Midpoints on a decimal grid ten times finer than the tolerance, so that
  // every value run is a decimal a user can type again.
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
    const std::vector<double> values = PointValues(study.sweep, mid, second);
    bisection->push_back({values, RunPoint(study, values, progress)});
    const Estimate c = ConformanceEstimate(bisection->back().statistics, target, confidence);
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
  return a;
}

// The allocated value of `a` as an estimate with its interval (flagged when
// there is no crossing, or no uncertainty of the conformance).
TargetFigure AllocatedFigure(const Study& study, const Allocation& a) {
  const bool two = study.sweep.parameters.size() > 1;
  const std::string item = two ? "at " + FormatNumber(a.second) : "";
  Estimate allocated;
  if (!a.crossing) {
    allocated.flag = "no_crossing";
    return {allocated, item};
  }
  allocated.value = a.crossing->value;
  if (a.allocated_u) {
    const double z = NormalQuantile(0.5 + 0.5 * study.uncertainty.confidence);
    allocated.u = a.allocated_u;
    allocated.ci_lo = allocated.value - z * *a.allocated_u;
    allocated.ci_hi = allocated.value + z * *a.allocated_u;
  } else {
    allocated.flag = "no_conformance_uncertainty";
  }
  return {allocated, item};
}

// Compute: the grid, then each row's allocation, and the allocated values.
std::shared_ptr<SweepResults> ComputeSweep(const Study& study, StudyProgress& progress) {
  const auto results = std::make_shared<SweepResults>();
  results->grid = RunGrid(study, progress);
  if (study.sweep.target) {
    const std::vector<double> second = SecondValues(study.sweep);
    for (std::size_t row = 0; row < results->grid.size(); ++row) {
      results->allocations.push_back(
          AllocateRow(study, second[row], results->grid[row], &results->bisection, progress));
      // Unused refinement budget leaves the progress total.
      const int unused =
          study.sweep.target->max_refinements - results->allocations.back().refinement_runs;
      progress.AddToTotal(-unused * study.samples);
      results->allocated.push_back(AllocatedFigure(study, results->allocations.back()));
    }
  }
  results->samples_simulated = progress.done();
  return results;
}

// Every point in the order sweep.csv lists them: the grid, then bisection.
std::vector<const SweepPoint*> AllPoints(const SweepResults& r) {
  std::vector<const SweepPoint*> points;
  for (const auto& row : r.grid)
    for (const SweepPoint& p : row) points.push_back(&p);
  for (const SweepPoint& p : r.bisection) points.push_back(&p);
  return points;
}

void WriteSweepPoint(CsvWriter& csv, const SweepPoint& p, const UncertaintySettings& unc,
                     const char* kind) {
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
      WriteEstimate(csv, PanelConformancePct(p.statistics, Stage::kCompensated, m, unc.confidence),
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
}

// Write: sweep.csv, one row per point run.
void WriteSweepCsv(const Study& study, const SweepResults& r, std::ostream& out) {
  CsvWriter csv(out);
  std::vector<std::string> header;
  for (const SweepParameter& p : study.sweep.parameters) header.push_back(PathColumnName(p.path));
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
  for (const auto& row : r.grid)
    for (const SweepPoint& p : row) WriteSweepPoint(csv, p, study.uncertainty, "grid");
  for (const SweepPoint& p : r.bisection) WriteSweepPoint(csv, p, study.uncertainty, "bisection");
}

// A conformance to the digits of its u, but never so that it reads equal to
// the target it met or failed (FormatAgainst); its u to two digits (every
// digit with statistics.full_precision).
void WriteBracketConformance(CsvWriter& csv, const std::optional<Estimate>& c, double target,
                             bool full_precision) {
  if (!c) {
    csv.Empty().Empty();
  } else if (!c->u || *c->u <= 0 || full_precision) {
    csv.Number(c->value);
    OptionalNumber(csv, c->u);
  } else {
    const int decimals = TwoSignificantDecimals(*c->u);
    csv.Text(FormatAgainst(c->value, target, decimals));
    csv.Text(FormatFixed(*c->u, decimals));
  }
}

// Write: allocation.csv, one row per allocation.
void WriteAllocationCsv(const Study& study, const SweepResults& r, std::ostream& out) {
  const SweepSettings& sweep = study.sweep;
  const SweepTarget& target = *sweep.target;
  const bool two = sweep.parameters.size() > 1;
  const bool full = study.uncertainty.full_precision;
  const std::string column = PathColumnName(sweep.parameters[0].path);
  CsvWriter csv(out);
  std::vector<std::string> header;
  if (two) header.push_back(PathColumnName(sweep.parameters[1].path));
  for (const char* c : {"target", "required_conformance_pct"}) header.push_back(c);
  header.push_back("largest_meeting_" + column);
  header.push_back("first_failing_" + column);
  for (const char* c :
       {"conformance_at_largest_pct", "conformance_at_largest_pct_u", "conformance_at_failing_pct",
        "conformance_at_failing_pct_u", "allocated_value", "allocated_value_u",
        "allocated_value_ci_lo", "allocated_value_ci_hi", "crossing_u", "refinement_runs", "status",
        "u_flags"}) {
    header.push_back(c);
  }
  csv.Header(header);
  const std::string what = target.metric ? MetricName(*target.metric) : "holes";
  for (std::size_t i = 0; i < r.allocations.size(); ++i) {
    const Allocation& a = r.allocations[i];
    if (two) csv.Number(a.second);
    csv.Text(what).Number(target.conformance_pct);
    OptionalNumber(csv, a.largest_meeting);
    OptionalNumber(csv, a.first_failing);
    WriteBracketConformance(csv, a.conformance_meeting, target.conformance_pct, full);
    WriteBracketConformance(csv, a.conformance_failing, target.conformance_pct, full);
    std::vector<std::string> flags;
    if (a.crossing) {
      // Printed to two significant digits of its u, never finer than the
      // bisection's decimal grid.
      WriteEstimate(csv, r.allocated[i].estimate, a.grid_step, study.uncertainty, "allocated_value",
                    &flags);
      if (a.crossing->u && *a.crossing->u > 0 && !full) {
        csv.Text(FormatFixed(*a.crossing->u, TwoSignificantDecimals(*a.crossing->u)));
      } else {
        OptionalNumber(csv, a.crossing->u);
      }
    } else {
      csv.Empty().Empty().Empty().Empty().Empty();
    }
    csv.Integer(a.refinement_runs).Text(a.status);
    WriteFlags(csv, flags);
    csv.EndRow();
  }
}

// Summary: the samples, and each allocation in a line.
std::string SweepSummary(const Study& study, const SweepResults& r) {
  const SweepSettings& sweep = study.sweep;
  std::ostringstream summary;
  summary << r.samples_simulated << " samples simulated (" << study.samples << " per point)\n";
  if (!sweep.target) return summary.str();
  const SweepTarget& target = *sweep.target;
  const bool two = sweep.parameters.size() > 1;
  const std::string what = target.metric ? MetricName(*target.metric) : "holes";
  for (const Allocation& a : r.allocations) {
    summary << "largest " << sweep.parameters[0].path;
    if (two) summary << " at " << sweep.parameters[1].path << " = " << FormatNumber(a.second);
    summary << " with " << what << " conformance >= " << FormatNumber(target.conformance_pct)
            << " %: ";
    if (a.largest_meeting) {
      summary << FormatNumber(*a.largest_meeting) << " ("
              << FormatAgainst(a.conformance_meeting->value, target.conformance_pct, 2) << " %)";
      if (a.first_failing) {
        summary << ", fails at " << FormatNumber(*a.first_failing) << " ("
                << FormatAgainst(a.conformance_failing->value, target.conformance_pct, 2) << " %)";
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
  return summary.str();
}

}  // namespace

StudyAnalysis AnalyseSweepStudy(const Study& study, StudyProgress& progress) {
  const std::shared_ptr<const SweepResults> results = ComputeSweep(study, progress);
  StudyAnalysis analysis;
  analysis.state = results;
  analysis.write = [&study, results](ReportWriter& writer) {
    WriteSweepCsv(study, *results, writer.Open("sweep.csv"));
    if (study.sweep.target) WriteAllocationCsv(study, *results, writer.Open("allocation.csv"));
    for (const SweepPoint* p : AllPoints(*results)) {
      for (const std::string& w : OutOfRangeWarnings(p->statistics)) {
        writer.AddWarning("at " + PointLabel(study.sweep, *p) + ": " + w);
      }
    }
  };
  // Precision: a panel figure of every point, or the widest allocation
  // interval.
  analysis.figure = [&study, results](const PrecisionTarget& t) {
    if (t.statistic == "allocated_value") return WidestInterval(results->allocated);
    std::vector<std::pair<std::string, const RunStatistics*>> runs;
    for (const SweepPoint* p : AllPoints(*results)) {
      runs.emplace_back(PointLabel(study.sweep, *p), &p->statistics);
    }
    return PanelTargetFigure(runs, t, study.uncertainty.confidence);
  };
  PrecisionTarget headline;
  if (study.sweep.target) headline.statistic = "allocated_value";
  analysis.headline = {headline};
  analysis.summary = SweepSummary(study, *results);
  return analysis;
}

std::vector<MemoryPart> SweepMemory(const Study& study, const MemoryContext& c) {
  // Every point's run statistics (and the bisection's), SweepSamples' runs.
  const std::uint64_t points =
      static_cast<std::uint64_t>(SweepSamples(study) / std::max<std::int64_t>(study.samples, 1));
  return {KeptMemory(points, c.per_run, "sweep.parameters", "sweep points")};
}

}  // namespace posebudget
