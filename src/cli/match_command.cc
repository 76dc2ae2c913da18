// posebudget match: best-fit measured points to nominal ones and print the
// deviation, for the shop floor.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "io/csv.h"
#include "io/input_error.h"
#include "io/input_file.h"
#include "io/number_format.h"
#include "io/point_file.h"
#include "metrology/point_match.h"

namespace posebudget::cli {
namespace {

struct MatchArguments {
  std::string nominal_file;
  std::string measured_file;
  std::string at;
  std::string format = "text";
  bool scale = false;
};

Vec3 ParsePoint(const std::string& text) {
  Vec3 p;
  std::size_t start = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const std::size_t comma = text.find(',', start);
    const bool last = axis == 2;
    if (last != (comma == std::string::npos)) {
      throw InputError("--at: expected three comma-separated numbers X,Y,Z in mm, got '" + text +
                       "'");
    }
    const std::string field = text.substr(start, last ? std::string::npos : comma - start);
    if (!ParseNumber(field, &p[axis])) {
      throw InputError("--at: '" + field + "' is not a number (expected X,Y,Z in mm)");
    }
    if (std::abs(p[axis]) > kMaxLengthMm) {
      throw InputError("--at: '" + field + "' is outside +-" + FormatNumber(kMaxLengthMm) +
                       " mm (1 km), the range of a coordinate");
    }
    start = comma + 1;
  }
  return p;
}

std::string Column(double value, int width = 11, int digits = 4) {
  std::string text = FormatFixed(value, digits);
  if (static_cast<int>(text.size()) < width) text.insert(0, width - text.size(), ' ');
  return text;
}

// The points MatchPoints paired, for the residuals (computed as they are
// printed, never all held).
struct MatchedPoints {
  const std::vector<NamedPoint>& nominal;
  const std::vector<NamedPoint>& measured;
};

void PrintText(const PointMatch& m, const MatchedPoints& points, const MatchArguments& args,
               std::ostream& out) {
  out << "best-fit of " << points.nominal.size() << " points: measured = D * nominal"
      << (args.scale ? " (with scale)" : " (rigid)") << "\n"
      << "  nominal:  " << args.nominal_file << "\n  measured: " << args.measured_file << "\n\n";
  const Vec3& c = m.nominal_centroid_mm;
  const std::string centroid_label = "at centroid (" + FormatFixed(c.x(), 3) + ", " +
                                     FormatFixed(c.y(), 3) + ", " + FormatFixed(c.z(), 3) + ")";
  const std::string point_label = "at " + args.at;
  const std::size_t width = std::max(centroid_label.size(), point_label.size()) + 2;
  out << "translation (mm)" << std::string(width - 14, ' ')
      << "        dx         dy         dz        |d|\n";
  auto row = [&](const std::string& label, const Vec3& d) {
    std::string padded = label;
    padded.resize(width, ' ');
    out << "  " << padded << Column(d.x()) << Column(d.y()) << Column(d.z()) << Column(d.norm())
        << "\n";
  };
  row(centroid_label, m.translation_at_centroid_mm);
  if (m.translation_at_point_mm) row(point_label, *m.translation_at_point_mm);
  out << "\nrotation angle (deg)          " << FormatFixed(m.rotation_angle_deg, 6) << "\n"
      << "Euler ZYX rz, ry, rx (deg)    " << FormatFixed(m.euler_zyx_deg[0], 6) << ", "
      << FormatFixed(m.euler_zyx_deg[1], 6) << ", " << FormatFixed(m.euler_zyx_deg[2], 6) << "\n";
  if (args.scale) out << "scale                         " << FormatFixed(m.fit.scale, 9) << "\n";
  out << "\nresiduals: measured - D * nominal (mm)\n"
      << "  id                 dx         dy         dz        |r|\n";
  std::string id;
  for (std::size_t i = 0; i < points.nominal.size(); ++i) {
    const Vec3 r = PointMatchResidual(m, points.nominal, points.measured, i);
    id = points.nominal[i].id;
    if (id.size() < 12) id.resize(12, ' ');
    out << "  " << id << Column(r.x()) << Column(r.y()) << Column(r.z()) << Column(r.norm())
        << "\n";
  }
  out << "\nrms " << FormatFixed(m.rms_mm, 4) << " mm, max " << FormatFixed(m.max_mm, 4) << " mm\n";
}

// Long ("tidy") form: one value per row, so a spreadsheet or script can pick
// any quantity without knowing a layout.
void PrintCsv(const PointMatch& m, const MatchedPoints& points, const MatchArguments& args,
              std::ostream& out) {
  CsvWriter csv(out);
  csv.Header({"quantity", "point_id", "axis", "value", "unit"});
  auto vector_rows = [&](const std::string& quantity, const std::string& id, const Vec3& v) {
    static const char* const kAxes[3] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
      csv.Text(quantity).Text(id).Text(kAxes[i]).Number(v[i]).Text("mm");
      csv.EndRow();
    }
    csv.Text(quantity).Text(id).Text("norm").Number(v.norm()).Text("mm");
    csv.EndRow();
  };
  vector_rows("centroid", "", m.nominal_centroid_mm);
  vector_rows("translation_at_centroid", "", m.translation_at_centroid_mm);
  if (m.translation_at_point_mm) {
    vector_rows("evaluation_point", "", ParsePoint(args.at));
    vector_rows("translation_at_point", "", *m.translation_at_point_mm);
  }
  csv.Text("rotation_angle").Text("").Text("").Number(m.rotation_angle_deg).Text("deg");
  csv.EndRow();
  static const char* const kEuler[3] = {"rz", "ry", "rx"};
  for (int i = 0; i < 3; ++i) {
    csv.Text("euler_zyx").Text("").Text(kEuler[i]).Number(m.euler_zyx_deg[i]).Text("deg");
    csv.EndRow();
  }
  csv.Text("scale").Text("").Text("").Number(m.fit.scale).Text("1");
  csv.EndRow();
  for (std::size_t i = 0; i < points.nominal.size(); ++i) {
    vector_rows("residual", points.nominal[i].id,
                PointMatchResidual(m, points.nominal, points.measured, i));
  }
  csv.Text("rms").Text("").Text("").Number(m.rms_mm).Text("mm");
  csv.EndRow();
  csv.Text("max").Text("").Text("").Number(m.max_mm).Text("mm");
  csv.EndRow();
}

}  // namespace

