// capability.csv: process capability of the drilled holes, per hole and for
// the panel, along the axes of each hole's Tag frame (signed compensated
// residual along Tag X, Tag Y and the normal: countersink depth, + deeper).
#pragma once

#include <ostream>

#include "simulation/run_statistics.h"
#include "study/config/study.h"

namespace posebudget {

// Rows: the panel first, then every drill hole; for each, the three axes
// with n, the mean (bias) and sd, the spec limits, Ppk and the ppm out of
// spec, with the uncertainty columns of the mean and the ppm.
void WriteCapabilityCsv(const Study& study, const RunStatistics& statistics, std::ostream& out);

}  // namespace posebudget
