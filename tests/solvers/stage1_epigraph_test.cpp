// Gradient solvers on stage 1 in its smooth (epigraph) form, against Firefly on the max form.
//
// Reference: the best of 10 Firefly runs on servo.stage1 (the max form, default settings), 0.02878392959
// m/s^2: the minimum of column stage1_objective_ms2 of results/paper/runs.csv (seeds 1..10, written by
// `tunebench paper --out results/paper`; each value is reproduced by `tunebench solve --problem
// servo.stage1 --solver firefly --seed k`). It is a number produced earlier by another solver, not by the
// runs of this test.
#include <gtest/gtest.h>

#include <vector>

#include "tests/solvers/test_support.hpp"

namespace {

constexpr double kBestFireflyOver10Seeds_ms2 = 0.02878392959;

/// Runs `solver` on the epigraph form from 10 random starts; returns how many ended feasible, and
/// checks that each feasible end is within 1 % of Firefly's best and feasible in the max form as well.
int feasible_runs_within_one_percent(const char* solver) {
  const tb::AnyModel max_form = tb::test::problems().make("servo.stage1");
  int feasible = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(std::string(solver) + " seed " + std::to_string(seed));
    const tb::Result r = tb::test::run("servo.stage1:form=epigraph", solver, seed);  // start=random
    EXPECT_GT(r.gradient_evaluations, 0);
    if (r.status != tb::Status::success) continue;
    ++feasible;
    EXPECT_LE(r.f, 1.01 * kBestFireflyOver10Seeds_ms2) << r.message;
    // The durations, evaluated in the max form: feasible, and its objective within 1 % too.
    EXPECT_EQ(r.x.size(), 18u);
    const std::vector<double> h(r.x.begin(), r.x.begin() + 17);
    tb::Evaluation e;
    max_form.evaluate(h, e);
    EXPECT_LE(tb::constraint_violation(max_form.info(), e), max_form.info().feasibility_tol);
    EXPECT_LE(e.f, 1.01 * kBestFireflyOver10Seeds_ms2);
    EXPECT_EQ(e.f, r.metrics[0]);  // the metric max_abs_a_paper_grid_ms2 is the max form's objective
  }
  return feasible;
}

TEST(Stage1Epigraph, IpoptEndsFeasibleAndWithinOnePercentOfFireflyFromEveryStart) {
  EXPECT_EQ(feasible_runs_within_one_percent("ipopt"), 10);
}

TEST(Stage1Epigraph, SlsqpEndsFeasibleAndWithinOnePercentOfFireflyFromMostStarts) {
  // NLopt 2.7.1's SLSQP can report success at an infeasible point (nlopt#552, fixed in >= 2.8): from 2
  // of these 10 starts it ends 3e-6 and 6e-4 above the constraints (the handle re-checks and reports
  // them infeasible).
  EXPECT_GE(feasible_runs_within_one_percent("nlopt:algorithm=LD_SLSQP"), 7);
}

}  // namespace
