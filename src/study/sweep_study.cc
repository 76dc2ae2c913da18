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

double Conformance(const RunStatistics& s, const SweepTarget& target) {
  if (target.metric) {
    return s.Panel(Stage::kCompensated, *target.metric).ConformancePct().value_or(0.0);
  }
  const HoleCounts c = s.PanelCounts();
  return c.attempts > 0
             ? 100.0 * static_cast<double>(c.conforming) / static_cast<double>(c.attempts)
             : 0.0;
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

std::string ColumnName(const std::string& path) {
  std::string name = path;
  std::replace(name.begin(), name.end(), '.', '_');
  std::replace(name.begin(), name.end(), '[', '_');
  name.erase(std::remove(name.begin(), name.end(), ']'), name.end());
  return name;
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

StudyOutcome RunSweepStudy(const Study& study, const StudyRunOptions& options) {
  const SweepSettings& sweep = study.sweep;
  StudyProgress progress(options, SweepSamples(study));
  const std::vector<double>& first = sweep.parameters[0].values;
  const std::vector<double> second =
      sweep.parameters.size() > 1 ? sweep.parameters[1].values : std::vector<double>{0.0};
  const bool two = sweep.parameters.size() > 1;

  std::vector<std::vector<SweepPoint>> grid;  // [second][first]
  for (const double b : second) {
    grid.emplace_back();
    for (const double a : first) {
      std::vector<double> values = {a};
      if (two) values.push_back(b);
      grid.back().push_back({values, RunPoint(study, values, progress)});
    }
  }

  // The allocation: per value of the second parameter, bracket and bisect.
  struct Allocation {
    double second = 0.0;
    std::string status;
    std::optional<double> largest_meeting, first_failing, conformance_meeting, conformance_failing;
    int refinement_runs = 0;
  };
  std::vector<Allocation> allocations;
  if (sweep.target) {
    const SweepTarget& target = *sweep.target;
    for (std::size_t row = 0; row < grid.size(); ++row) {
      Allocation a;
      a.second = second[row];
      // Points ordered by the first parameter's value.
      std::vector<std::pair<double, double>> curve;  // (value, conformance)
      for (const SweepPoint& p : grid[row])
        curve.push_back({p.values[0], Conformance(p.statistics, target)});
      std::sort(curve.begin(), curve.end());
      std::size_t k = 0;
      while (k < curve.size() && curve[k].second >= target.conformance_pct) ++k;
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
        double c_lo = curve[k - 1].second, c_hi = curve[k].second;
        const double tolerance = target.tolerance > 0 ? target.tolerance : 0.01 * (hi - lo);
        // Midpoints on a decimal grid ten times finer than the tolerance,
        // so that every value run is a decimal a user can type again.
        const double grid = std::pow(10.0, std::floor(std::log10(tolerance)) - 1);
        while (hi - lo > tolerance && a.refinement_runs < target.max_refinements) {
          const double mid = RoundToResolution(0.5 * (lo + hi), grid);
          if (mid <= lo || mid >= hi) break;
          std::vector<double> values = {mid};
          if (two) values.push_back(second[row]);
          const double c = Conformance(RunPoint(study, values, progress), target);
          ++a.refinement_runs;
          if (c >= target.conformance_pct) {
            lo = mid;
            c_lo = c;
          } else {
            hi = mid;
            c_hi = c;
          }
        }
        a.status =
            hi - lo <= tolerance ? "bracketed to the tolerance" : "bracketed (refinement limit)";
        a.largest_meeting = lo;
        a.first_failing = hi;
        a.conformance_meeting = c_lo;
        a.conformance_failing = c_hi;
      }
      // Unused refinement budget leaves the progress total.
      progress.AddToTotal(-(target.max_refinements - a.refinement_runs) * study.samples);
      allocations.push_back(a);
    }
  }

  StudyOutcome outcome;
  outcome.samples_done = progress.done();
  outcome.samples_total = progress.total();

  ReportWriter writer(study, options.output_directory, options.write_html);
  {
    CsvWriter csv(writer.Open("sweep.csv"));
    std::vector<std::string> header;
    for (const SweepParameter& p : sweep.parameters) header.push_back(ColumnName(p.path));
    header.push_back("n_drilled");
    for (const Metric m : kSweepMetrics) {
      for (const char* stat : {"p95", "p99", "max", "conformance_pct"}) {
        header.push_back(
            std::string(MetricName(m)) + "_" + stat +
            (std::string(stat) == "conformance_pct" ? "" : std::string("_") + MetricUnit(m)));
      }
    }
    header.push_back("holes_conformance_pct");
    csv.Header(header);
    for (const auto& row : grid) {
      for (const SweepPoint& p : row) {
        for (const double v : p.values) csv.Number(v);
        const HoleCounts counts = p.statistics.PanelCounts();
        csv.Integer(counts.drilled);
        for (const Metric m : kSweepMetrics) {
          const MetricStatistics& s = p.statistics.Panel(Stage::kCompensated, m);
          if (s.count() == 0) {
            csv.Empty().Empty().Empty().Empty();
            continue;
          }
          WriteQuantile(csv, s, 0.95);
          WriteQuantile(csv, s, 0.99);
          csv.Number(s.moments().Max());
          csv.Number(s.ConformancePct().value_or(0.0));
        }
        csv.Number(counts.attempts > 0 ? 100.0 * counts.conforming / counts.attempts : 0.0);
        csv.EndRow();
      }
    }
  }
  std::ostringstream summary;
  summary << progress.done() << " samples simulated (" << study.samples << " per point)\n";
  if (sweep.target) {
    const SweepTarget& target = *sweep.target;
    const std::string column = ColumnName(sweep.parameters[0].path);
    CsvWriter csv(writer.Open("allocation.csv"));
    std::vector<std::string> header;
    if (two) header.push_back(ColumnName(sweep.parameters[1].path));
    for (const char* c : {"target", "required_conformance_pct"}) header.push_back(c);
    header.push_back("largest_meeting_" + column);
    header.push_back("first_failing_" + column);
    for (const char* c : {"conformance_at_largest_pct", "conformance_at_failing_pct",
                          "refinement_runs", "status"}) {
      header.push_back(c);
    }
    csv.Header(header);
    const std::string what = target.metric ? MetricName(*target.metric) : "holes";
    for (const Allocation& a : allocations) {
      if (two) csv.Number(a.second);
      csv.Text(what).Number(target.conformance_pct);
      for (const auto* v :
           {&a.largest_meeting, &a.first_failing, &a.conformance_meeting, &a.conformance_failing}) {
        if (*v) {
          csv.Number(**v);
        } else {
          csv.Empty();
        }
      }
      csv.Integer(a.refinement_runs).Text(a.status).EndRow();
      summary << "largest " << sweep.parameters[0].path;
      if (two) summary << " at " << sweep.parameters[1].path << " = " << FormatNumber(a.second);
      summary << " with " << what << " conformance >= " << FormatNumber(target.conformance_pct)
              << " %: ";
      if (a.largest_meeting) {
        summary << FormatNumber(*a.largest_meeting) << " ("
                << FormatAgainst(*a.conformance_meeting, target.conformance_pct, 2) << " %)";
        if (a.first_failing) {
          summary << ", fails at " << FormatNumber(*a.first_failing) << " ("
                  << FormatAgainst(*a.conformance_failing, target.conformance_pct, 2) << " %)";
        }
      } else {
        summary << "none";
      }
      summary << " — " << a.status << "\n";
    }
  }
  for (const auto& row : grid) {
    for (const SweepPoint& p : row) {
      std::string at;
      for (std::size_t k = 0; k < p.values.size(); ++k) {
        at += (k ? ", " : "") + sweep.parameters[k].path + " = " + FormatNumber(p.values[k]);
      }
      for (const std::string& w : OutOfRangeWarnings(p.statistics)) {
        writer.AddWarning("at " + at + ": " + w);
      }
    }
  }
  writer.Commit(progress.Total(), nullptr);
  outcome.directory = writer.directory();
  outcome.reports = writer.names();
  outcome.warnings = writer.warnings();
  outcome.summary = summary.str();
  return outcome;
}

}  // namespace posebudget
