// Searches for the reference-hole layout that minimises a LayoutObjective.
//
// Continuous: k holes anywhere in the surface's allowed zones, each hole a
// point (u, v). NLopt's CRS2-LM (controlled random search with local
// mutation; the constraints as an exact penalty) explores from a random
// start inside the zones. It costs a fraction of ISRES per evaluation (whose
// stochastic ranking draws ~n random numbers per comparison) and found the
// same optima on the wing panel. COBYLA then refines the result with the
// constraints as they are:
// every hole inside a zone (signed distance to the nearest zone <= 0), clear
// of every drill hole and of every other reference hole; for the min-max
// objective a polish in epigraph form follows, which constrains only what is
// near active at its start and adds whatever ends violated (see
// layout_search.cc). Several starts,
// each with its own fixed seed (nlopt::srand), make the search multi-start
// and deterministic.
//
// Discrete: k of a candidate list, by a Fedorov-style exchange: from a
// random k-subset, the best improving swap of a chosen candidate for an
// unchosen one, until no swap improves; several random starts.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "optimisation/layout_objective.h"
#include "optimisation/workpiece_surface.h"

namespace posebudget {

// Well clear of the error-source streams and the bootstrap's.
constexpr std::uint64_t kLayoutSearchStreamId = 0x50B0'0003;
// A constraint counts as met up to this violation: 1 um, far below any
// drilling tolerance, and what COBYLA reaches on an active zone edge.
constexpr double kLayoutFeasibilityToleranceMm = 1e-3;

struct SearchBudget {
  std::uint64_t seed = 1;
  int starts = 6;
  int global_evaluations = 20000;  // CRS2, per start
  int local_evaluations = 6000;    // COBYLA, per start
  double position_tolerance_mm = 1e-3;
};

// What a search answers to while it runs: an interrupt flag (a search that
// sees it set stops within one objective evaluation: NLopt's forced stop
// from the objective, or the exchange's next evaluation) and a progress
// report every kSearchProgressEvery evaluations (and once at each start):
// (start, starts, evaluations so far).
struct SearchControl {
  const std::atomic<bool>* interrupt = nullptr;
  std::function<void(int, int, std::int64_t)> progress;
};
constexpr std::int64_t kSearchProgressEvery = 1000;

// The most objective evaluations a continuous search may plan, over all its
// k: 1e9 evaluations are already hours (a few us each), so a study that
// plans more is refused at validation.
constexpr std::int64_t kMaxSearchEvaluations = 1'000'000'000;
// The evaluations one k's continuous search plans: starts x (global +
// local). (The exchange's are bounded by its pass cap.)
std::int64_t PlannedEvaluations(const SearchBudget& budget);

struct FoundLayout {
  int k = 0;
  std::vector<ReferenceHole> holes;  // ids R1..Rk (continuous) or the candidates'
  std::vector<Vec2> uv_mm;           // surface coordinates (continuous)
  std::vector<std::string> zones;    // zone of each hole (continuous)
  double objective_mm = 0.0;
  bool converged = false;
  bool feasible = false;
  double max_violation_mm = 0.0;  // of zone, keep-out and spacing constraints
  std::string status;             // how the search stopped, in words
  int start = 0;
};

struct SearchOutcome {
  std::vector<FoundLayout> layouts;  // distinct layouts, feasible first, best first
  std::int64_t evaluations = 0;      // objective evaluations
  double seconds = 0.0;              // wall time of the search
  bool interrupted = false;          // stopped by control.interrupt: layouts incomplete
};

// `zones`: the zones allowed (of surface.zones), non-empty. Throws
// std::runtime_error for an NLopt failure it cannot classify.
SearchOutcome SearchContinuousLayouts(const LayoutObjective& objective,
                                      const WorkpieceSurface& surface,
                                      const std::vector<SurfaceZone>& zones, int k,
                                      const SearchBudget& budget,
                                      const SearchControl& control = {});

struct LayoutCandidate {
  std::string id;
  Vec3 position_mm = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
};
// Precondition: 3 <= k <= candidates.size().
SearchOutcome ExchangeSearch(const LayoutObjective& objective,
                             const std::vector<LayoutCandidate>& candidates, int k,
                             double spacing_mm, const SearchBudget& budget,
                             const SearchControl& control = {});

// NLopt's stop reason in words, and whether it means convergence.
std::string NloptStatusText(int result, bool* converged);

// Two layouts are the same when every hole of one has a hole of the other
// within `tolerance_mm` (and they have as many holes).
bool SameLayout(const std::vector<ReferenceHole>& a, const std::vector<ReferenceHole>& b,
                double tolerance_mm);

}  // namespace posebudget
