// type: scenarios — what-if variants of one study on common random numbers.
//
// Each scenario is an arbitrary override of the study tree (a better
// tracker, a calibrated robot, another delta_p, a second station, another
// panel temperature), merged like a piece override and read again through
// the whole validation. Every scenario runs the study's samples with its
// seed, so sample i sees the same draws of every source that the scenarios
// share, and each scenario's figures are compared with the first one's by
// paired differences. A layout study is the special case in which only the
// reference holes change.
#pragma once

#include <vector>

#include "study/run/memory_estimate.h"

#include "study/run/study_analysis.h"
#include "study/run/variant_runs.h"

namespace posebudget {

// Reads the `scenarios` section; each variant is validated by reading the
// study with its override applied (errors name the scenario).
void ReadScenarioSettings(const ConfigReader& r, ScenarioSettings* settings);

// The study with scenario `index`'s override applied, as a plain Monte Carlo
// study.
Study ReadScenarioStudy(const Study& study, std::size_t index);

// The scenario type's check, after ReadStudy: each scenario read again,
// its warnings added to the study's.
void CheckScenarios(Study* study, const std::function<void(const std::string&)>& phase);

std::int64_t ScenarioSamples(const Study& study);
// Runs every scenario at the study's samples (a round of study.precision):
// scenarios.csv, scenario_holes.csv and the reference's usual reports.
StudyAnalysis AnalyseScenarioStudy(const Study& study, StudyProgress& progress);

// What the study holds beyond its running statistics (StudyTypeEntry::memory).
std::vector<MemoryPart> ScenarioMemory(const Study& study, const MemoryContext& c);

}  // namespace posebudget
