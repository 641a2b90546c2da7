// Error control of the closed-loop simulation (docs/stage2.md: every metric within 1e-4 relative of a
// converged reference in the paper's gain box, within 1e-3 over the wide box and under plant variations).
// References: the same model integrated by explicit RK4 with a fixed step of 1e-6 s (paper box) or 2e-6 s
// (wide box and variations); a second, independent converged solution (ROS4 with 512 substeps per
// period) checks that the references themselves are converged. The gain sets are the cases where the
// earlier default (one ROS4 step per period) was wrong, plus the worst cases of a 200-point log-uniform
// sample of the wide box (docs/servo-model.md, section 4).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/options.hpp"
#include "problems/servo/servo_config.hpp"
#include "problems/servo/simulate.hpp"
#include "problems/trajectory/poly7.hpp"

namespace {

using tb::servo::Gains;
using tb::servo::SimOptions;
using tb::servo::SimResult;

struct Case {
  Gains gains;
  std::vector<std::pair<std::string, std::string>> settings;  // plant.* / controller.* keys
  const char* why;
};

tb::servo::ServoConfig config(const Case& c) {
  tb::servo::ServoConfig cfg;
  tb::OptionBinder b("test");
  cfg.bind(b);
  b.apply(c.settings);
  return cfg;
}

SimResult run(const Case& c, const SimOptions& o) {
  const tb::servo::ServoConfig cfg = config(c);
  return tb::servo::simulate(cfg.plant, cfg.controller, c.gains, tb::traj::Poly7Trajectory{}, o);
}

SimOptions fixed(const char* scheme, double step_s) {
  SimOptions o;
  o.scheme = scheme;
  o.tol = 0.0;
  o.max_step_s = step_s;
  return o;
}

double rel(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

// Largest relative deviation over the metrics the spec names (errors, command, flows).
double deviation(const SimResult& r, const SimResult& ref) {
  const double d[] = {rel(r.max_error_m, ref.max_error_m),
                      rel(r.rms_error_m, ref.rms_error_m),
                      rel(r.rms_u_V, ref.rms_u_V),
                      rel(r.max_abs_u_V, ref.max_abs_u_V),
                      rel(r.max_flow_chamber1_m3s, ref.max_flow_chamber1_m3s),
                      rel(r.max_flow_chamber2_m3s, ref.max_flow_chamber2_m3s)};
  double worst = 0.0;
  for (const double v : d) worst = std::max(worst, v);
  return worst;
}

void expect_within(const std::vector<Case>& cases, double ref_step_s, double bound, bool paper_box) {
  for (const Case& c : cases) {
    const SimResult ref = run(c, fixed("rk4", ref_step_s));
    ASSERT_FALSE(ref.failed) << c.why << ": " << ref.failure_reason;
    const SimResult r = run(c, SimOptions{});
    ASSERT_FALSE(r.failed) << c.why << ": " << r.failure_reason;
    EXPECT_FALSE(r.unresolved) << c.why;
    EXPECT_LT(deviation(r, ref), bound) << c.why << " (" << r.substeps << " substeps, " << r.runs << " runs)";
    if (paper_box) {
      // In the paper's box the error estimate asks for at most one check (at the low-gain corner, where
      // the loop is slowest to settle); the common gains run once with one substep per period.
      EXPECT_LE(r.runs, 2) << c.why;
      EXPECT_LE(r.substeps, 2) << c.why;
    }
  }
}

TEST(ServoErrorControl, PaperBoxWithin1e4OfTheReference) {
  expect_within({{{200, 5000, 150}, {}, "empirical gains [10]"},
                 {{46.01, 3891.38, 335.96}, {}, "the paper's optimized gains"},
                 {{15, 500, 30}, {}, "lower corner of the paper box"},
                 {{250, 4100, 350}, {}, "upper corner of the paper box"},
                 {{17.5671, 516.961, 40.3387}, {}, "worst of 40 log-uniform paper-box samples"}},
                1e-6, 1e-4, true);
  for (const Gains& g : {Gains::empirical(), Gains::optimized()}) {
    const SimResult r = run({g, {}, ""}, SimOptions{});
    EXPECT_EQ(r.runs, 1);
    EXPECT_EQ(r.substeps, 1);
  }
}

// The cases where one ROS4 step per period was wrong by up to 68 %: the error control must find them.
const std::vector<Case>& wide_cases() {
  static const std::vector<Case> cases{
      {{25.9, 2591.5, 1083.6}, {}, "wide box: 68 % off with one step per period"},
      {{45.56, 5858.2, 635.24}, {}, "wide box: Firefly's exploit (true RMS 7.23e-5 m, one step said 2.83e-5 m)"},
      {{9.2971069147308434, 14800.931993709048, 100.61990922369066}, {}, "wide box: stick-slip oscillation"},
      {{759.21152, 6448.2961, 257.85580}, {}, "wide box: 41 % off with one step"},
      {{1880.3735035614507, 3880.9251121043681, 64.713401538391977}, {}, "wide box: limit cycle after each stroke"},
      {{407.09731215825605, 106.29343865405582, 1547.8365860363792}, {}, "wide box: needs 64 substeps"},
      // Lightly damped loops whose one-step solution the error estimate does not flag: only the damping
      // check of the error control catches them.
      {{41.81176553490375, 5812.676493279268, 601.6580473686387}, {}, "wide box: Firefly's optimum, 1.3 % off"},
      {{628.18554061687630, 7685.796269417797, 3.1813894402984397}, {}, "wide box: 6e-4 off"}};
  return cases;
}

TEST(ServoErrorControl, WideBoxWithin1e3OfTheReference) { expect_within(wide_cases(), 2e-6, 1e-3, false); }

TEST(ServoErrorControl, PlantVariationsWithin1e3OfTheReference) {
  expect_within({{{15, 500, 30}, {{"plant.tau_v", "0"}}, "ideal valve (was 5e-3 off)"},
                 {{45.56, 5858.2, 635.24},
                  {{"plant.beta", "7e8"}, {"controller.beta", "7e8"}},
                  "softer oil, controller told (was 1.2e-1 off)"},
                 {{759.21152, 6448.2961, 257.85580}, {{"plant.Fc", "185.9"}}, "friction x 1.3 (was 2.1e-1 off)"},
                 {{200, 5000, 150}, {{"plant.M", "13"}}, "heavier load, controller not told"},
                 {{46.01, 3891.38, 335.96}, {{"plant.ps", "3.5e6"}, {"controller.ps", "3.5e6"}}, "supply x 0.7"}},
                2e-6, 1e-3, false);
}

// The same cases with error control off (one ROS4 step per period): the check above is not vacuous.
TEST(ServoErrorControl, OneStepPerPeriodIsWrongOnTheWideCases) {
  for (const Case& c : wide_cases()) {
    const SimResult ref = run(c, fixed("rk4", 2e-6));
    const SimResult coarse = run(c, fixed("ros4", 1e-3));
    EXPECT_TRUE(coarse.failed || deviation(coarse, ref) > 5e-4) << c.why;
  }
}

// Which trigger sends a run to the check: the error estimate, or the loop's damping.
TEST(ServoErrorControl, LightlyDampedLoopsAreCheckedEvenWhenTheEstimateIsSmall) {
  const Case optimum = wide_cases()[6];
  const SimResult r = run(optimum, SimOptions{});
  EXPECT_EQ(r.stressed_periods, 0);  // the estimate alone would keep the first run
  EXPECT_GT(r.loop_mode_modulus, 0.97);
  EXPECT_GT(r.runs, 1);
  SimOptions no_damping_check;
  no_damping_check.min_damping = 0.0;
  EXPECT_EQ(run(optimum, no_damping_check).runs, 1);
  // The paper box's loops are well damped: its least-damped fast mode decays by more than 3 % a period.
  for (const Gains& g : {Gains{200, 5000, 150}, Gains{250, 4100, 350}, Gains{46.01, 3891.38, 335.96}}) {
    const SimResult p = run({g, {}, ""}, SimOptions{});
    EXPECT_GT(p.loop_mode_modulus, 0.0);
    EXPECT_LT(p.loop_mode_modulus, 0.97);
  }
}

// The references are converged: an implicit scheme with 512 substeps per period (about 2e-6 s) agrees
// with explicit RK4 at 2e-6 s far below the 1e-3 asked of the default, on the hardest wide cases.
TEST(ServoErrorControl, ReferencesAgreeWithAnIndependentFineSolution) {
  for (const Case& c : {wide_cases()[0], wide_cases()[4]}) {
    const SimResult rk4 = run(c, fixed("rk4", 2e-6));
    const SimResult ros4 = run(c, fixed("ros4", 1e-3 / 512));
    EXPECT_LT(deviation(ros4, rk4), 1e-5) << c.why;
  }
}

// A diverging run is refined too: the failure time (the stability constraint of stage 2) is checked.
TEST(ServoErrorControl, FailureTimesAreCheckedLikeMetrics) {
  const Case c{{2000, 5000, 150}, {}, "high force-loop gain"};
  const SimResult r = run(c, SimOptions{});
  ASSERT_TRUE(r.failed);
  ASSERT_TRUE(r.diverged);
  EXPECT_GT(r.runs, 1);
  const SimResult ref = run(c, fixed("rk4", 2e-6));
  ASSERT_TRUE(ref.failed);
  EXPECT_NEAR(*r.failure_time_s, *ref.failure_time_s, 1e-4 * 6.0 + 2e-6);
}

}  // namespace
