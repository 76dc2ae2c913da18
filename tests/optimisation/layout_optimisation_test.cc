// The layout objective against the general closed form, the surface model,
// and the searches against known answers: the 4-hole min-max layout on a
// flat plate with a symmetric drill pattern sits at the allowed rectangle's
// corners, and the exchange finds the exhaustive optimum of a small list.
#include <gtest/gtest.h>

#include <atomic>

#include <cmath>

#include "geometry/pose_math.h"
#include "geometry/rigid_fit_covariance.h"
#include "optimisation/layout_search.h"

namespace posebudget {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A flat plate in z = 0: drill holes on a symmetric 5 x 3 grid, Tag Z into
// the plate (-z), reference-hole errors isotropic in the plane plus adapter.
std::vector<DrillHole> PlateHoles() {
  std::vector<DrillHole> holes;
  for (int i = -2; i <= 2; ++i) {
    for (int j = -1; j <= 1; ++j) {
      DrillHole h;
      h.id = "D" + std::to_string(holes.size());
      h.o_T_h = MakePose(FrameFromZAndApproximateX(-Vec3::UnitZ(), Vec3::UnitX()),
                         Vec3(100.0 * i, 100.0 * j, 0.0));
      holes.push_back(h);
    }
  }
  return holes;
}

ReferencePointErrorModel PlateModel() {
  ReferencePointErrorModel m;
  m.manufacturing_sd_mm = 0.05;
  m.adapter_sd_mm = 0.02;
  return m;
}

// The tracker in the model: noise that grows with range, station off-axis,
// so that each hole's covariance is anisotropic and position-dependent.
ReferencePointErrorModel TrackerModel() {
  ReferencePointErrorModel m = PlateModel();
  TrackerNoise noise;
  noise.range_sigma = {0.005, 0.0015};
  noise.horizontal_sigma = {0.0075, 0.003};
  noise.vertical_sigma = {0.0075, 0.003};
  noise.in_situ_sigma_mm = 0.01;
  m.w_T_o = MakePose(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix(),
                     Vec3(2000, -500, 800));
  m.tracker = Tracker(MakePose(Mat3::Identity(), Vec3(-1500, 3000, 1200)), noise);
  return m;
}

TEST(LayoutObjective, MeanSquaresEqualTheGeneralClosedForm) {
  const std::vector<DrillHole> holes = PlateHoles();
  const ReferencePointErrorModel model = TrackerModel();
  const LayoutObjective objective(holes, model, LayoutObjectiveKind::kWorstHole,
                                  FrameErrorComponent::kInPlane);
  const std::vector<Vec3> positions = {
      {-350, -220, 3}, {340, -180, -2}, {310, 230, 5}, {-290, 250, 0}, {0, 260, 1}};
  std::vector<Vec3> normals;
  PointSet points(3, 5);
  std::vector<Mat3> world;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    normals.push_back(Vec3(0.01 * i, -0.02, 1.0).normalized());
    points.col(static_cast<Eigen::Index>(i)) = positions[i];
    world.push_back(model.WorldCovariance(positions[i], normals[i]));
  }
  std::vector<double> ms3, ms2;
  ASSERT_TRUE(objective.HoleMeanSquares(positions, normals, &ms3, &ms2));
  double worst = 0.0;
  for (std::size_t h = 0; h < holes.size(); ++h) {
    const Mat3 c =
        RigidFitPointCovariance(points, model.w_T_o.linear(), world, holes[h].o_T_h.translation());
    const Vec3 n = model.w_T_o.linear() * holes[h].o_T_h.linear().col(2);
    // Same algebra in another order: equal to rounding (1e-12 relative).
    EXPECT_NEAR(ms3[h], c.trace(), 1e-12 * c.trace());
    EXPECT_NEAR(ms2[h], c.trace() - n.dot(c * n), 1e-12 * c.trace());
    worst = std::max(worst, ms2[h]);
  }
  EXPECT_NEAR(objective.Evaluate(positions, normals), std::sqrt(worst), 1e-15);
  // Collinear reference holes define no frame.
  EXPECT_EQ(objective.Evaluate({{0, 0, 0}, {100, 0, 0}, {200, 0, 0}},
                               {normals[0], normals[1], normals[2]}),
            kDegenerateLayoutObjective);
}

TEST(LayoutObjective, MixtureQuantileSolvesItsEquation) {
  // One member: the Rayleigh quantile sqrt(-ms ln(1 - p)) exactly.
  const double one = 0.004;
  EXPECT_NEAR(IsotropicMixtureQuantile(&one, 1, 2, 0.95), std::sqrt(-one * std::log(0.05)), 1e-12);
  // Maxwell: x^2 / (ms / 3) is the 3-dof chi-square quantile, 7.814727903.
  EXPECT_NEAR(std::pow(IsotropicMixtureQuantile(&one, 1, 3, 0.95), 2) / (one / 3.0), 7.814727903,
              1e-8);
  // A mixture: the mean of the member CDFs at the answer is p.
  const double ms[] = {0.001, 0.004, 0.0025, 0.0002};
  const double x = IsotropicMixtureQuantile(ms, 4, 2, 0.95);
  double cdf = 0.0;
  for (const double m : ms) cdf += (1.0 - std::exp(-x * x / m)) / 4.0;
  EXPECT_NEAR(cdf, 0.95, 1e-12);
}

