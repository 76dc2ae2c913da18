#include "io/csv_columns.h"

#include <algorithm>
#include <cctype>

#include "io/input_error.h"
#include "io/number_format.h"
#include "io/sha256.h"

namespace posebudget {
namespace {

std::string Trim(const std::string& text) {
  const std::size_t begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t") - begin + 1);
}

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         Lower(text.substr(text.size() - suffix.size())) == suffix;
}

// A YAML document where a CSV table is expected: named so, or its first
// non-blank line is a comment, a document marker or "key: value" without
// the separator.
bool LooksLikeYaml(const std::string& path, const std::string& text, char separator) {
  if (EndsWith(path, ".yaml") || EndsWith(path, ".yml")) return true;
  const std::size_t begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return false;
  const std::string line = text.substr(begin, text.find_first_of("\r\n", begin) - begin);
  if (line[0] == '#' || line.rfind("---", 0) == 0) return true;
  const std::size_t colon = line.find(": ");
  return colon != std::string::npos && line.find(separator) == std::string::npos;
}

std::string ListNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ",") + name;
  return text;
}

}  // namespace

bool ParseCsvSeparator(const std::string& text, char* separator) {
  if (text == "," || text == ";") {
    *separator = text[0];
    return true;
  }
  if (text == "tab") {
    *separator = '\t';
    return true;
  }
  return false;
}

CsvColumnTable::CsvColumnTable(const std::string& path, char separator,
                               const std::vector<std::string>& required,
                               const std::vector<std::string>& optional,
                               const std::string& what_rows)
    : path_(path), separator_(separator) {
  std::string text;
  try {
    text = ReadCsvText(path);
  } catch (const CsvError& error) {
    throw InputError(error.what());
  }
  sha256_ = Sha256Hex(text);
  if (LooksLikeYaml(path, text, separator)) {
    throw InputError(path + ":1:1: this looks like a YAML file, but a CSV table of " + what_rows +
                     " is expected here (a header row " + ListNames(required) + ", then one row " +
                     "per entry)");
  }
  bool header = true;
  CsvRow header_row;
  try {
    ParseCsvRows(text, path, separator, [&](CsvRow& row) {
      if (header) {
        header_row = std::move(row);
        header = false;
      } else {
        rows_.push_back(std::move(row));
      }
    });
  } catch (const CsvError& error) {
    throw InputError(error.what());
  }
  if (header) throw InputError(path + ":1:1: the file is empty (expected a header row " +
                               ListNames(required) + ")");
  const auto at = [&](std::size_t i) {
    return path + ":" + std::to_string(header_row.line) + ":" +
           std::to_string(header_row.columns[i]) + ": ";
  };
  for (std::size_t i = 0; i < header_row.fields.size(); ++i) {
    const std::string name = Lower(Trim(header_row.fields[i]));
    const bool known = std::find(required.begin(), required.end(), name) != required.end() ||
                       std::find(optional.begin(), optional.end(), name) != optional.end();
    if (!known) {
      throw InputError(at(i) + "unknown column " + std::to_string(i + 1) + " in the header " +
                       "(expected " + ListNames(required) +
                       (optional.empty() ? "" : ", optionally " + ListNames(optional)) + ")");
    }
    if (std::find(names_.begin(), names_.end(), name) != names_.end())
      throw InputError(at(i) + "column '" + name + "' appears twice in the header");
    names_.push_back(name);
  }
  for (const std::string& name : required) {
    if (!Has(name)) {
      throw InputError(path + ":" + std::to_string(header_row.line) + ":1: the header has no '" +
                       name + "' column (expected " + ListNames(required) + ")");
    }
  }
  if (rows_.empty()) throw InputError(at(0) + "the file has a header but no " + what_rows);
  for (const CsvRow& row : rows_) {
    if (row.fields.size() == names_.size()) continue;
    const std::size_t column = std::min(row.fields.size(), names_.size()) - 1;
    throw InputError(path + ":" + std::to_string(row.line) + ":" +
                     std::to_string(row.columns[column]) + ": expected " +
                     std::to_string(names_.size()) + " fields as in the header, found " +
                     std::to_string(row.fields.size()));
  }
}

int CsvColumnTable::Index(const std::string& column) const {
  const auto it = std::find(names_.begin(), names_.end(), column);
  return it == names_.end() ? -1 : static_cast<int>(it - names_.begin());
}

std::string CsvColumnTable::Text(std::size_t row, const std::string& column) const {
  return Trim(rows_[row].fields[static_cast<std::size_t>(Index(column))]);
}

double CsvColumnTable::Number(std::size_t row, const std::string& column) const {
  std::string text = Text(row, column);
  if (separator_ == ';') std::replace(text.begin(), text.end(), ',', '.');
  double value = 0.0;
  if (!ParseNumber(text, &value)) {
    Fail(row, column,
         text.empty() ? "column '" + column + "' is empty: expected a number"
                      : "column '" + column + "': expected a finite number" +
                            (separator_ == ';' ? " (decimal comma or point)" : ""));
  }
  return value;
}

int CsvColumnTable::Column(std::size_t row, const std::string& column) const {
  const int index = column.empty() ? 0 : Index(column);
  return rows_[row].columns[static_cast<std::size_t>(std::max(0, index))];
}

std::string CsvColumnTable::Where(std::size_t row, const std::string& column) const {
  return path_ + ":" + std::to_string(rows_[row].line) + ":" + std::to_string(Column(row, column));
}

void CsvColumnTable::Fail(std::size_t row, const std::string& column,
                          const std::string& message) const {
  throw InputError(Where(row, column) + ": " + message);
}

}  // namespace posebudget
