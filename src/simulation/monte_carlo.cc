#include "simulation/monte_carlo.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>

namespace posebudget {

RunSummary RunSamples(const SimulationInputs& inputs, std::int64_t count,
                      const std::function<SampleAddress(std::int64_t)>& address_of,
                      const std::function<std::unique_ptr<SampleSink>(int)>& make_sink,
                      std::vector<std::unique_ptr<SampleSink>>* sinks, const RunControl& control) {
  const int threads = control.threads > 0 ? control.threads : omp_get_max_threads();
  sinks->clear();
  for (int t = 0; t < threads; ++t) sinks->push_back(make_sink(t));
  // Built before the parallel region so that a bad plan throws here, in the
  // caller's thread, not inside it.
  std::vector<std::unique_ptr<SampleSimulator>> simulators;
  for (int t = 0; t < threads; ++t) {
    simulators.push_back(std::make_unique<SampleSimulator>(
        *inputs.cell, *inputs.errors, inputs.sources, inputs.compensation, *inputs.ik));
  }

  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  std::atomic<std::int64_t> done{0};
  std::atomic<bool> stopped{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  Clock::time_point last_progress = start;

  // Threads take chunks of consecutive samples from a shared counter: the
  // samples cost about the same, but a sample whose holes need more
  // iterations costs more, and the chunk keeps the scheduling overhead
  // negligible. The schedule does not affect results. Unlike an `omp for`,
  // the loop ends as soon as the run is stopped, however many samples are
  // left (an interrupt at 10^9 remaining samples returns at once).
  constexpr std::int64_t kChunk = 4;
  std::atomic<std::int64_t> next{0};
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    SampleSimulator& simulator = *simulators[static_cast<std::size_t>(t)];
    SampleSink& sink = *(*sinks)[static_cast<std::size_t>(t)];
    SampleResult result;
    bool running = true;
    while (running) {
      const std::int64_t begin = next.fetch_add(kChunk, std::memory_order_relaxed);
      if (begin >= count) break;
      const std::int64_t end = std::min(count, begin + kChunk);
      for (std::int64_t i = begin; i < end; ++i) {
        if (stopped.load(std::memory_order_relaxed)) {
          running = false;
          break;
        }
        if (control.interrupt && control.interrupt->load(std::memory_order_relaxed)) {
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

  RunSummary summary;
  summary.samples_done = done.load();
  summary.interrupted = summary.samples_done < count;
  summary.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  summary.threads = threads;
  if (control.progress) control.progress(summary.samples_done);
  return summary;
}

namespace {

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

}  // namespace

MonteCarloResult RunMonteCarlo(const SimulationInputs& inputs, std::uint64_t seed,
                               std::int64_t samples, const SpecLimits& spec,
                               const HistogramResolution& resolution, const RunControl& control) {
  const int holes = static_cast<int>(inputs.cell->workpiece.drill_holes.size());
  const int max_corrections = inputs.compensation.max_corrections;
  std::vector<std::unique_ptr<SampleSink>> sinks;
  RunSummary summary = RunSamples(
      inputs, samples, [seed](std::int64_t i) { return SampleAddress::ForSample(seed, i); },
      [&](int) {
        return std::make_unique<StatisticsSink>(holes, spec, resolution, max_corrections);
      },
      &sinks, control);
  RunStatistics total(holes, spec, resolution, max_corrections);
  // Exact merges: the order (here: thread order) cannot change the result.
  for (const auto& sink : sinks) total.Merge(static_cast<StatisticsSink&>(*sink).statistics);
  return MonteCarloResult{summary, std::move(total)};
}

}  // namespace posebudget
