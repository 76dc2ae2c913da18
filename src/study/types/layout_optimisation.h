// type: layout_optimisation — where the reference holes should go.
//
// A first-order search (optimisation/layout_search.h) proposes layouts that
// minimise the predicted workpiece-frame error at the drill holes; the best
// few, the workpiece piece's own layout and any user layouts are then run
// through the full Monte Carlo chain on common random numbers, so the
// recommendation rests on paired differences of the panel p95 and of the
// conformance, not on the first-order model alone.
#pragma once

#include <vector>

#include "study/run/memory_estimate.h"

#include <string>

#include "study/config/study.h"
#include "study/run/run_options.h"

namespace posebudget {

// Samples the study simulates: study.samples per verified layout.
std::int64_t LayoutOptimisationSamples(const Study& study);

StudyOutcome RunLayoutOptimisationStudy(const Study& study, const StudyRunOptions& options);

// best_layout.yaml: a workpiece piece fragment (reference_holes in the
// workpiece piece's syntax), with comments saying where it came from.
std::string BestLayoutYaml(const std::vector<ReferenceHole>& holes,
                           const std::string& comment_lines);

// What the study holds beyond its running statistics (StudyTypeEntry::memory).
std::vector<MemoryPart> LayoutOptimisationMemory(const Study& study, const MemoryContext& c);

}  // namespace posebudget
