#include "study/config/study_types.h"

#include <stdexcept>

#include "study/config/study.h"
#include "study/run/study_analysis.h"
#include "study/types/allocation.h"
#include "study/types/budget.h"
#include "study/types/layout_optimisation.h"
#include "study/types/layouts.h"
#include "study/types/monte_carlo.h"
#include "study/types/scenarios.h"
#include "study/types/sweep.h"

namespace posebudget {
namespace {

// A study made of several runs, run once or in rounds to a precision.
template <StudyAnalysis (*Analyse)(const Study&, StudyProgress&)>
StudyOutcome RunAnalysed(const Study& study, const StudyRunOptions& options) {
  return RunInRounds(study, options, Analyse);
}

void ReadBudget(const ConfigReader& r, Study* study) { ReadBudgetSettings(r, &study->budget); }
void ReadLayouts(const ConfigReader& r, Study* study) {
  ReadLayoutSettings(r, study->cell.workpiece, &study->layouts);
}
void ReadSweep(const ConfigReader& r, Study* study) {
  ReadSweepSettings(r, study->source.tree, &study->sweep);
}
void CheckSweep(Study* study, const std::function<void(const std::string&)>&) {
  CheckSweepValues(study->source, study->sweep);
}
void ReadLayoutOptimisationSection(const ConfigReader& r, Study* study) {
  ReadLayoutOptimisation(r, study->cell.workpiece, study->workpiece_surface,
                         &study->layout_optimisation);
}
void ReadScenarios(const ConfigReader& r, Study* study) {
  ReadScenarioSettings(r, &study->scenarios);
}
void ReadAllocation(const ConfigReader& r, Study* study) {
  ReadAllocationSettings(r, *study, &study->allocation);
}

DifferenceVariants LayoutDifferences(const Study& study) {
  return {&study.layouts.metrics, "layouts", "layout", study.layouts.layouts.size()};
}
// The workpiece's own layout and at least one found one.
DifferenceVariants LayoutOptimisationDifferences(const Study& study) {
  return {&study.layout_optimisation.metrics, "layout_optimisation", "layout", 2};
}
DifferenceVariants ScenarioDifferences(const Study& study) {
  return {&study.scenarios.metrics, "scenarios", "scenario", study.scenarios.variants.size()};
}

// New study types add one row here.
// clang-format off
const StudyTypeEntry kStudyTypes[] = {
    // type, name, section, section reader, check, least samples, precision figures,
    //   paired differences, samples, memory, runner
    {StudyType::kMonteCarlo, "monte_carlo", nullptr, nullptr, nullptr, 1, {}, nullptr,
     MonteCarloSamples, nullptr, RunMonteCarloStudy},
    // The Sobol estimators take variances over the base samples: two at least.
    {StudyType::kBudget, "budget", "budget", ReadBudget, nullptr, 2,
     {"total_index", "first_order_index"}, nullptr,
     BudgetSamples, BudgetMemory, RunAnalysed<AnalyseBudgetStudy>},
    {StudyType::kLayouts, "layouts", "layouts", ReadLayouts, nullptr, 1,
     {"p95_difference", "mean_difference"}, LayoutDifferences,
     LayoutSamples, LayoutMemory, RunAnalysed<AnalyseLayoutStudy>},
    {StudyType::kSweep, "sweep", "sweep", ReadSweep, CheckSweep, 1, {"allocated_value"}, nullptr,
     SweepSamples, SweepMemory, RunAnalysed<AnalyseSweepStudy>},
    {StudyType::kLayoutOptimisation, "layout_optimisation", "layout_optimisation",
     ReadLayoutOptimisationSection, nullptr, 1, {"p95_difference", "mean_difference"},
     LayoutOptimisationDifferences,
     LayoutOptimisationSamples, LayoutOptimisationMemory, RunLayoutOptimisationStudy},
    {StudyType::kScenarios, "scenarios", "scenarios", ReadScenarios, CheckScenarios, 1,
     {"p95_difference"}, ScenarioDifferences,
     ScenarioSamples, ScenarioMemory, RunAnalysed<AnalyseScenarioStudy>},
    // Its rounds grow the fresh verification run (RunAllocationStudy).
    {StudyType::kAllocation, "allocation", "allocation", ReadAllocation, CheckAllocation, 1, {},
     nullptr,
     AllocationSamples, AllocationMemory, RunAllocationStudy},
};
// clang-format on

}  // namespace

const StudyTypeEntry& StudyTypeOf(StudyType type) {
  for (const StudyTypeEntry& entry : kStudyTypes)
    if (entry.type == type) return entry;
  throw std::logic_error("a study type without its row in study_types.cc");
}

const StudyTypeEntry* FindStudyType(const std::string& name) {
  for (const StudyTypeEntry& entry : kStudyTypes)
    if (name == entry.name) return &entry;
  return nullptr;
}

std::vector<const StudyTypeEntry*> StudyTypeEntries() {
  std::vector<const StudyTypeEntry*> entries;
  for (const StudyTypeEntry& entry : kStudyTypes) entries.push_back(&entry);
  return entries;
}

std::vector<std::string> StudyTypeNames() {
  std::vector<std::string> names;
  for (const StudyTypeEntry& entry : kStudyTypes) names.push_back(entry.name);
  return names;
}

const char* StudyTypeName(StudyType type) { return StudyTypeOf(type).name; }

}  // namespace posebudget
