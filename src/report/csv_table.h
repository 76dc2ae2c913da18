// A report CSV read by its header: columns are found by name, so reports
// that gain columns (uncertainties, new rows) still read. Every row must
// have as many fields as the header; a file cut short or edited by hand is
// reported with its name and line as an InputError.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "io/csv.h"
#include "io/json_value.h"

namespace posebudget {

class CsvTable {
 public:
  // Parses `text`; `name` is used in messages (e.g. "reports/x/holes.csv").
  CsvTable(const std::string& name, const std::string& text);

  const std::string& name() const { return name_; }
  const std::vector<std::string>& header() const { return header_; }
  std::size_t row_count() const { return rows_.size(); }
  bool HasColumn(const std::string& column) const { return Column(column).has_value(); }
  std::optional<std::size_t> Column(const std::string& column) const;
  // Throws InputError naming the file if the column is missing.
  std::size_t RequireColumn(const std::string& column) const;

  const std::string& Cell(std::size_t row, std::size_t column) const;
  int Line(std::size_t row) const { return rows_[row].line; }
  // The cell as a number; InputError (file:line, column) if it is not one.
  double Number(std::size_t row, std::size_t column) const;
  // Empty cell: nullopt; otherwise as Number().
  std::optional<double> OptionalNumber(std::size_t row, std::size_t column) const;
  // Checks that every non-empty cell of each named column (those present)
  // is a number, so that a hand-edited value is reported with its file and
  // line instead of silently becoming text. The columns a section charts.
  void CheckNumbers(const std::vector<std::string>& columns) const;
  // The first row whose cells equal the given (column, value) pairs.
  std::optional<std::size_t> FindRow(
      const std::vector<std::pair<std::string, std::string>>& match) const;

  // The rows as an array of objects keyed by the header. A column whose
  // non-empty cells are all JSON numbers is numeric: its cells are written
  // as the CSV text itself (so values are exactly the CSV's), empty cells
  // as null; every other column is text.
  JsonValue ToJson() const;
  // Whether the column is numeric in ToJson's sense.
  bool IsNumericColumn(std::size_t column) const;

 private:
  std::string name_;
  std::vector<std::string> header_;
  std::vector<CsvRow> rows_;
};


}  // namespace posebudget