TEST(WorkpieceSurface, CylinderCoordinatesRoundTripAndNormalsAreRadial) {
  const WorkpieceSurface s =
      WorkpieceSurface::Cylinder(Vec3(0, 0, -1200), Vec3::UnitY(), 1200, Vec3::UnitZ());
  for (const Vec2& uv : {Vec2(0, 0), Vec2(-407.7, 560), Vec2(455, -590), Vec2(1200 * kPi / 2, 3)}) {
    const Vec3 p = s.Point(uv);
    double distance = 1.0;
    EXPECT_LT((s.Coordinates(p, &distance) - uv).norm(), 1e-9);
    EXPECT_LT(distance, 1e-9);
    const Vec3 radial = p - Vec3(0, p.y(), -1200);
    EXPECT_LT((s.Normal(uv) - radial.normalized()).norm(), 1e-12);
  }
  // u is arc length: a quarter turn is pi R / 2, towards +x (axis x reference).
  EXPECT_LT((s.Point(Vec2(1200 * kPi / 2, 0)) - Vec3(1200, 0, -1200)).norm(), 1e-9);
  const WorkpieceSurface plane =
      WorkpieceSurface::Plane(Vec3(1, 2, 3), Vec3::UnitX(), Vec3(1, 1, 0));
  EXPECT_LT((plane.Point(Vec2(2, 5)) - Vec3(3, 7, 3)).norm(), 1e-12);
  EXPECT_LT((plane.Normal(Vec2(0, 0)) - Vec3::UnitZ()).norm(), 1e-12);
}

TEST(WorkpieceSurface, PolygonDistanceAndContainment) {
  const std::vector<Vec2> square = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_DOUBLE_EQ(PolygonArea(square), 100.0);
  EXPECT_TRUE(PolygonContains(square, Vec2(5, 5)));
  EXPECT_FALSE(PolygonContains(square, Vec2(11, 5)));
  EXPECT_DOUBLE_EQ(PolygonSignedDistance(square, Vec2(5, 3)), -3.0);
  EXPECT_DOUBLE_EQ(PolygonSignedDistance(square, Vec2(13, 14)), 5.0);
  EXPECT_FALSE(PolygonSelfIntersects(square));
  EXPECT_TRUE(PolygonSelfIntersects({{0, 0}, {10, 10}, {10, 0}, {0, 10}}));
}

// The flat plate with one allowed rectangle, 600 x 400 mm, and keep-outs of
// 30 mm to drill holes and 50 mm between reference holes.
WorkpieceSurface ZonedPlate() {
  WorkpieceSurface plate = WorkpieceSurface::Plane(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY());
  plate.zones.push_back({"plate", {{-300, -200}, {300, -200}, {300, 200}, {-300, 200}}});
  plate.keep_out = {30.0, 50.0};
  return plate;
}

// The known answer: with the drill pattern symmetric and the errors the
// same everywhere, spreading the holes as far as the zone allows shrinks
// the rotation error most, and the corners of the allowed rectangle are the
// min-max optimum. COBYLA ends on the active corner constraints to within
// its position tolerance (1e-3 mm); 0.05 mm leaves room for the constraint
// tolerance without admitting a different layout.
TEST(LayoutSearch, FourHoleMinMaxOptimumOnAFlatPlateIsAtTheZoneCorners) {
  const LayoutObjective objective(PlateHoles(), PlateModel(), LayoutObjectiveKind::kWorstHole,
                                  FrameErrorComponent::kInPlane);
  const WorkpieceSurface plate = ZonedPlate();
  SearchBudget budget;
  budget.seed = 11;
  budget.starts = 3;
  budget.global_evaluations = 4000;
  budget.local_evaluations = 4000;
  const SearchOutcome outcome = SearchContinuousLayouts(objective, plate, plate.zones, 4, budget);
  ASSERT_FALSE(outcome.layouts.empty());
  const FoundLayout& best = outcome.layouts.front();
  EXPECT_TRUE(best.feasible) << best.max_violation_mm;
  for (const Vec2& corner : {Vec2(-300, -200), Vec2(300, -200), Vec2(300, 200), Vec2(-300, 200)}) {
    double nearest = 1e9;
    for (const Vec2& uv : best.uv_mm) nearest = std::min(nearest, (uv - corner).norm());
    EXPECT_LT(nearest, 0.05) << corner.transpose();
  }
  // Its objective is that of the exact corners, and no worse than a user's
  // layout inside the zone.
  const std::vector<Vec3> n(4, Vec3::UnitZ());
  const double corners =
      objective.Evaluate({{-300, -200, 0}, {300, -200, 0}, {300, 200, 0}, {-300, 200, 0}}, n);
  EXPECT_NEAR(best.objective_mm, corners, 1e-6 * corners);
  EXPECT_LE(
      best.objective_mm,
      objective.Evaluate({{-250, -200, 0}, {300, -150, 0}, {280, 200, 0}, {-300, 180, 0}}, n));
  // Deterministic: the same seed gives the same layout, bit for bit.
  const SearchOutcome again = SearchContinuousLayouts(objective, plate, plate.zones, 4, budget);
  EXPECT_EQ(again.evaluations, outcome.evaluations);
  EXPECT_EQ(again.layouts.front().uv_mm, best.uv_mm);
}

