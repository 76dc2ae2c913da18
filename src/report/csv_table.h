// A report CSV read by its header: columns are found by name, so reports
// that gain columns (uncertainties, new rows) still read. Every row must
// have as many fields as the header; a file cut short or edited by hand is
// reported with its name and line as an InputError. The cells are held in
// one buffer (about the file's size again), not as a string per cell.
#pragma once

#include <optional>
#include <string>
#include <string_view>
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
  std::size_t row_count() const { return lines_.size(); }
  bool HasColumn(const std::string& column) const { return Column(column).has_value(); }
  std::optional<std::size_t> Column(const std::string& column) const;
  // Throws InputError naming the file if the column is missing.
  std::size_t RequireColumn(const std::string& column) const;

  std::string Cell(std::size_t row, std::size_t column) const {
    return std::string(CellView(row, column));
  }
  std::string_view CellView(std::size_t row, std::size_t column) const;
  int Line(std::size_t row) const { return lines_[row]; }
  // The cell as a number; InputError (file:line, column) if it is not one.
  double Number(std::size_t row, std::size_t column) const;
  // As Number(), and InputError if |value| > max_abs (`unit` names its
  // unit in the message): a coordinate no input could have given.
  double BoundedNumber(std::size_t row, std::size_t column, double max_abs,
                       const std::string& unit) const;
  // Empty cell: nullopt; otherwise as Number().
  std::optional<double> OptionalNumber(std::size_t row, std::size_t column) const;
  // Checks that every non-empty cell of each named column (those present)
  // is a number, so that a hand-edited value is reported with its file and
  // line instead of silently becoming text. The columns a section charts.
  void CheckNumbers(const std::vector<std::string>& columns) const;
  // The first row whose cells equal the given (column, value) pairs.
  std::optional<std::size_t> FindRow(
      const std::vector<std::pair<std::string, std::string>>& match) const;

  // The name the page's data and chart specs give `column`: the column's
  // own name, but for the characters Vega-Lite reads in a field name ('.',
  // '[', ']', '\\', quotes) and control characters, which become '_' (a
  // suffix _2, _3, ... keeps the names distinct). A hand-edited header
  // thus never breaks the expressions Vega-Lite generates from it.
  const std::string& FieldName(const std::string& column) const;
  const std::string& FieldName(std::size_t column) const { return field_names_[column]; }

  // Appends the rows as a JSON array of objects keyed by FieldName. A
  // column whose non-empty cells are all JSON numbers is numeric: its cells
  // are written as the CSV text itself (so values are exactly the CSV's),
  // empty cells as null; every other column is text. Written straight from
  // the cells, without a JSON value per cell.
  void AppendJson(std::string& out) const;
  // Whether the column is numeric in AppendJson's sense.
  bool IsNumericColumn(std::size_t column) const;

 private:
  std::string name_;
  std::vector<std::string> header_;
  std::vector<std::string> field_names_;
  std::string cells_;              // every cell's text, row by row
  std::vector<std::size_t> ends_;  // where each cell ends in cells_
  std::vector<int> lines_;         // each row's line
};


}  // namespace posebudget
