// The Monte Carlo engine: samples in parallel (OpenMP), one simulator
// workspace and one result sink per thread, the design shared read-only.
//
// Every sample's random numbers come from counter-based streams addressed by
// (seed, source, sample index), never by thread, and sinks merge exactly;
// results are therefore identical for any thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>

#include "simulation/run_statistics.h"

namespace posebudget {

// What a run simulates; shared by all threads, never written.
struct SimulationInputs {
  const CellDesign* cell = nullptr;
  const ErrorModel* errors = nullptr;
  const InverseKinematics* ik = nullptr;
  SourceMask sources = AllSourcesOn();
  CompensationSettings compensation;
  // Whether each hole's workpiece_frame_error is computed (read by the
  // layouts study only; the other studies can skip its cost).
  bool workpiece_frame_error = true;
};

struct RunControl {
  int threads = 0;  // 0: all the machine has
  // Checked before each sample; when it turns true the run stops early.
  const std::atomic<bool>* interrupt = nullptr;
  // Called from one thread about every `progress_interval_s` with the
  // number of samples finished so far.
  std::function<void(std::int64_t done)> progress;
  double progress_interval_s = 0.25;
};

// Receives the samples one thread simulates.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void Consume(std::int64_t index, const SampleResult& result) = 0;
};

struct RunSummary {
  std::int64_t samples_done = 0;
  bool interrupted = false;
  double wall_seconds = 0.0;
  int threads = 1;
};

// Simulates samples 0..count-1; sample i uses address_of(i). make_sink(t)
// is called once per thread t (in the calling thread, before the parallel
// part) and the sinks are handed back for merging in thread order.
RunSummary RunSamples(const SimulationInputs& inputs, std::int64_t count,
                      const std::function<SampleAddress(std::int64_t)>& address_of,
                      const std::function<std::unique_ptr<SampleSink>(int)>& make_sink,
                      std::vector<std::unique_ptr<SampleSink>>* sinks, const RunControl& control);

// Blocks of consecutive samples: the engine runs a block in parallel, then
// (in the calling thread) merges the threads' statistics into the block's and
// records the block as one batch of the run's batch record. Block
// membership depends only on the sample index, so the record is the same
// for any thread count; memory is one block's statistics per thread.
//
// A schedule returns the end of the block that starts at `begin` (> begin),
// or `begin` itself to stop.
using BlockSchedule = std::function<std::int64_t(std::int64_t begin)>;
// The blocks of a run of fixed size: min(kFixedBatches, samples) blocks,
// block k = [floor(k N / B), floor((k + 1) N / B)), sizes differing by at
// most one sample.
constexpr int kFixedBatches = 32;
BlockSchedule FixedBlocks(std::int64_t samples);

// A sink that accumulates RunStatistics (derive to collect more).
class StatisticsSink : public SampleSink {
 public:
  StatisticsSink(int holes, const SpecLimits& spec, const HistogramResolution& resolution,
                 int max_corrections)
      : statistics(holes, spec, resolution, max_corrections) {}
  void Consume(std::int64_t index, const SampleResult& result) override {
    statistics.Add(index, result);
  }
  RunStatistics statistics;
};

// Runs the blocks of `schedule` with one StatisticsSink per thread
// (make_sink(t)); after each complete block the sinks' statistics are
// merged in thread order into `total` by AddBlock, the sinks cleared, and
// `after_block(end)` called (e.g. to decide the next block). An interrupted
// block is not added.
RunSummary RunStatisticsInBlocks(
    const SimulationInputs& inputs, const BlockSchedule& schedule,
    const std::function<SampleAddress(std::int64_t)>& address_of,
    const std::function<std::unique_ptr<StatisticsSink>(int)>& make_sink, const RunControl& control,
    RunStatistics* total, const std::function<void(std::int64_t end)>& after_block = nullptr);

// The plain study: `samples` samples at seed `seed`, statistics merged.
struct MonteCarloResult {
  RunSummary summary;
  RunStatistics statistics;
};
MonteCarloResult RunMonteCarlo(const SimulationInputs& inputs, std::uint64_t seed,
                               std::int64_t samples, const SpecLimits& spec,
                               const HistogramResolution& resolution, const RunControl& control);

}  // namespace posebudget
