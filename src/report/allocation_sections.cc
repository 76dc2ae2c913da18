// allocation: the allocated values and costs with their u first, the
// fresh-seed check against the target, the cost-yield points the search
// walked and each parameter's path; the fresh run's charts below.
#include <algorithm>

#include "io/number_format.h"
#include "report/report_context.h"

namespace posebudget {
namespace {

std::string Shown(double value, int decimals) {
  return decimals < 0 ? FormatNumber(value) : Fixed(value, decimals);
}

struct Row {
  const CsvTable* t;
  std::size_t r;
  std::optional<double> Get(const char* column) const {
    const auto c = t->Column(column);
    return c ? t->OptionalNumber(r, *c) : std::nullopt;
  }
  std::string Text(const char* column) const { return t->Cell(r, t->RequireColumn(column)); }
};

// "x ± u [lo, hi] unit" for a row of cost_allocation.csv (value columns),
// the number in a ValueSpan when `span`.
std::string ValueText(const Row& row, const std::string& unit, bool span) {
  const auto value = row.Get("value");
  if (!value) return "";
  const auto u = row.Get("value_u");
  const int d = row.Text("kind") == "conformance" ? 2 : DecimalsForU(u);
  const std::string suffix = unit.empty() ? "" : " " + HtmlEscape(unit);
  std::string out = span ? ValueSpan(*value, d < 0 ? 6 : d) : Shown(*value, d);
  if (span && d < 0) out = "<span class=\"value\">" + FormatNumber(*value) + "</span>";
  if (u) out += " ± " + (*u > 0 ? Shown(*u, d) : std::string("0"));
  const auto lo = row.Get("ci_lo"), hi = row.Get("ci_hi");
  if (lo && hi && *hi > *lo) out += " [" + Shown(*lo, d) + ", " + Shown(*hi, d) + "]";
  return out + suffix;
}

std::string CostText(const Row& row) {
  const auto cost = row.Get("cost");
  if (!cost) return "";
  const auto u = row.Get("cost_u");
  const int d = u && *u > 0 ? DecimalsForU(u) : 2;
  return Fixed(*cost, d) + (u && *u > 0 ? " ± " + Fixed(*u, d) : "");
}

void AddHeadlines(const ReportContext& context, const CsvTable& t) {
  const std::size_t kind_c = t.RequireColumn("kind");
  std::optional<std::size_t> target;
  for (std::size_t r = 0; r < t.row_count(); ++r) if (t.Cell(r, kind_c) == "target") target = r;
  const std::string target_text =
      target ? FormatNumber(t.Number(*target, t.RequireColumn("value"))) + " % (" +
                   HtmlEscape(Row{&t, *target}.Text("status")) + ")"
             : std::string("the target");
  for (std::size_t r = 0; r < t.row_count(); ++r) {
    const Row row{&t, r};
    const std::string kind = t.Cell(r, kind_c), item = row.Text("item");
    Headline h;
    h.source = "cost_allocation.csv";
    h.match = {{"item", item}, {"kind", kind}};
    if (kind == "conformance" && item.find("fresh") != std::string::npos) {
      h.text_html = "Fresh-seed check: <b>" + ValueText(row, "%", true) +
                    "</b> of holes within every limit, against " + target_text + ": <b>" +
                    HtmlEscape(row.Text("status")) + "</b>";
      h.column = "value";
    } else if (kind == "total" && row.Get("cost")) {
      const auto u = row.Get("cost_u");
      const int d = DecimalsForU(u) < 0 ? 2 : DecimalsForU(u);
      h.text_html = "Total cost <b>" + ValueSpan(*row.Get("cost"), d) +
                    (u && *u > 0 ? " ± " + Fixed(*u, d) : "") +
                    "</b> (the study's cost units): " + HtmlEscape(row.Text("status"));
      h.column = "cost";
    } else if (kind == "parameter") {
      h.text_html = HtmlEscape(item) + " = <b>" + ValueText(row, UnitOfPath(item), true) +
                    "</b>, cost " + CostText(row);
      h.column = "value";
    } else {
      continue;
    }
    h.value = t.Cell(r, t.RequireColumn(h.column));
    const int d = DecimalsForU(row.Get(h.column == "cost" ? "cost_u" : "value_u"));
    h.decimals = kind == "conformance" ? 2 : d >= 0 ? d : kind == "total" ? 2 : 6;
    context.headlines.push_back(h);
  }
}

std::string AllocationTable(const CsvTable& t) {
  std::vector<std::vector<std::string>> rows;
  for (std::size_t r = 0; r < t.row_count(); ++r) {
    const Row row{&t, r};
    const std::string item = row.Text("item"), kind = row.Text("kind");
    std::string bounds;
    if (row.Get("lower_bound") && row.Get("upper_bound")) {
      bounds = FormatNumber(*row.Get("lower_bound")) + " to " + FormatNumber(*row.Get("upper_bound"));
    }
    rows.push_back({"<code>" + HtmlEscape(item) + "</code>", HtmlEscape(kind),
                    ValueText(row, kind == "conformance" || kind == "target" ? "%" : UnitOfPath(item), false),
                    bounds, HtmlEscape(row.Text("cost_model")), CostText(row),
                    HtmlEscape(row.Text("status"))});
  }
  return HtmlTableBlock("The allocation (cost_allocation.csv)",
                        {"item", "kind", "value ± u [95 % interval]", "bounds", "cost model",
                         "cost ± u", "status"},
                        rows, false);
}

const char* kFrontierTemplate = R"json({
  "data": {"name": "cost_allocation_search.csv"},
  "width": 560, "height": 320,
  "layer": [
    {"mark": {"type": "line", "color": "#bbb", "strokeWidth": 1},
     "encoding": {"x": {"field": "total_cost", "type": "quantitative", "scale": {"zero": false}, "title": "total cost (study's cost units)"},
                  "y": {"field": "holes_conformance_pct", "type": "quantitative", "scale": {"zero": false}, "title": "holes within every limit (%)"},
                  "order": {"field": "run"}}},
    {"mark": {"type": "rule", "strokeWidth": 1.5},
     "encoding": {"x": {"field": "total_cost", "type": "quantitative"},
                  "y": {"field": "conformance_ci_lo", "type": "quantitative"}, "y2": {"field": "conformance_ci_hi"},
                  "color": {"field": "role", "type": "nominal", "title": "run"}}},
    {"mark": {"type": "point", "filled": true, "size": 70, "tooltip": true},
     "encoding": {"x": {"field": "total_cost", "type": "quantitative"},
                  "y": {"field": "holes_conformance_pct", "type": "quantitative"},
                  "color": {"field": "role", "type": "nominal"},
                  "shape": {"field": "meets_target", "type": "nominal", "title": "meets the target"}}},
    {"data": {"values": [{}]}, "mark": {"type": "rule", "color": "#d62728", "strokeDash": [5, 3], "strokeWidth": 2},
     "encoding": {"y": {"datum": "@TARGET@"}}}
  ]
})json";

