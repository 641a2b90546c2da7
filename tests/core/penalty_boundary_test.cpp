// The l1 penalty at the boundary between the equalities and the inequalities (core/constraint_handling.hpp:
// penalised = f + weight * sum_i viol_i, viol_i = |h_i| for the equalities (stored first), max(0, g_i) for
// the inequalities), on a problem with one equality h and one inequality g, at points where each is
// exactly at, just inside and just outside the feasibility tolerance (and on both sides of zero), the
// other constraint held inactive. The handle's feasibility (violation = the largest viol_i <= tol,
// core/problem.hpp) is checked at the same points. tol = 2^-10, weight 8, f = 1.5: every value below is
// exact in binary and computed by hand.
#include <gtest/gtest.h>

#include <span>
#include <vector>

#include "core/constraint_handling.hpp"
#include "core/problem.hpp"

namespace {

constexpr double kTol = 0x1p-10;  // 9.765625e-4

// x = (h, g): c[0] = h (equality), c[1] = g (inequality), f = 1.5.
struct EqualityThenInequality {
  tb::ProblemInfo info() const {
    tb::ProblemInfo i;
    i.name = "eq_then_ineq";
    i.lower = {-1, -1};
    i.upper = {1, 1};
    i.n_eq = 1;
    i.n_ineq = 1;
    i.feasibility_tol = kTol;
    return i;
  }
  void evaluate(std::span<const double> x, tb::Evaluation& out) const {
    out.f = 1.5;
    out.c[0] = x[0];
    out.c[1] = x[1];
  }
};

struct Point {
  double h, g;
  double penalised;  // 1.5 + 8 (|h| + max(0, g)), by hand
  double violation;  // max(|h|, max(0, g))
  bool feasible;     // violation <= 2^-10
};

TEST(PenaltyBoundary, EqualityAndInequalityAtJustInsideAndJustOutsideTheirTolerance) {
  const double out = 0x1p-10 + 0x1p-20;  // just outside the tolerance
  const Point points[] = {
      // the equality, g = -0.25 inactive (no penalty, whatever |g| is)
      {0.0, -0.25, 1.5, 0.0, true},
      {0x1p-10, -0.25, 1.5078125, 0x1p-10, true},        // at: 1.5 + 8 * 2^-10 = 1.5 + 2^-7
      {-0x1p-10, -0.25, 1.5078125, 0x1p-10, true},       // at, negative side: |h|
      {0x1p-11, -0.25, 1.50390625, 0x1p-11, true},       // inside: 1.5 + 2^-8
      {-0x1p-11, -0.25, 1.50390625, 0x1p-11, true},      // inside, negative side
      {out, -0.25, 1.50782012939453125, out, false},     // outside: 1.5 + 2^-7 + 2^-17
      {-out, -0.25, 1.50782012939453125, out, false},    // outside, negative side
      // the inequality, h = 0
      {0.0, 0x1p-10, 1.5078125, 0x1p-10, true},          // at
      {0.0, 0x1p-11, 1.50390625, 0x1p-11, true},         // inside, above zero: penalised all the same
      {0.0, -0x1p-11, 1.5, 0.0, true},                   // inside, below zero: no penalty
      {0.0, -0x1p-10, 1.5, 0.0, true},                   // at -tol: no penalty
      {0.0, -out, 1.5, 0.0, true},                       // beyond -tol: satisfied, no penalty
      {0.0, out, 1.50782012939453125, out, false},       // outside
      // both: the penalty adds them up, the feasibility test takes the larger
      {0x1p-11, 0x1p-11, 1.5078125, 0x1p-11, true},
      {-0x1p-11, -0x1p-11, 1.50390625, 0x1p-11, true},
      {-0x1p-11, out, 1.5 + 0x1p-8 + 0x1p-7 + 0x1p-17, out, false},
  };
  tb::ConstraintHandling ch;
  ch.penalty_weight = 8.0;
  tb::Problem p{tb::AnyModel(EqualityThenInequality{})};
  for (const Point& pt : points) {
    SCOPED_TRACE(testing::Message() << "h = " << pt.h << ", g = " << pt.g);
    const std::vector<double> x{pt.h, pt.g};
    const tb::EvalRecord& r = p.evaluate(x);
    ASSERT_EQ(r.eval.c.size(), 2u);
    EXPECT_EQ(tb::penalised_value(p.info(), r, ch), pt.penalised);
    EXPECT_EQ(tb::total_violation(p.info(), r.eval), (pt.penalised - 1.5) / 8.0);
    EXPECT_EQ(r.violation, pt.violation);
    EXPECT_EQ(r.feasible, pt.feasible);
  }
}

}  // namespace
