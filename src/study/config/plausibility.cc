#include "study/config/plausibility.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "io/number_format.h"

namespace posebudget {
namespace {

constexpr double kPerMicro = 1e-3;  // um -> mm, or mm/m -> um/m the other way
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
const PlausibleRange::Slip kNoSlip{};
const PlausibleRange::Slip kUmAsMm{kPerMicro, "a value in um written as mm"};
const PlausibleRange::Slip kMmAsUm{1.0 / kPerMicro, "a value in mm written as um"};
const PlausibleRange::Slip kMmPerMAsUmPerM{1.0 / kPerMicro, "a value in mm/m written as um/m"};
const PlausibleRange::Slip kRadAsDeg{kDegPerRad, "a value in rad written as deg"};
const PlausibleRange::Slip kArcAsDeg{0.0, "an angle in arc-seconds or mrad written as deg"};
const PlausibleRange::Slip kExponent{0.0,
                                     "a slipped exponent (steel 11.7e-6/K, aluminium 23.1e-6/K)"};
const PlausibleRange::Slip kTemperature{
    0.0, "the temperature itself rather than its difference from the reference temperature"};

// Smallest panel a drilling cell works on, in mm: below it a panel is a
// coupon, and the likely slip is coordinates in cm or inches.
constexpr double kMinPanelExtentMm = 100.0;
constexpr double kMmPerCm = 10.0, kMmPerInch = 25.4;

std::vector<std::string> SplitPath(const std::string& path) {
  std::vector<std::string> segments;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    segments.push_back(path.substr(start, dot == std::string::npos ? dot : dot - start));
    if (dot == std::string::npos) return segments;
    start = dot + 1;
  }
}

// A path segment matches a key equal to it; a '*' in it stands for any
// text ("*" any key, "*_deg" any key ending in "_deg").
bool SegmentMatches(const std::string& segment, const std::string& key) {
  const std::size_t star = segment.find('*');
  if (star == std::string::npos) return segment == key;
  const std::size_t tail = segment.size() - star - 1;
  return key.size() >= star + tail && key.compare(0, star, segment, 0, star) == 0 &&
         key.compare(key.size() - tail, tail, segment, star + 1, tail) == 0;
}

using Visit = std::function<void(const ConfigNode&, const std::string&)>;

// Every number at or below `node` (the parameters of a distribution).
void VisitNumbers(const ConfigNode& node, const std::string& key, const Visit& visit) {
  if (node.kind == ConfigNode::Kind::kScalar) {
    visit(node, key);
  } else if (node.kind == ConfigNode::Kind::kMap) {
    for (const auto& [child_key, child] : node.entries) {
      VisitNumbers(child, key + "." + child_key, visit);
    }
  }
}

void VisitPath(const ConfigNode& node, const std::vector<std::string>& segments, std::size_t at,
               const std::string& key, const Visit& visit) {
  if (at == segments.size()) {
    VisitNumbers(node, key, visit);
    return;
  }
  if (node.kind != ConfigNode::Kind::kMap) return;
  for (const auto& [child_key, child] : node.entries) {
    if (!SegmentMatches(segments[at], child_key)) continue;
    VisitPath(child, segments, at + 1, key.empty() ? child_key : key + "." + child_key, visit);
  }
}

std::string SlipText(double value, const PlausibleRange::Slip& slip, const char* unit) {
  if (*slip.what == '\0') return "";
  if (slip.factor == 0.0) return "; did you mean " + std::string(slip.what) + "?";
  return "; did you mean " + FormatNumber(RoundToSignificant(value * slip.factor, 6)) + " " + unit +
         " (" + slip.what + ")?";
}

void CheckRow(const ConfigNode& tree, const PlausibleRange& row,
              std::vector<StudyWarning>* warnings) {
  VisitPath(tree, SplitPath(row.path), 0, "", [&](const ConfigNode& node, const std::string& key) {
    double value = 0.0;
    if (node.quoted || !ParseNumber(node.scalar, &value) || value == 0.0) return;
    const double magnitude = std::abs(value);
    if (magnitude >= row.low && magnitude <= row.high) return;
    const bool below = magnitude < row.low;
    warnings->push_back({node.mark, key,
                         FormatNumber(value) + " " + row.unit + " is " +
                             (below ? "below" : "above") + " the typical range " +
                             FormatNumber(row.low) + " to " + FormatNumber(row.high) + " " +
                             row.unit + " (" + row.typical + ")" +
                             SlipText(value, below ? row.below : row.above, row.unit)});
  });
}

// The two largest extents of the box around every hole of the panel.
void CheckPanelExtent(const ConfigNode& tree, const WorkpieceDesign& workpiece,
                      std::vector<StudyWarning>* warnings) {
  Vec3 lo = Vec3::Constant(HUGE_VAL), hi = Vec3::Constant(-HUGE_VAL);
  for (const ReferenceHole& h : workpiece.reference_holes) {
    lo = lo.cwiseMin(h.position_mm);
    hi = hi.cwiseMax(h.position_mm);
  }
  for (const DrillHole& h : workpiece.drill_holes) {
    lo = lo.cwiseMin(h.o_T_h.translation());
    hi = hi.cwiseMax(h.o_T_h.translation());
  }
  Vec3 extent = hi - lo;
  std::sort(extent.data(), extent.data() + 3, std::greater<double>());
  if (!(extent[0] < kMinPanelExtentMm)) return;
  const ConfigNode* piece = tree.Find("workpiece");
  const ConfigNode* holes = piece ? piece->Find("reference_holes") : nullptr;
  const auto span = [&](double scale) {
    return FormatNumber(RoundToSignificant(extent[0] * scale, 4)) + " x " +
           FormatNumber(RoundToSignificant(extent[1] * scale, 4)) + " mm";
  };
  warnings->push_back({holes ? holes->mark : SourceMark{}, "workpiece",
                       "the holes span a panel of " + span(1.0) + ", below the typical " +
                           FormatNumber(kMinPanelExtentMm) +
                           " mm to 40 m of a drilled panel; did you mean " + span(kMmPerCm) +
                           " (coordinates in cm) or " + span(kMmPerInch) +
                           " (coordinates in inches)?"});
}

}  // namespace

