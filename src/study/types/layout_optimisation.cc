#include "study/types/layout_optimisation.h"

#include <cmath>
#include <sstream>

#include "io/config_tree.h"
#include "io/number_format.h"
#include "study/reports/reports.h"
#include "study/run/layout_runs.h"

namespace posebudget {
namespace {

// One layout of the study: the workpiece's own, a user's, or one the search
// found.
struct Entry {
  std::string name;
  std::string role;  // workpiece | user | found
  std::vector<ReferenceHole> holes;
  double objective_mm = 0.0;
  const FoundLayout* found = nullptr;  // the search's record, for found layouts
};

std::string Vector(const Vec3& v) {
  return "[" + FormatNumber(v.x()) + ", " + FormatNumber(v.y()) + ", " + FormatNumber(v.z()) + "]";
}

std::string HoleList(const std::vector<ReferenceHole>& holes) {
  std::string s;
  for (const ReferenceHole& h : holes) {
    s += (s.empty() ? "" : "; ") + h.id + " " + Vector(h.position_mm);
  }
  return s;
}

double LayoutObjectiveOf(const LayoutObjective& objective, const std::vector<ReferenceHole>& h) {
  std::vector<Vec3> positions, normals;
  for (const ReferenceHole& r : h) {
    positions.push_back(r.position_mm);
    normals.push_back(r.normal);
  }
  return objective.Evaluate(positions, normals);
}

std::string ZoneNames(const std::vector<SurfaceZone>& zones) {
  std::string s;
  for (const SurfaceZone& z : zones) s += (s.empty() ? "'" : ", '") + z.name + "'";
  return s;
}

}  // namespace

std::int64_t LayoutOptimisationSamples(const Study& study) {
  return LayoutOptimisationRuns(study) * study.samples;
}

std::string BestLayoutYaml(const std::vector<ReferenceHole>& holes,
                           const std::string& comment_lines) {
  std::ostringstream out;
  out << comment_lines << "reference_holes:\n";
  for (const ReferenceHole& h : holes) {
    out << "  - {id: " << h.id << ", position_mm: " << Vector(h.position_mm)
        << ", normal: " << Vector(h.normal) << "}\n";
  }
  return out.str();
}

StudyOutcome RunLayoutOptimisationStudy(const Study& study, const StudyRunOptions& options) {
  const LayoutOptimisationSettings& settings = study.layout_optimisation;
  const LayoutObjective objective(study.cell.workpiece.drill_holes, StudyReferenceErrorModel(study),
                                  settings.objective, settings.component);
  std::ostringstream summary, warnings;
  const std::int64_t planned = LayoutOptimisationRuns(study);
  StudyProgress progress(options, planned * study.samples);

  // 1. The first-order search, k by k.
  std::vector<SearchOutcome> searches;
  std::int64_t evaluations = 0;
  double search_seconds = 0.0;
  int chosen_k = settings.k_max;
  bool target_met = false;
  for (int k = settings.k_min; k <= settings.k_max; ++k) {
    SearchControl control;
    control.interrupt = progress.interrupt();
    control.progress = [&progress, k](int start, int starts, std::int64_t done) {
      progress.Phase("layout search k = " + std::to_string(k) + ": start " +
                     std::to_string(start + 1) + " of " + std::to_string(starts) + ", " +
                     std::to_string(done) + " evaluations");
    };
    SearchOutcome s = settings.discrete
                          ? ExchangeSearch(objective, settings.candidates, k, settings.spacing_mm,
                                           settings.search, control)
                          : SearchContinuousLayouts(objective, *study.workpiece_surface,
                                                    settings.zones, k, settings.search, control);
    if (s.interrupted) progress.ThrowIfInterrupted();
    evaluations += s.evaluations;
    search_seconds += s.seconds;
    if (s.layouts.empty() || !s.layouts.front().feasible) {
      // An input problem: the zones cannot hold k holes with these
      // keep-outs. Reported at the study's k (exit 2, nothing written).
      const ConfigNode* section = study.source.tree.Find("layout_optimisation");
      const ConfigNode* k_node = section ? section->Find("k") : nullptr;
      throw ConfigError(
          k_node ? k_node->mark : (section ? section->key_mark : SourceMark{}),
          "layout_optimisation.k",
          "no feasible layout of " + std::to_string(k) + " reference holes " +
              (settings.discrete
                   ? "among the candidates (spacing " + FormatNumber(settings.spacing_mm) + " mm)"
                   : "in zone(s) " + ZoneNames(settings.zones) + " with keep-outs of " +
                         FormatNumber(study.workpiece_surface->keep_out.drill_hole_mm) +
                         " mm to drill holes and " +
                         FormatNumber(study.workpiece_surface->keep_out.reference_hole_mm) +
                         " mm between reference holes") +
              ": enlarge the zones, relax the keep-outs or lower k");
    }
    const double best = s.layouts.front().objective_mm;
    searches.push_back(std::move(s));
    if (settings.target_mm && best <= *settings.target_mm) {
      chosen_k = k;
      target_met = true;
      break;
    }
  }
  if (settings.target_mm && !target_met) {
    warnings << "warning: no k in [" << settings.k_min << ", " << settings.k_max
             << "] meets the objective target of " << FormatNumber(*settings.target_mm)
             << " mm; verifying the best layouts of k = " << settings.k_max << "\n";
  }

  // 2. What to verify: the workpiece's own layout (the baseline of every
  // paired difference), the user's, then the best found ones.
  std::vector<Entry> entries;
  entries.push_back({"workpiece", "workpiece", study.cell.workpiece.reference_holes,
                     LayoutObjectiveOf(objective, study.cell.workpiece.reference_holes), nullptr});
  for (const NamedLayout& u : settings.user_layouts) {
    entries.push_back({u.name, "user", u.holes, LayoutObjectiveOf(objective, u.holes), nullptr});
  }
  const bool per_k = !settings.target_mm && settings.k_min != settings.k_max;
  for (const SearchOutcome& s : searches) {
    if (!per_k && s.layouts.front().k != chosen_k) continue;
    const int take = per_k ? 1 : settings.verify;
    int taken = 0;
    for (std::size_t i = 0; i < s.layouts.size() && taken < take; ++i) {
      const FoundLayout& f = s.layouts[i];
      if (!f.feasible) continue;
      entries.push_back({"k" + std::to_string(f.k) + "_rank" + std::to_string(taken + 1), "found",
                         f.holes, f.objective_mm, &f});
      ++taken;
    }
  }
  for (const SearchOutcome& s : searches) {
    for (const FoundLayout& f : s.layouts) {
      if (!f.converged) {
        warnings << "warning: k = " << f.k << ", start " << f.start << ": " << f.status << "\n";
      }
      if (!f.feasible) {
        warnings << "warning: k = " << f.k << ", start " << f.start
                 << ": ended infeasible (constraint violated by "
                 << FormatNumber(f.max_violation_mm) << " mm); not verified\n";
      }
    }
  }

  // 3. The full Monte Carlo of each, on common random numbers.
  progress.AddToTotal((static_cast<std::int64_t>(entries.size()) - planned) * study.samples);
  const InverseKinematics ik = MakeInverseKinematics(study);
  std::vector<HoleValue> values = LayoutRunValues(settings.metrics);
  values.push_back(HoleConformance(study.spec));
  const std::size_t metrics = settings.metrics.size();
  const std::size_t conformance_index = metrics + 2;
  std::vector<LayoutRun> runs;
  for (const Entry& e : entries) {
    runs.push_back(RunLayout(study, ik, e.holes, values, progress));  // throws if interrupted
  }
  StudyOutcome outcome;
  outcome.samples_done = progress.done();
  outcome.samples_total = progress.total();

  // 4. Paired differences to the workpiece's layout; the winner is the
  // found layout with the lowest Monte Carlo panel p95 of the first metric.
  const int holes = static_cast<int>(study.cell.workpiece.drill_holes.size());
  const int resamples = settings.bootstrap_resamples;
  std::vector<std::vector<LayoutDifference>> differences(entries.size());
  std::vector<PairedComparison> conformance(entries.size());
  std::size_t winner = entries.size();
  for (std::size_t l = 0; l < entries.size(); ++l) {
    progress.Phase("paired bootstrap: layout " + std::to_string(l + 1) + " of " +
                   std::to_string(entries.size()) + ", " + std::to_string(resamples) +
                   " resamples");
    for (std::size_t m = 0; m < metrics; ++m) {
      differences[l].push_back(CompareLayouts(runs[0].result.values[m], runs[l].result.values[m],
                                              holes, resamples, settings.confidence, study.seed,
                                              progress.interrupt()));
      progress.ThrowIfInterrupted();
    }
    PairedDifference c;
    const std::vector<double> x = SampleMeans(runs[0].result.values[conformance_index], holes);
    const std::vector<double> y = SampleMeans(runs[l].result.values[conformance_index], holes);
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!std::isnan(x[i]) && !std::isnan(y[i])) c.Add(100.0 * x[i], 100.0 * y[i]);
    }
    conformance[l] = c.Compare(settings.confidence);
    if (entries[l].role != "found") continue;
    const double p95 = differences[l][0].p95.quantile_y;
    if (winner == entries.size() || p95 < differences[winner][0].p95.quantile_y ||
        (p95 == differences[winner][0].p95.quantile_y &&
         entries[l].objective_mm < entries[winner].objective_mm)) {
      winner = l;
    }
  }

  // 5. Reports.
  const char* objective_name = LayoutObjectiveName(settings.objective);
  const char* component_name = FrameErrorComponentName(settings.component);
  std::ostringstream main_csv, holes_csv, search_csv, winner_csv;
  {
    CsvWriter csv(main_csv);
    std::vector<std::string> header = {
        "layout",        "role",   "k",      "objective", "error", "objective_mm",
        "search_status", "winner", "metric", "unit",      "n"};
    for (const char* name : {"mean", "p95", "p99", "holes_conformance_pct", "p95_diff"})
      AddEstimateColumns(&header, name);
    header.insert(header.end(), {"p95_diff_unpaired_ci_lo", "p95_diff_unpaired_ci_hi"});
    AddEstimateColumns(&header, "holes_conformance_diff_pct");
    header.insert(header.end(), {"reference_holes_mm", "u_flags"});
    csv.Header(header);
    const UncertaintySettings& unc = study.uncertainty;
    for (std::size_t l = 0; l < entries.size(); ++l) {
      const Entry& e = entries[l];
      const RunStatistics& s = runs[l].result.statistics;
      for (std::size_t m = 0; m < metrics; ++m) {
        const Metric metric = settings.metrics[m];
        const MetricStatistics& stat = s.Panel(Stage::kCompensated, metric);
        std::vector<std::string> flags;
        csv.Text(e.name).Text(e.role).Integer(static_cast<std::int64_t>(e.holes.size()));
        csv.Text(objective_name).Text(component_name).Number(e.objective_mm);
        csv.Text(e.found ? e.found->status : "").Text(l == winner ? "true" : "false");
        csv.Text(MetricName(metric)).Text(MetricUnit(metric)).Integer(stat.count());
        if (stat.count() == 0) {
          for (int k = 0; k < 3 * 4; ++k) csv.Empty();
        } else {
          WritePanelMeanAndQuantiles(csv, s, metric, unc, &flags);
        }
        WriteEstimate(csv, HolesConformancePct(s, unc.confidence), 0.0, unc,
                      "holes_conformance_pct", &flags);
        const QuantileDifference& d = differences[l][m].p95;
        WriteEstimate(csv, DifferenceEstimate(d), 0.0, unc, "p95_diff", &flags);
        csv.Number(d.unpaired_ci_lo).Number(d.unpaired_ci_hi);
        WriteEstimate(csv, DifferenceEstimate(conformance[l].paired), 0.0, unc,
                      "holes_conformance_diff_pct", &flags);
        csv.Text(HoleList(e.holes));
        WriteFlags(csv, flags);
        csv.EndRow();
      }
    }
  }
  {
    // Every reference hole of every verified layout, with its surface
    // coordinates where the search placed it.
    CsvWriter csv(holes_csv);
    csv.Header({"layout", "hole_id", "zone", "u_mm", "v_mm", "x_mm", "y_mm", "z_mm", "normal_x",
                "normal_y", "normal_z"});
    for (const Entry& e : entries) {
      for (std::size_t i = 0; i < e.holes.size(); ++i) {
        const ReferenceHole& h = e.holes[i];
        csv.Text(e.name).Text(h.id);
        const bool uv = e.found && i < e.found->uv_mm.size();
        if (uv) {
          csv.Text(e.found->zones[i]).Number(e.found->uv_mm[i].x()).Number(e.found->uv_mm[i].y());
        } else if (study.workpiece_surface && !settings.discrete) {
          const Vec2 c = study.workpiece_surface->Coordinates(h.position_mm);
          csv.Empty().Number(c.x()).Number(c.y());
        } else {
          csv.Empty().Empty().Empty();
        }
        csv.Number(h.position_mm.x()).Number(h.position_mm.y()).Number(h.position_mm.z());
        csv.Number(h.normal.x()).Number(h.normal.y()).Number(h.normal.z());
        csv.EndRow();
      }
    }
  }
  {
    // Every distinct layout the search ended on, verified or not.
    CsvWriter csv(search_csv);
    csv.Header({"k", "rank", "start", "objective_mm", "status", "converged", "feasible",
                "max_violation_mm", "verified_as", "reference_holes_mm"});
    for (const SearchOutcome& s : searches) {
      for (std::size_t i = 0; i < s.layouts.size(); ++i) {
        const FoundLayout& f = s.layouts[i];
        std::string verified;
        for (const Entry& e : entries) verified = e.found == &f ? e.name : verified;
        csv.Integer(f.k).Integer(static_cast<std::int64_t>(i + 1)).Integer(f.start);
        csv.Number(f.objective_mm).Text(f.status).Text(f.converged ? "true" : "false");
        csv.Text(f.feasible ? "true" : "false").Number(f.max_violation_mm).Text(verified);
        csv.Text(HoleList(f.holes)).EndRow();
      }
    }
  }
  const Entry& best = entries[winner];
  {
    CsvWriter csv(winner_csv);
    WriteLayoutHolesHeader(csv, settings.metrics);
    WriteLayoutHolesRows(csv, study, best.name, best.holes, runs[winner].result, settings.metrics);
  }
  const Metric first = settings.metrics.front();
  const LayoutDifference& wd = differences[winner][0];
  std::ostringstream comments;
  comments << "# Reference-hole layout '" << best.name << "' found by posebudget (study '"
           << study.name << "', type layout_optimisation, seed " << study.seed << ").\n"
           << "# First-order objective (" << objective_name << ", " << component_name
           << " frame-error): " << FormatNumber(best.objective_mm) << " mm; workpiece layout "
           << FormatNumber(entries[0].objective_mm) << " mm.\n"
           << "# Monte Carlo (" << study.samples << " samples): panel p95 of " << MetricName(first)
           << " " << FormatNumber(wd.p95.quantile_y) << " " << MetricUnit(first)
           << ", paired difference to the workpiece layout " << FormatNumber(wd.p95.estimate)
           << " [" << FormatNumber(wd.p95.ci_lo) << ", " << FormatNumber(wd.p95.ci_hi) << "].\n"
           << "# Paste into the workpiece piece in place of its reference_holes.\n";
  const std::string best_yaml = BestLayoutYaml(best.holes, comments.str());

  ReportWriter writer(study, options.output_directory, options.write_html);
  writer.Open("layout_optimisation.csv") << main_csv.str();
  writer.Open("layout_optimisation_holes.csv") << holes_csv.str();
  writer.Open("layout_search.csv") << search_csv.str();
  writer.Open("best_layout_holes.csv") << winner_csv.str();
  writer.Open("best_layout.yaml") << best_yaml;
  writer.WriteRunReports(runs[0].result.statistics);
  writer.Commit(progress.Total(), &runs[0].result.statistics);
  outcome.directory = writer.directory();
  outcome.reports = writer.names();

  summary << "search: " << evaluations << " layouts evaluated in " << FormatFixed(search_seconds, 3)
          << " s (" << FormatFixed(search_seconds > 0 ? evaluations / search_seconds : 0.0, 0)
          << " layouts/s), objective " << objective_name << " of the " << component_name
          << " frame error\n";
  if (settings.target_mm) {
    summary << "smallest k meeting " << FormatNumber(*settings.target_mm)
            << " mm: " << (target_met ? std::to_string(chosen_k) : std::string("none")) << "\n";
  }
  summary << warnings.str();
  summary << progress.done() << " samples simulated (" << study.samples << " per layout)\n";
  summary << "objective (mm) and panel p95 of " << MetricName(first) << " (" << MetricUnit(first)
          << "), paired difference to the workpiece layout; holes conformance (%):\n";
  for (std::size_t l = 0; l < entries.size(); ++l) {
    const LayoutDifference& d = differences[l][0];
    summary << "  " << entries[l].name << (l == winner ? " (best)" : "") << ": "
            << FormatFixed(entries[l].objective_mm, 5) << ", " << FormatFixed(d.p95.quantile_y, 4);
    if (l > 0) {
      summary << " (" << (d.p95.estimate >= 0 ? "+" : "") << FormatFixed(d.p95.estimate, 4) << " ["
              << FormatFixed(d.p95.ci_lo, 4) << ", " << FormatFixed(d.p95.ci_hi, 4) << "])";
    }
    summary << "; " << FormatFixed(conformance[l].mean_y, 2);
    if (l > 0) {
      const DifferenceInterval& c = conformance[l].paired;
      summary << " (" << (c.estimate >= 0 ? "+" : "") << FormatFixed(c.estimate, 2) << " ["
              << FormatFixed(c.ci_lo, 2) << ", " << FormatFixed(c.ci_hi, 2) << "])";
    }
    summary << "\n";
  }
  summary << "best layout: " << best.name << ": " << HoleList(best.holes) << "\n";
  outcome.summary = summary.str();
  return outcome;
}

std::vector<MemoryPart> LayoutOptimisationMemory(const Study& study, const MemoryContext& c) {
  const std::uint64_t e = static_cast<std::uint64_t>(LayoutOptimisationRuns(study));
  const std::uint64_t m = study.layout_optimisation.metrics.size();
  return {ValuesMemory(e * (m + 3), c.samples, c.holes, c.samples_key),
          KeptMemory(e, c.per_run, "layout_optimisation.verify", "layouts"),
          BootstrapMemory(c.samples, c.holes, c.threads, c.samples_key)};
}

}  // namespace posebudget
