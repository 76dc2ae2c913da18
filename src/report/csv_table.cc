#include "report/csv_table.h"

#include <cmath>
#include <cstdlib>

#include "io/input_error.h"
#include "io/json_writer.h"
#include "io/number_format.h"

namespace posebudget {

CsvTable::CsvTable(const std::string& name, const std::string& text) : name_(name) {
  try {
    rows_ = ParseCsv(text, name);
  } catch (const CsvError& error) {
    throw InputError(error.what());
  }
  if (rows_.empty()) throw InputError(name + ": empty file, no header row");
  header_ = rows_.front().fields;
  rows_.erase(rows_.begin());
  for (std::size_t c = 0; c < header_.size(); ++c) {
    if (header_[c].empty()) throw InputError(name + ":1: empty column name in the header");
  }
  if (!text.empty() && text.back() != '\n') {
    throw InputError(name + ":" + std::to_string(rows_.empty() ? 1 : rows_.back().line) +
                     ": the file does not end with a line break (truncated?)");
  }
  for (const CsvRow& row : rows_) {
    if (row.fields.size() != header_.size()) {
      throw InputError(name + ":" + std::to_string(row.line) + ": " +
                       std::to_string(row.fields.size()) + " fields, the header has " +
                       std::to_string(header_.size()) + " (truncated or edited by hand?)");
    }
  }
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

const std::string& CsvTable::Cell(std::size_t row, std::size_t column) const {
  return rows_[row].fields[column];
}

double CsvTable::Number(std::size_t row, std::size_t column) const {
  double value = 0.0;
  if (!ParseNumber(Cell(row, column), &value)) {
    throw InputError(name_ + ":" + std::to_string(Line(row)) + ": column '" + header_[column] +
                     "': '" + Cell(row, column) + "' is not a number");
  }
  return value;
}

std::optional<double> CsvTable::OptionalNumber(std::size_t row, std::size_t column) const {
  if (Cell(row, column).empty()) return std::nullopt;
  return Number(row, column);
}

void CsvTable::CheckNumbers(const std::vector<std::string>& columns) const {
  for (const std::string& name : columns) {
    const auto c = Column(name);
    if (!c) continue;
    for (std::size_t r = 0; r < rows_.size(); ++r) OptionalNumber(r, *c);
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
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    bool all = true;
    for (std::size_t k = 0; k < match.size() && all; ++k) {
      all = Cell(r, columns[k]) == match[k].second;
    }
    if (all) return r;
  }
  return std::nullopt;
}

bool CsvTable::IsNumericColumn(std::size_t column) const {
  bool any = false;
  for (const CsvRow& row : rows_) {
    const std::string& cell = row.fields[column];
    if (cell.empty()) continue;
    if (!IsJsonNumber(cell)) return false;
    any = true;
  }
  return any;
}

JsonValue CsvTable::ToJson() const {
  std::vector<bool> numeric(header_.size());
  for (std::size_t c = 0; c < header_.size(); ++c) numeric[c] = IsNumericColumn(c);
  JsonValue rows = JsonValue::MakeArray();
  for (const CsvRow& row : rows_) {
    JsonValue object = JsonValue::MakeObject();
    for (std::size_t c = 0; c < header_.size(); ++c) {
      const std::string& cell = row.fields[c];
      if (numeric[c]) {
        object.Set(header_[c], cell.empty() ? JsonValue() : JsonValue::NumberText(cell));
      } else {
        object.Set(header_[c], JsonValue(cell));
      }
    }
    rows.Push(std::move(object));
  }
  return rows;
}

}  // namespace posebudget
