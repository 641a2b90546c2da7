// The stopping study's measures (bench/report/report_stopping.hpp) on hand-made runs with hand-computed values.
#include "bench/report/report_stopping.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tb::report {
namespace {

StopRun run(double f_end, std::optional<StopRun::Stop> stop, std::optional<double> hit, double e_end = 100.0) {
  StopRun r;
  r.end_evaluations = e_end;
  r.end_f = f_end;
  r.end_feasible = true;
  r.stop = stop;
  r.hit_evaluation = hit;
  return r;
}

// Five runs of 100 evaluations with final f 0.01 ... 0.05 and a criterion that fires in three of them
// (the hand store's solver A at cv 0.01, tests/report/data/make_store.py), target 0.02, delta 0.01.
std::vector<StopRun> five_runs() {
  return {run(0.010, StopRun::Stop{75, 0.015, 0}, 60.0), run(0.020, StopRun::Stop{80, 0.025, 0}, 85.0),
          run(0.030, std::nullopt, std::nullopt), run(0.040, StopRun::Stop{10, 0.040, 0}, std::nullopt),
          run(0.050, std::nullopt, std::nullopt)};
}

TEST(ReportStopping, HandComputedMeasures) {
  const auto s = summarize_stops(five_runs(), 0.02, 0.01);
  EXPECT_EQ(s.runs, 5u);
  EXPECT_EQ(s.fired, 3u);
  // Saved: 1 - 75/100, 1 - 80/100, 0, 1 - 10/100, 0 = 0.25, 0.2, 0, 0.9, 0: mean 0.27, median 0.2.
  EXPECT_NEAR(s.saved_mean, 0.27, 1e-15);
  EXPECT_NEAR(s.saved_median, 0.2, 1e-15);
  // E_stop: 75, 80, 100, 10, 100: median 80.
  EXPECT_EQ(s.e_stop_median, 80.0);
  // Penalty: 0.005, 0.005, 0, 0, 0: median 0, mean 0.002, max 0.005; relative 0.5, 0.25, 0, 0, 0: median 0.
  EXPECT_EQ(s.penalty_runs, 5u);
  EXPECT_NEAR(s.penalty_median, 0.0, 1e-15);
  EXPECT_NEAR(s.penalty_mean, 0.002, 1e-15);
  EXPECT_NEAR(s.penalty_max, 0.005, 1e-15);
  EXPECT_NEAR(s.penalty_relative_median, 0.0, 1e-15);
  // Premature: run 1 improved by 0.005 > 0.01 * 0.015, run 2 by 0.005 > 0.01 * 0.025; run 4 by 0.
  EXPECT_EQ(s.premature, 2u);
  // Success at 0.02: without the stop runs 1 and 2 (0.010, 0.020); with it only run 1 (0.015).
  EXPECT_EQ(s.success_without, 2u);
  EXPECT_EQ(s.success_with, 1u);
  // Effort of run 1: (75 - 60) / 60 = 0.25.
  EXPECT_EQ(s.effort_runs, 1u);
  ASSERT_TRUE(s.additional_effort_mean.has_value());
  EXPECT_NEAR(*s.additional_effort_mean, 0.25, 1e-15);
  // Wilson 95 % of 1/5 (Newcombe 1998 method 3): [0.0362, 0.6245].
  EXPECT_NEAR(s.wilson_with.lower, 0.0362, 5e-5);
  EXPECT_NEAR(s.wilson_with.upper, 0.6245, 5e-5);
}

TEST(ReportStopping, DeltaDecidesPrematurity) {
  // With delta = 0.5: run 1 improved by 0.005 <= 0.5 * 0.015 = 0.0075, run 2 by 0.005 <= 0.0125: none.
  EXPECT_EQ(summarize_stops(five_runs(), 0.02, 0.5).premature, 0u);
}

TEST(ReportStopping, InfeasibleStopPointIsPrematureAndHasNoPenalty) {
  // The run ends feasible (violation 0), the stop point had violation 0.3: it counts as premature and
  // as a failure with the stop; its penalty is not defined.
  StopRun r = run(0.01, StopRun::Stop{50, 0.001, 0.3}, 20.0);
  const auto s = summarize_stops({r}, 0.02, 0.01);
  EXPECT_FALSE(stop_point_feasible(r));
  EXPECT_EQ(s.premature, 1u);
  EXPECT_EQ(s.success_with, 0u);
  EXPECT_EQ(s.success_without, 1u);
  EXPECT_EQ(s.penalty_runs, 0u);
  EXPECT_TRUE(std::isnan(s.penalty_median));
  EXPECT_NEAR(s.saved_mean, 0.5, 1e-15);
}

// The verdict pooled over pair A (the five runs above, target 0.02) and pair B (two runs of 100
// evaluations that never fire, final f 0.5 and 0.7, target 0.6), by hand: 7 runs, 3 fired (all in A),
// saved 0.25, 0.20, 0.90 in them (mean 0.45), all runs' evaluations 700 of which E_stop 565 (saved
// share 135/700); premature 2 (A's first two runs improved by 0.005 after the stop); success without
// 2 + 1, with 1 + 1 (A's second run stops at 0.025 > 0.02): A loses one; relative penalties of the
// fired runs 0.5, 0.25, 0 (median 0.25, max 0.5).
TEST(ReportStopping, VerdictPooledByHand) {
  const std::vector<PairStops> pairs = {
      {"P", "A", five_runs(), 0.02},
      {"Q", "B", {run(0.5, std::nullopt, 10.0), run(0.7, std::nullopt, std::nullopt)}, 0.6}};
  const StopVerdict v = pool_stops(pairs, 0.01);
  EXPECT_EQ(v.pairs, 2u);
  EXPECT_EQ(v.pairs_fired, 1u);
  EXPECT_EQ(v.runs, 7u);
  EXPECT_EQ(v.fired, 3u);
  EXPECT_NEAR(v.saved_mean_fired, 0.45, 1e-15);
  EXPECT_NEAR(v.saved_share, 135.0 / 700.0, 1e-15);
  EXPECT_EQ(v.premature, 2u);
  EXPECT_EQ(v.success_without, 3u);
  EXPECT_EQ(v.success_with, 2u);
  EXPECT_NEAR(v.penalty_relative_median, 0.25, 1e-12);
  EXPECT_NEAR(v.penalty_relative_max, 0.5, 1e-12);
  ASSERT_EQ(v.losses.size(), 1u);
  EXPECT_EQ(v.losses[0].problem, "P");
  EXPECT_EQ(v.losses[0].solver, "A");
  EXPECT_EQ(v.losses[0].lost, 1u);
  EXPECT_EQ(v.successes_lost, 1u);
  EXPECT_EQ(verdict_sentence("CV", 0.01, v),
            "The CV stop at 0.01 fires in 3 of 7 runs (1 of 2 solver x problem pairs), saving 45 % of their "
            "evaluations on average (19 % of all 7 runs' evaluations), with 2 premature stops; success at the "
            "problems' hardest targets: 3 of 7 runs without the stop, 2 with it. It loses 1 success on 1 pair: "
            "`A` on `P` (1).");
}

// A stop that fires only where it costs nothing is said to save evaluations without losing accuracy;
// one that never fires, to save nothing.
TEST(ReportStopping, VerdictWithoutLossAndWithoutStops) {
  // Stops at 50 of 100 evaluations at the final f 0.01 (target 0.02): success kept, half saved.
  const StopVerdict kept = pool_stops({{"P", "A", {run(0.01, StopRun::Stop{50, 0.01, 0}, 40.0)}, 0.02}}, 0.01);
  EXPECT_TRUE(kept.losses.empty());
  EXPECT_NEAR(kept.saved_mean_fired, 0.5, 1e-15);
  const std::string s = verdict_sentence("CV", 0.001, kept);
  EXPECT_NE(s.find("saving 50 % of their evaluations"), std::string::npos) << s;
  EXPECT_NE(s.find("with 0 premature stops"), std::string::npos) << s;
  const std::string end = "1 with it. It saves evaluations without losing accuracy.";
  EXPECT_EQ(s.substr(s.size() - end.size()), end) << s;
  const StopVerdict never = pool_stops({{"P", "A", {run(0.01, std::nullopt, 40.0)}, 0.02}}, 0.01);
  EXPECT_EQ(verdict_sentence("CV", 0.001, never),
            "The CV stop at 0.001 never fires in the 1 runs of 1 solver x problem pairs that log generations: it "
            "saves nothing and costs nothing.");
  EXPECT_THROW(pool_stops({}, 0.01), std::invalid_argument);
}

}  // namespace
}  // namespace tb::report
