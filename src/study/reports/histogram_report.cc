#include "study/reports/histogram_report.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "io/csv.h"

namespace posebudget {
namespace {

// The smallest of 1, 2, 5 x 10^k that is >= x (x > 0).
double NiceStepAtLeast(double x) {
  const double decade = std::pow(10.0, std::floor(std::log10(x)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * decade >= x * (1.0 - 1e-12)) return m * decade;
  }
  return 10.0 * decade;
}

void WriteOne(const MetricStatistics& s, Metric metric, Stage stage, CsvWriter& csv) {
  if (s.count() == 0) return;
  const Histogram& h = s.histogram();
  const HistogramLayout& layout = h.layout();
  const double max = s.moments().Max();
  double range = 1.25 * std::max(s.Quantile(0.999), s.spec_limit().value_or(0.0));
  range = std::min(range, max);
  if (!(range > 0.0)) range = std::max(max, layout.bin_width);
  // A width that is a whole number of linear bins, so merged edges are
  // layout edges in the linear part.
  const std::int64_t per_group = std::max<std::int64_t>(
      1, std::llround(NiceStepAtLeast(range / kHistogramChartBins) / layout.bin_width));
  const double width = static_cast<double>(per_group) * layout.bin_width;
  const std::int64_t fine_bins = std::llround(layout.fine_range / layout.bin_width);
  const std::int64_t overflow_group = static_cast<std::int64_t>(std::ceil(range / width - 1e-9));

  auto group_of = [&](std::size_t bin) {
    const std::int64_t g = static_cast<std::int64_t>(bin) < fine_bins
                               ? static_cast<std::int64_t>(bin) / per_group
                               : static_cast<std::int64_t>(std::floor(h.LowerEdge(bin) / width));
    return std::min(g, overflow_group);
  };
  std::int64_t current = 0;
  std::size_t start = 0;
  std::int64_t count = 0;
  auto flush = [&](std::size_t end) {
    if (count == 0) return;
    csv.Text(MetricName(metric)).Text(StageName(stage)).Text(MetricUnit(metric));
    csv.Number(h.LowerEdge(start)).Number(h.LowerEdge(end)).Integer(count);
    csv.Integer(current == overflow_group ? 1 : 0).EndRow();
  };
  std::size_t bin = 0;
  std::int64_t seen = 0;
  for (; bin < h.memory_bins(); ++bin) {
    const std::int64_t g = std::max(current, group_of(bin));  // monotone across the seam
    if (g != current) {
      if (seen == s.count()) break;  // the group holding the maximum is complete
      flush(bin);
      current = g;
      start = bin;
      count = 0;
    }
    count += h.bin_count(bin);
    seen += h.bin_count(bin);
    if (current == overflow_group && seen == s.count()) {
      ++bin;  // the overflow row ends at the bin holding the maximum
      break;
    }
  }
  flush(bin);
}

}  // namespace

void WriteHistogramsCsv(const RunStatistics& statistics, std::ostream& out) {
  CsvWriter csv(out);
  csv.Header({"metric", "stage", "unit", "bin_lo", "bin_hi", "count", "overflow"});
  for (int m = 0; m < kMetricCount; ++m) {
    for (int s = 0; s < kStageCount; ++s) {
      const Metric metric = static_cast<Metric>(m);
      const Stage stage = static_cast<Stage>(s);
      WriteOne(statistics.Panel(stage, metric), metric, stage, csv);
    }
  }
}

}  // namespace posebudget