const char* kCheckTemplate = R"json({
  "data": {"name": "cost_allocation.csv"},
  "transform": [{"filter": "datum.kind === 'conformance'"},
                {"calculate": "indexof(datum.item, 'fresh') >= 0 ? 'fresh seed (the check)' : 'search seed'", "as": "run"}],
  "width": 480, "height": {"step": 36},
  "layer": [
    {"mark": {"type": "rule", "strokeWidth": 3, "color": "#08519c"},
     "encoding": {"y": {"field": "run", "type": "nominal", "title": null, "sort": null},
                  "x": {"field": "ci_lo", "type": "quantitative", "scale": {"zero": false}, "title": "holes within every limit (%), 95 % interval"},
                  "x2": {"field": "ci_hi"}}},
    {"mark": {"type": "point", "filled": true, "size": 90, "color": "#08519c", "tooltip": true},
     "encoding": {"y": {"field": "run", "type": "nominal", "sort": null}, "x": {"field": "value", "type": "quantitative"}}},
    {"data": {"values": [{}]}, "mark": {"type": "rule", "color": "#d62728", "strokeDash": [5, 3], "strokeWidth": 2},
     "encoding": {"x": {"datum": "@TARGET@"}}}
  ]
})json";

const char* kPathTemplate = R"json({
  "data": {"name": "cost_allocation_search.csv"},
  "transform": [{"fold": "@COLUMNS@", "as": ["parameter", "value"]}],
  "facet": {"row": {"field": "parameter", "type": "nominal", "title": null, "header": {"labelAngle": 0, "labelAlign": "left"}}},
  "spec": {"width": 480, "height": 90,
           "layer": [{"mark": {"type": "line", "color": "#bbb"}, "encoding": {"x": {"field": "run", "type": "quantitative", "title": "run"}, "y": {"field": "value", "type": "quantitative", "scale": {"zero": false}, "title": "value"}}},
                     {"mark": {"type": "point", "filled": true, "tooltip": true}, "encoding": {"x": {"field": "run", "type": "quantitative"}, "y": {"field": "value", "type": "quantitative"}, "color": {"field": "role", "type": "nominal", "title": "run"}}}]},
  "resolve": {"scale": {"y": "independent"}}
})json";

}  // namespace

