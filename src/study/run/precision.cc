#include "study/run/precision.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "io/csv.h"
#include "io/json_writer.h"
#include "io/number_format.h"

namespace posebudget {

Estimate EvaluateTarget(const RunStatistics& s, const PrecisionTarget& target, double confidence) {
  if (!target.metric) return HolesConformancePct(s, confidence);
  if (target.statistic == "mean") return PanelMean(s, target.stage, *target.metric, confidence);
  if (target.statistic == "conformance_pct") {
    return PanelConformancePct(s, target.stage, *target.metric, confidence);
  }
  const std::size_t q = target.statistic == "p50"   ? 0
                        : target.statistic == "p95" ? 1
                        : target.statistic == "p99" ? 2
                                                    : 3;
  return PanelQuantile(s, target.stage, *target.metric, q, confidence);
}

TargetFigure WidestInterval(const std::vector<TargetFigure>& figures) {
  TargetFigure widest;
  bool first = true;
  for (const TargetFigure& f : figures) {
    const std::optional<double> h = f.estimate.HalfWidth(), w = widest.estimate.HalfWidth();
    if (first || (!h && w) || (h && w && *h > *w)) widest = f;
    first = false;
  }
  if (first) widest.estimate.flag = "no_figure";
  return widest;
}

PrecisionRecord::PrecisionRecord(const PrecisionSettings& settings,
                                 std::vector<PrecisionTarget> figures)
    : settings_(settings), figures_(std::move(figures)), met_(figures_.size(), false) {}

bool PrecisionRecord::Record(std::int64_t samples, const std::vector<TargetFigure>& values) {
  samples_done_ = samples;
  bool all = true;
  for (std::size_t f = 0; f < figures_.size(); ++f) {
    rows_.push_back(Row{samples, f, values[f]});
    const std::optional<double> half = values[f].estimate.HalfWidth();
    met_[f] = adaptive() && half && *half <= figures_[f].tolerance;
    all = all && met_[f];
  }
  return all;
}

bool PrecisionRecord::all_met() const {
  return std::all_of(met_.begin(), met_.end(), [](bool m) { return m; });
}

std::vector<std::string> PrecisionRecord::UnmetTargets() const {
  std::vector<std::string> unmet;
  for (std::size_t f = 0; f < figures_.size(); ++f)
    if (!met_[f]) unmet.push_back(figures_[f].Label());
  return unmet;
}

std::vector<std::optional<double>> PrecisionRecord::LastHalfWidths() const {
  std::vector<std::optional<double>> half(figures_.size());
  for (std::size_t r = rows_.size() >= figures_.size() ? rows_.size() - figures_.size() : 0;
       r < rows_.size(); ++r) {
    half[rows_[r].figure] = rows_[r].value.estimate.HalfWidth();
  }
  return half;
}

void PrecisionRecord::WriteConvergenceCsv(std::ostream& out, bool full_precision) const {
  CsvWriter csv(out);
  csv.Header({"samples", "figure", "unit", "estimate", "u", "ci_half_width", "tolerance", "met",
              "u_flag", "item"});
  for (const Row& row : rows_) {
    const PrecisionTarget& f = figures_[row.figure];
    const Estimate& e = row.value.estimate;
    const std::optional<double> half = e.HalfWidth();
    const bool met = half && *half <= f.tolerance;
    csv.Integer(row.samples).Text(f.Label()).Text(f.Unit());
    // An estimate to the decimals of its u's two digits, a half-width to
    // two digits but never so that it reads equal to the tolerance it
    // failed (or passed); all digits with statistics.full_precision.
    if (!e.u || *e.u <= 0 || full_precision) {
      csv.Number(e.value);
      e.u ? csv.Number(*e.u) : csv.Empty();
      half ? csv.Number(*half) : csv.Empty();
    } else {
      const int decimals = TwoSignificantDecimals(*e.u);
      csv.Text(FormatFixed(e.value, decimals)).Text(FormatFixed(*e.u, decimals));
      if (!half) {
        csv.Empty();
      } else if (adaptive()) {
        csv.Text(FormatAgainst(*half, f.tolerance, TwoSignificantDecimals(*half)));
      } else {
        csv.Text(FormatFixed(*half, TwoSignificantDecimals(*half)));
      }
    }
    if (adaptive()) {
      csv.Number(f.tolerance).Text(met ? "true" : "false");
    } else {
      csv.Empty().Empty();
    }
    csv.Text(e.flag).Text(row.value.item).EndRow();
  }
}

std::string PrecisionRecord::ManifestJson(const std::function<void(JsonWriter&)>& schedule) const {
  JsonWriter json;
  json.BeginObject();
  json.Boolean("adaptive", adaptive());
  schedule(json);
  json.Integer("samples", samples_done_);
  if (adaptive()) {
    json.Integer("max_samples", settings_.max_samples);
    json.Boolean("all_targets_met", all_met());
    json.String("stopped_by", all_met() ? "targets_met" : "max_samples");
  }
  json.BeginArray("targets");
  for (std::size_t f = 0; f < figures_.size() && adaptive(); ++f) {
    const TargetFigure last =
        rows_.empty() ? TargetFigure{} : rows_[rows_.size() - figures_.size() + f].value;
    json.BeginObject();
    json.String("figure", figures_[f].Label()).String("unit", figures_[f].Unit());
    if (!last.item.empty()) json.String("widest", last.item);
    json.Number("tolerance", figures_[f].tolerance).Number("estimate", last.estimate.value);
    if (last.estimate.HalfWidth()) json.Number("ci_half_width", *last.estimate.HalfWidth());
    json.Boolean("met", met_[f]);
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
  return json.str();
}

std::string PrecisionRecord::Summary() const {
  if (!adaptive()) return "";
  std::ostringstream out;
  if (all_met()) {
    out << "precision: every target met after " << samples_done_ << " samples\n";
  } else {
    out << "precision: max_samples (" << settings_.max_samples << ") reached; not met:";
    for (const std::string& t : UnmetTargets()) out << " " << t << ";";
    out << "\n";
  }
  return out.str();
}

PrecisionRun::PrecisionRun(const PrecisionSettings& settings, std::int64_t samples,
                           double confidence)
    : record_(settings, settings.enabled() ? settings.targets : HeadlineFigures()),
      samples_(samples),
      block_size_((samples + kFixedBatches - 1) / kFixedBatches),
      confidence_(confidence) {}

std::int64_t PrecisionRun::samples_limit() const {
  return adaptive() ? record_.settings().max_samples : samples_;
}

BlockSchedule PrecisionRun::Schedule() {
  if (!adaptive()) return FixedBlocks(samples_);
  return [this](std::int64_t begin) -> std::int64_t {
    const std::int64_t limit = record_.settings().max_samples;
    if (stop_ || begin >= limit) return begin;
    return std::min(begin + block_size_, limit);
  };
}

void PrecisionRun::AfterBlock(const RunStatistics& total, std::int64_t end) {
  ++blocks_;
  std::vector<TargetFigure> values;
  for (const PrecisionTarget& f : record_.figures())
    values.push_back({EvaluateTarget(total, f, confidence_), ""});
  const bool all = record_.Record(end, values);
  // The first chunk (32 blocks) always runs: batch means need their
  // batches before a stopping decision means anything.
  if (adaptive() && blocks_ >= kFixedBatches && all) stop_ = true;
}

std::string PrecisionRun::ManifestJson() const {
  return record_.ManifestJson([this](JsonWriter& json) {
    json.Integer("block_samples", adaptive() ? block_size_ : 0);
    json.Integer("blocks", blocks_);
  });
}

PrecisionRounds::PrecisionRounds(const PrecisionSettings& settings,
                                 std::vector<PrecisionTarget> headline, std::int64_t samples)
    : record_(settings, settings.enabled() ? settings.targets : std::move(headline)),
      samples_(samples) {}

std::int64_t PrecisionRounds::AfterRound(std::int64_t samples,
                                         const std::vector<TargetFigure>& figures) {
  rounds_.push_back(samples);
  const bool all = record_.Record(samples, figures);
  const std::int64_t limit = record_.settings().max_samples;
  if (!record_.adaptive() || all || samples >= limit) return 0;
  // A half-width h shrinks as 1 / sqrt(n): n (h / tolerance)^2 samples meet
  // the tolerance. Aim 10 % beyond that, grow by at least a quarter (a
  // round has a fixed cost) and at most fourfold (the prediction is from
  // one round's estimate of h); twofold when a figure has no interval yet.
  double growth = 0.0;
  const std::vector<std::optional<double>> half = record_.LastHalfWidths();
  for (std::size_t f = 0; f < half.size(); ++f) {
    const double tolerance = record_.figures()[f].tolerance;
    if (!half[f]) {
      growth = std::max(growth, 2.0);
    } else if (*half[f] > tolerance) {
      growth = std::max(growth, 1.1 * (*half[f] / tolerance) * (*half[f] / tolerance));
    }
  }
  growth = std::clamp(growth, 1.25, 4.0);
  const double next = std::ceil(static_cast<double>(samples) * growth);
  return next >= static_cast<double>(limit)
             ? limit
             : std::max(samples + 1, static_cast<std::int64_t>(next));
}

std::string PrecisionRounds::ManifestJson() const {
  return record_.ManifestJson([this](JsonWriter& json) {
    json.Integer("rounds", static_cast<std::int64_t>(rounds_.size()));
    json.BeginArray("round_samples");
    for (const std::int64_t n : rounds_) json.Integer("", n);
    json.EndArray();
  });
}

}  // namespace posebudget
