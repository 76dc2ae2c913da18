// budget: Sobol contributor charts per metric (sorted, Pareto-style) with
// the linear variance shares beside them, and the per-hole total index of
// each metric's top source on the panel.
#include <algorithm>

#include "io/input_limits.h"
#include "report/report_context.h"

namespace posebudget {
namespace {

const char* kContributorTemplate = R"json({
  "data": {"name": "budget.csv"},
  "transform": [{"filter": {"and": [{"field": "metric", "equal": "@METRIC@"}, {"field": "scope", "equal": "panel"}]}}],
  "spacing": 24,
  "hconcat": [
    {"width": 380, "height": {"step": 24},
     "encoding": {"y": {"field": "source", "type": "nominal", "title": null,
                        "sort": {"field": "st", "op": "max", "order": "descending"}}},
     "layer": [
       {"mark": {"type": "bar", "color": "#4c78a8", "opacity": 0.8, "tooltip": true},
        "encoding": {"x": {"field": "st", "type": "quantitative", "title": "total index ST (bar, CI line) and first-order S1 (orange, CI)"}}},
       {"mark": {"type": "rule", "color": "#08306b", "strokeWidth": 2},
        "encoding": {"x": {"field": "st_ci_lo", "type": "quantitative"}, "x2": {"field": "st_ci_hi"}}},
       {"mark": {"type": "rule", "color": "#e6550d", "strokeWidth": 2, "yOffset": 6},
        "encoding": {"x": {"field": "s1_ci_lo", "type": "quantitative"}, "x2": {"field": "s1_ci_hi"}}},
       {"mark": {"type": "point", "filled": true, "color": "#e6550d", "size": 50, "yOffset": 6},
        "encoding": {"x": {"field": "s1", "type": "quantitative"},
                     "tooltip": [{"field": "source"}, {"field": "s1", "format": ".4f"}, {"field": "s1_ci_lo", "format": ".4f"},
                                 {"field": "s1_ci_hi", "format": ".4f"}, {"field": "st", "format": ".4f"},
                                 {"field": "st_ci_lo", "format": ".4f"}, {"field": "st_ci_hi", "format": ".4f"}]}}
     ]},
    {"width": 220, "height": {"step": 24},
     "transform": [
       {"window": [{"op": "sum", "field": "var_share_pct", "as": "cumulative_pct"}], "sort": [{"field": "st", "order": "descending"}]}
     ],
     "encoding": {"y": {"field": "source", "type": "nominal", "axis": null,
                        "sort": {"field": "st", "op": "max", "order": "descending"}}},
     "layer": [
       {"mark": {"type": "bar", "color": "#72b7b2", "tooltip": true},
        "encoding": {"x": {"field": "var_share_pct", "type": "quantitative", "title": "variance share % (bar) and cumulative (line)",
                           "scale": {"domain": [0, 100]}}}},
       {"mark": {"type": "line", "color": "#333", "point": true},
        "encoding": {"x": {"field": "cumulative_pct", "type": "quantitative"}, "order": {"field": "cumulative_pct"}}}
     ]}
  ]
})json";

const char* kHoleIndexTemplate = R"json({
  "data": {"name": "budget.csv"},
  "width": "@WIDTH@", "height": "@HEIGHT@",
  "layer": [
    {"transform": [
       {"filter": {"and": [{"field": "metric", "equal": "@METRIC@"}, {"field": "source", "equal": "@SOURCE@"},
                           {"not": {"field": "scope", "equal": "panel"}}]}},
       {"lookup": "scope", "from": {"data": {"name": "holes.csv"}, "key": "hole_id", "fields": ["x_mm", "y_mm"]}}
     ],
     "mark": {"type": "circle", "size": 150, "stroke": "#333", "strokeWidth": 0.6, "opacity": 1},
     "encoding": {
       "x": {"field": "x_mm", "type": "quantitative", "title": "x in O (mm)", "scale": {"domain": "@XDOMAIN@", "nice": false}},
       "y": {"field": "y_mm", "type": "quantitative", "title": "y in O (mm)", "scale": {"domain": "@YDOMAIN@", "nice": false}},
       "color": {"field": "st", "type": "quantitative", "title": "ST", "scale": {"scheme": "turbo"}},
       "tooltip": [{"field": "scope", "title": "hole"}, {"field": "st", "format": ".4f"}, {"field": "st_ci_lo", "format": ".4f"},
                   {"field": "st_ci_hi", "format": ".4f"}, {"field": "s1", "format": ".4f"}]}},
    {"data": {"values": "@REFS@"},
     "mark": {"type": "point", "shape": "triangle-up", "size": 260, "filled": true, "color": "#000"},
     "encoding": {"x": {"field": "x_mm", "type": "quantitative"}, "y": {"field": "y_mm", "type": "quantitative"},
                  "tooltip": [{"field": "id", "title": "reference hole"}]}}
  ]
})json";

}  // namespace