std::vector<ReportSection> AllocationSections(const ReportContext& context) {
  const CsvTable& t = context.RequireTable("cost_allocation.csv");
  for (const char* c : {"item", "kind", "value", "value_u", "ci_lo", "ci_hi", "cost", "cost_u", "status"})
    t.RequireColumn(c);
  t.CheckNumbers({"value", "value_u", "ci_lo", "ci_hi", "lower_bound", "upper_bound", "cost", "cost_u"});
  AddHeadlines(context, t);
  double target = 0;
  if (const auto row = t.FindRow({{"kind", "target"}})) target = t.Number(*row, t.RequireColumn("value"));
  ReportSection section;
  section.title = "Cost allocation: the cheapest mix that meets the yield";
  section.intro_html =
      "<p>The search trades the parameters' costs (and the loop's cycle time) against the "
      "conformance, then runs the best point once more on fresh samples (seed + 1): that check "
      "decides whether the allocation is confirmed. u: standard uncertainty; intervals 95 %.</p>" +
      AllocationTable(t);
  ChartBlock check;
  check.title = "Fresh-seed check against the target";
  check.how_to_read_html = "The conformance of the best point in the search (study seed) and on fresh "
                           "samples, with their intervals; the dashed red line is the target.";
  check.spec = SpecFromTemplate(kCheckTemplate, {{"TARGET", target}});
  check.datasets = {"cost_allocation.csv"};
  section.charts.push_back(std::move(check));
  if (const CsvTable* search = context.Table("cost_allocation_search.csv")) {
    search->CheckNumbers({"run", "seed", "samples", "parameter_cost", "mean_iterations", "total_cost",
                          "holes_conformance_pct", "conformance_ci_lo", "conformance_ci_hi"});
    ChartBlock frontier;
    frontier.title = "Cost against yield: every run of the search";
    frontier.how_to_read_html =
        "Each run of the search at its total cost and conformance, with the conformance's interval; "
        "the grey line joins the runs in order; the dashed red line is the target. Upper left is "
        "better: the cheapest point whose interval clears the target is the allocation.";
    frontier.spec = SpecFromTemplate(kFrontierTemplate, {{"TARGET", target}});
    frontier.datasets = {"cost_allocation_search.csv"};
    section.charts.push_back(std::move(frontier));
    const auto& header = search->header();
    const auto first = std::find(header.begin(), header.end(), "samples");
    const auto last = std::find(header.begin(), header.end(), "parameter_cost");
    JsonValue columns = JsonValue::MakeArray();
    for (auto it = first == header.end() ? header.end() : first + 1; it < last; ++it)
      columns.Push(search->FieldName(*it));
    if (!columns.items().empty()) {
      ChartBlock path;
      path.title = "Each parameter over the search's runs";
      path.how_to_read_html = "The value of every allocated parameter in each run (design, trust-region "
                              "steps, line search, the fresh-seed check).";
      path.spec = SpecFromTemplate(kPathTemplate, {{"COLUMNS", columns}});
      path.datasets = {"cost_allocation_search.csv"};
      section.charts.push_back(std::move(path));
    }
  }
  std::vector<ReportSection> sections = {std::move(section)};
  if (context.Table("summary.csv")) {
    sections.push_back(RunSection(context, "The allocation on fresh samples: the run"));
  }
  return sections;
}

}  // namespace posebudget
