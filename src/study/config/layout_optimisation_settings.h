// type: layout_optimisation — settings, and their reader.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "io/config_tree.h"
#include "optimisation/layout_search.h"
#include "optimisation/workpiece_surface.h"
#include "simulation/cell_design.h"
#include "simulation/run_statistics.h"

namespace posebudget {

struct NamedLayout {
  std::string name;
  std::vector<ReferenceHole> holes;
};

struct LayoutOptimisationSettings {
  // k reference holes, or the smallest k in [k_min, k_max] whose best
  // objective meets target_mm.
  int k_min = 4;
  int k_max = 4;
  std::optional<double> target_mm;
  LayoutObjectiveKind objective = LayoutObjectiveKind::kWorstHole;
  FrameErrorComponent component = FrameErrorComponent::kInPlane;
  // Continuous: anywhere in `zones` (of the workpiece surface). Discrete:
  // k of `candidates`.
  bool discrete = false;
  std::vector<SurfaceZone> zones;
  std::vector<LayoutCandidate> candidates;
  double spacing_mm = 0.0;  // between reference holes (discrete; the surface's keep-out)
  SearchBudget search;
  // Found layouts verified by the full Monte Carlo (per k without a target
  // when a range of k is searched).
  int verify = 3;
  std::vector<NamedLayout> user_layouts;
  std::vector<Metric> metrics;
  int bootstrap_resamples = 400;
  double confidence = 0.95;
};

struct Study;
// Reads the `layout_optimisation` section against the workpiece it places
// holes on and its surface (none: candidates only). ConfigError naming the
// key for an unknown objective, an unknown zone, k larger than the
// candidates, a candidate in a drill hole's keep-out, or a continuous
// search without zones.
void ReadLayoutOptimisation(const ConfigReader& reader, const WorkpieceDesign& workpiece,
                            const std::optional<WorkpieceSurface>& surface,
                            LayoutOptimisationSettings* settings);

// The Monte Carlo runs the study will make: workpiece, user and found layouts.
std::int64_t LayoutOptimisationRuns(const Study& study);

}  // namespace posebudget
