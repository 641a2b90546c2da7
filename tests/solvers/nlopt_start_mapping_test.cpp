// The NLopt adapter's start point under each `scale` (solvers/nlopt/nlopt_solver.hpp): with scale=none
// NLopt is handed the start point x0 itself; with scale=box it is handed u0 = (x0 - lower) / (upper -
// lower) on the unit box and every point u it asks for is evaluated at lower + u (upper - lower). Either
// way the first point the model is evaluated at (COBYLA and SLSQP evaluate their start first) is x0.
// The box below has unequal widths and non-zero lower bounds, and its numbers are dyadic, so that every
// value is exact and computed here by hand.
#include <gtest/gtest.h>

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "tests/solvers/test_support.hpp"

namespace {

// f = sum (x_i - m_i)^2 / w_i^2 (minimum inside the box), recording every point it is evaluated at.
struct RecordingBowl {
  std::shared_ptr<std::vector<std::vector<double>>> points = std::make_shared<std::vector<std::vector<double>>>();
  static constexpr double lo[3] = {2.0, -5.0, 500.0}, hi[3] = {10.0, -1.0, 4100.0};
  static constexpr double m[3] = {7.0, -2.0, 3000.0};
  tb::ProblemInfo info() const {
    tb::ProblemInfo i;
    i.name = "recording_bowl";
    i.lower.assign(lo, lo + 3);
    i.upper.assign(hi, hi + 3);
    i.x0 = {3.0, -4.0, 1400.0};
    return i;
  }
  void evaluate(std::span<const double> x, tb::Evaluation& out) const {
    points->emplace_back(x.begin(), x.end());
    out.f = 0.0;
    for (int i = 0; i < 3; ++i) out.f += (x[i] - m[i]) * (x[i] - m[i]) / ((hi[i] - lo[i]) * (hi[i] - lo[i]));
  }
  void evaluate_with_derivatives(std::span<const double> x, tb::Evaluation& out, std::span<double> g,
                                 std::span<double>) const {
    evaluate(x, out);
    for (int i = 0; i < 3; ++i) g[i] = 2.0 * (x[i] - m[i]) / ((hi[i] - lo[i]) * (hi[i] - lo[i]));
  }
};

struct StartCase {
  const char* start;
  std::vector<double> x0;  // the start rule's point, by hand
  std::vector<double> u0;  // what NLopt is handed under scale=box, by hand: (x0 - lower) / width
};

TEST(NloptStartMapping, FirstEvaluatedPointIsTheStartPointUnderEveryScale) {
  // widths 8, 4, 3600
  const StartCase starts[] = {
      {"problem", {3.0, -4.0, 1400.0}, {0.125, 0.25, 0.25}},  // (1/8, 1/4, 900/3600)
      {"center", {6.0, -3.0, 2300.0}, {0.5, 0.5, 0.5}},
  };
  const double lower[3] = {2.0, -5.0, 500.0}, width[3] = {8.0, 4.0, 3600.0};
  for (const char* algorithm : {"LN_COBYLA", "LD_SLSQP"}) {
    for (const char* scale : {"none", "box"}) {
      for (const StartCase& s : starts) {
        const std::string spec =
            std::string("nlopt:algorithm=") + algorithm + ",scale=" + scale + ",start=" + s.start;
        SCOPED_TRACE(spec);
        RecordingBowl bowl;
        const tb::AnyModel model(bowl);
        const auto solver = tb::test::solvers().make(spec);
        tb::Problem p(model, tb::Budget{.max_evaluations = 20});
        const tb::Result r = tb::solve(*solver, p, tb::RunContext{.seed = 9});
        if (bowl.points->empty()) {
          ADD_FAILURE() << "no point was evaluated: " << r.message;
          continue;
        }
        const std::vector<double>& first = bowl.points->front();
        ASSERT_EQ(first.size(), 3u);
        for (int i = 0; i < 3; ++i) {
          // scale=none: NLopt starts at x0; scale=box: at u0, evaluated at lower + u0 width (= x0 exactly).
          const double expected = std::string(scale) == "box" ? lower[i] + s.u0[i] * width[i] : s.x0[i];
          EXPECT_EQ(expected, s.x0[i]);  // the hand values agree with each other
          EXPECT_EQ(first[i], expected) << "coordinate " << i;
        }
        // The run moves: later points differ from the start (so the first point is not a fixed default).
        EXPECT_GT(bowl.points->size(), 1u);
      }
    }
  }
}

}  // namespace
