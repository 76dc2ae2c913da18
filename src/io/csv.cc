#include "io/csv.h"

#include <cmath>

#include "io/input_file.h"
#include "io/number_format.h"

namespace posebudget {

std::string CsvQuote(std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(field);
  std::string quoted = "\"";
  for (const char c : field) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  quoted += '"';
  return quoted;
}

void CsvWriter::Separator() {
  if (row_started_) out_ << ',';
  row_started_ = true;
}

void CsvWriter::Header(std::initializer_list<std::string_view> columns) {
  for (const std::string_view column : columns) Text(column);
  EndRow();
}

void CsvWriter::Header(const std::vector<std::string>& columns) {
  for (const std::string& column : columns) Text(column);
  EndRow();
}

CsvWriter& CsvWriter::Text(std::string_view text) {
  Separator();
  out_ << CsvQuote(text);
  return *this;
}

CsvWriter& CsvWriter::Number(double value) {
  Separator();
  if (std::isfinite(value)) out_ << FormatNumber(value);
  return *this;
}

CsvWriter& CsvWriter::NumberAtResolution(double value, double resolution) {
  Separator();
  if (std::isfinite(value)) out_ << FormatAtResolution(value, resolution);
  return *this;
}

CsvWriter& CsvWriter::Integer(std::int64_t value) {
  Separator();
  out_ << value;
  return *this;
}

CsvWriter& CsvWriter::Empty() {
  Separator();
  return *this;
}

void CsvWriter::EndRow() {
  out_ << '\n';
  row_started_ = false;
}

std::vector<CsvRow> ParseCsv(const std::string& text, const std::string& file) {
  std::vector<CsvRow> rows;
  ParseCsvRows(text, file, [&rows](CsvRow& row) { rows.push_back(std::move(row)); });
  return rows;
}

void ParseCsvRows(const std::string& text, const std::string& file,
                  const std::function<void(CsvRow&)>& on_row) {
  ParseCsvRows(text, file, ',', on_row);
}

void ParseCsvRows(const std::string& text, const std::string& file, char separator,
                  const std::function<void(CsvRow&)>& on_row) {
  CsvRow row;
  std::string field;
  int line = 1;
  row.line = 1;
  // Column of the current character (UTF-8 continuation bytes do not count)
  // and of the current field's start.
  int column = 0;
  int field_column = 1;
  bool in_quotes = false;
  bool after_quote = false;  // just closed a quoted field
  bool row_has_content = false;
  auto end_field = [&] {
    row.fields.push_back(field);
    row.columns.push_back(field_column);
    field.clear();
    after_quote = false;
  };
  auto end_row = [&] {
    end_field();
    if (row_has_content) on_row(row);
    row = CsvRow();
    row_has_content = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++column;
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
          ++column;
        } else {
          in_quotes = false;
          after_quote = true;
        }
      } else {
        if (c == '\n') {
          ++line;
          column = 0;
        }
        field += c;
      }
      continue;
    }
    if (c == separator) {
      end_field();
      field_column = column + 1;
      row_has_content = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      end_row();
      ++line;
      row.line = line;
      column = 0;
      field_column = 1;
    } else if (c == '"' && field.empty() && !after_quote) {
      in_quotes = true;
      row_has_content = true;
    } else if (after_quote) {
      throw CsvError(file, line, column, "text after a closing quote");
    } else {
      field += c;
      if (c != ' ' && c != '\t') row_has_content = true;
    }
  }
  if (in_quotes) throw CsvError(file, row.line, field_column, "unterminated quoted field");
  end_row();
}

std::string ReadCsvText(const std::string& path) {
  std::string content, problem;
  if (!ReadInputFile(path, &content, &problem))
    throw CsvError(path, 0, "cannot open file: " + problem);
  // Spreadsheets on Windows start UTF-8 files with a byte-order mark.
  static const std::string kUtf8Bom = "\xEF\xBB\xBF";
  if (content.compare(0, kUtf8Bom.size(), kUtf8Bom) == 0) content.erase(0, kUtf8Bom.size());
  return content;
}

std::vector<CsvRow> ReadCsvFile(const std::string& path) {
  return ParseCsv(ReadCsvText(path), path);
}

void ForEachCsvFileRow(const std::string& path, const std::function<void(const CsvRow&)>& visit) {
  ParseCsvRows(ReadCsvText(path), path, visit);
}

}  // namespace posebudget