std::string StudyWarning::Text(const std::string& severity) const {
  return mark.ToString() + ": " + severity + ": " + (key.empty() ? "" : key + ": ") + message;
}

const std::vector<PlausibleRange>& PlausibleRanges() {
  static const std::vector<PlausibleRange> table = {
      {"errors.reference_holes.position_mm", 0.005, 2, "mm",
       "position tolerance of NC-drilled reference holes", kNoSlip, kUmAsMm},
      {"errors.tracker.in_situ_sigma_mm", 0.001, 0.5, "mm", "floor vibration, air turbulence",
       kNoSlip, kUmAsMm},
      {"errors.fitting.*_mm", 0.001, 0.5, "mm",
       "form errors of gauge cylinders and end faces, centring of hole adapters", kNoSlip, kUmAsMm},
      {"errors.ers_survey.position_mm", 0.001, 0.5, "mm", "survey of ERS points", kNoSlip, kUmAsMm},
      {"errors.robot_kinematics.*_mm", 0.01, 5, "mm",
       "DH length errors, calibrated 0.1 mm to uncalibrated 1 mm", kNoSlip, kUmAsMm},
      {"errors.robot_kinematics.*_deg", 1e-4, 0.5, "deg",
       "DH angle errors, calibrated 0.005 deg to uncalibrated 0.05 deg", kNoSlip, kArcAsDeg},
      {"errors.robot_repeatability.rp_mm", 0.005, 1, "mm",
       "ISO 9283 RP of industrial robots; KR 500: 0.08 mm", kNoSlip, kUmAsMm},
      {"errors.robot_repeatability.position_mm", 0.002, 0.5, "mm",
       "per-axis repeatability of industrial robots", kNoSlip, kUmAsMm},
      {"errors.robot_repeatability.orientation_deg", 1e-4, 0.1, "deg",
       "orientation repeatability of industrial robots", kNoSlip, kArcAsDeg},
      {"errors.flange_seats.*_mm", 5e-4, 0.5, "mm", "machined SMR seats and their re-seating",
       kNoSlip, kUmAsMm},
      {"errors.temperature.delta_k", 0.1, 30, "K", "shop swing about the reference temperature",
       kNoSlip, kTemperature},
      {"errors.temperature.*_expansion_per_k", 1e-7, 3e-5, "1/K",
       "invar 1.2e-6/K to aluminium 23.1e-6/K", kExponent, kExponent},
      {"tracker.noise.*.constant_um", 1, 100, "um",
       "constant terms of laser tracker MPEs; AT500 class: 10 and 15 um", kMmAsUm, kNoSlip},
      {"tracker.noise.*.per_m_um", 0.05, 20, "um/m",
       "per-metre terms of laser tracker MPEs; AT500 class: 0.3 and 6 um/m", kMmPerMAsUmPerM,
       kNoSlip},
      {"spec.position*_mm", 0.02, 5, "mm", "hole position tolerances", kNoSlip, kUmAsMm},
      {"spec.normality_deg", 0.05, 5, "deg", "hole normality tolerances", kRadAsDeg, kNoSlip},
      {"spec.rotation_deg", 0.05, 10, "deg", "Tag frame rotation tolerances", kRadAsDeg, kNoSlip},
      {"compensation.position_tolerance_mm", 0.005, 2, "mm", "closed-loop position tolerances",
       kNoSlip, kUmAsMm},
      {"compensation.angle_tolerance_deg", 0.01, 5, "deg", "closed-loop angle tolerances",
       kRadAsDeg, kNoSlip},
  };
  return table;
}

std::vector<StudyWarning> PlausibilityWarnings(const ConfigNode& tree,
                                               const WorkpieceDesign& workpiece) {
  std::vector<StudyWarning> warnings;
  for (const PlausibleRange& row : PlausibleRanges()) CheckRow(tree, row, &warnings);
  CheckPanelExtent(tree, workpiece, &warnings);
  return warnings;
}

}  // namespace posebudget
