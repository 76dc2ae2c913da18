#include "simulation/monte_carlo.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>

namespace posebudget {

namespace {

// The parallel engine: runs the blocks of `schedule`, calling on_block(end)
// in the calling thread after each complete one.
RunSummary RunBlocks(const SimulationInputs& inputs, const BlockSchedule& schedule,
                     const std::function<SampleAddress(std::int64_t)>& address_of,
                     std::vector<std::unique_ptr<SampleSink>>* sinks, int threads,
                     const std::function<void(std::int64_t end)>& on_block,
                     const RunControl& control) {
  // Built before the parallel region so that a bad plan throws here, in the
  // caller's thread, not inside it.
  std::vector<std::unique_ptr<SampleSimulator>> simulators;
  for (int t = 0; t < threads; ++t) {
    simulators.push_back(std::make_unique<SampleSimulator>(
        *inputs.cell, *inputs.errors, inputs.sources, inputs.compensation, *inputs.ik));
    simulators.back()->set_workpiece_frame_error(inputs.workpiece_frame_error);
  }

  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  std::atomic<std::int64_t> done{0};
  std::atomic<bool> stopped{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  Clock::time_point last_progress = start;
  std::int64_t requested = 0;

  for (std::int64_t begin = 0;;) {
    const std::int64_t end = schedule(begin);
    if (end <= begin) break;
    requested = end;
    // Threads take chunks of consecutive samples of the block from a shared
    // counter: the samples cost about the same, but a sample whose holes
    // need more iterations costs more, and the chunk keeps the scheduling
    // overhead negligible. The schedule does not affect results. Unlike an
    // `omp for`, the loop ends as soon as the run is stopped, however many
    // samples are left.
    constexpr std::int64_t kChunk = 4;
    std::atomic<std::int64_t> next{begin};
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num();
      SampleSimulator& simulator = *simulators[static_cast<std::size_t>(t)];
      SampleSink& sink = *(*sinks)[static_cast<std::size_t>(t)];
      SampleResult result;
      bool running = true;
      while (running) {
        const std::int64_t first = next.fetch_add(kChunk, std::memory_order_relaxed);
        if (first >= end) break;
        const std::int64_t last = std::min(end, first + kChunk);
        for (std::int64_t i = first; i < last; ++i) {
          if (stopped.load(std::memory_order_relaxed) ||
              (control.interrupt && control.interrupt->load(std::memory_order_relaxed))) {
            stopped = true;
            running = false;
            break;
          }
          try {
            simulator.Run(address_of(i), &result);
            sink.Consume(i, result);
          } catch (...) {
            std::lock_guard<std::mutex> lock(failure_mutex);
            if (!failure) failure = std::current_exception();
            stopped = true;
            running = false;
            break;
          }
          const std::int64_t finished = ++done;
          if (t == 0 && control.progress) {
            const Clock::time_point now = Clock::now();
            if (std::chrono::duration<double>(now - last_progress).count() >=
                control.progress_interval_s) {
              last_progress = now;
              control.progress(finished);
            }
          }
        }
      }
    }
    if (failure) std::rethrow_exception(failure);
    if (stopped) break;
    if (on_block) on_block(end);
    begin = end;
  }

  RunSummary summary;
  summary.samples_done = done.load();
  summary.interrupted = stopped.load() || summary.samples_done < requested;
  summary.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  summary.threads = threads;
  if (control.progress) control.progress(summary.samples_done);
  return summary;
}

int ThreadCount(const RunControl& control) {
  return control.threads > 0 ? control.threads : omp_get_max_threads();
}

}  // namespace

RunSummary RunSamples(const SimulationInputs& inputs, std::int64_t count,
                      const std::function<SampleAddress(std::int64_t)>& address_of,
                      const std::function<std::unique_ptr<SampleSink>(int)>& make_sink,
                      std::vector<std::unique_ptr<SampleSink>>* sinks, const RunControl& control) {
  const int threads = ThreadCount(control);
  sinks->clear();
  for (int t = 0; t < threads; ++t) sinks->push_back(make_sink(t));
  return RunBlocks(
      inputs, [count](std::int64_t begin) { return begin == 0 ? count : begin; }, address_of, sinks,
      threads, nullptr, control);
}

BlockSchedule FixedBlocks(std::int64_t samples) {
  const std::int64_t blocks = std::min<std::int64_t>(kFixedBatches, samples);
  return [samples, blocks](std::int64_t begin) -> std::int64_t {
    if (begin >= samples || blocks == 0) return begin;
    // The block k that starts at `begin` is the smallest k with
    // floor(k N / B) >= begin; its end is floor((k + 1) N / B).
    std::int64_t k = (begin * blocks + samples - 1) / samples;
    while (k * samples / blocks < begin) ++k;
    return (k + 1) * samples / blocks;
  };
}

RunSummary RunStatisticsInBlocks(
    const SimulationInputs& inputs, const BlockSchedule& schedule,
    const std::function<SampleAddress(std::int64_t)>& address_of,
    const std::function<std::unique_ptr<StatisticsSink>(int)>& make_sink, const RunControl& control,
    RunStatistics* total, const std::function<void(std::int64_t end)>& after_block) {
  const int threads = ThreadCount(control);
  std::vector<std::unique_ptr<SampleSink>> sinks;
  for (int t = 0; t < threads; ++t) sinks.push_back(make_sink(t));
  auto statistics_of = [&](int t) -> RunStatistics& {
    return static_cast<StatisticsSink&>(*sinks[static_cast<std::size_t>(t)]).statistics;
  };
  return RunBlocks(
      inputs, schedule, address_of, &sinks, threads,
      [&](std::int64_t end) {
        // Exact merges in thread order; the block is the same for any
        // thread count because its samples are.
        RunStatistics& block = statistics_of(0);
        for (int t = 1; t < threads; ++t) {
          block.Merge(statistics_of(t));
          statistics_of(t).Clear();
        }
        total->AddBlock(block);
        block.Clear();
        if (after_block) after_block(end);
      },
      control);
}

MonteCarloResult RunMonteCarlo(const SimulationInputs& inputs, std::uint64_t seed,
                               std::int64_t samples, const SpecLimits& spec,
                               const HistogramResolution& resolution, const RunControl& control) {
  const int holes = static_cast<int>(inputs.cell->workpiece.drill_holes.size());
  const int max_corrections = inputs.compensation.max_corrections;
  RunStatistics total(holes, spec, resolution, max_corrections);
  const RunSummary summary = RunStatisticsInBlocks(
      inputs, FixedBlocks(samples),
      [seed](std::int64_t i) { return SampleAddress::ForSample(seed, i); },
      [&](int) {
        return std::make_unique<StatisticsSink>(holes, spec, resolution, max_corrections);
      },
      control, &total);
  return MonteCarloResult{summary, std::move(total)};
}

}  // namespace posebudget
