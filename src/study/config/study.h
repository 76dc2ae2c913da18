// A study: what to run (a type, samples, seed), on which cell (pieces from
// configs/, each overridable), with which errors, and how to judge the
// result. LoadStudy validates everything before any work.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "io/config_tree.h"
#include "robot/inverse_kinematics.h"
#include "simulation/cell_design.h"
#include "simulation/error_model.h"
#include "simulation/run_statistics.h"
#include "study/config/layout_optimisation_settings.h"
#include "study/config/plausibility.h"
#include "study/config/precision_settings.h"
#include "study/config/study_types.h"

namespace posebudget {

// The study file with its pieces loaded and merged in (each piece key holds
// the piece's map, overrides applied, marks pointing at the right files).
// Variants of a study (sweep points) are made by editing this tree and
// reading it again, so they pass the same validation.
struct StudyTree {
  std::string path;
  ConfigNode tree;
  ConfigNode files;  // piece -> file it came from
};

// type: budget. Groups of error sources; indices are estimated per group.
struct BudgetSettings {
  std::vector<std::string> group_names;
  std::vector<std::vector<ErrorSource>> group_sources;
  std::vector<Metric> metrics;
  int bootstrap_resamples = 500;
  double confidence = 0.95;
};

// type: layouts. Named reference-hole layouts; the first is the baseline.
struct LayoutVariant {
  std::string name;
  std::vector<ReferenceHole> holes;
};
struct LayoutSettings {
  std::vector<LayoutVariant> layouts;
  std::vector<Metric> metrics;
  bool leave_one_out = true;
  double move_step_mm = 5.0;  // finite-difference step of the sensitivity; 0 = none
  int bootstrap_resamples = 400;
  double confidence = 0.95;
};

// type: sweep. One or two parameters, each a path into the study tree
// ("errors.reference_holes.position_mm.max") with its values.
struct SweepParameter {
  std::string path;
  std::vector<double> values;
};
struct SweepTarget {
  // The conformance to keep: of one metric's spec limit, or of every limit
  // ("holes": a hole conforms when it meets all of them).
  std::optional<Metric> metric;
  double conformance_pct = 99.73;
  // Bisection between bracketing sweep points stops at this width (in the
  // first parameter's unit), or after max_refinements runs.
  double tolerance = 0.0;  // 0: 1 % of the bracket
  int max_refinements = 8;
};
struct SweepSettings {
  std::vector<SweepParameter> parameters;
  std::optional<SweepTarget> target;
};

// type: scenarios. Named what-if variants, each an override of the study
// tree merged like a piece override; the first is the reference of every
// paired difference.
struct ScenarioVariant {
  std::string name;
  std::string description;
  ConfigNode overrides;  // a map of study keys (pieces, compensation, spec, ...)
  // Where a check of the scenario read as a study points (its override, or
  // its name when it has none), after ReadStudy.
  SourceMark mark;
  std::string key_path;
};
struct ScenarioSettings {
  std::vector<ScenarioVariant> variants;
  std::vector<Metric> metrics;
  int bootstrap_resamples = 400;
  double confidence = 0.95;
};

// type: allocation. Parameters (paths into the study tree) with bounds and
// a cost model each; the cheapest mix that keeps the verified conformance.
struct CostModel {
  enum class Kind { kReciprocal, kExponential, kTable };
  Kind kind = Kind::kReciprocal;
  double a = 0.0, b = 0.0, c = 0.0;              // a + b/t, a + b exp(-c t)
  std::vector<std::pair<double, double>> table;  // (value, cost), value increasing
  double Cost(double value) const;
  std::string Describe() const;
};
struct AllocationParameter {
  std::string path;
  double lower = 0.0, upper = 0.0;
  std::optional<double> start;  // default: the middle of the bounds
  bool integer = false;         // rounded before it is written (max_iterations)
  CostModel cost;
};
struct AllocationSettings {
  std::vector<AllocationParameter> parameters;
  double cost_per_iteration = 0.0;  // per mean correction per hole: cycle time
  double conformance_pct = 99.0;    // holes within every limit, at the lower bound
  double confidence = 0.95;         // of the two-sided interval whose lower end counts
  int max_steps = 10;               // trust-region steps, each verified by a run
  double initial_radius = 0.25;     // trust region, as a fraction of each range
  double min_radius = 0.02;
  int line_search_steps = 4;              // bisections toward the boundary after the trust region
  std::int64_t verification_samples = 0;  // of the fresh run; 0: study.samples
};

struct Study {
  std::string name;
  std::string description;
  std::string file;  // the study file as given
  StudyType type = StudyType::kMonteCarlo;
  std::int64_t samples = 10000;
  std::uint64_t seed = 1;
  // study.precision: run in blocks until every target is met (see
  // study/precision.h); empty: a fixed run of `samples`.
  PrecisionSettings precision;

  CellDesign cell;
  ErrorModel errors;
  SourceMask sources = AllSourcesOn();
  CompensationSettings compensation;
  SpecLimits spec;
  HistogramResolution resolution;
  UncertaintySettings uncertainty;  // statistics.confidence, statistics.full_precision

