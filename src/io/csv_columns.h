// CSV tables whose columns a header row names, as CAD systems and
// spreadsheets export them: a UTF-8 byte-order mark, CRLF line ends, blank
// lines, quoted fields, and `;` as separator with a decimal comma. Every
// problem is one InputError "file:line:column: message" that never quotes
// the file's contents (a binary or a huge line stays off the terminal).
#pragma once

#include <string>
#include <vector>

#include "io/csv.h"

namespace posebudget {

class CsvColumnTable {
 public:
  // Reads `path`. The first row names the columns (trimmed, case-insensitive);
  // every name in `required` must be there, and any name in neither list is
  // an error at its header cell, as is a repeated one. Rejects a file that
  // looks like YAML (a .yaml/.yml name, a first line "key: value", "---" or
  // "# comment") and a file without data rows. With separator ';' a number
  // may have a decimal comma.
  CsvColumnTable(const std::string& path, char separator, const std::vector<std::string>& required,
                 const std::vector<std::string>& optional, const std::string& what_rows);

  const std::string& path() const { return path_; }
  // SHA-256 (hex) of the file as read, for a manifest.
  const std::string& sha256() const { return sha256_; }
  std::size_t rows() const { return rows_.size(); }
  bool Has(const std::string& column) const { return Index(column) >= 0; }
  int Line(std::size_t row) const { return rows_[row].line; }
  // The trimmed text of a cell.
  std::string Text(std::size_t row, const std::string& column) const;
  // A finite number; else an error at the cell ("column 'x': expected a
  // number").
  double Number(std::size_t row, const std::string& column) const;
  // "file:line:column" of a cell (of the row's first cell for an empty
  // column name).
  std::string Where(std::size_t row, const std::string& column) const;
  int Column(std::size_t row, const std::string& column) const;
  [[noreturn]] void Fail(std::size_t row, const std::string& column,
                         const std::string& message) const;

 private:
  int Index(const std::string& column) const;
  std::string path_;
  std::string sha256_;
  char separator_;
  std::vector<std::string> names_;
  std::vector<CsvRow> rows_;
};

// The separator a config key gives: "," or ";" (and "tab"); false for
// anything else.
bool ParseCsvSeparator(const std::string& text, char* separator);

}  // namespace posebudget
