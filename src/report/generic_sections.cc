// The fallback for a study type without its own section: every CSV of the
// folder as a table, so that a new study type's report opens (and can be
// read) before it has charts.
#include "report/report_context.h"

namespace posebudget {

std::vector<ReportSection> GenericSections(const ReportContext& context) {
  constexpr std::size_t kMaxRows = 500;  // a page, not a spreadsheet
  ReportSection section;
  section.title = "Reports of this " + context.study_type() + " study";
  section.intro_html = "<p>posebudget has no charts for study type '" +
                       HtmlEscape(context.study_type()) +
                       "' yet; every CSV of the folder is shown as a table.</p>";
  for (const auto& [name, content] : context.files()) {
    if (name.size() < 4 || name.compare(name.size() - 4, 4, ".csv") != 0) continue;
    const CsvTable& table = *context.Table(name);
    std::string html = "<div class=\"table-block\"><h3>" + HtmlEscape(name) + "</h3>";
    if (table.row_count() > kMaxRows) {
      html += "<p class=\"note\">First " + std::to_string(kMaxRows) + " of " +
              std::to_string(table.row_count()) + " rows.</p>";
    }
    html += "<table class=\"data\"><thead><tr>";
    for (const std::string& column : table.header()) html += "<th>" + HtmlEscape(column) + "</th>";
    html += "</tr></thead><tbody>";
    for (std::size_t r = 0; r < table.row_count() && r < kMaxRows; ++r) {
      html += "<tr>";
      for (std::size_t c = 0; c < table.header().size(); ++c) {
        html += "<td>" + HtmlEscape(table.Cell(r, c)) + "</td>";
      }
      html += "</tr>";
    }
    html += "</tbody></table></div>";
    section.tables_html += html;
  }
  return {std::move(section)};
}

}  // namespace posebudget