TEST(LayoutSearch, ExchangeFindsTheExhaustiveOptimumOfASmallList) {
  const LayoutObjective objective(PlateHoles(), TrackerModel(), LayoutObjectiveKind::kMeanHole,
                                  FrameErrorComponent::k3d);
  std::vector<LayoutCandidate> candidates;
  for (int i = 0; i < 11; ++i) {
    const double a = 2.0 * kPi * i / 11.0;
    candidates.push_back({"C" + std::to_string(i),
                          Vec3(300 * std::cos(a) + 20 * (i % 3), 220 * std::sin(a), 0.0),
                          Vec3::UnitZ()});
  }
  const int k = 4;
  double exhaustive = 1e9;
  std::vector<Vec3> p(k), n(k, Vec3::UnitZ());
  for (int a = 0; a < 11; ++a)
    for (int b = a + 1; b < 11; ++b)
      for (int c = b + 1; c < 11; ++c)
        for (int d = c + 1; d < 11; ++d) {
          p = {candidates[a].position_mm, candidates[b].position_mm, candidates[c].position_mm,
               candidates[d].position_mm};
          exhaustive = std::min(exhaustive, objective.Evaluate(p, n));
        }
  SearchBudget budget;
  budget.starts = 4;
  const SearchOutcome outcome = ExchangeSearch(objective, candidates, k, 0.0, budget);
  ASSERT_FALSE(outcome.layouts.empty());
  EXPECT_NEAR(outcome.layouts.front().objective_mm, exhaustive, 1e-12 * exhaustive);
  EXPECT_TRUE(outcome.layouts.front().converged);
}

// The interrupt flag, set from the progress report after a few thousand
// evaluations, stops the continuous search (NLopt's forced stop from the
// objective) and the exchange within an evaluation of the next report;
// every report is on a multiple of kSearchProgressEvery or a start.
TEST(LayoutSearch, InterruptStopsTheSearchesWithinAnEvaluation) {
  const LayoutObjective objective(PlateHoles(), PlateModel(), LayoutObjectiveKind::kWorstHole,
                                  FrameErrorComponent::kInPlane);
  const WorkpieceSurface plate = ZonedPlate();
  SearchBudget budget;
  budget.starts = 50;
  budget.global_evaluations = 1000000;
  budget.local_evaluations = 100000;
  std::atomic<bool> interrupt{false};
  constexpr std::int64_t kStopAfter = 3 * kSearchProgressEvery;
  int reports = 0, last_start = -1;
  SearchControl control;
  control.interrupt = &interrupt;
  control.progress = [&](int start, int starts, std::int64_t done) {
    ++reports;
    last_start = start;
    EXPECT_EQ(starts, budget.starts);
    if (done >= kStopAfter) interrupt = true;
  };
  const SearchOutcome continuous =
      SearchContinuousLayouts(objective, plate, plate.zones, 4, budget, control);
  EXPECT_TRUE(continuous.interrupted);
  // The report at kStopAfter sets the flag; the next evaluation stops (the
  // local stage's first, and the found layout's own evaluation, follow).
  EXPECT_LE(continuous.evaluations, kStopAfter + 3);
  EXPECT_EQ(reports, 1 + static_cast<int>(kStopAfter / kSearchProgressEvery));
  EXPECT_EQ(last_start, 0);  // stopped within the first of 50 starts

  std::vector<LayoutCandidate> candidates;
  for (int i = 0; i < 60; ++i) {
    const double a = 2.0 * kPi * i / 60.0;
    candidates.push_back(
        {"C" + std::to_string(i), Vec3(300 * std::cos(a), 220 * std::sin(a), 0.0), Vec3::UnitZ()});
  }
  interrupt = false;
  reports = 0;
  const SearchOutcome exchange = ExchangeSearch(objective, candidates, 6, 0.0, budget, control);
  EXPECT_TRUE(exchange.interrupted);
  EXPECT_EQ(exchange.evaluations, kStopAfter);
  // Not interrupted: the same search runs to its end.
  budget.starts = 1;
  const SearchOutcome full = ExchangeSearch(objective, candidates, 6, 0.0, budget);
  EXPECT_FALSE(full.interrupted);
  EXPECT_FALSE(full.layouts.empty());
}

TEST(LayoutSearch, NloptStatusesHaveWords) {
  bool converged = true;
  EXPECT_EQ(NloptStatusText(5, &converged), "not converged: evaluation limit reached");
  EXPECT_FALSE(converged);
  NloptStatusText(4, &converged);
  EXPECT_TRUE(converged);
}

}  // namespace
}  // namespace posebudget
