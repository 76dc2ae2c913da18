#include "study/reports/capability_report.h"

#include <cmath>

#include "simulation/figure_uncertainty.h"
#include "study/reports/reports.h"

namespace posebudget {

void WriteCapabilityCsv(const Study& study, const RunStatistics& statistics, std::ostream& out) {
  const UncertaintySettings& settings = study.uncertainty;
  const double confidence = settings.confidence;
  const SpecLimits& spec = statistics.spec();
  CsvWriter csv(out);
  std::vector<std::string> header = {"scope", "hole_id", "axis", "n"};
  AddEstimateColumns(&header, "mean_mm");
  AddEstimateColumns(&header, "std_mm");
  for (const char* c : {"lsl_mm", "usl_mm"}) header.push_back(c);
  AddEstimateColumns(&header, "ppk");
  AddEstimateColumns(&header, "ppm_out_of_spec");
  header.push_back("u_flags");
  csv.Header(header);

  // `hole`: kPanelScope for the panel (every hole of every sample).
  auto row = [&](const std::string& scope, const std::string& id, int hole, int axis) {
    const AxisCapability& c = hole == kPanelScope
                                  ? statistics.PanelCapability()[static_cast<std::size_t>(axis)]
                                  : statistics.HoleCapability(hole)[static_cast<std::size_t>(axis)];
    std::vector<std::string> flags;
    const std::int64_t n = c.moments.count();
    csv.Text(scope).Text(id).Text(CapabilityAxisName(axis)).Integer(n);
    if (n == 0) {
      // Every column after n but the flags.
      for (std::size_t k = 4; k + 1 < header.size(); ++k) csv.Empty();
      csv.Text("").EndRow();
      return;
    }
    auto figure = [&](CapabilityFigure f, const char* column) {
      const Estimate e = Capability(statistics, f, hole, axis, confidence);
      if (std::isnan(e.value)) {  // Ppk without spread
        csv.Empty().Empty().Empty().Empty();
        flags.push_back(std::string(column) + ":" + e.flag);
        return;
      }
      WriteEstimate(csv, e, 0.0, settings, column, &flags);
    };
    figure(CapabilityFigure::kMean, "mean_mm");
    figure(CapabilityFigure::kStd, "std_mm");
    csv.Number(spec.LowerLimit(axis)).Number(spec.UpperLimit(axis));
    figure(CapabilityFigure::kPpk, "ppk");
    figure(CapabilityFigure::kPpmOutOfSpec, "ppm_out_of_spec");
    WriteFlags(csv, flags);
    csv.EndRow();
  };
  for (int a = 0; a < kCapabilityAxes; ++a) row("panel", "", kPanelScope, a);
  const auto& holes = study.cell.workpiece.drill_holes;
  for (int h = 0; h < statistics.hole_count(); ++h) {
    for (int a = 0; a < kCapabilityAxes; ++a) {
      row("hole", holes[static_cast<std::size_t>(h)].id, h, a);
    }
  }
}

}  // namespace posebudget
