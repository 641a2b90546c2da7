#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/problem.hpp"
#include "core/options.hpp"

namespace {

// f = sum x^2 on [-1, 2]^2 with one inequality x0 + x1 >= 1 written as 1 - x0 - x1 <= 0, and a
// region x0 > 1.5 where the "simulation" fails (NaN objective).
struct Toy {
  tb::ProblemInfo info() const {
    tb::ProblemInfo i;
    i.name = "toy";
    i.lower = {-1, -1};
    i.upper = {2, 2};
    i.n_ineq = 1;
    i.metric_names = {"norm_m"};
    return i;
  }
  void evaluate(std::span<const double> x, tb::Evaluation& out) const {
    out.f = x[0] > 1.5 ? std::numeric_limits<double>::quiet_NaN() : x[0] * x[0] + x[1] * x[1];
    out.c[0] = 1.0 - x[0] - x[1];
    out.metrics = {std::sqrt(x[0] * x[0] + x[1] * x[1])};
  }
};
static_assert(tb::ProblemModel<Toy>);
static_assert(!tb::HasDerivatives<Toy>);

struct BadBounds : Toy {
  double lo = 0, hi = 1;
  tb::ProblemInfo info() const {
    auto i = Toy::info();
    i.lower = {lo, -1};
    i.upper = {hi, 2};
    return i;
  }
};

TEST(ProblemHandle, CountsAndBestIsFeasibilityFirst) {
  tb::Problem p{tb::AnyModel(Toy{})};
  const std::vector<double> infeasible{0.0, 0.0}, feasible_bad{1.0, 1.0}, feasible_good{0.5, 0.5};
  EXPECT_FALSE(p.evaluate(infeasible).feasible);
  EXPECT_DOUBLE_EQ(p.best().eval.f, 0.0);  // infeasible but the only one
  EXPECT_TRUE(p.evaluate(feasible_bad).feasible);
  EXPECT_DOUBLE_EQ(p.best().eval.f, 2.0);  // feasible beats a lower infeasible f
  p.evaluate(feasible_good);
  EXPECT_DOUBLE_EQ(p.best().eval.f, 0.5);
  EXPECT_EQ(p.evaluations(), 3);
  EXPECT_EQ(p.constraint_evaluations(), 3);
  ASSERT_EQ(p.trace().size(), 3u);
  EXPECT_EQ(p.trace()[2].evaluation, 3);
  EXPECT_DOUBLE_EQ(p.best().eval.metrics[0], std::sqrt(0.5));
}

TEST(ProblemHandle, NonFiniteObjectiveIsAFailedEvaluationNotACrash) {
  tb::Problem p{tb::AnyModel(Toy{})};
  const std::vector<double> x{1.8, 0.0};
  const auto& r = p.evaluate(x);
  EXPECT_TRUE(r.eval.failed);
  EXPECT_NE(r.eval.failure_reason.find("non-finite"), std::string::npos);
  EXPECT_EQ(p.failed_evaluations(), 1);
  EXPECT_FALSE(p.has_best());
  EXPECT_TRUE(std::isinf(tb::constraint_violation(p.info(), r.eval)));
}

// A model that marks points with x0 < 0 as diverged simulations: finite f and c, ranked as data.
struct DivergingToy : Toy {
  void evaluate(std::span<const double> x, tb::Evaluation& out) const {
    Toy::evaluate(x, out);
    out.diverged = x[0] < 0.0;
  }
};

TEST(ProblemHandle, DivergedEvaluationsAreCountedApartFromFailedOnes) {
  tb::Problem p{tb::AnyModel(DivergingToy{})};
  const std::vector<double> diverged{-0.5, 0.5}, failed{1.8, 0.0}, ok{0.5, 0.5};
  const auto& r = p.evaluate(diverged);
  EXPECT_TRUE(r.eval.diverged);
  EXPECT_FALSE(r.eval.failed);
  EXPECT_TRUE(p.has_best());  // a diverged point is ranked, not discarded
  p.evaluate(failed);
  p.evaluate(ok);
  EXPECT_FALSE(p.last().eval.diverged);  // the flag is reset for every evaluation
  EXPECT_EQ(p.diverged_evaluations(), 1);
  EXPECT_EQ(p.failed_evaluations(), 1);
  EXPECT_EQ(p.evaluations(), 3);
}

TEST(ProblemHandle, BudgetStopsBeforeTheNextEvaluation) {
  tb::Budget b;
  b.max_evaluations = 2;
  tb::Problem p{tb::AnyModel(Toy{}), b};
  const std::vector<double> x{1.0, 1.0};
  p.evaluate(x);
  EXPECT_FALSE(p.exhausted());
  p.evaluate(x);
  EXPECT_TRUE(p.exhausted());
  try {
    p.evaluate(x);
    FAIL() << "expected StopRun";
  } catch (const tb::StopRun& s) {
    EXPECT_EQ(s.reason(), tb::StopReason::max_evaluations);
  }
  EXPECT_EQ(p.evaluations(), 2);
}

TEST(ProblemHandle, TargetAndObserverStopTheRun) {
  tb::Budget b;
  b.target = 1.0;
  tb::Problem p{tb::AnyModel(Toy{}), b};
  const std::vector<double> x{0.5, 0.5};
  p.evaluate(x);  // f = 0.5 <= target, feasible
  EXPECT_TRUE(p.exhausted());
  try {
    p.evaluate(x);
    FAIL();
  } catch (const tb::StopRun& s) {
    EXPECT_EQ(s.reason(), tb::StopReason::target_reached);
  }

  int calls = 0;
  tb::Problem q{tb::AnyModel(Toy{}), {}, [&](const tb::TracePoint&) { return ++calls < 2; }};
  q.evaluate(std::vector<double>{1.0, 1.0});
  try {
    q.evaluate(std::vector<double>{0.5, 0.5});
    FAIL();
  } catch (const tb::StopRun& s) {
    EXPECT_EQ(s.reason(), tb::StopReason::observer);
  }
  EXPECT_EQ(calls, 2);
}

TEST(ProblemHandle, WrongDimensionNaNAndOutOfBoundsAreErrors) {
  tb::Problem p{tb::AnyModel(Toy{})};
  EXPECT_THROW(p.evaluate(std::vector<double>{1.0}), std::invalid_argument);
  EXPECT_THROW(p.evaluate(std::vector<double>{std::nan(""), 0.0}), std::invalid_argument);
  try {
    p.evaluate(std::vector<double>{2.5, 0.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("x[0] = 2.5 is outside its bounds [-1, 2]"), std::string::npos) << e.what();
  }
  EXPECT_EQ(p.evaluations(), 0);
}

TEST(ProblemHandle, InvertedOrNaNBoundsAreRejected) {
  BadBounds inverted;
  inverted.lo = 1, inverted.hi = 0;
  try {
    tb::AnyModel m(inverted);
    FAIL();
  } catch (const tb::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inverted"), std::string::npos) << e.what();
  }
  BadBounds nan_bound;
  nan_bound.lo = std::nan("");
  EXPECT_THROW(tb::AnyModel{nan_bound}, tb::InputError);
}

TEST(ProblemHandle, ViolationIsTheLargestSingleViolation) {
  tb::ProblemInfo info;
  info.n_eq = 1;
  info.n_ineq = 2;
  tb::Evaluation e;
  e.c = {-0.3, 0.2, -5.0};
  EXPECT_DOUBLE_EQ(tb::constraint_violation(info, e), 0.3);
  e.c = {0.0, 0.2, -5.0};
  EXPECT_DOUBLE_EQ(tb::constraint_violation(info, e), 0.2);
}

}  // namespace
