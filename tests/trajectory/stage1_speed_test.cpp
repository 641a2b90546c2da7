// The stage-1 speed constraint and the max_abs_v_ms metric see |v|, not the largest v
// (problems/trajectory/stage1.hpp: "max |v| on the grid", c[2] = max|v| / Vc - 1), on profiles whose
// most negative velocity has the larger magnitude: a hand-built sine with an analytic minimum (the
// sampling path) and a TCH timing whose retraction is faster than its extension (the spline path).
// Expectations: the analytic extremes of the sine; for the TCH, direct sampling of the spline's at()
// (not the power-basis scan under test) and the mean-value bound |v| >= |dQ| / h on an interval.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/problem.hpp"
#include "problems/trajectory/stage1.hpp"

namespace tb::traj {
namespace {

// q = c + A sin(w t) + B sin(2 w t), T = 6 s, with B < 0 and A > 8 |B|: v = w (A cos + 2 B cos 2)
// is stationary only where sin(w t) = 0, so max v = v(0) = w (A - 2 |B|) and
// min v = v(T / 2) = -w (A + 2 |B|): the retraction is the faster side, by 4 w |B|.
class RetractFasterSine final : public Trajectory {
 public:
  RetractFasterSine(double c, double A, double B) : c_(c), A_(A), B_(B) {}
  RefSample at(double t) const override {
    const double s1 = std::sin(w_ * t), c1 = std::cos(w_ * t), s2 = std::sin(2 * w_ * t), c2 = std::cos(2 * w_ * t);
    return {c_ + A_ * s1 + B_ * s2, w_ * (A_ * c1 + 2 * B_ * c2), -w_ * w_ * (A_ * s1 + 4 * B_ * s2),
            -w_ * w_ * w_ * (A_ * c1 + 8 * B_ * c2)};
  }
  double duration_s() const override { return 6.0; }
  std::string name() const override { return "retract-faster sine"; }
  double w() const { return w_; }

