// CSV as RFC 4180 has it: comma-separated, fields with a comma, quote or line
// break are quoted and quotes doubled; one header row.
#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace posebudget {

std::string CsvQuote(std::string_view field);

class CsvWriter {
 public:
  explicit CsvWriter(std::ostream& out) : out_(out) {}

  void Header(std::initializer_list<std::string_view> columns);
  void Header(const std::vector<std::string>& columns);
  CsvWriter& Text(std::string_view text);
  // Shortest round-trip. A non-finite value (an unknown mean, a quantile
  // beyond the statistics' range) is a missing value: an empty cell, so no
  // report ever holds a NaN or an inf.
  CsvWriter& Number(double value);
  CsvWriter& NumberAtResolution(double value, double resolution);  // see FormatAtResolution
  CsvWriter& Integer(std::int64_t value);
  CsvWriter& Empty();  // a missing value is an empty cell
  void EndRow();

 private:
  void Separator();
  std::ostream& out_;
  bool row_started_ = false;
};

struct CsvRow {
  int line = 0;  // 1-based line of the row's first character
  std::vector<std::string> fields;
  // 1-based column (in characters, UTF-8 aware) of each field's first
  // character on its line, for messages.
  std::vector<int> columns;
};

class CsvError : public std::runtime_error {
 public:
  CsvError(const std::string& file, int line, const std::string& message)
      : CsvError(file, line, 0, message) {}
  // "file:line:column: message" (the column left out when 0).
  CsvError(const std::string& file, int line, int column, const std::string& message)
      : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) +
                           (line > 0 && column > 0 ? ":" + std::to_string(column) : std::string()) +
                           ": " + message) {}
};

// Parses CSV text; blank lines are skipped. Throws CsvError (naming `file`
// and the line) on an unterminated quote or text after a closing quote.
std::vector<CsvRow> ParseCsv(const std::string& text, const std::string& file);
// As ParseCsv, handing each row to `on_row` as it is read (which may move
// from it), so that a large file is never held as a whole vector of rows.
void ParseCsvRows(const std::string& text, const std::string& file,
                  const std::function<void(CsvRow&)>& on_row);
// As ParseCsvRows with another field separator (';' where spreadsheets
// write a decimal comma).
void ParseCsvRows(const std::string& text, const std::string& file, char separator,
                  const std::function<void(CsvRow&)>& on_row);
// A file's text as the parsers take it: a leading UTF-8 byte-order mark is
// skipped; throws CsvError, with the reason, if it cannot be read.
std::string ReadCsvText(const std::string& path);
// Reads and parses a file (a leading UTF-8 byte-order mark is skipped);
// throws CsvError, with the reason, if it cannot be read.
std::vector<CsvRow> ReadCsvFile(const std::string& path);
// ReadCsvFile's rows one at a time (see ParseCsvRows).
void ForEachCsvFileRow(const std::string& path, const std::function<void(const CsvRow&)>& visit);

}  // namespace posebudget
