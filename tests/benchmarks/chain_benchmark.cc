// The calibration chain and the compensation loop on the shipped baseline
// cell: one loop iteration, one calibration, one whole sample.
#include <benchmark/benchmark.h>

#include "geometry/pose_math.h"
#include "simulation/sample_simulator.h"
#include "study/config/study.h"

namespace posebudget {
namespace {

const Study& Baseline() {
  static const Study study =
      LoadStudy(std::string(POSEBUDGET_SOURCE_DIR) + "/studies/baseline.yaml");
  return study;
}

// A noiseless plant whose robot is off by a constant tool offset: the loop
// then makes exactly one correction, i.e. two iterations (command, move,
// measure, fit) per hole.
class OffsetPlant : public CompensationPlant {
 public:
  explicit OffsetPlant(const CellDesign& cell)
      : cell_(cell), f_T_t_(cell.NominalToolFrame()), offset_(TranslationPose(Vec3(0, 1, 0))) {}
  void MoveTo(const Joints& q) override {
    tool_ = cell_.w_T_b * cell_.robot.Forward(q) * f_T_t_ * offset_;
  }
  void MeasureTargets(PointSet* targets) override {
    *targets = tool_ * (f_T_t_.inverse() * cell_.end_effector.targets_mm);
  }

 private:
  const CellDesign& cell_;
  Pose f_T_t_, offset_, tool_ = Pose::Identity();
};

void BM_CompensationIteration(benchmark::State& state) {
  const Study& study = Baseline();
  const InverseKinematics ik = MakeInverseKinematics(study);
  ControllerKnowledge controller;
  controller.w_T_b = study.cell.w_T_b;
  controller.f_T_t = study.cell.NominalToolFrame();
  controller.targets_in_tool = controller.f_T_t.inverse() * study.cell.end_effector.targets_mm;
  controller.w_T_o.transform = study.cell.w_T_o;
  OffsetPlant plant(study.cell);
  CompensationScratch scratch;
  CompensationRecord record;
  const auto& holes = study.cell.workpiece.drill_holes;
  std::size_t i = 0;
  int iterations = 0;
  for (auto _ : state) {
    CompensateHole(controller, ik, holes[i++ % holes.size()].o_T_h, study.cell.robot_home,
                   study.compensation, plant, scratch, &record);
    iterations += record.corrections + 1;
  }
  state.counters["iterations_per_hole"] =
      benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  // Seconds per loop iteration (printed with an SI prefix: 1.9u = 1.9 us).
  state.counters["s_per_iteration"] = benchmark::Counter(
      static_cast<double>(iterations), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_CompensationIteration)->Unit(benchmark::kMicrosecond);

void BM_BaselineSample(benchmark::State& state) {
  const Study& study = Baseline();
  const InverseKinematics ik = MakeInverseKinematics(study);
  SampleSimulator simulator(study.cell, study.errors, study.sources, study.compensation, ik);
  SampleResult result;
  std::uint64_t sample = 0;
  for (auto _ : state) {
    simulator.Run(SampleAddress::ForSample(study.seed, sample++), &result);
    benchmark::DoNotOptimize(result.holes.data());
  }
  state.counters["holes"] = static_cast<double>(result.holes.size());
}
BENCHMARK(BM_BaselineSample)->Unit(benchmark::kMicrosecond);

void BM_BaselineCalibrationOnly(benchmark::State& state) {
  Study study = Baseline();
  study.cell.workpiece.drill_holes.resize(1);  // the chain, plus one hole
  const InverseKinematics ik = MakeInverseKinematics(study);
  SampleSimulator simulator(study.cell, study.errors, study.sources, study.compensation, ik);
  SampleResult result;
  std::uint64_t sample = 0;
  for (auto _ : state) simulator.Run(SampleAddress::ForSample(study.seed, sample++), &result);
}
BENCHMARK(BM_BaselineCalibrationOnly)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace posebudget

namespace posebudget {
namespace {

// The bookkeeping of one block boundary of the batch-means record on the
// baseline's 55 holes and default histograms, with 2 threads: the second
// thread's statistics merged into the first's, the block added to the
// total (merge + batch estimates), both cleared. A run has 32 of them;
// compare 32 x this with the run's time (samples / BM_WholeSample rate).
void BM_BlockBoundary(benchmark::State& state) {
  const Study& study = Baseline();
  const int holes = static_cast<int>(study.cell.workpiece.drill_holes.size());
  RunStatistics total(holes, study.spec, study.resolution, study.compensation.max_corrections);
  RunStatistics first = total, second = total;
  for (auto _ : state) {
    first.Merge(second);
    second.Clear();
    total.AddBlock(first);
    first.Clear();
    benchmark::DoNotOptimize(total);
  }
}
BENCHMARK(BM_BlockBoundary)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace posebudget