 private:
  double c_, A_, B_;
  double w_ = 2 * std::numbers::pi / 6.0;
};

TEST(Stage1Speed, SampledPathTakesTheMagnitudeOfTheMostNegativeVelocity) {
  const double c = 0.12, A = 0.03, B = -0.003;
  const RetractFasterSine tr(c, A, B);
  const double w = tr.w();
  const double v_extend = w * (A + 2 * B), v_retract = w * (A - 2 * B);  // max v and -min v, analytic
  ASSERT_GT(v_retract, v_extend);
  Stage1Settings s;
  const TrajectoryMetrics m = trajectory_metrics(tr, s);
  EXPECT_NEAR(m.max_abs_v_ms, v_retract, 1e-15);
  EXPECT_NEAR(stage1_inequalities(m, s)[1], v_retract / 0.2 - 1.0, 1e-14);
  // A speed limit between the two peaks: only the retraction breaks it.
  s.Vc_ms = 0.5 * (v_extend + v_retract);
  const TrajectoryMetrics m2 = trajectory_metrics(tr, s);
  EXPECT_NEAR(stage1_inequalities(m2, s)[1], v_retract / s.Vc_ms - 1.0, 1e-14);
  EXPECT_GT(stage1_inequalities(m2, s)[1], 0.0);
  EXPECT_FALSE(m2.feasible);
}

TEST(Stage1Speed, FastRetractionTchConstraintAndMetricSeeTheMagnitudeOfV) {
  // Key points (tch_key_points): Q_0..Q_8 extend 0.1 -> 0.16 m, Q_8 -> Q_9 holds, Q_9..Q_17 retract.
  // Extension intervals 0.45 s each, hold 0.4 s, retraction intervals 0.25 s each: 3.6 + 0.4 + 2.0 = 6 s.
  std::vector<double> h(17);
  for (int k = 0; k < 8; ++k) h[k] = 0.45;
  h[8] = 0.4;
  for (int k = 9; k < 17; ++k) h[k] = 0.25;
  const Stage1Model model;
  tb::Evaluation e;
  model.evaluate(h, e);
  ASSERT_FALSE(e.failed);
  ASSERT_EQ(e.c.size(), 5u);

  // Independent grid extremes: the spline's at() on t_k = k * 1 ms (and T).
  const BSplineTrajectory tr = make_tch(h);
  const double T = tr.duration_s();
  double max_v = -1e300, min_v = 1e300;
  for (int k = 0;; ++k) {
    const double t = k * 1e-3;
    if (t > T) break;
    const double v = tr.at(t).v_ms;
    max_v = std::max(max_v, v);
    min_v = std::min(min_v, v);
  }
  const double v_end = tr.at(T).v_ms;
  max_v = std::max(max_v, v_end);
  min_v = std::min(min_v, v_end);
  ASSERT_GT(-min_v, 1.2 * max_v) << "the retraction must be clearly the faster side";
  // Mean-value theorem on interval 13 (Q_12 = 0.1454 -> Q_13 = 0.1300 m in 0.25 s): some |v| there is
  // at least 0.0154 / 0.25 = 0.0616 m/s, far above anything the extension reaches.
  const double mean_retract = (0.1454 - 0.1300) / 0.25;
  EXPECT_GT(-min_v, mean_retract);
  EXPECT_LT(max_v, mean_retract);

  const double Vc = 0.2;
  EXPECT_NEAR(e.c[2], -min_v / Vc - 1.0, 1e-14);  // the speed constraint
  EXPECT_GT(e.c[2], mean_retract / Vc - 1.0);
  const auto& names = Stage1Model::metric_names();
  const auto it = std::find(names.begin(), names.end(), "max_abs_v_ms");
  ASSERT_NE(it, names.end());
  EXPECT_NEAR(e.metrics[static_cast<std::size_t>(it - names.begin())], -min_v, 1e-15);
  // The metrics themselves, and a speed limit set between the two sides: broken by the retraction.
  Stage1Settings s;
  s.Vc_ms = 0.5 * (max_v - min_v);
  const TrajectoryMetrics m = tch_metrics(h, s);
  EXPECT_NEAR(m.max_abs_v_ms, -min_v, 1e-15);
  EXPECT_NEAR(stage1_inequalities(m, s)[1], -min_v / s.Vc_ms - 1.0, 1e-14);
  EXPECT_GT(stage1_inequalities(m, s)[1], 0.0);
}

// The same fast-retraction timing on a 50 ms grid: a 0.25 s retraction interval then holds 5 grid points,
// fewer than the scan's blocks of 8, so its scalar branch finds the most negative velocity. Expectation:
// direct sampling of the spline's at() on t_k = k * 50 ms (and T).
TEST(Stage1Speed, CoarseGridScalarBranchSeesTheMagnitudeOfV) {
  std::vector<double> h(17);
  for (int k = 0; k < 8; ++k) h[k] = 0.45;
  h[8] = 0.4;
  for (int k = 9; k < 17; ++k) h[k] = 0.25;
  const BSplineTrajectory tr = make_tch(h);
  const double T = tr.duration_s(), step = 0.05;
  double max_abs_v = 0.0, max_v = -1e300;
  for (int k = 0;; ++k) {
    const double t = k * step;
    if (t > T) break;
    max_abs_v = std::max(max_abs_v, std::abs(tr.at(t).v_ms));
    max_v = std::max(max_v, tr.at(t).v_ms);
  }
  max_abs_v = std::max(max_abs_v, std::abs(tr.at(T).v_ms));
  ASSERT_GT(max_abs_v, 1.2 * max_v) << "on this grid too the retraction must be the faster side";
  Stage1Settings s;
  s.grid_step_s = step;
  const TrajectoryMetrics m = tch_metrics(h, s);
  EXPECT_NEAR(m.max_abs_v_ms, max_abs_v, 1e-15);
}

}  // namespace
}  // namespace tb::traj
