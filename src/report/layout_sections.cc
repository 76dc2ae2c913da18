// layouts: paired p95 differences per layout with their CIs, a panel map
// per layout with its reference holes, and leave-one-out bars.
#include <algorithm>

#include "io/input_error.h"
#include "report/report_context.h"

namespace posebudget {
namespace {

const char* kLeaveOneOutTemplate = R"json({
  "data": {"name": "leave_one_out.csv"},
  "transform": [{"calculate": "datum.layout + ' without ' + datum.removed_hole", "as": "case"}],
  "facet": {"row": {"field": "metric", "type": "nominal", "title": null, "sort": null,
                     "header": {"labelAngle": 0, "labelAlign": "left", "labelFontWeight": "bold"}}},
  "spec": {
    "width": 480, "height": {"step": 18},
    "encoding": {"y": {"field": "case", "type": "nominal", "sort": null, "title": null}},
    "layer": [
      {"mark": {"type": "bar", "color": "#f58518", "tooltip": true},
       "encoding": {"x": {"field": "p95_change", "type": "quantitative",
                          "title": "change of the panel p95 when the hole is lost (mm or deg, the metric's unit)"}}},
      {"mark": {"type": "rule", "color": "#7f2704", "strokeWidth": 1.5},
       "encoding": {"x": {"field": "p95_change_ci_lo", "type": "quantitative"}, "x2": {"field": "p95_change_ci_hi"}}},
      {"transform": [{"filter": "datum.usable !== true && datum.usable !== 'true'"}],
       "mark": {"type": "text", "align": "left", "color": "#d62728", "dx": 4},
       "encoding": {"x": {"datum": 0}, "text": {"value": "no frame without this hole"}}}
    ]
  },
  "resolve": {"scale": {"x": "independent"}}
})json";

}  // namespace

