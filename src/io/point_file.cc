#include "io/point_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <unordered_map>

#include "io/csv.h"
#include "io/input_error.h"
#include "io/input_file.h"
#include "io/number_format.h"

namespace posebudget {
namespace {

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string Trim(const std::string& text) {
  const std::size_t begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t") - begin + 1);
}

bool IsHeader(const CsvRow& row) {
  if (row.fields.size() != 4) return false;
  static const char* const kAccepted[2][4] = {{"id", "x", "y", "z"},
                                              {"id", "x_mm", "y_mm", "z_mm"}};
  for (const auto& names : kAccepted) {
    bool match = true;
    for (int i = 0; i < 4; ++i) match = match && Lower(Trim(row.fields[i])) == names[i];
    if (match) return true;
  }
  return false;
}

}  // namespace

std::vector<NamedPoint> ReadPointFile(const std::string& path) {
  std::vector<NamedPoint> points;
  // Row by row (a million-point file is not held as text fields), ids in a
  // hash map: linear in the points.
  std::unordered_map<std::string, int> first_line_of_id;
  std::size_t rows = 0;
  const auto read_row = [&](const CsvRow& row) {
    const auto where = [&] { return path + ":" + std::to_string(row.line) + ": "; };
    if (rows++ == 0 && IsHeader(row)) return;
    if (row.fields.size() != 4) {
      throw InputError(where() + "expected 4 fields (id,x,y,z in mm), found " +
                       std::to_string(row.fields.size()));
    }
    NamedPoint point;
    point.id = Trim(row.fields[0]);
    point.line = row.line;
    if (point.id.empty()) throw InputError(where() + "the point id is empty");
    const auto [it, inserted] = first_line_of_id.emplace(point.id, row.line);
    if (!inserted) {
      throw InputError(where() + "duplicate point id '" + point.id + "' (first on line " +
                       std::to_string(it->second) + ")");
    }
    static const char* const kAxes[3] = {"x", "y", "z"};
    for (int axis = 0; axis < 3; ++axis) {
      if (!ParseNumber(row.fields[axis + 1], &point.position_mm[axis])) {
        throw InputError(where() + kAxes[axis] + " of point '" + point.id + "' is not a number: '" +
                         row.fields[axis + 1] + "'");
      }
      if (std::abs(point.position_mm[axis]) > kMaxLengthMm) {
        throw InputError(where() + kAxes[axis] + " of point '" + point.id + "' is " +
                         Trim(row.fields[axis + 1]) + " mm, outside +-" +
                         FormatNumber(kMaxLengthMm) +
                         " mm (1 km): the best-fit squares coordinates, and beyond this it "
                         "loses its precision or overflows");
      }
    }
    points.push_back(std::move(point));
  };
  try {
    ForEachCsvFileRow(path, read_row);
  } catch (const CsvError& error) {
    throw InputError(error.what());
  }
  if (points.empty()) {
    throw InputError(path + ": " +
                     (rows == 0 ? std::string("the file is empty")
                                   : std::string("the file has a header but no points")) +
                     " (expected rows id,x,y,z in mm)");
  }
  return points;
}

}  // namespace posebudget
