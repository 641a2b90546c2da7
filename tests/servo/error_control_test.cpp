// The error control's rules (docs/servo-model.md, section 4), each on runs built by hand so that the
// expectation is the rule as documented, not a number the simulation produced: when a first run is
// checked, when two runs agree (metrics within rtol, failure times within ttol in absolute time, margins
// settled), that a diverging run needs three agreeing runs from 16 substeps on, and that a run the
// refinement cannot settle is unresolved. A last test runs the whole simulation on a case built so that
// only one period of the first run is stressed.
#include <cmath>
#include <optional>

#include <gtest/gtest.h>

#include "problems/servo/simulate.hpp"
#include "problems/servo/simulate_impl.hpp"
#include "problems/trajectory/poly7.hpp"

namespace {

using tb::servo::SimOptions;
using tb::servo::SimResult;
namespace detail = tb::servo::detail;

SimOptions wide() {
  SimOptions o;
  o.rtol = 1e-3;
  o.ttol_s = 1e-3;
  return o;
}

// A completed run of the 6 s cycle with given substeps and a scale on every metric.
SimResult completed(int substeps, double scale = 1.0) {
  SimResult r;
  r.duration_s = 6.0;
  r.samples_planned = r.samples_done = 6001;
  r.substeps = substeps;
  r.max_error_m = 1e-4 * scale;
  r.rms_error_m = 5e-5 * scale;
  r.rms_u_V = 0.5 * scale;
  r.max_abs_u_V = 1.1 * scale;
  r.max_flow_chamber1_m3s = r.max_flow_chamber2_m3s = 3.2e-5 * scale;
  r.p1_min_Pa = r.p2_min_Pa = 2.3e6;
  r.p1_max_Pa = r.p2_max_Pa = 2.8e6;
  r.margin_p_Pa = 2.3e6;
  r.margin_y_m = 0.04;
  return r;
}

// A diverging run that failed at t_fail [s], its part before the failure the same in every run.
SimResult diverged(int substeps, double t_fail, double margin_p = 1e5) {
  SimResult r = completed(substeps);
  r.failed = r.diverged = true;
  r.failure_time_s = t_fail;
  r.samples_done = static_cast<std::int64_t>(t_fail / 1e-3) + 1;
  r.margin_p_Pa = margin_p;
  for (std::int64_t k = 49; k < r.samples_done; k += 50) r.checkpoints.push_back({k, 1e-6 * static_cast<double>(k), 0.25 * static_cast<double>(k), 1e-4, 1.1});
  return r;
}

// Feeds runs to accept_refinement as a refinement would: the first is the run before the first
// refinement. Returns the index of the run at which the refinement ended (or -1) and the result.
std::pair<int, SimResult> refine(const std::vector<SimResult>& runs, const SimOptions& o, int m_max = 2048) {
  SimResult res = runs.front(), prev = runs.front();
  res.runs = 1;
  res.unresolved = true;
  for (std::size_t i = 1; i < runs.size(); ++i) {
    detail::LoopStats st;
    st.substeps = 6000 * runs[i].substeps;
    if (detail::accept_refinement(o, m_max, res, prev, SimResult(runs[i]), st)) return {static_cast<int>(i), res};
  }
  return {-1, res};
}

TEST(ErrorControlRules, CompletedRunsAgreeWhenEveryMetricChangedByAtMostRtol) {
  // 0.9 rtol apart: accepted, the finer run kept; 1.1 rtol apart: not.
  auto [at, res] = refine({completed(4), completed(8, 1.0 + 0.9e-3)}, wide());
  EXPECT_EQ(at, 1);
  EXPECT_FALSE(res.unresolved);
  EXPECT_EQ(res.substeps, 8);
  EXPECT_NEAR(res.refinement_change, 0.9e-3 / (1.0 + 0.9e-3), 1e-12);
  auto [at2, res2] = refine({completed(4), completed(8, 1.0 + 1.1e-3)}, wide());
  EXPECT_EQ(at2, -1);
  EXPECT_TRUE(res2.unresolved);
}

TEST(ErrorControlRules, FailureTimesAgreeInAbsoluteTimeNotRelativeToTheCycle) {
  // 4 ms apart is 6.7e-4 of the 6 s cycle (within rtol = 1e-3 relative) but beyond ttol = 1 ms.
  auto [at, res] = refine({diverged(8, 3.000), diverged(16, 3.004), diverged(32, 3.000), diverged(64, 3.004)}, wide());
  EXPECT_EQ(at, -1);
  EXPECT_TRUE(res.unresolved);
  EXPECT_DOUBLE_EQ(res.failure_time_change_s, 0.004);
  // 0.5 ms apart: agreement.
  auto [at2, res2] =
      refine({diverged(8, 3.0000), diverged(16, 3.0005), diverged(32, 3.0003), diverged(64, 3.0004)}, wide());
  EXPECT_EQ(at2, 2);  // the second agreement, at 32 substeps
  EXPECT_FALSE(res2.unresolved);
  EXPECT_EQ(res2.substeps, 32);
}

TEST(ErrorControlRules, ADivergingRunNeedsThreeAgreeingRunsFromSixteenSubstepsOn) {
  // Runs 1, 2 and 4 agree exactly: still below 16 substeps per period, so not accepted; 8 and 16 agree
  // with them: accepted at 16.
  auto [at, res] = refine({diverged(1, 2.0), diverged(2, 2.0), diverged(4, 2.0), diverged(8, 2.0), diverged(16, 2.0)},
                          wide());
  EXPECT_EQ(at, 4);
  EXPECT_EQ(res.substeps, 16);
  EXPECT_EQ(res.agreements, 4);
  // One agreement is not enough: 16 and 32 agree, 8 did not.
  auto [at2, res2] = refine({diverged(8, 2.5), diverged(16, 2.0), diverged(32, 2.0)}, wide());
  EXPECT_EQ(at2, -1);
  EXPECT_TRUE(res2.unresolved);
}

TEST(ErrorControlRules, AMarginThatMovesByHalfOfItselfIsNotSettled) {
  // The pressure margin before the failure: 300 Pa then 100 Pa (the change is twice the margin):
  // an earlier trough may cross in a finer run, so the failure time is not settled.
  auto [at, res] = refine({diverged(16, 2.0, 300.0), diverged(32, 2.0, 100.0), diverged(64, 2.0, 100.0)}, wide());
  EXPECT_EQ(at, -1);
  // 1600 then 1000 Pa: the change (600 Pa) is more than half the margin: not settled either.
  EXPECT_EQ(refine({diverged(16, 2.0, 1600.0), diverged(32, 2.0, 1000.0), diverged(64, 2.0, 1000.0)}, wide()).first, -1);
  // 1.0e5 then 0.9e5 Pa: settled.
  auto [at2, res2] = refine({diverged(16, 2.0, 1.0e5), diverged(32, 2.0, 0.9e5), diverged(64, 2.0, 0.95e5)}, wide());
  EXPECT_EQ(at2, 2);
  // A completed run whose margin to p = 0 shrinks from 3 kPa to 1 kPa is not settled either.
  SimResult a = completed(16), b = completed(32);
  a.margin_p_Pa = 3e3;
  b.margin_p_Pa = 1e3;
  EXPECT_EQ(refine({a, b}, wide()).first, -1);
}

TEST(ErrorControlRules, OneRunCompletedAndOneDivergedNeverAgree) {
  auto [at, res] = refine({completed(8), diverged(16, 5.9), completed(32)}, wide());
  EXPECT_EQ(at, -1);
  ASSERT_TRUE(res.earliest_failure_s.has_value());
  EXPECT_DOUBLE_EQ(*res.earliest_failure_s, 5.9);
}

TEST(ErrorControlRules, TheRefinementOfADivergingRunEndsAtItsLimitUnresolved) {
  // Failure times that never settle: the refinement ends at kMaxFailureSubsteps.
  std::vector<SimResult> runs;
  for (int m = 16; m <= 2048; m *= 2) runs.push_back(diverged(m, 2.0 + 0.01 * (m % 3)));
  auto [at, res] = refine(runs, wide());
  ASSERT_GE(at, 0);
  EXPECT_EQ(res.substeps, detail::kMaxFailureSubsteps);
  EXPECT_TRUE(res.unresolved);
}

TEST(ErrorControlRules, AFirstRunWithOneStressedPeriodIsChecked) {
  const tb::servo::PlantParams plant;
  const tb::servo::ControllerParams ctrl;
  const auto ref = tb::servo::SampledReference::of(tb::traj::Poly7Trajectory{}, ctrl.Ts);
  SimResult res = completed(1);
  detail::RunPlan plan = detail::plan_run(plant, ctrl, tb::servo::Gains::optimized(), ref, SimOptions{}, res);
  ASSERT_TRUE(plan.ok);
  res = completed(1);
  detail::LoopStats first;
  first.stressed_periods = 1;
  first.max_estimate = 1.5;
  const detail::Capture none;
  EXPECT_TRUE(detail::needs_check(plant, ctrl, tb::servo::Gains::optimized(), ref, plan, first, none, res));
  first.stressed_periods = 0;
  first.max_estimate = 0.5;
  res = completed(1);
  EXPECT_FALSE(detail::needs_check(plant, ctrl, tb::servo::Gains::optimized(), ref, plan, first, none, res));
  // The first refinement from the size of the estimate: m0 est^(1/4) substeps bring it to tol; the ladder
  // starts one level below the power of two under that, and at 2 m0 at least.
  first.max_estimate = 5e3;  // 5e3^(1/4) = 8.4: power of two 8, start at 4
  EXPECT_EQ(detail::first_refinement(plan, first), 4);
  first.max_estimate = 1.4e3;  // 6.1: 4, start at 2
  EXPECT_EQ(detail::first_refinement(plan, first), 2);
}

TEST(ErrorControlRules, AFirstRunCloseToAFailureBoundIsChecked) {
  const tb::servo::PlantParams plant;
  const tb::servo::ControllerParams ctrl;
  const auto ref = tb::servo::SampledReference::of(tb::traj::Poly7Trajectory{}, ctrl.Ts);
  SimResult res = completed(1);
  const detail::RunPlan plan = detail::plan_run(plant, ctrl, tb::servo::Gains::optimized(), ref, SimOptions{}, res);
  detail::LoopStats first;  // no stressed period
  const detail::Capture none;
  res = completed(1);
  res.margin_p_Pa = 0.04 * 2.0 * plant.ps;  // below 5 % of [0, 2 ps]
  EXPECT_TRUE(detail::needs_check(plant, ctrl, tb::servo::Gains::optimized(), ref, plan, first, none, res));
  res = completed(1);
  res.margin_y_m = 0.04 * plant.L;  // below 5 % of the stroke
  EXPECT_TRUE(detail::needs_check(plant, ctrl, tb::servo::Gains::optimized(), ref, plan, first, none, res));
}

// The whole simulation: with sim.tol just below the largest error estimate of the paper's optimised
// gains at one substep per period, exactly one period is stressed (found by bisection on tol, checked
// below), and the run is refined.
TEST(ErrorControlRules, ASimulationWithOneStressedPeriodIsRefined) {
  const tb::servo::PlantParams plant;
  const tb::servo::ControllerParams ctrl;
  const auto ref = tb::servo::SampledReference::of(tb::traj::Poly7Trajectory{}, ctrl.Ts);
  const auto g = tb::servo::Gains::optimized();
  SimOptions o;
  o.min_damping = 0.0;  // only the estimate decides
  // The largest estimate of the first run at tol = 1e-4 (in units of tol).
  SimResult res;
  const detail::RunPlan plan = detail::plan_run(plant, ctrl, g, ref, o, res);
  detail::LoopMetrics<double> lm;
  const detail::LoopStats st =
      detail::run_once<double>(plant, ctrl, tb::servo::gain_set(g), ref, plan.ls, false, res, lm);
  ASSERT_GT(st.max_estimate, 0.0);
  ASSERT_LT(st.max_estimate, 1.0);  // not stressed at the default tol
  // Bisection on tol for a single stressed period.
  double lo = 1e-4 * st.max_estimate * 0.5, hi = 1e-4 * st.max_estimate;
  std::int64_t stressed = 0;
  for (int i = 0; i < 60 && stressed != 1; ++i) {
    o.tol = 0.5 * (lo + hi);
    const SimResult r = tb::servo::simulate(plant, ctrl, g, ref, o);
    stressed = r.stressed_periods;
    (stressed > 1 ? lo : hi) = o.tol;
    if (stressed == 0) hi = o.tol;
  }
  ASSERT_EQ(stressed, 1) << "no tol gives exactly one stressed period";
  const SimResult r = tb::servo::simulate(plant, ctrl, g, ref, o);
  EXPECT_EQ(r.stressed_periods, 1);
  EXPECT_GE(r.runs, 2);  // checked against a finer run
}

}  // namespace