CommandAction AddMatchCommand(CLI::App& app) {
  auto args = std::make_shared<MatchArguments>();
  CLI::App* command = app.add_subcommand(
      "match",
      "Best-fit measured points to nominal ones (paired by id) and print the deviation D "
      "(measured = D * nominal): translation at the centroid and at --at, rotation angle, ZYX "
      "Euler angles, per-point residuals, RMS and max. Point files: CSV rows id,x,y,z in mm, "
      "optional header.");
  command->add_option("--nominal", args->nominal_file, "Nominal (theoretical) points, CSV")
      ->required();
  command->add_option("--measured", args->measured_file, "Measured points, CSV")->required();
  command->add_option("--at", args->at, "Also report the translation at this point: X,Y,Z (mm)");
  command->add_option("--format", args->format, "Output format")
      ->check(CLI::IsMember({"text", "csv"}));
  command->add_flag("--scale", args->scale,
                    "Fit a uniform scale too (temperature expansion); default rigid");
  return [command, args]() -> int {
    if (!command->parsed()) return -1;
    PointMatchOptions options;
    options.estimate_scale = args->scale;
    if (!args->at.empty()) options.evaluation_point = ParsePoint(args->at);
    const std::vector<NamedPoint> nominal = ReadPointFile(args->nominal_file);
    const std::vector<NamedPoint> measured = ReadPointFile(args->measured_file);
    const PointMatch match =
        MatchPoints(nominal, args->nominal_file, measured, args->measured_file, options);
    const MatchedPoints points{nominal, measured};
    if (args->format == "csv") {
      PrintCsv(match, points, *args, std::cout);
    } else {
      PrintText(match, points, *args, std::cout);
    }
    return 0;
  };
}

}  // namespace posebudget::cli