std::vector<ReportSection> BudgetSections(const ReportContext& context) {
  const CsvTable& budget = context.RequireTable("budget.csv");
  for (const char* c : {"source", "metric", "unit", "scope", "var_share_pct", "s1", "s1_ci_lo",
                        "s1_ci_hi", "st", "st_ci_lo", "st_ci_hi"}) {
    budget.RequireColumn(c);
  }
  budget.CheckNumbers({"var_share_pct", "s1", "s1_ci_lo", "s1_ci_hi", "st", "st_ci_lo", "st_ci_hi",
                       "p95_alone", "p95_without", "p99_alone", "p99_without"});
  const std::size_t metric_c = budget.RequireColumn("metric");
  const std::size_t scope_c = budget.RequireColumn("scope");
  const std::size_t source_c = budget.RequireColumn("source");
  const std::size_t st_c = budget.RequireColumn("st");
  std::vector<std::string> metrics;
  for (std::size_t r = 0; r < budget.row_count(); ++r) {
    if (std::find(metrics.begin(), metrics.end(), budget.Cell(r, metric_c)) == metrics.end()) {
      metrics.push_back(budget.Cell(r, metric_c));
    }
  }
  const JsonValue refs = ReferenceHoleValues(
      context, context.manifest().FindPath("resolved_study.workpiece.reference_holes"), "");
  ReportSection section;
  section.title = "Error budget: which source matters most";
  section.intro_html =
      "<p>Sobol indices of the drilled-hole error over the whole panel (per-hole variances "
      "pooled), with percentile-bootstrap intervals. ST (total index) is the share of variance "
      "that would vanish if the source were exact; S1 the share it explains alone. Because the "
      "loop's stop rule makes the chain non-additive, S1 is much smaller than ST and the STs sum "
      "above 1. The variance share is the linear, 3DCS-style contributor share (variance with "
      "only this source on, as a % of the sum).</p>";
  ReportSection maps;
  maps.title = "Error budget: where the top source acts";
  const CsvTable* holes = context.Table("holes.csv");
  for (const std::string& metric : metrics) {
    // The top source: the panel row with the largest ST.
    std::optional<std::size_t> top;
    for (std::size_t r = 0; r < budget.row_count(); ++r) {
      if (budget.Cell(r, metric_c) != metric || budget.Cell(r, scope_c) != "panel") continue;
      if (!top || budget.Number(r, st_c) > budget.Number(*top, st_c)) top = r;
    }
    if (!top) continue;
    const std::string source = budget.Cell(*top, source_c);
    Headline h;
    h.text_html = HtmlEscape(metric) + ": top contributor <b>" + HtmlEscape(source) + "</b>, ST " +
                  WithUncertainty(budget, *top, "st", 3, "");
    h.source = "budget.csv";
    h.match = {{"metric", metric}, {"scope", "panel"}, {"source", source}};
    h.column = "st";
    h.value = budget.Cell(*top, st_c);
    h.decimals = 3;
    context.headlines.push_back(h);

    ChartBlock chart;
    chart.title = "Contributors to " + metric + " (whole panel)";
    chart.how_to_read_html =
        "Sources sorted by total index, largest first: tighten the top one first. Blue bar and "
        "dark line: ST and its CI; orange dot and line: S1 and its CI. Right: the linear "
        "variance share and its running sum (Pareto).";
    chart.spec = SpecFromTemplate(kContributorTemplate, {{"METRIC", metric}});
    chart.datasets = {"budget.csv"};
    section.charts.push_back(std::move(chart));

    if (!holes) continue;
    Extent extent;
    const std::size_t x = holes->RequireColumn("x_mm"), y = holes->RequireColumn("y_mm");
    for (std::size_t r = 0; r < holes->row_count(); ++r) {
      extent.Add(holes->BoundedNumber(r, x, kMaxLengthMm, "mm"),
                 holes->BoundedNumber(r, y, kMaxLengthMm, "mm"));
    }
    for (const JsonValue& ref : refs.items()) {
      extent.Add(ref.Find("x_mm")->number(), ref.Find("y_mm")->number());
    }
    const double margin =
        0.06 * std::max(extent.x_max - extent.x_min, extent.y_max - extent.y_min) + 1.0;
    const auto [width, height] =
        EqualAspectSize(extent.x_max - extent.x_min + 2 * margin,
                        extent.y_max - extent.y_min + 2 * margin, 420, 520);
    ChartBlock map;
    map.title = "Per-hole ST of " + source + " for " + metric;
    map.how_to_read_html =
        "The total index of the metric's top source at each drill hole (design position in O); "
        "black triangles are the reference holes. Where the colour is high this source decides "
        "the hole.";
    map.spec = SpecFromTemplate(
        kHoleIndexTemplate,
        {{"METRIC", metric},
         {"SOURCE", source},
         {"WIDTH", width},
         {"HEIGHT", height},
         {"XDOMAIN", JsonArray({extent.x_min - margin, extent.x_max + margin})},
         {"YDOMAIN", JsonArray({extent.y_min - margin, extent.y_max + margin})},
         {"REFS", refs}});
    map.datasets = {"budget.csv", "holes.csv"};
    maps.charts.push_back(std::move(map));
  }
  std::vector<ReportSection> sections = {std::move(section)};
  if (!maps.charts.empty()) sections.push_back(std::move(maps));
  if (context.Table("summary.csv")) {
    sections.push_back(RunSection(context, "All sources on: the baseline run"));
  }
  return sections;
}

}  // namespace posebudget
