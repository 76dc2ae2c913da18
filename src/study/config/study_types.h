// The study types: one table, and the one place a type is listed. Each row
// names the type as the study file does (`study.type`), its own section of
// the study file, the reader of that section, the precision targets it can
// follow beyond the panel statistics, how many samples it simulates and how
// it runs. A new study type is one file (its analysis) and one row here
// (study_types.cc); see docs/developing.md.
//
// This header sits below the study types it lists: it forward-declares
// what the rows point to, so that configuration code (ReadStudy) can look a
// type up without depending on the runner.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace posebudget {

enum class StudyType {
  kMonteCarlo,
  kBudget,
  kLayouts,
  kSweep,
  kLayoutOptimisation,
  kScenarios,
  kAllocation
};

class ConfigReader;
enum class Metric;
struct Study;
struct StudyRunOptions;
struct StudyOutcome;
struct MemoryPart;
struct MemoryContext;

// The variants a study's paired differences are between (layouts,
// scenarios, verified layouts): their metrics, their section, what one is
// called, and how many there are.
struct DifferenceVariants {
  const std::vector<Metric>* metrics;
  const char* section;
  const char* what;
  std::size_t count;
};

struct StudyTypeEntry {
  StudyType type;
  const char* name;     // the value of study.type
  const char* section;  // the type's own section of the study file; nullptr: none
  // Reads the type's section into `study` (everything before it is read).
  // Throws ConfigError naming the key.
  void (*read_settings)(const ConfigReader& section, Study* study);
  // Checks the variants the type will run (sweep points, scenarios,
  // allocation corners: each read again as a plain study) and adds their
  // warnings; LoadStudy runs it after ReadStudy, so that ReadStudy never
  // reaches itself. nullptr: none.
  // `phase` (may be empty) hears how far a long check is ("checking
  // scenarios: 120 of 3000").
  void (*check)(Study* study, const std::function<void(const std::string&)>& phase);
  std::int64_t min_samples;  // of study.samples
  // study.precision (every type runs to one): the figures the type can
  // follow besides the panel statistics (see study/run/precision.h).
  std::vector<std::string> precision_statistics;
  // What its paired-difference targets (p95_difference, mean_difference)
  // compare; nullptr: the type has none.
  DifferenceVariants (*differences)(const Study& study);
  // Samples the study simulates in all (for progress and limits).
  std::int64_t (*samples)(const Study& study);
  // What the study holds beyond its running statistics, for the up-front
  // memory estimate (study/run/memory_estimate.h); nullptr: nothing (streamed).
  std::vector<MemoryPart> (*memory)(const Study& study, const MemoryContext& context);
  // Runs the study and writes its reports.
  StudyOutcome (*run)(const Study& study, const StudyRunOptions& options);
};

// The row of `type`.
const StudyTypeEntry& StudyTypeOf(StudyType type);
// The row named `name` (nullptr: none).
const StudyTypeEntry* FindStudyType(const std::string& name);
// Every row, in the table's order.
std::vector<const StudyTypeEntry*> StudyTypeEntries();
// Every type's name, in the table's order (for "expected one of").
std::vector<std::string> StudyTypeNames();
const char* StudyTypeName(StudyType type);

}  // namespace posebudget
