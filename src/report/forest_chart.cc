// A forest plot panel of paired differences with their CIs (scenarios,
// layout_optimisation, layouts): better / worse / no difference resolved
// by whether the interval excludes zero, on an axis one outlier cannot
// stretch.
#include <algorithm>

#include "report/report_context.h"

namespace posebudget {
namespace {

const char* kForestTemplate = R"json({
  "data": {"name": "@DATASET@"},
  "transform": "@TRANSFORM@",
  "title": {"text": "@PANEL_TITLE@", "anchor": "start", "fontSize": 12},
  "width": 520, "height": {"step": 26},
  "layer": [
    {"mark": {"type": "rule", "strokeWidth": 2.5, "clip": true},
     "encoding": {"y": {"field": "@LABEL@", "type": "nominal", "sort": null, "title": null},
                  "x": {"field": "@LO@", "type": "quantitative", "title": "@XTITLE@",
                        "scale": {"domain": "@DOMAIN@", "zero": true}},
                  "x2": {"field": "@HI@"},
                  "color": {"field": "verdict", "type": "nominal", "title": null,
                            "scale": {"domain": ["better", "worse", "no difference resolved"],
                                      "range": ["#2ca02c", "#d62728", "#7f7f7f"]}}}},
    {"mark": {"type": "point", "filled": true, "size": 70, "clip": true},
     "encoding": {"y": {"field": "@LABEL@", "type": "nominal", "sort": null, "title": null},
                  "x": {"field": "@DIFF@", "type": "quantitative"},
                  "color": {"field": "verdict", "type": "nominal"},
                  "tooltip": [{"field": "@LABEL@", "title": "@LABEL_TITLE@"}, {"field": "@DIFF@", "title": "difference"},
                              {"field": "@LO@", "title": "CI from"}, {"field": "@HI@", "title": "CI to"},
                              {"field": "verdict"}]}},
    {"data": {"values": [{}]}, "mark": {"type": "rule", "color": "#000", "strokeDash": [3, 3]},
     "encoding": {"x": {"datum": 0}}}
  ]
})json";

}  // namespace

JsonValue ForestPanel(const ForestRows& rows, const std::string& x_title,
                      const std::string& panel_title, std::string* cut_note) {
  const CsvTable& table = *rows.table;
  const std::string lo = rows.diff + "_ci_lo", hi = rows.diff + "_ci_hi";
  const std::size_t lo_c = table.RequireColumn(lo), hi_c = table.RequireColumn(hi);
  const std::size_t label_c = table.RequireColumn(rows.label);
  std::string filter = "datum[" + VegaString(table.FieldName(rows.label)) + "] !== " +
                       VegaString(rows.exclude_label);
  for (const auto& [column, value] : rows.keep) {
    filter += " && datum[" + VegaString(table.FieldName(column)) + "] === " + VegaString(value);
  }
  std::vector<std::string> labels;
  std::vector<double> los, his;
  for (std::size_t r = 0; r < table.row_count(); ++r) {
    bool kept = table.Cell(r, label_c) != rows.exclude_label;
    for (const auto& [column, value] : rows.keep) {
      kept = kept && table.Cell(r, table.RequireColumn(column)) == value;
    }
    const auto l = table.OptionalNumber(r, lo_c), h = table.OptionalNumber(r, hi_c);
    if (!kept || !l || !h) continue;
    labels.push_back(table.Cell(r, label_c));
    los.push_back(*l);
    his.push_back(*h);
  }
  const RobustRange range = RobustIntervalRange(labels, los, his);
  const double pad = 0.05 * std::max(range.hi - range.lo, 1e-12);
  for (const std::string& cut : range.cut) {
    const std::string name = HtmlEscape(cut);
    if ((", " + *cut_note + ", ").find(", " + name + ", ") != std::string::npos) continue;
    *cut_note += (cut_note->empty() ? "" : ", ") + name;
  }
  const std::string field_lo = table.FieldName(lo), field_hi = table.FieldName(hi);
  const char* below = rows.lower_is_better ? "'better'" : "'worse'";
  const char* above = rows.lower_is_better ? "'worse'" : "'better'";
  const std::string verdict = "datum[" + VegaString(field_hi) + "] < 0 ? " + below + " : datum[" +
                              VegaString(field_lo) + "] > 0 ? " + above +
                              " : 'no difference resolved'";
  JsonValue transform = JsonValue::MakeArray();
  JsonValue f = JsonValue::MakeObject();
  f.Set("filter", filter);
  transform.Push(std::move(f));
  JsonValue c = JsonValue::MakeObject();
  c.Set("calculate", verdict);
  c.Set("as", "verdict");
  transform.Push(std::move(c));
  return SpecFromTemplate(kForestTemplate, {{"DATASET", rows.dataset},
                                            {"TRANSFORM", transform},
                                            {"PANEL_TITLE", AxisTitle(panel_title)},
                                            {"LABEL", table.FieldName(rows.label)},
                                            {"LABEL_TITLE", rows.label},
                                            {"LO", field_lo},
                                            {"HI", field_hi},
                                            {"DIFF", table.FieldName(rows.diff)},
                                            {"XTITLE", AxisTitle(x_title)},
                                            {"DOMAIN", JsonArray({range.lo - pad, range.hi + pad})}});
}

void PushP95Panels(const CsvTable& table, const std::string& dataset, const std::string& label,
                   const std::string& reference, const std::vector<std::string>& metrics,
                   JsonValue* panels, std::string* cut) {
  for (const std::string& metric : metrics) {
    const auto row = table.FindRow({{"metric", metric}});
    const std::string unit = row ? table.Cell(*row, table.RequireColumn("unit")) : "";
    const ForestRows rows{&table, dataset, label, reference, "p95_diff", {{"metric", metric}}, true};
    panels->Push(ForestPanel(rows, "panel p95 minus " + reference + "'s (" + unit + ")",
                             metric + ": panel p95", cut));
  }
}

ChartBlock ForestChart(const std::string& title, const std::string& dataset, JsonValue panels,
                       const std::string& cut) {
  ChartBlock chart;
  chart.title = title;
  chart.how_to_read_html =
      "Every variant ran on the same samples as the reference, so the differences are paired: "
      "point = difference, line = its 95 % paired interval. Green: better, red: worse, grey: the "
      "interval holds zero (no difference resolved).";
  if (!cut.empty()) {
    chart.how_to_read_html += " Off the axis (cut so that it shows the rest): " + cut + ".";
  }
  JsonValue spec = JsonValue::MakeObject();
  spec.Set("vconcat", std::move(panels));
  spec.Set("spacing", 18);
  chart.spec = std::move(spec);
  chart.datasets = {dataset};
  return chart;
}

}  // namespace posebudget