std::vector<ReportSection> LayoutSections(const ReportContext& context) {
  const CsvTable& layouts = context.RequireTable("layouts.csv");
  for (const char* c :
       {"layout", "metric", "p95", "p95_diff", "p95_diff_ci_lo", "p95_diff_ci_hi"}) {
    layouts.RequireColumn(c);
  }
  layouts.CheckNumbers({"n", "mean", "p95", "p99", "max", "spec_limit", "conformance_pct",
                        "holes_conformance_pct", "p95_diff", "p95_diff_ci_lo", "p95_diff_ci_hi",
                        "p95_diff_unpaired_ci_lo", "p95_diff_unpaired_ci_hi"});
  const std::size_t layout_c = layouts.RequireColumn("layout");
  const std::size_t metric_c = layouts.RequireColumn("metric");
  const std::size_t diff_c = layouts.RequireColumn("p95_diff");
  const std::size_t unit_c = layouts.RequireColumn("unit");
  std::vector<std::string> names;
  std::vector<std::string> metrics;
  for (std::size_t r = 0; r < layouts.row_count(); ++r) {
    if (std::find(names.begin(), names.end(), layouts.Cell(r, layout_c)) == names.end()) {
      names.push_back(layouts.Cell(r, layout_c));
    }
    if (std::find(metrics.begin(), metrics.end(), layouts.Cell(r, metric_c)) == metrics.end()) {
      metrics.push_back(layouts.Cell(r, metric_c));
    }
  }
  if (names.empty()) {
    throw InputError(layouts.name() +
                     ":1: no rows, only the header: a layouts report lists at least its "
                     "baseline layout (cut short or edited by hand?)");
  }
  // Headline per metric: the layout with the lowest paired p95 difference,
  // called best only when its interval lies wholly below zero.
  for (const std::string& metric : metrics) {
    std::optional<std::size_t> best;
    for (std::size_t r = 0; r < layouts.row_count(); ++r) {
      if (layouts.Cell(r, metric_c) != metric) continue;
      // An unknown difference (empty: no hole drilled) cannot be best.
      const std::optional<double> diff = layouts.OptionalNumber(r, diff_c);
      if (!diff) continue;
      if (!best || *diff < *layouts.OptionalNumber(*best, diff_c)) best = r;
    }
    if (!best) continue;
    const std::string unit = layouts.Cell(*best, unit_c);
    const bool resolved = IntervalSign(layouts, *best, "p95_diff") < 0;
    Headline h;
    h.text_html = HtmlEscape(metric) + ": " +
                  (resolved ? "best layout <b>" : "no difference resolved; lowest p95 <b>") +
                  HtmlEscape(layouts.Cell(*best, layout_c)) + "</b>, panel p95 " +
                  ValueWithU(layouts, *best, "p95", 4, unit) + ", difference " +
                  WithUncertainty(layouts, *best, "p95_diff", 4, " " + unit) +
                  " against " + HtmlEscape(names.front()) +
                  (resolved ? "" : " (the interval holds zero)");
    h.source = "layouts.csv";
    h.match = {{"layout", layouts.Cell(*best, layout_c)}, {"metric", metric}};
    h.column = "p95_diff";
    h.value = layouts.Cell(*best, diff_c);
    h.decimals = 4;
    context.headlines.push_back(h);
  }

  ReportSection section;
  section.title = "Reference-hole layouts";
  section.intro_html =
      "<p>Every layout ran on the same samples, so differences are paired (bootstrap over whole "
      "samples). Left of the dotted zero line is better than the baseline layout (" +
      HtmlEscape(names.front()) + "); a layout is called best only when its interval excludes zero.</p>";
  std::string cut;
  JsonValue panels = JsonValue::MakeArray();
  PushP95Panels(layouts, "layouts.csv", "layout", names.front(), metrics, &panels, &cut);
  ChartBlock diff = ForestChart("Panel p95 against the baseline layout", "layouts.csv",
                                std::move(panels), cut);
  section.charts.push_back(std::move(diff));

  if (context.Table("layout_holes.csv")) {
    const JsonValue* variants = context.manifest().FindPath("resolved_study.layouts.variants");
    const JsonValue* workpiece_refs =
        context.manifest().FindPath("resolved_study.workpiece.reference_holes");
    for (const std::string& name : names) {
      const JsonValue* refs = workpiece_refs;
      if (variants && variants->is_array()) {
        for (const JsonValue& v : variants->items()) {
          const JsonValue* n = v.Find("name");
          const JsonValue* holes = v.Find("reference_holes");
          if (n && n->is_string() && n->string() == name && holes && holes->is_array()) {
            refs = holes;
          }
        }
      }
      section.charts.push_back(PanelMapChart(context, "layout_holes.csv", name,
                                             ReferenceHoleValues(context, refs, name),
                                             "Panel map, layout " + name));
    }
  }
  if (context.Table("leave_one_out.csv")) {
    const CsvTable& loo = *context.Table("leave_one_out.csv");
    for (const char* c : {"layout", "removed_hole", "metric", "usable", "p95_change",
                          "p95_change_ci_lo", "p95_change_ci_hi"}) {
      loo.RequireColumn(c);
    }
    loo.CheckNumbers({"p95", "p95_change", "p95_change_ci_lo", "p95_change_ci_hi"});
    ChartBlock chart;
    chart.title = "Leave one out: losing a reference hole";
    chart.how_to_read_html =
        "How much the panel p95 grows when one reference hole is lost (damaged, hidden from the "
        "tracker), with its paired CI. A long bar marks a hole the layout depends on; 'no frame' "
        "means the remaining holes cannot define the workpiece frame.";
    chart.spec = SpecFromTemplate(kLeaveOneOutTemplate);
    chart.datasets = {"leave_one_out.csv"};
    section.charts.push_back(std::move(chart));
  }
  std::vector<ReportSection> sections = {std::move(section)};
  if (context.Table("summary.csv")) {
    sections.push_back(RunSection(context, "Baseline layout (" + names.front() + "): the run"));
  }
  return sections;
}

}  // namespace posebudget
