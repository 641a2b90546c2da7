// The SIMD-batched simulation (servo::simulate_batch) and the tanh both paths share.
//   - portable_tanh against glibc's tanh: within 4 units in the last place over the range the model uses;
//   - a pack's tanh equals the double one bit for bit (they are the same formula);
//   - simulate_batch equals simulate() bit for bit, gain set by gain set, on a mix that exercises every
//     per-lane decision: runs that need no check, runs the error estimate or the damping check sends to
//     refinement (at different depths), runs that diverge at different times, invalid gains, and a
//     batch whose size is not a multiple of the pack width.
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "problems/servo/portable_tanh.hpp"
#include "tests/servo/expect_same_result.hpp"
#include "problems/servo/simulate.hpp"
#include "problems/trajectory/poly7.hpp"

namespace {

using tb::servo::Gains;
using tb::servo::SimResult;
using tb::test::expect_same;

std::int64_t ulps(double a, double b) {
  const auto ia = std::bit_cast<std::int64_t>(a), ib = std::bit_cast<std::int64_t>(b);
  return ia > ib ? ia - ib : ib - ia;
}

TEST(PortableTanh, WithinFourUlpOfGlibcOverTheModelsRange) {
  std::mt19937_64 rng(11);
  std::int64_t worst = 0;
  for (int e = -40; e <= 4; ++e) {
    for (int i = 0; i < 4000; ++i) {
      const double x = std::ldexp(std::uniform_real_distribution<double>(1.0, 2.0)(rng), e);
      if (x > 25.0) continue;
      for (const double s : {1.0, -1.0})
        worst = std::max(worst, ulps(tb::servo::detail::portable_tanh(s * x), std::tanh(s * x)));
    }
  }
  EXPECT_LE(worst, 4);
  EXPECT_EQ(tb::servo::detail::portable_tanh(30.0), 1.0);
  EXPECT_EQ(tb::servo::detail::portable_tanh(-30.0), -1.0);
  EXPECT_EQ(tb::servo::detail::portable_tanh(0.0), 0.0);
  EXPECT_TRUE(std::signbit(tb::servo::detail::portable_tanh(-0.0)));
  EXPECT_TRUE(std::isnan(tb::servo::detail::portable_tanh(std::nan(""))));
}

TEST(SimulateBatch, EqualsScalarSimulationBitForBitInEveryLane) {
  const tb::servo::PlantParams plant;
  const tb::servo::ControllerParams ctrl;
  const auto ref = tb::servo::SampledReference::of(tb::traj::Poly7Trajectory{}, ctrl.Ts);
  std::vector<Gains> gains = {
      {200.0, 4100.0, 150.0},                                       // paper box, no check
      {45.56, 5858.2, 635.24},                                      // wide box: refined (the earlier Firefly exploit)
      {2000.0, 50000.0, 3000.0},                                    // diverges within milliseconds
      {15.0, 500.0, 30.0},                                          // paper box corner
      {25.9, 2591.5, 1083.6},                                       // wide box: refined deeper
      {std::nan(""), 4100.0, 150.0},                                // invalid: not simulated
      {628.18554061687630, 7685.796269417797, 3.1813894402984397},  // the damping check sends it to refinement
      {250.0, 4100.0, 350.0},                                       // paper box corner
      {2000.0, 100.0, 3000.0},                                      // diverges later (0.24 s)
      {800.0, 30000.0, 2000.0},                                     // diverges at 0.19 s
  };
  std::mt19937_64 rng(5);
  for (int i = 0; i < 4; ++i) {
    gains.push_back({std::uniform_real_distribution<double>(15.0, 250.0)(rng),
                     std::uniform_real_distribution<double>(500.0, 4100.0)(rng),
                     std::uniform_real_distribution<double>(30.0, 350.0)(rng)});
  }
  const std::vector<SimResult> batch = tb::servo::simulate_batch(plant, ctrl, gains, ref);
  ASSERT_EQ(batch.size(), gains.size());
  int refined = 0, diverged = 0;
  for (std::size_t i = 0; i < gains.size(); ++i) {
    const SimResult scalar = tb::servo::simulate(plant, ctrl, gains[i], ref);
    expect_same(batch[i], scalar, "gain set " + std::to_string(i));
    refined += scalar.runs > 1;
    diverged += scalar.diverged;
  }
  // The mix does exercise the per-lane decisions.
  EXPECT_GE(refined, 3);
  EXPECT_GE(diverged, 2);
  EXPECT_TRUE(batch[5].failed && !batch[5].diverged);
}

TEST(SimulateBatch, LanesThatFailInsideAPeriodOfSeveralSubstepsCountOnlyTheirOwnEstimates) {
  // With four substeps per period from the start (sim.max_step = Ts / 4), a lane that fails at one
  // substep must not count the error estimates of the substeps its neighbours still take.
  const tb::servo::PlantParams plant;
  const tb::servo::ControllerParams ctrl;
  const auto ref = tb::servo::SampledReference::of(tb::traj::Poly7Trajectory{}, ctrl.Ts);
  tb::servo::SimOptions o;
  o.max_step_s = 2.5e-4;
  const std::vector<Gains> gains = {{2000.0, 50000.0, 3000.0}, {200.0, 4100.0, 150.0},   {800.0, 30000.0, 2000.0},
                                    {1200.0, 20000.0, 100.0},  {46.01, 3891.38, 335.96}, {2000.0, 100.0, 3000.0},
                                    {250.0, 4100.0, 350.0},    {15.0, 500.0, 30.0}};
  const std::vector<SimResult> batch = tb::servo::simulate_batch(plant, ctrl, gains, ref, o);
  for (std::size_t i = 0; i < gains.size(); ++i) {
    expect_same(batch[i], tb::servo::simulate(plant, ctrl, gains[i], ref, o), "gain set " + std::to_string(i));
  }
}

TEST(SimulateBatch, EmptyAndOneAndRecordedSeries) {
  const tb::servo::PlantParams plant;
  const tb::servo::ControllerParams ctrl;
  const auto ref = tb::servo::SampledReference::of(tb::traj::Poly7Trajectory{}, ctrl.Ts);
  EXPECT_TRUE(tb::servo::simulate_batch(plant, ctrl, std::vector<Gains>{}, ref).empty());
  const std::vector<Gains> one = {{200.0, 4100.0, 150.0}};
  tb::servo::SimOptions rec;
  rec.record_series = true;
  const auto b = tb::servo::simulate_batch(plant, ctrl, one, ref, rec);
  const auto s = tb::servo::simulate(plant, ctrl, one[0], ref, rec);
  expect_same(b[0], s, "recorded");
  EXPECT_EQ(b[0].series.e_m, s.series.e_m);
  EXPECT_GE(tb::servo::simulate_batch_width(), 2);
}

}  // namespace
