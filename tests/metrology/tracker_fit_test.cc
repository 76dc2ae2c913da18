#include "metrology/tracker_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "io/input_error.h"
#include "metrology/tracker.h"
#include "random/random_stream.h"
#include "support/run_command.h"

namespace posebudget {
namespace {

using posebudget::testing::TempDirectory;
using posebudget::testing::WriteWholeFile;

// The truth the simulated data sets are drawn from: half the Leica AT960
// class MPE (range 5 um + 0.2 um/m, transverse 7.5 um + 3 um/m) and 10 um
// in situ, as scripts/simulate_tracker_measurements.py draws by default.
TrackerNoise Truth() {
  TrackerNoise noise;
  noise.range_sigma = {5.0, 0.2};
  noise.horizontal_sigma = noise.vertical_sigma = {7.5, 3.0};
  noise.in_situ_sigma_mm = 0.010;
  return noise;
}

// 20 fixed points 1.5 m to 30 m from the station in varying directions
// (the script's design), each measured `repeats` times by the tracker
// model the simulation draws from.
std::vector<PointScatter> Simulate(const TrackerNoise& noise, int repeats, std::uint64_t set) {
  const Tracker tracker(Pose::Identity(), noise);
  RandomStream stream(20261218, 17, set);
  std::vector<PointScatter> points;
  for (int k = 0; k < 20; ++k) {
    const double d_mm = 1500.0 + 28500.0 * k / 19.0;
    const double azimuth = 0.7 * k, elevation = 0.05 * (k % 5) - 0.1;
    const Vec3 truth = d_mm * Vec3(std::cos(elevation) * std::cos(azimuth),
                                   std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    FixedPointMeasurements p;
    for (int r = 0; r < repeats; ++r)
      p.measured_mm.push_back(tracker.MeasureInStation(truth, stream));
    points.push_back(ScatterOf(p));
  }
  return points;
}

std::vector<FittedValue> Values(const TrackerNoiseFit& fit) {
  return {fit.range_constant_um, fit.range_per_m_um, fit.transverse_constant_um,
          fit.transverse_per_m_um, fit.in_situ_um};
}

std::vector<double> TrueValues() {
  const TrackerNoise t = Truth();
  return {t.range_sigma.constant_um, t.range_sigma.per_m_um, t.horizontal_sigma.constant_um,
          t.horizontal_sigma.per_m_um, 1e3 * t.in_situ_sigma_mm};
}

// Many repeats: every estimate within 4 of its standard errors of the truth
// (a 6e-5 chance per term for a correct fit), the errors below a quarter of the truth.
TEST(TrackerFit, RecoversKnownSigmasFromALargeDataSet) {
  const TrackerNoiseFit fit = FitTrackerNoise(Simulate(Truth(), 5000, 1));
  const std::vector<FittedValue> got = Values(fit);
  const std::vector<double> truth = TrueValues();
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_NEAR(got[i].value, truth[i], 4.0 * got[i].standard_error) << "term " << i;
    EXPECT_LT(got[i].standard_error, 0.25 * truth[i]) << "term " << i;
    EXPECT_LT(got[i].lower, got[i].value);
    EXPECT_GT(got[i].upper, got[i].value);
  }
  EXPECT_EQ(fit.points, 20);
  EXPECT_EQ(fit.measurements, 20 * 5000);
}

// The 95 % intervals over 200 independent simulated data sets (100 repeats
// of 20 points each, the example's design): each term's coverage within 4
// binomial standard errors (sqrt(0.95 * 0.05 / 200) = 0.0154) of 0.95.
TEST(TrackerFitCoverage, IntervalsCoverTheTruthAtTheirNominalRate) {
  const std::vector<double> truth = TrueValues();
  const int sets = 200;
  std::vector<int> covered(truth.size(), 0);
  for (int s = 0; s < sets; ++s) {
    const std::vector<FittedValue> got = Values(FitTrackerNoise(Simulate(Truth(), 100, s)));
    for (std::size_t i = 0; i < got.size(); ++i)
      covered[i] += got[i].lower <= truth[i] && truth[i] <= got[i].upper;
  }
  const double tolerance = 4.0 * std::sqrt(0.95 * 0.05 / sets);
  for (std::size_t i = 0; i < truth.size(); ++i)
    EXPECT_NEAR(covered[i] / static_cast<double>(sets), 0.95, tolerance) << "term " << i;
}

TEST(TrackerFit, PointsAtTooFewDistancesAreRejected) {
  std::vector<PointScatter> points = Simulate(Truth(), 10, 2);
  for (PointScatter& p : points) p.distance_m = p.distance_m < 10.0 ? 5.0 : 20.0;
  try {
    FitTrackerNoise(points);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("2 distinct distances"), std::string::npos) << e.what();
  }
}

// Each malformed file: one line naming file:line:column, never its text.
void ExpectRejected(const std::string& content, const std::string& where,
                    const std::string& reason) {
  TempDirectory dir("tracker_fit");
  const std::string path = (dir.path() / "m.csv").string();
  WriteWholeFile(path, content);
  try {
    ReadTrackerMeasurements(path);
    FAIL() << "expected an InputError for " << reason;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ":" + where + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(reason), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.find("SECRET"), std::string::npos) << message;
  }
}

TEST(TrackerMeasurementFile, MalformedFilesNameFileLineAndColumn) {
  const std::string header = "station,point,x,y,z\n";
  ExpectRejected(header + "S1,F1,1000,0,0\nS1,F1,1000.01,0,0\nS1,F2,3000,0,0\n", "4:4",
                 "measured once");
  ExpectRejected(header + "S1,F1,1000,SECRET,0\n", "2:12", "column 'y': expected a finite number");
  ExpectRejected("station,point,x,y,z,SECRET\n", "1:21", "unknown column 6");
  ExpectRejected("station,point,x,y\n", "1:1", "no 'z' column");
  ExpectRejected(header + "S1,F1,0.5,0,0\n", "2:7", "within 1 mm of its station");
  ExpectRejected("station,point,x,y,z,station_x,station_y,station_z\n"
                 "S1,F1,1000,0,0,0,0,0\nS1,F1,1000,0,0,5,0,0\n",
                 "3:16", "position differs from its first row's (line 2)");
  ExpectRejected("name: SECRET\nnoise: {}\n", "1:1", "looks like a YAML file");
}

// Spreadsheet habits: a byte-order mark, CRLF, blank lines, quoted fields,
// ';' with a decimal comma.
TEST(TrackerMeasurementFile, ReadsSpreadsheetExports) {
  TempDirectory dir("tracker_fit");
  const std::string path = (dir.path() / "m.csv").string();
  WriteWholeFile(path,
                 "\xEF\xBB\xBFstation;point;x;y;z\r\n\r\n\"S 1\";\"F;1\";1000,5;0;0\r\n"
                 "\"S 1\";\"F;1\";1000,25;0;1e-3\r\n");
  const std::vector<FixedPointMeasurements> points = ReadTrackerMeasurements(path, ';');
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].station, "S 1");
  EXPECT_EQ(points[0].point, "F;1");
  ASSERT_EQ(points[0].measured_mm.size(), 2u);
  EXPECT_DOUBLE_EQ(points[0].measured_mm[1].x(), 1000.25);
  EXPECT_DOUBLE_EQ(points[0].measured_mm[1].z(), 1e-3);
}

}  // namespace
}  // namespace posebudget
