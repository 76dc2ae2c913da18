// The first-order objective of a reference-hole layout: how well the
// workpiece frame fitted to the measured reference holes is known at every
// drill hole, from the closed-form best-fit covariance
// (geometry/rigid_fit_covariance.h), cheap enough (microseconds) for a
// search to try hundreds of thousands of layouts.
//
// Per evaluation: each reference hole's measurement covariance (its
// manufacturing error in the tangent plane, adapter centring, tracker noise
// at its position), the 6x6 covariance of the fitted frame (translation at
// the centroid, rotation), then per drill hole x the mean square of the
// frame error dx = dt - [x - c]x dtheta, in closed form:
//   E|dx|^2   = tr Ctt - 2 r.w + |r|^2 tr Cqq - r^T Cqq r,  r = x - c,
//   E(n.dx)^2 = n^T Ctt n - 2 n^T Ctq m + m^T Cqq m,         m = n x r,
// with w the axial vector of Cqt - Cqt^T (tr([r]x B) = r.w) and n the
// hole's Tag Z. In-plane = 3-D minus the normal part. Everything is in the
// design frame O; the traces do not depend on the frame.
#pragma once

#include <vector>

#include "geometry/rigid_fit_covariance.h"
#include "geometry/types.h"
#include "metrology/tracker.h"
#include "simulation/cell_design.h"

namespace posebudget {

// Measurement error of one reference hole (adapter in the hole, measured by
// the tracker): covariance in the design frame O.
struct ReferencePointErrorModel {
  double manufacturing_sd_mm = 0.0;  // per tangent-plane component
  double adapter_sd_mm = 0.0;        // per axis
  Pose w_T_o = Pose::Identity();
  Tracker tracker{Pose::Identity(), TrackerNoise{}};  // the workpiece station

  Mat3 WorldCovariance(const Vec3& position_o_mm, const Vec3& normal_o) const;
  Mat3 DesignCovariance(const Vec3& position_o_mm, const Vec3& normal_o) const;
};

enum class LayoutObjectiveKind { kWorstHole, kMeanHole, kPanelP95 };
enum class FrameErrorComponent { kInPlane, k3d };
const char* LayoutObjectiveName(LayoutObjectiveKind kind);
const char* FrameErrorComponentName(FrameErrorComponent component);

// What a degenerate (collinear) layout scores: far above any real one, and
// finite, so that derivative-free searches keep working.
constexpr double kDegenerateLayoutObjective = 1e6;

class LayoutObjective {
 public:
  LayoutObjective(const std::vector<DrillHole>& drill_holes, ReferencePointErrorModel model,
                  LayoutObjectiveKind kind, FrameErrorComponent component);

  // The objective (mm) of reference holes at `positions` (O) with outward
  // `normals`: the worst hole's RMS frame error, the mean of the holes'
  // RMS, or the panel p95 of the frame error's magnitude when each hole's
  // error is taken as an isotropic Gaussian (in its plane: Rayleigh; in 3-D:
  // Maxwell) of the predicted mean square. Degenerate layouts score
  // kDegenerateLayoutObjective. Not thread-safe (it reuses buffers).
  double Evaluate(const std::vector<Vec3>& positions, const std::vector<Vec3>& normals) const;
  // The same with the holes' covariances given (a candidate list
  // precomputes them).
  double EvaluateWithCovariances(const std::vector<Vec3>& positions,
                                 const std::vector<Mat3>& covariances) const;

  // The RMS (mm) of the objective's component at each drill hole into
  // `rms` (hole_count() values); false for a degenerate layout. The
  // epigraph form of the min-max search needs them one by one.
  bool HoleRms(const std::vector<Vec3>& positions, const std::vector<Vec3>& normals,
               double* rms) const;

  // Per drill hole, the predicted mean squares of the frame error (mm^2), 3-D
  // and in-plane; false for a degenerate layout.
  bool HoleMeanSquares(const std::vector<Vec3>& positions, const std::vector<Vec3>& normals,
                       std::vector<double>* mean_square_3d,
                       std::vector<double>* mean_square_inplane) const;

  const ReferencePointErrorModel& model() const { return model_; }
  LayoutObjectiveKind kind() const { return kind_; }
  FrameErrorComponent component() const { return component_; }
  int hole_count() const { return static_cast<int>(holes_.cols()); }
  const PointSet& drill_positions() const { return holes_; }

 private:
  // The mean squares of the selected components at every drill hole into
  // ms_3d and/or ms_inplane (either may be null); false when degenerate.
  bool MeanSquares(const std::vector<Vec3>& positions, const std::vector<Mat3>& covariances,
                   double* ms_3d, double* ms_inplane) const;
  void FillCovariances(const std::vector<Vec3>& positions, const std::vector<Vec3>& normals) const;
  double Aggregate(const double* mean_squares) const;

  PointSet holes_;    // drill-hole centres in O
  PointSet normals_;  // their Tag Z
  ReferencePointErrorModel model_;
  LayoutObjectiveKind kind_;
  FrameErrorComponent component_;
  // Precomputed. The frame error's covariance is taken about the drill
  // holes' centroid `anchor_` (fixed, unlike the layout's centroid); each
  // hole's mean squares are then linear in its 21 distinct entries, with
  // per-hole coefficients (rows of features_3d_, features_inplane_).
  Vec3 anchor_ = Vec3::Zero();
  Eigen::Matrix<double, Eigen::Dynamic, 21> features_3d_, features_inplane_;
  // The tracker's part of a design-frame covariance: o_R_l S(l_T_o p) o_R_l^T.
  bool tracker_on_ = false;
  Pose l_T_o_ = Pose::Identity();
  Mat3 o_R_l_ = Mat3::Identity();
  mutable std::vector<Mat3> covariances_;
  mutable std::vector<double> mean_squares_;
};

// The p-quantile of a mixture with equal weights of the magnitudes of
// isotropic zero-mean Gaussians in `dimensions` (2 or 3) with the given mean
// squares: solves (1/H) sum_h F_h(x) = p by safeguarded Newton.
double IsotropicMixtureQuantile(const double* mean_squares, int count, int dimensions, double p);

}  // namespace posebudget
