// histograms.csv: the panel histograms of every metric and stage, merged to
// a chart resolution, for the HTML report's histograms.
#pragma once

#include <ostream>

#include "simulation/run_statistics.h"

namespace posebudget {

// About this many bins from 0 to the chart range of a metric and stage.
constexpr int kHistogramChartBins = 50;

// One row per non-empty merged bin: metric, stage, unit, bin_lo, bin_hi,
// count, overflow. Each merged bin is a run of consecutive bins of the
// run's fixed-layout histogram, so its count is exact and its edges are
// edges of that layout. The merged width is a 1-2-5 step near
// range / kHistogramChartBins (a multiple of the linear bin width), where
// range = 1.25 x max(p99.9, spec limit), capped at the maximum. Every value
// beyond the range is counted in one last row with overflow = 1, whose
// bin_hi is the upper edge of the bin holding the maximum. The counts of a
// metric and stage sum to its n in summary.csv.
void WriteHistogramsCsv(const RunStatistics& statistics, std::ostream& out);

}  // namespace posebudget