  BudgetSettings budget;
  LayoutSettings layouts;
  SweepSettings sweep;
  LayoutOptimisationSettings layout_optimisation;
  // The workpiece piece's optional surface model (candidate positions).
  std::optional<WorkpieceSurface> workpiece_surface;
  ScenarioSettings scenarios;
  AllocationSettings allocation;

  // What validation found but let pass, at the value it is about: values
  // outside the typical range of real cells (study/plausibility.h), holes
  // the nominal robot cannot reach through the nominal frames (they are
  // simulated and reported as unreachable). `--strict` makes them errors.
  std::vector<StudyWarning> warnings;
  // What was read from imported files (hole lists from CSV: count, bounding
  // box, units; as-built deviations), one line each, for `validate`.
  std::vector<std::string> input_notes;
  // Where each drill hole's row is, when they come from a CSV file (for
  // warnings about a hole: its row, not the workpiece key).
  std::vector<SourceMark> drill_hole_rows;

  // cell: {generate: ...}: the cell map generated (what validate
  // --write-cell writes, to pin it) and what was chosen, for validate.
  std::optional<ConfigNode> generated_cell;
  std::string cell_summary;

  // Every value read, defaults filled in: the manifest's "resolved study".
  ConfigNode resolved;
  // What it was read from, for variants.
  StudyTree source;
};

// Command-line overrides of the study section, as the user typed them.
// They are written into the tree before it is read, so that they pass
// exactly the validation the file's values get, and so that every variant
// read again from the tree (sweep points, scenarios) carries them.
struct StudyOverrides {
  std::optional<std::string> samples;  // --samples
  std::optional<std::string> seed;     // --seed
};

// The tree of a study of `type` as a plain, fixed Monte Carlo study: its
// type's own section and study.precision dropped (a variant, a sweep point,
// is one fixed run; a study run to a precision goes in rounds of whole
// studies, see study/precision.h).
StudyTree PlainStudyTree(const StudyTree& source, StudyType type);

// Why `name` cannot name a report folder ("" when it can): empty, '.' or
// '..', a leading '.', path separators, control characters, over 255 bytes.
std::string ReportFolderNameProblem(const std::string& name);

// The readers of the sections of the budget, layouts and sweep types (see
// study/study_types.h). Throw ConfigError.
void ReadBudgetSettings(const ConfigReader& section, BudgetSettings* budget);
void ReadLayoutSettings(const ConfigReader& section, const WorkpieceDesign& workpiece,
                        LayoutSettings* layouts);
void ReadSweepSettings(const ConfigReader& section, const ConfigNode& tree, SweepSettings* sweep);
// Every swept value gives a valid study (read as a plain study with it).
void CheckSweepValues(const StudyTree& source, const SweepSettings& sweep);

// The bootstrap of a type's intervals (paired differences, Sobol indices):
// bootstrap_resamples, 20 ... 100000 (or 0, no intervals, where
// `none_allowed`), and confidence, 0.5 ... 0.999. The defaults are the
// values the settings struct holds: each is stated once, there.
void ReadBootstrapSettings(const ConfigReader& reader, bool none_allowed, int* resamples,
                           double* confidence);

// A list of metric names at `key` (`fallback` when absent).
std::vector<Metric> ReadMetrics(const ConfigReader& reader, const std::string& key,
                                const std::vector<Metric>& fallback);

// Loads the study file and its pieces. Throws ConfigError (exit 2).
StudyTree LoadStudyTree(const std::string& path);
// Writes the overrides into study.* of the tree, marked as coming from the
// command line (errors then name the flag).
void ApplyOverrides(StudyTree* tree, const StudyOverrides& overrides);
// Reads and validates a study from its tree. Throws ConfigError / InputError.
Study ReadStudy(const StudyTree& tree);
// All three, then the type's check of its variants (StudyTypeEntry::check).
// `phase` (may be empty) hears how far the type's check is.
Study LoadStudy(const std::string& path, const StudyOverrides& overrides = {},
                const std::function<void(const std::string&)>& phase = {});

// Sets the number at `path` ("a.b[2].c") in the tree; throws InputError
// naming the path if it does not lead to an existing scalar.
void SetTreeNumber(ConfigNode* tree, const std::string& path, double value);
// A report column named after a study path: "errors.reference_holes.position_mm.max"
// -> "errors_reference_holes_position_mm_max", "a[2].b" -> "a_2_b".
std::string PathColumnName(const std::string& path);

// Merges `overrides` (a map of top-level study keys) onto the tree with the
// rules of piece overrides: a piece given as a file path, or as a map with
// `file:`, replaces the tree's piece (paths relative to the study file); a
// map without `file:` merges key by key onto it, a distribution replacing
// the piece's whole. Other keys (compensation, spec, ...) merge alike.
// `key_path` names the override in messages. Throws ConfigError.
void ApplyStudyOverride(StudyTree* tree, const ConfigNode& overrides, const std::string& key_path);

// The closed-form IK for the study's robot (validated by LoadStudy).
InverseKinematics MakeInverseKinematics(const Study& study);

}  // namespace posebudget
