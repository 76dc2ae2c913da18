// type: sweep — one or two parameters over a list or range, every point on
// common random numbers, and the allocation question answered directly:
// the largest value of the (first) swept parameter at which the panel
// conformance still meets a required level.
//
// Under common random numbers the conformance is a deterministic, stepwise
// function of the parameter (a sample's hole either passes or not), and for
// a tolerance it falls as the tolerance grows. The answer is bracketed
// between sweep points and refined by bisection, each probe a full run on
// the same samples; derivative-free optimisers gain nothing on a step
// function, bisection is exact on it.
#pragma once

#include <vector>

#include "study/run/memory_estimate.h"

#include "study/run/study_analysis.h"
#include "study/run/variant_runs.h"

namespace posebudget {

std::int64_t SweepSamples(const Study& study);
// One analysis of the sweep study at its samples (see study/study_analysis.h).
StudyAnalysis AnalyseSweepStudy(const Study& study, StudyProgress& progress);

// What the study holds beyond its running statistics (StudyTypeEntry::memory).
std::vector<MemoryPart> SweepMemory(const Study& study, const MemoryContext& c);

}  // namespace posebudget
