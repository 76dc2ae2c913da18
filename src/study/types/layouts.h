// type: layouts — where to put the reference holes.
//
// Every layout runs on common random numbers (same seed: the same sample
// sees the same robot, tracker and fitting errors; only the reference-hole
// geometry differs), so differences to the first (baseline) layout are
// paired. Beside the Monte Carlo figure of the workpiece-frame error at each
// drill hole stands its first-order prediction from the layout's geometry
// (the best-fit covariance); leave-one-out and finite-difference runs show
// what losing or moving each reference hole does to the panel's p95.
#pragma once

#include <vector>

#include "study/run/memory_estimate.h"

#include <vector>

#include "geometry/types.h"
#include "study/run/layout_runs.h"
#include "study/run/study_analysis.h"

namespace posebudget {

// Samples the layout study simulates in all.
std::int64_t LayoutSamples(const Study& study);

// One analysis of the layouts study at its samples (see study/study_analysis.h).
StudyAnalysis AnalyseLayoutStudy(const Study& study, StudyProgress& progress);

// What the study holds beyond its running statistics (StudyTypeEntry::memory).
std::vector<MemoryPart> LayoutMemory(const Study& study, const MemoryContext& c);

}  // namespace posebudget
