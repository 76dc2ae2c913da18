#include "study/reports/capability_report.h"

#include <algorithm>

#include "simulation/figure_uncertainty.h"
#include "study/reports/reports.h"

namespace posebudget {
namespace {

Estimate Scaled(Estimate e, double factor) {
  e.value *= factor;
  if (e.u) e.u = *e.u * factor;
  if (e.ci_lo) e.ci_lo = *e.ci_lo * factor;
  if (e.ci_hi) e.ci_hi = *e.ci_hi * factor;
  return e;
}

}  // namespace

void WriteCapabilityCsv(const Study& study, const RunStatistics& statistics, std::ostream& out) {
  const UncertaintySettings& settings = study.uncertainty;
  const double confidence = settings.confidence;
  const SpecLimits& spec = statistics.spec();
  CsvWriter csv(out);
  std::vector<std::string> header = {"scope", "hole_id", "axis", "n"};
  AddEstimateColumns(&header, "mean_mm");
  for (const char* c : {"std_mm", "lsl_mm", "usl_mm", "ppk"}) header.push_back(c);
  AddEstimateColumns(&header, "ppm_out_of_spec");
  header.push_back("u_flags");
  csv.Header(header);

  // `panel`: pooled over every hole of every sample (batch means), else one
  // hole (i.i.d. over samples).
  auto row = [&](const std::string& scope, const std::string& id, int axis, const AxisCapability& c,
                 bool panel) {
    std::vector<std::string> flags;
    const std::int64_t n = c.moments.count();
    csv.Text(scope).Text(id).Text(CapabilityAxisName(axis)).Integer(n);
    if (n == 0) {
      // Every column after n but the flags: mean (4), std, lsl, usl, ppk,
      // ppm (4).
      for (std::size_t k = 4; k + 1 < header.size(); ++k) csv.Empty();
      csv.Text("").EndRow();
      return;
    }
    const double lower = spec.LowerLimit(axis);
    const double upper = spec.UpperLimit(axis);
    const double mean = c.moments.Mean();
    const double sd = c.moments.StandardDeviation();
    const std::size_t a = static_cast<std::size_t>(axis);
    const Estimate mean_estimate =
        panel ? statistics.batches().capability_mean[a].Around(mean, confidence)
              : MeanOfIid(c.moments, confidence);
    WriteEstimate(csv, mean_estimate, 0.0, settings, "mean_mm", &flags);
    csv.Number(sd).Number(lower).Number(upper);
    if (sd > 0) {
      csv.Number(std::min(upper - mean, mean - lower) / (3.0 * sd));
    } else {
      csv.Empty();
      flags.push_back("ppk:zero_spread");
    }
    const std::int64_t out_of_spec = c.below + c.above;
    Estimate ppm;
    if (panel) {
      ppm = statistics.batches().capability_ppm[a].Around(
          1e6 * static_cast<double>(out_of_spec) / static_cast<double>(n), confidence);
      if (ppm.ci_lo) ppm.ci_lo = std::max(0.0, *ppm.ci_lo);
    } else {
      ppm = Scaled(PercentOfIid(out_of_spec, n, confidence), 1e4);
    }
    WriteEstimate(csv, ppm, 0.0, settings, "ppm_out_of_spec", &flags);
    WriteFlags(csv, flags);
    csv.EndRow();
  };
  for (int a = 0; a < kCapabilityAxes; ++a) {
    row("panel", "", a, statistics.PanelCapability()[static_cast<std::size_t>(a)], true);
  }
  const auto& holes = study.cell.workpiece.drill_holes;
  for (int h = 0; h < statistics.hole_count(); ++h) {
    for (int a = 0; a < kCapabilityAxes; ++a) {
      row("hole", holes[static_cast<std::size_t>(h)].id, a,
          statistics.HoleCapability(h)[static_cast<std::size_t>(a)], false);
    }
  }
}

}  // namespace posebudget
