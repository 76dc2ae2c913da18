// The first-order layout objective on the wing panel (55 drill holes) with 8
// reference holes in its trim strips, and the continuous search's rate of
// layouts per second (target: <= 5 us per evaluation, >= 1e5 layouts/s).
#include <benchmark/benchmark.h>

#include "optimisation/layout_search.h"
#include "study/config/study.h"
#include "study/run/layout_runs.h"

namespace posebudget {
namespace {

const Study& Panel() {
  static const Study study =
      LoadStudy(std::string(POSEBUDGET_SOURCE_DIR) + "/studies/layout_optimisation.yaml");
  return study;
}

// Eight holes along the panel's edges, on its surface.
void EightHoles(std::vector<Vec3>* positions, std::vector<Vec3>* normals) {
  const WorkpieceSurface& s = *Panel().workpiece_surface;
  for (const Vec2& uv : {Vec2(-420, -570), Vec2(0, -565), Vec2(420, -570), Vec2(430, 0),
                         Vec2(420, 570), Vec2(0, 565), Vec2(-420, 570), Vec2(-430, 0)}) {
    positions->push_back(s.Point(uv));
    normals->push_back(s.Normal(uv));
  }
}

void BM_LayoutObjective(benchmark::State& state) {
  const Study& study = Panel();
  const auto kind = static_cast<LayoutObjectiveKind>(state.range(0));
  const LayoutObjective objective(study.cell.workpiece.drill_holes, StudyReferenceErrorModel(study),
                                  kind, FrameErrorComponent::kInPlane);
  std::vector<Vec3> positions, normals;
  EightHoles(&positions, &normals);
  for (auto _ : state) {
    positions[0].x() += 1e-9;  // defeat any caching
    benchmark::DoNotOptimize(objective.Evaluate(positions, normals));
  }
  state.SetLabel(LayoutObjectiveName(kind));
}
BENCHMARK(BM_LayoutObjective)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// The whole continuous search (CRS2-LM, then COBYLA, one start) for 4 and 8
// holes. layouts_per_s: objective evaluations (every layout the search
// evaluated: global, local and polish, SearchOutcome::evaluations) per
// CPU-second of the search (kIsRate divides by the CPU time benchmark
// measures, and the timed loop is the search alone). layouts_per_wall_s:
// the same per second of the search's wall time, which on a shared machine
// also counts the time other processes hold the core.
void BM_LayoutSearch(benchmark::State& state) {
  const Study& study = Panel();
  const LayoutObjective objective(study.cell.workpiece.drill_holes, StudyReferenceErrorModel(study),
                                  LayoutObjectiveKind::kWorstHole, FrameErrorComponent::kInPlane);
  SearchBudget budget;
  budget.starts = 1;
  budget.global_evaluations = 20000;
  budget.local_evaluations = 6000;
  std::int64_t evaluations = 0;
  double wall_seconds = 0.0;
  for (auto _ : state) {
    const SearchOutcome outcome =
        SearchContinuousLayouts(objective, *study.workpiece_surface, study.workpiece_surface->zones,
                                static_cast<int>(state.range(0)), budget);
    evaluations += outcome.evaluations;
    wall_seconds += outcome.seconds;
  }
  state.counters["layouts_per_s"] =
      benchmark::Counter(static_cast<double>(evaluations), benchmark::Counter::kIsRate);
  state.counters["layouts_per_wall_s"] = static_cast<double>(evaluations) / wall_seconds;
  state.counters["layouts_per_search"] =
      static_cast<double>(evaluations) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_LayoutSearch)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace posebudget
