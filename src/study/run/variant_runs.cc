#include "study/run/variant_runs.h"

#include "statistics/exact_moments.h"

#include <cmath>

namespace posebudget {

Variant StudyVariant(const Study& study) {
  Variant v;
  v.cell = &study.cell;
  v.errors = &study.errors;
  v.sources = study.sources;
  v.compensation = study.compensation;
  return v;
}

HoleValue CompensatedMetric(Metric metric) {
  return [metric](const HoleOutcome& hole) {
    return hole.HasResidual() ? MetricValue(hole.compensated, metric) : kMissing;
  };
}

HoleValue ConformingPct(const SpecLimits& spec) {
  return [spec](const HoleOutcome& hole) {
    return hole.HasResidual() && spec.Conforms(hole.compensated) ? 100.0 : 0.0;
  };
}

HoleValue Corrections() {
  return [](const HoleOutcome& hole) {
    return hole.HasResidual() ? static_cast<double>(hole.corrections) : kMissing;
  };
}

Study ReadVariantStudy(const Study& study, const std::function<void(StudyTree*)>& edit) {
  StudyTree tree = PlainStudyTree(study.source, study.type);
  ConfigNode* header = tree.tree.Find("study");
  header->Set("samples", ConfigNode::Scalar(std::to_string(study.samples)));
  header->Set("seed", ConfigNode::Scalar(std::to_string(study.seed)));
  if (edit) edit(&tree);
  return ReadStudy(tree);
}

VariantResult RunStudyVariant(const Study& variant, std::int64_t count,
                              const std::vector<HoleValue>& values, StudyProgress& progress) {
  const InverseKinematics ik = MakeInverseKinematics(variant);
  Variant v = StudyVariant(variant);
  v.workpiece_frame_error = false;  // their values are residual metrics, conformance, corrections
  return RunVariant(variant, v, ik, count, values, progress);
}

PairedComparison PairedMeanDifference(const std::vector<double>& x, const std::vector<double>& y,
                                      int holes, double confidence) {
  // Exact sums: unknown (NaN: empty cells) when a mean or a difference is
  // beyond their range (absurd inputs).
  const auto in_range = [](double v) { return std::abs(v) < ExactMoments::kMaxAbsValue; };
  PairedDifference difference;
  bool exact = true;
  const std::vector<double> mx = SampleMeans(x, holes), my = SampleMeans(y, holes);
  for (std::size_t i = 0; i < mx.size() && i < my.size(); ++i) {
    if (std::isnan(mx[i]) || std::isnan(my[i])) continue;
    if (!in_range(mx[i]) || !in_range(my[i]) || !in_range(my[i] - mx[i])) {
      exact = false;
      continue;
    }
    difference.Add(mx[i], my[i]);
  }
  PairedComparison c = difference.Compare(confidence);
  if (!exact) {
    for (DifferenceInterval* i : {&c.paired, &c.unpaired}) {
      i->estimate = i->standard_error = i->ci_lo = i->ci_hi = kMissing;
    }
  }
  return c;
}

MeanInterval SampleMeanInterval(const std::vector<double>& values, int holes) {
  ExactMoments moments;
  for (const double m : SampleMeans(values, holes))
    if (!std::isnan(m)) moments.Add(m);
  MeanInterval interval;
  interval.samples = moments.count();
  if (interval.samples == 0) return interval;
  interval.mean = moments.Mean();
  interval.standard_error =
      std::sqrt(moments.Variance() / static_cast<double>(interval.samples));
  return interval;
}

RunControl StudyProgress::Control() {
  RunControl control;
  control.threads = options_.threads;
  control.interrupt = options_.interrupt;
  if (options_.progress) {
    const std::int64_t base = done_;
    const std::int64_t total = total_;
    const auto& report = options_.progress;
    control.progress = [base, total, &report](std::int64_t done) { report(base + done, total); };
  }
  return control;
}

void StudyProgress::Finished(const RunSummary& run) {
  done_ += run.samples_done;
  interrupted_ = interrupted_ || run.interrupted;
  total_run_.samples_done = done_;
  total_run_.wall_seconds += run.wall_seconds;
  total_run_.threads = run.threads;
  total_run_.interrupted = interrupted_;
  if (interrupted_) throw StudyInterrupted{done_, total_};
}

void StudyProgress::ThrowIfInterrupted() {
  if (options_.interrupt != nullptr && options_.interrupt->load()) {
    interrupted_ = true;
    total_run_.interrupted = true;
    throw StudyInterrupted{done_, total_};
  }
}

namespace {

class VariantSink : public StatisticsSink {
 public:
  VariantSink(int holes, const Study& study, int max_corrections,
              const std::vector<HoleValue>& extractors, std::vector<std::vector<double>>* values)
      : StatisticsSink(holes, study.spec, study.resolution, max_corrections),
        holes_(holes),
        extractors_(extractors),
        values_(values) {}

  void Consume(std::int64_t index, const SampleResult& result) override {
    statistics.Add(index, result);
    for (std::size_t v = 0; v < extractors_.size(); ++v) {
      double* row = (*values_)[v].data() + index * holes_;
      for (int h = 0; h < holes_; ++h) {
        // Each sample writes its own row: no two threads touch the same
        // element.
        row[h] = result.calibrated ? extractors_[v](result.holes[static_cast<std::size_t>(h)])
                                   : kMissing;
      }
    }
  }

 private:
  int holes_;
  const std::vector<HoleValue>& extractors_;
  std::vector<std::vector<double>>* values_;
};

}  // namespace

VariantResult RunVariant(const Study& study, const Variant& variant, const InverseKinematics& ik,
                         std::int64_t count, const std::vector<HoleValue>& values,
                         StudyProgress& progress,
                         const std::function<SampleAddress(std::int64_t)>& address_of) {
  const int holes = static_cast<int>(variant.cell->workpiece.drill_holes.size());
  SimulationInputs inputs;
  inputs.cell = variant.cell;
  inputs.errors = variant.errors;
  inputs.ik = &ik;
  inputs.sources = variant.sources;
  inputs.compensation = variant.compensation;
  inputs.workpiece_frame_error = variant.workpiece_frame_error;
  VariantResult result{
      {},
      RunStatistics(holes, study.spec, study.resolution, variant.compensation.max_corrections),
      std::vector<std::vector<double>>(
          values.size(), std::vector<double>(static_cast<std::size_t>(count * holes), kMissing))};
  const std::uint64_t seed = study.seed;
  // Blocks by sample index (the run's batch record, see RunStatisticsInBlocks).
  result.summary = RunStatisticsInBlocks(
      inputs, FixedBlocks(count),
      address_of ? address_of
                 : [seed](std::int64_t i) { return SampleAddress::ForSample(seed, i); },
      [&](int) {
        return std::make_unique<VariantSink>(holes, study, variant.compensation.max_corrections,
                                             values, &result.values);
      },
      progress.Control(), &result.statistics);
  progress.Finished(result.summary);
  return result;
}

std::vector<double> SampleMeans(const std::vector<double>& values, int holes) {
  const std::size_t samples = values.size() / static_cast<std::size_t>(holes);
  std::vector<double> means(samples, kMissing);
  for (std::size_t i = 0; i < samples; ++i) {
    double sum = 0.0;
    int n = 0;
    for (int h = 0; h < holes; ++h) {
      const double v = values[i * static_cast<std::size_t>(holes) + static_cast<std::size_t>(h)];
      if (std::isnan(v)) continue;
      sum += v;
      ++n;
    }
    if (n > 0) means[i] = sum / n;
  }
  return means;
}

}  // namespace posebudget
