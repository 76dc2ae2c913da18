#include "report/csv_table.h"

#include <cmath>
#include <cstdlib>
#include <set>

#include "io/input_error.h"
#include "io/json_writer.h"
#include "io/number_format.h"

namespace posebudget {
namespace {

// What Vega-Lite reads in a field name: '.' and brackets are paths into
// nested objects, '\' escapes the next character, and its generated
// expressions quote the name. Control characters have no place in a name.
bool IsFieldNameSafe(char c) {
  return !(c == '.' || c == '[' || c == ']' || c == '\\' || c == '"' || c == '\'' ||
           static_cast<unsigned char>(c) < 0x20 || c == 0x7f);
}

// The header's names, each safe as a Vega-Lite field name and distinct: a
// safe name is kept, an unsafe character becomes '_' with a suffix if the
// result is taken.
std::vector<std::string> FieldNames(const std::vector<std::string>& header) {
  std::set<std::string> taken;
  for (const std::string& name : header) {
    bool safe = true;
    for (const char c : name) safe = safe && IsFieldNameSafe(c);
    if (safe) taken.insert(name);
  }
  std::vector<std::string> names;
  for (const std::string& name : header) {
    std::string field = name;
    for (char& c : field) {
      if (!IsFieldNameSafe(c)) c = '_';
    }
    if (field != name) {
      const std::string stem = field;
      for (int k = 2; taken.count(field); ++k) field = stem + "_" + std::to_string(k);
      taken.insert(field);
    }
    names.push_back(field);
  }
  return names;
}

}  // namespace

CsvTable::CsvTable(const std::string& name, const std::string& text) : name_(name) {
  bool have_header = false;
  int bad_line = 0;  // the first row whose field count is not the header's
  std::size_t bad_fields = 0;
  int last_line = 1;
  try {
    ParseCsvRows(text, name, [&](CsvRow& row) {
      last_line = row.line;
      if (!have_header) {
        header_ = std::move(row.fields);
        have_header = true;
        return;
      }
      if (bad_line) return;
      if (row.fields.size() != header_.size()) {
        bad_line = row.line;
        bad_fields = row.fields.size();
        return;
      }
      for (const std::string& field : row.fields) {
        cells_ += field;
        ends_.push_back(cells_.size());
      }
      lines_.push_back(row.line);
    });
  } catch (const CsvError& error) {
    throw InputError(error.what());
  }
  if (!have_header) throw InputError(name + ": empty file, no header row");
  for (std::size_t c = 0; c < header_.size(); ++c) {
    if (header_[c].empty()) throw InputError(name + ":1: empty column name in the header");
  }
  if (!text.empty() && text.back() != '\n') {
    throw InputError(name + ":" + std::to_string(last_line) +
                     ": the file does not end with a line break (truncated?)");
  }
  if (bad_line) {
    throw InputError(name + ":" + std::to_string(bad_line) + ": " + std::to_string(bad_fields) +
                     " fields, the header has " + std::to_string(header_.size()) +
                     " (truncated or edited by hand?)");
  }
  cells_.shrink_to_fit();
  field_names_ = FieldNames(header_);
}

std::optional<std::size_t> CsvTable::Column(const std::string& column) const {
  for (std::size_t c = 0; c < header_.size(); ++c) {
    if (header_[c] == column) return c;
  }
  return std::nullopt;
}

std::size_t CsvTable::RequireColumn(const std::string& column) const {
  const auto c = Column(column);
  if (!c) throw InputError(name_ + ":1: no column '" + column + "' in the header");
  return *c;
}

const std::string& CsvTable::FieldName(const std::string& column) const {
  return field_names_[RequireColumn(column)];
}

std::string_view CsvTable::CellView(std::size_t row, std::size_t column) const {
  const std::size_t index = row * header_.size() + column;
  const std::size_t begin = index == 0 ? 0 : ends_[index - 1];
  return std::string_view(cells_).substr(begin, ends_[index] - begin);
}

double CsvTable::Number(std::size_t row, std::size_t column) const {
  double value = 0.0;
  const std::string cell = Cell(row, column);
  if (!ParseNumber(cell, &value)) {
    throw InputError(name_ + ":" + std::to_string(Line(row)) + ": column '" + header_[column] +
                     "': '" + cell + "' is not a number");
  }
  return value;
}

double CsvTable::BoundedNumber(std::size_t row, std::size_t column, double max_abs,
                               const std::string& unit) const {
  const double value = Number(row, column);
  if (std::abs(value) > max_abs) {
    throw InputError(name_ + ":" + std::to_string(Line(row)) + ": column '" + header_[column] +
                     "': " + Cell(row, column) + " lies beyond +-" + FormatNumber(max_abs) + " " +
                     unit + ", the most any input may give");
  }
  return value;
}

std::optional<double> CsvTable::OptionalNumber(std::size_t row, std::size_t column) const {
  if (CellView(row, column).empty()) return std::nullopt;
  return Number(row, column);
}

void CsvTable::CheckNumbers(const std::vector<std::string>& columns) const {
  for (const std::string& name : columns) {
    const auto c = Column(name);
    if (!c) continue;
    for (std::size_t r = 0; r < row_count(); ++r) OptionalNumber(r, *c);
  }
}

std::optional<std::size_t> CsvTable::FindRow(
    const std::vector<std::pair<std::string, std::string>>& match) const {
  std::vector<std::size_t> columns;
  for (const auto& [column, value] : match) {
    const auto c = Column(column);
    if (!c) return std::nullopt;
    columns.push_back(*c);
  }
  for (std::size_t r = 0; r < row_count(); ++r) {
    bool all = true;
    for (std::size_t k = 0; k < match.size() && all; ++k) {
      all = CellView(r, columns[k]) == match[k].second;
    }
    if (all) return r;
  }
  return std::nullopt;
}

bool CsvTable::IsNumericColumn(std::size_t column) const {
  bool any = false;
  for (std::size_t r = 0; r < row_count(); ++r) {
    const std::string_view cell = CellView(r, column);
    if (cell.empty()) continue;
    if (!IsJsonNumber(std::string(cell))) return false;
    any = true;
  }
  return any;
}

void CsvTable::AppendJson(std::string& out) const {
  std::vector<bool> numeric(header_.size());
  std::vector<std::string> keys(header_.size());
  for (std::size_t c = 0; c < header_.size(); ++c) {
    numeric[c] = IsNumericColumn(c);
    keys[c] = JsonQuote(field_names_[c]) + ":";
  }
  out += '[';
  for (std::size_t r = 0; r < row_count(); ++r) {
    out += r == 0 ? "{" : ",{";
    for (std::size_t c = 0; c < header_.size(); ++c) {
      if (c > 0) out += ',';
      out += keys[c];
      const std::string_view cell = CellView(r, c);
      if (!numeric[c]) {
        out += JsonQuote(std::string(cell));
      } else if (cell.empty()) {
        out += "null";
      } else {
        out += cell;
      }
    }
    out += '}';
  }
  out += ']';
}

}  // namespace posebudget
