#include "study/config/hole_list.h"

#include <filesystem>
#include <memory>
#include <unordered_map>

#include "geometry/pose_math.h"
#include "io/csv_columns.h"
#include "io/input_limits.h"
#include "io/number_format.h"
#include "study/config/piece_configs.h"

namespace posebudget {
namespace {

constexpr double kMmPerInch = 25.4;
// An x-axis (given or projected) closer than this to the normal (the sine
// of the angle between them) leaves the Tag frame undefined: the YAML
// drill holes' limit.
constexpr double kMinAxisSine = 1e-3;
// A hole's distance to the declared surface beyond which it is off it:
// CAD exports round to 1e-3..1e-4 mm, a wrong surface is off by millimetres.
constexpr double kDefaultSurfaceToleranceMm = 0.1;

struct CsvListSettings {
  std::string path;
  char separator = ',';
  double scale_mm = 1.0;  // per file unit
  double normal_sign = 1.0;
  std::string units, normals;
};

// The file as opened and its digest, in the resolved study (the manifest).
void RecordFile(const ConfigReader& m, const CsvColumnTable& t) {
  if (ConfigNode* resolved = m.resolved()) {
    resolved->Set("opened", ConfigNode::Scalar(t.path()));
    resolved->Set("sha256", ConfigNode::Scalar(t.sha256()));
    resolved->Set("rows", ConfigNode::Scalar(std::to_string(t.rows())));
  }
}

// The path relative to the file that names it.
std::string PathNextTo(const ConfigNode& node, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path given(path);
  if (given.is_absolute() || !node.mark.file) return given.lexically_normal().string();
  return (fs::path(*node.mark.file).parent_path() / given).lexically_normal().string();
}

CsvListSettings ReadListSettings(const ConfigReader& m, bool needs_normals) {
  CsvListSettings s;
  const std::string csv = m.String("csv");
  if (csv.empty()) m.Fail("csv", "expected the path of a CSV file");
  s.path = PathNextTo(*m.Node("csv"), csv);
  if (!ParseCsvSeparator(m.String("separator", ","), &s.separator)) {
    m.Fail("separator", "expected ',' or ';' (with a decimal comma) or tab");
  }
  s.units = m.Choice("units", {"mm", "in"});
  s.scale_mm = s.units == "in" ? kMmPerInch : 1.0;
  if (needs_normals) {
    s.normals = m.Choice("normals", {"into_skin", "out_of_skin"});
    s.normal_sign = s.normals == "out_of_skin" ? -1.0 : 1.0;
  }
  return s;
}

Vec3 ReadCsvPoint(const CsvColumnTable& t, std::size_t row, double scale_mm) {
  Vec3 p;
  static const char* const kNames[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    p[i] = scale_mm * t.Number(row, kNames[i]);
    if (std::abs(p[i]) > kMaxLengthMm) {
      t.Fail(row, kNames[i],
             std::string("column '") + kNames[i] + "' lies beyond +-" +
                 FormatNumber(kMaxLengthMm) + " mm (1 km), the limit of any coordinate");
    }
  }
  return p;
}

// A unit vector from three columns; zero length is an error at the first.
Vec3 ReadCsvDirection(const CsvColumnTable& t, std::size_t row, const char* const names[3],
                      const std::string& what) {
  const Vec3 v(t.Number(row, names[0]), t.Number(row, names[1]), t.Number(row, names[2]));
  const double largest = v.cwiseAbs().maxCoeff();
  if (!(largest > 0.0)) t.Fail(row, names[0], "the " + what + " has zero length");
  return (v / largest).normalized();
}

std::string Id(const CsvColumnTable& t, std::size_t row,
               std::unordered_map<std::string, int>* first_line) {
  const std::string id = t.Text(row, "id");
  if (id.empty()) t.Fail(row, "id", "the id is empty");
  const auto [it, inserted] = first_line->emplace(id, t.Line(row));
  if (!inserted) {
    t.Fail(row, "id", "duplicate id (first on line " + std::to_string(it->second) + ")");
  }
  return id;
}

void Summarise(const std::string& key, const CsvListSettings& s, const std::vector<Vec3>& points,
               ImportedHoleList* imported) {
  Vec3 lo = points.front(), hi = lo;
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  auto box = [](const Vec3& v) {
    return "[" + FormatAtResolution(v.x(), 1e-3) + ", " + FormatAtResolution(v.y(), 1e-3) + ", " +
           FormatAtResolution(v.z(), 1e-3) + "]";
  };
  imported->key = key;
  imported->path = s.path;
  imported->summary = key + ": " + std::to_string(points.size()) + " holes from " + s.path +
                      " (units " + s.units +
                      (s.normals.empty() ? std::string() : ", normals " + s.normals) +
                      "), bounding box " + box(lo) + " to " + box(hi) + " mm";
}

double ReadSurfaceTolerance(const ConfigReader& m) {
  return m.Number("surface_tolerance_mm", kDefaultSurfaceToleranceMm,
                  Within(kMaxLengthMm, GreaterThan(0)));
}

}  // namespace

bool IsCsvHoleList(const ConfigReader& parent, const std::string& key) {
  const ConfigNode* node = parent.node().Find(key);
  return node && node->kind == ConfigNode::Kind::kMap && node->Find("csv");
}

std::vector<DrillHole> ReadDrillHoleCsv(const ConfigReader& parent, const std::string& key,
                                        ImportedHoleList* imported) {
  std::vector<DrillHole> holes;
  parent.ReadMap(key, [&](const ConfigReader& m) {
    const CsvListSettings s = ReadListSettings(m, true);
    imported->surface_tolerance_mm = ReadSurfaceTolerance(m);
    std::optional<Vec3> project;
    m.ReadOptionalMap("x_axis", [&](const ConfigReader& x) { project = ReadDirection(x, "project"); });
    const CsvColumnTable t(s.path, s.separator, {"id", "x", "y", "z", "nx", "ny", "nz"},
                           {"xx", "xy", "xz"}, "drill holes");
    RecordFile(m, t);
    const auto file = std::make_shared<const std::string>(t.path());
    const bool given_x = t.Has("xx") || t.Has("xy") || t.Has("xz");
    if (given_x && !(t.Has("xx") && t.Has("xy") && t.Has("xz")))
      t.Fail(0, "", "an x-axis needs all three columns xx, xy, xz");
    if (given_x && project)
      m.Fail("x_axis", "the file gives each hole's x-axis (xx, xy, xz): drop this rule or them");
    if (!given_x && !project) {
      m.Fail("csv", "the file has no x-axis columns (xx, xy, xz): give a rule, "
                    "x_axis: {project: [x, y, z]}");
    }
    static const char* const kNormal[3] = {"nx", "ny", "nz"};
    static const char* const kAxis[3] = {"xx", "xy", "xz"};
    std::unordered_map<std::string, int> first_line;
    std::vector<Vec3> points;
    holes.reserve(t.rows());
    for (std::size_t row = 0; row < t.rows(); ++row) {
      DrillHole hole;
      hole.id = Id(t, row, &first_line);
      const Vec3 position = ReadCsvPoint(t, row, s.scale_mm);
      const Vec3 z = s.normal_sign * ReadCsvDirection(t, row, kNormal, "normal (nx, ny, nz)");
      const Vec3 x = given_x ? ReadCsvDirection(t, row, kAxis, "x-axis (xx, xy, xz)") : *project;
      if (z.cross(x).norm() < kMinAxisSine) {
        t.Fail(row, given_x ? "xx" : "nx",
               given_x ? "the x-axis is parallel to the normal"
                       : "x_axis.project is parallel to this hole's normal: its projection "
                         "onto the hole's plane is undefined");
      }
      hole.o_T_h = MakePose(FrameFromZAndApproximateX(z, x), position);
      holes.push_back(hole);
      points.push_back(position);
      imported->rows.push_back(SourceMark{file, t.Line(row), t.Column(row, "x")});
    }
    Summarise(key, s, points, imported);
  });
  return holes;
}

std::vector<ReferenceHole> ReadReferenceHoleCsv(const ConfigReader& parent, const std::string& key,
                                                ImportedHoleList* imported) {
  std::vector<ReferenceHole> holes;
  parent.ReadMap(key, [&](const ConfigReader& m) {
    // The normal only spans the plane the hole's error lies in: its sign
    // does not matter, so `normals` is optional here.
    CsvListSettings s = ReadListSettings(m, false);
    if (m.Has("normals")) s.normals = m.Choice("normals", {"into_skin", "out_of_skin"});
    imported->surface_tolerance_mm = ReadSurfaceTolerance(m);
    const CsvColumnTable t(s.path, s.separator, {"id", "x", "y", "z", "nx", "ny", "nz"}, {},
                           "reference holes");
    RecordFile(m, t);
    const auto file = std::make_shared<const std::string>(t.path());
    static const char* const kNormal[3] = {"nx", "ny", "nz"};
    std::unordered_map<std::string, int> first_line;
    std::vector<Vec3> points;
    for (std::size_t row = 0; row < t.rows(); ++row) {
      ReferenceHole hole;
      hole.id = Id(t, row, &first_line);
      hole.position_mm = ReadCsvPoint(t, row, s.scale_mm);
      hole.normal = ReadCsvDirection(t, row, kNormal, "normal (nx, ny, nz)");
      holes.push_back(hole);
      points.push_back(hole.position_mm);
      imported->rows.push_back(SourceMark{file, t.Line(row), t.Column(row, "x")});
    }
    Summarise(key, s, points, imported);
  });
  ValidateReferenceHoles(parent, key, holes);
  return holes;
}

void CheckHolesOnSurface(const WorkpieceSurface& surface, const ImportedHoleList& list,
                         const std::vector<Vec3>& positions_mm) {
  for (std::size_t i = 0; i < positions_mm.size() && i < list.rows.size(); ++i) {
    double distance_mm = 0.0;
    surface.Coordinates(positions_mm[i], &distance_mm);
    if (std::abs(distance_mm) > list.surface_tolerance_mm) {
      throw InputError(list.rows[i].ToString() + ": the hole lies " + FormatAtResolution(distance_mm, 1e-3) +
                       " mm off the workpiece's surface, more than " + list.key +
                       ".surface_tolerance_mm (" + FormatNumber(list.surface_tolerance_mm) +
                       " mm)");
    }
  }
}

AsBuiltDeviations ReadAsBuiltCsv(const ConfigReader& parent, const std::string& key) {
  AsBuiltDeviations result;
  parent.ReadMap(key, [&](const ConfigReader& m) {
    const CsvListSettings s = ReadListSettings(m, false);
    result.path = s.path;
    result.where = m.Node("csv")->mark.ToString();
    const CsvColumnTable t(s.path, s.separator, {"id", "dx", "dy", "dz"}, {},
                           "as-built reference hole deviations");
    RecordFile(m, t);
    std::unordered_map<std::string, int> first_line;
    static const char* const kNames[3] = {"dx", "dy", "dz"};
    for (std::size_t row = 0; row < t.rows(); ++row) {
      AsBuiltDeviation d;
      d.id = Id(t, row, &first_line);
      for (int i = 0; i < 3; ++i) {
        d.deviation_mm[i] = s.scale_mm * t.Number(row, kNames[i]);
        if (std::abs(d.deviation_mm[i]) > kMaxErrorMm) {
          t.Fail(row, kNames[i], "a deviation beyond +-" + FormatNumber(kMaxErrorMm) +
                                     " mm, the limit of any error");
        }
      }
      d.where = t.Where(row, "id");
      result.holes.push_back(d);
    }
  });
  return result;
}

void ApplyAsBuilt(const AsBuiltDeviations& as_built, std::vector<ReferenceHole>* holes) {
  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < holes->size(); ++i) index.emplace((*holes)[i].id, i);
  for (const AsBuiltDeviation& d : as_built.holes) {
    const auto it = index.find(d.id);
    if (it == index.end()) {
      throw InputError(d.where + ": this id is none of the workpiece's reference holes");
    }
    (*holes)[it->second].as_built_deviation_mm = d.deviation_mm;
  }
  for (const ReferenceHole& hole : *holes) {
    if (!hole.as_built_deviation_mm) {
      throw InputError(as_built.where + ": errors.reference_holes.as_built: " + as_built.path +
                       " has no row for reference hole '" + hole.id +
                       "' (as-built deviations replace the sampled error of every hole)");
    }
  }
}

}  // namespace posebudget
