#include "metrology/point_match.h"

#include <gtest/gtest.h>

#include "geometry/pose_math.h"
#include "io/input_error.h"
#include "support/expect_eigen.h"
#include "support/test_geometry.h"

namespace posebudget {
namespace {

std::vector<NamedPoint> Points(const std::vector<std::pair<std::string, Vec3>>& list) {
  std::vector<NamedPoint> points;
  for (const auto& [id, p] : list) points.push_back({id, p, 0});
  return points;
}

TEST(PointMatch, RecoversAKnownDeviationInAnyIdOrder) {
  const auto nominal =
      Points({{"A", {0, 0, 0}}, {"B", {100, 0, 0}}, {"C", {0, 200, 0}}, {"D", {50, 50, 80}}});
  const Pose deviation =
      TranslationPose(Vec3(0.1, -0.2, 0.05)) * RotationPose(Vec3(1, 2, 3), DegToRad(0.01));
  std::vector<NamedPoint> measured;
  for (int i = 3; i >= 0; --i) {  // reversed order: pairing is by id
    measured.push_back({nominal[i].id, deviation * nominal[i].position_mm, 0});
  }
  PointMatchOptions options;
  options.evaluation_point = Vec3(1000, 0, 0);
  const PointMatch m = MatchPoints(nominal, "n.csv", measured, "m.csv", options);
  EXPECT_POSE_NEAR(m.fit.transform, deviation, 1e-12, 1e-14);
  EXPECT_NEAR(m.rotation_angle_deg, 0.01, 1e-12);
  EXPECT_MATRIX_NEAR(*m.translation_at_point_mm,
                     (deviation * Vec3(1000, 0, 0) - Vec3(1000, 0, 0)).eval(), 1e-12);
  EXPECT_LT(m.max_mm, 1e-12);
  // Nominal A pairs with measured A, the last of the reversed list.
  EXPECT_EQ(m.measured_of[0], 3u);
  EXPECT_LT(PointMatchResidual(m, nominal, measured, 0).norm(), 1e-12);
}

// The paper's Table 1: the robot offset by +10 mm along tool Y, three
// flange targets. The table has typos, so only the gross figures hold.
TEST(PointMatch, PaperTableOneShowsTheTenMillimetreOffset) {
  const auto theoretical = Points({{"T1", {1881.61, 674.596, 1456.83}},
                                   {"T2", {2001.59, 675.611, 1478.97}},
                                   {"T3", {2063.8, 570.556, 1484.79}}});
  const auto measured = Points({{"T1", {1878.79, 684.192, 1456.83}},
                                {"T2", {1998.78, 685.208, 1478.97}},
                                {"T3", {2060.99, 580.152, 1484.79}}});
  const PointMatch m = MatchPoints(theoretical, "t", measured, "m");
  EXPECT_NEAR(m.translation_at_centroid_mm.norm(), 10.0, 0.01);
  EXPECT_LT(m.rotation_angle_deg, 0.005);
  EXPECT_LT(m.rms_mm, 0.01);
}

std::string MatchError(const std::vector<NamedPoint>& a, const std::vector<NamedPoint>& b) {
  try {
    MatchPoints(a, "nominal.csv", b, "measured.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PointMatch, InputProblemsAreNamed) {
  const auto three = Points({{"A", {0, 0, 0}}, {"B", {1, 0, 0}}, {"C", {0, 1, 0}}});
  EXPECT_EQ(MatchError(three, Points({{"A", {0, 0, 0}}, {"B", {1, 0, 0}}, {"X", {0, 1, 0}}})),
            "point ids do not match: only in nominal.csv: C; only in measured.csv: X");
  const auto two = Points({{"A", {0, 0, 0}}, {"B", {1, 0, 0}}});
  EXPECT_EQ(MatchError(two, two),
            "nominal.csv, measured.csv: a best-fit needs at least 3 paired points, found 2");
  const auto line = Points({{"A", {0, 0, 0}}, {"B", {1, 0, 0}}, {"C", {2, 0, 0}}});
  EXPECT_NE(MatchError(line, line)
                .find("nominal.csv: the nominal points cannot define a "
                      "best-fit: points are (nearly) collinear: condition "
                      "number"),
            std::string::npos);
}

}  // namespace
}  // namespace posebudget
