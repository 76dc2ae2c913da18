// type: allocation — the cheapest mix of tolerances and loop settings that
// keeps the drilled holes' conformance.
//
// Each parameter is a path into the study (as in a sweep) with bounds and a
// cost model (reciprocal a + b/t, exponential a + b exp(-c t), or a table,
// piecewise linear); the loop's cycle time counts as a cost per mean
// correction per hole, so delta_p is traded against yield. The goal is the
// least total cost with the conformance of holes within every spec limit at
// or above the target at the lower end of its confidence interval.
//
// Under common random numbers that conformance is a step function of the
// parameters, useless to a gradient or simplex. The search therefore fits
// smooth surrogates to full Monte Carlo runs on common random numbers,
// weighted towards the current point: the conformance c enters as the index
// y = -1 / ln(1 - c), which for a 2-D Gaussian error of mean square S and a
// limit L is exactly S / L^2 (c = 1 - exp(-L^2 / S)), fitted linear in the
// squared parameters (the drilled-error variance is linear in the squared
// tolerances where the chain is linear); the mean corrections per hole are
// fitted linear in the same terms. NLopt's COBYLA minimises the cost on
// them within a trust region, every proposed step is verified by a Monte
// Carlo run and accepted only if that run meets the target and costs less.
// The final allocation is run once more on fresh samples (seed + 1) and
// reported with its interval.
#pragma once

#include <vector>

#include "study/run/memory_estimate.h"

#include "study/run/variant_runs.h"

namespace posebudget {

void ReadAllocationSettings(const ConfigReader& r, const Study& study,
                            AllocationSettings* settings);

// The most samples the allocation may simulate: the design runs, one per
// trust-region step, and the fresh verification.
// The allocation type's check, after ReadStudy: the study with every
// parameter at its lower, then its upper bound is valid.
void CheckAllocation(Study* study, const std::function<void(const std::string&)>& phase);

std::int64_t AllocationSamples(const Study& study);
StudyOutcome RunAllocationStudy(const Study& study, const StudyRunOptions& options);

// What the study holds beyond its running statistics (StudyTypeEntry::memory).
std::vector<MemoryPart> AllocationMemory(const Study& study, const MemoryContext& c);

}  // namespace posebudget
