// tb::Problem cannot be copied or moved, and its time budget runs from the start of the run
// (tb::solve), not from when the handle was built.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <type_traits>

#include "core/problem.hpp"
#include "core/solver.hpp"

namespace {

static_assert(!std::is_copy_constructible_v<tb::Problem>);
static_assert(!std::is_copy_assignable_v<tb::Problem>);
static_assert(!std::is_move_constructible_v<tb::Problem>);
static_assert(!std::is_move_assignable_v<tb::Problem>);

struct Line {
  tb::ProblemInfo info() const {
    tb::ProblemInfo i;
    i.name = "line";
    i.lower = {0.0};
    i.upper = {1.0};
    return i;
  }
  void evaluate(std::span<const double> x, tb::Evaluation& out) const { out.f = x[0]; }
};

// Evaluates five points and stops on its own: well within any budget of seconds.
class FivePoints final : public tb::Solver {
 public:
  std::string spec() const override { return "five_points"; }
  tb::Capabilities capabilities() const override { return {}; }
  tb::SolverReport run(tb::Problem& problem, const tb::RunContext&) override {
    for (int i = 0; i < 5; ++i) {
      const double x = 0.2 * i;
      problem.evaluate(std::span<const double>(&x, 1));
    }
    return {tb::StopReason::solver_converged, "done", 1};
  }
};

TEST(RunClock, BuildingTheHandleDoesNotSpendTheTimeBudget) {
  tb::Budget budget;
  budget.max_seconds = 0.2;
  tb::Problem problem(tb::AnyModel(Line{}), budget);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // e.g. a slow model set-up
  EXPECT_EQ(problem.elapsed_seconds(), 0.0);
  EXPECT_FALSE(problem.exhausted());
  FivePoints solver;
  const tb::Result r = tb::solve(solver, problem, {});
  EXPECT_EQ(r.evaluations, 5);
  EXPECT_EQ(r.stop_reason, tb::StopReason::solver_converged);
  ASSERT_FALSE(r.trace.empty());
  EXPECT_LT(r.trace.front().elapsed_s, 0.2);  // measured from the run's start, not the handle's
}

TEST(RunClock, WithoutSolveTheClockStartsAtTheFirstEvaluation) {
  tb::Budget budget;
  budget.max_seconds = 0.2;
  tb::Problem problem(tb::AnyModel(Line{}), budget);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const double x = 0.5;
  EXPECT_NO_THROW(problem.evaluate(std::span<const double>(&x, 1)));
  EXPECT_LT(problem.elapsed_seconds(), 0.2);
  // The budget still ends the run once its time has passed.
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  EXPECT_TRUE(problem.exhausted());
  EXPECT_THROW(problem.evaluate(std::span<const double>(&x, 1)), tb::StopRun);
}

}  // namespace
