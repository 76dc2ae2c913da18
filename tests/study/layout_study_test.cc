// The layout study's two promises: paired differences are much sharper than
// unpaired ones, and the Monte Carlo workpiece-frame error agrees with the
// closed form where the closed form holds.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io/csv.h"
#include "study/layout_study.h"
#include "support/run_command.h"
#include "support/strict_json.h"

namespace posebudget {
namespace {

namespace fs = std::filesystem;
const std::string kSource = POSEBUDGET_SOURCE_DIR;

// With only the reference holes and their adapters as error sources, the
// workpiece frame's error at each drill hole is linear in independent
// inputs, so its mean square equals the trace of the first-order covariance.
// The Monte Carlo mean square over N samples has standard error
// sd(|dx|^2) / sqrt(N), estimated from the same samples; 5 of them bound it
// (a false alarm below 1e-6 per hole).
TEST(LayoutStudy, MonteCarloFrameErrorMatchesTheClosedForm) {
  Study study = LoadStudy(kSource + "/studies/layouts.yaml");
  study.samples = 4000;
  study.sources = AllSourcesOff();
  study.sources[static_cast<int>(ErrorSource::kReferenceHoles)] = true;
  study.sources[static_cast<int>(ErrorSource::kFitting)] = true;
  study.errors.gauge_form_mm = Distribution::Off();
  study.errors.end_face_form_mm = Distribution::Off();
  const InverseKinematics ik = MakeInverseKinematics(study);
  StudyRunOptions options;
  for (const LayoutVariant& layout : study.layouts.layouts) {
    CellDesign cell = study.cell;
    cell.workpiece.reference_holes = layout.holes;
    Variant variant = StudyVariant(study);
    variant.cell = &cell;
    StudyProgress progress(options, study.samples);
    const VariantResult result = RunVariant(
        study, variant, ik, study.samples,
        {[](const HoleOutcome& h) { return h.workpiece_frame_error.position_3d_mm; }}, progress);
    Study layout_study = study;
    layout_study.cell = cell;
    const std::vector<Mat3> predicted = PredictedWorkpieceFrameCovariance(study, layout.holes);
    const int holes = static_cast<int>(cell.workpiece.drill_holes.size());
    for (int h = 0; h < holes; ++h) {
      double sum = 0.0, sum_squares = 0.0;
      for (std::int64_t i = 0; i < study.samples; ++i) {
        const double x2 = std::pow(result.values[0][static_cast<std::size_t>(i * holes + h)], 2);
        sum += x2;
        sum_squares += x2 * x2;
      }
      const double n = static_cast<double>(study.samples);
      const double mean_square = sum / n;
      const double se = std::sqrt((sum_squares / n - mean_square * mean_square) / n);
      EXPECT_NEAR(mean_square, predicted[static_cast<std::size_t>(h)].trace(), 5.0 * se)
          << layout.name << " hole " << cell.workpiece.drill_holes[h].id;
    }
  }
}

// The study end to end on few samples: every report, and on the same
// samples the paired interval of the mean difference to the baseline is far
// narrower than the unpaired one (common random numbers at work) for the
// layouts that resemble the baseline. Three clustered holes are not one of
// them: they amplify the reference-hole error so much that the layout's
// own variability dominates the difference and pairing gains little.
TEST(LayoutStudy, PairedIntervalsAreMuchNarrowerThanUnpaired) {
  const fs::path directory = fs::temp_directory_path() / "posebudget_layout_study";
  fs::remove_all(directory);
  const auto result = testing::RunPosebudget(
      "run " + kSource + "/studies/layouts.yaml --samples 150 --quiet --out " + directory.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  for (const char* name : {"layouts.csv", "layout_holes.csv", "leave_one_out.csv",
                           "sensitivity.csv", "summary.csv", "manifest.json"}) {
    EXPECT_TRUE(fs::exists(directory / name)) << name;
  }
  EXPECT_EQ(testing::StrictJsonError(testing::ReadWholeFile(directory / "manifest.json")), "");
  const std::vector<CsvRow> rows = ReadCsvFile((directory / "layouts.csv").string());
  const std::vector<std::string>& header = rows[0].fields;
  auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  int compared = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& f = rows[r].fields;
    if (f[column("layout")] == "corners" || f[column("layout")] == "three_clustered") continue;
    const double paired =
        std::stod(f[column("mean_diff_ci_hi")]) - std::stod(f[column("mean_diff_ci_lo")]);
    const double unpaired = std::stod(f[column("mean_diff_unpaired_ci_hi")]) -
                            std::stod(f[column("mean_diff_unpaired_ci_lo")]);
    EXPECT_LT(paired, 0.5 * unpaired) << f[column("layout")] << " " << f[column("metric")];
    ++compared;
  }
  EXPECT_EQ(compared, 2 * 3);  // 2 layouts x 3 metrics
  // A 3-hole layout cannot lose a hole.
  const std::vector<CsvRow> loo = ReadCsvFile((directory / "leave_one_out.csv").string());
  int unusable = 0;
  for (const CsvRow& row : loo)
    unusable += row.fields[0] == "three_clustered" && row.fields[4] == "false";
  EXPECT_EQ(unusable, 3 * 3);
  fs::remove_all(directory);
}

}  // namespace
}  // namespace posebudget
