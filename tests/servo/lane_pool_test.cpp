// servo::LanePool: simulations of many threads packed into shared SIMD lanes.
//   - every simulation gets simulate()'s own result bit for bit, whatever it was packed with: many
//     threads at once, one gain set at a time or a few, on a mix of gain sets that need no check, need
//     refinement to different depths, diverge at different times or are invalid, on two plants and on
//     a reference with sensor errors (requests that must not share a pack);
//   - lanes are shared across threads (more lanes used than packs run);
//   - the derivative pass and recorded series, done as whole tasks, equal their direct results;
//   - an exception thrown on a worker reaches the caller; a thread without the pool simulates directly.
#include "problems/servo/lane_pool.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "problems/servo/simulate.hpp"
#include "problems/trajectory/poly7.hpp"
#include "tests/servo/expect_same_result.hpp"

namespace {

using tb::servo::Gains;
using tb::servo::LanePool;
using tb::servo::SimResult;
using tb::test::expect_same;

std::vector<Gains> mixed_gains() {
  std::vector<Gains> gains = {
      {200.0, 4100.0, 150.0},                                       // paper box, no check
      {45.56, 5858.2, 635.24},                                      // wide box: refined
      {2000.0, 50000.0, 3000.0},                                    // diverges within milliseconds
      {25.9, 2591.5, 1083.6},                                       // wide box: refined deeper
      {std::nan(""), 4100.0, 150.0},                                // invalid: not simulated
      {628.18554061687630, 7685.796269417797, 3.1813894402984397},  // the damping check refines it
      {2000.0, 100.0, 3000.0},                                      // diverges later
      {250.0, 4100.0, 350.0},                                       // paper box corner
  };
  std::mt19937_64 rng(17);
  for (int i = 0; i < 8; ++i) {
    gains.push_back({std::exp(std::uniform_real_distribution<double>(std::log(1.0), std::log(2000.0))(rng)),
                     std::exp(std::uniform_real_distribution<double>(std::log(100.0), std::log(50000.0))(rng)),
                     std::exp(std::uniform_real_distribution<double>(std::log(1.0), std::log(3000.0))(rng))});
  }
  return gains;
}

TEST(LanePool, ConcurrentSimulationsEqualTheirOwnBitForBit) {
  tb::servo::PlantParams nominal;
  tb::servo::PlantParams heavy;
  heavy.M = 13.0;
  const tb::servo::ControllerParams ctrl;
  const auto ref = tb::servo::SampledReference::of(tb::traj::Poly7Trajectory{}, ctrl.Ts);
  auto noisy = ref;
  tb::servo::SensorParams sp;
  sp.quantum_m = 1e-6;
  sp.noise_y_m = 1e-6;
  sp.noise_p_Pa = 2e4;
  sp.noise_seed = 3;
  noisy.set_sensors(sp);
  const tb::servo::SimOptions options;
  const std::vector<Gains> gains = mixed_gains();
  // Case c of thread t: gain set (t + c) % n on plant/reference (t + c) % 3.
  const tb::servo::PlantParams* plants[] = {&nominal, &heavy, &nominal};
  const tb::servo::SampledReference* refs[] = {&ref, &ref, &noisy};
  std::vector<std::vector<SimResult>> direct(3);
  for (int k = 0; k < 3; ++k) {
    for (const Gains& g : gains) direct[k].push_back(tb::servo::simulate(*plants[k], ctrl, g, *refs[k], options));
  }
  int refined = 0, diverged = 0;
  for (const auto& r : direct[0]) {
    refined += r.runs > 2;
    diverged += r.diverged;
  }
  ASSERT_GE(refined, 2);  // the mix does exercise the levels
  ASSERT_GE(diverged, 2);
  ASSERT_TRUE(direct[2][0].rms_error_m != direct[0][0].rms_error_m);  // the sensors change the result

  LanePool pool(2);
  constexpr int kThreads = 7;
  const std::size_t n = gains.size();
  std::vector<std::vector<SimResult>> got(kThreads);
  {
    std::vector<std::jthread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        const LanePool::Use use(&pool);
        for (std::size_t c = 0; c < n; ++c) {
          const std::size_t i = (static_cast<std::size_t>(t) + c) % n;
          const int k = static_cast<int>((static_cast<std::size_t>(t) + c) % 3);
          if (t % 2 == 0) {
            got[t].push_back(tb::servo::simulate(*plants[k], ctrl, gains[i], *refs[k], options));
          } else {  // a batch of two, as a small population would hand it over
            const std::vector<Gains> two = {gains[i], gains[(i + 1) % n]};
            got[t].push_back(tb::servo::simulate_batch(*plants[k], ctrl, two, *refs[k], options)[0]);
          }
        }
      });
    }
  }
  for (int t = 0; t < kThreads; ++t) {
    for (std::size_t c = 0; c < n; ++c) {
      const std::size_t i = (static_cast<std::size_t>(t) + c) % n;
      const int k = static_cast<int>((static_cast<std::size_t>(t) + c) % 3);
      expect_same(got[t][c], direct[k][i], "thread " + std::to_string(t) + " case " + std::to_string(c));
    }
  }
  const LanePool::Counts counts = pool.counts();
  EXPECT_GT(counts.lanes_used, counts.packs);  // lanes were shared
  EXPECT_EQ(counts.tasks, 0u);
}

// A derivative pass in the pool is one whole task on a worker and gives its direct result, whether the run was
// refined or not, diverged or had invalid gains, with per-sample derivatives or without.
TEST(LanePool, DerivativePassesAndRecordedSeriesGiveTheirDirectResults) {
  const tb::servo::PlantParams plant;
  const tb::servo::ControllerParams ctrl;
  const auto ref = tb::servo::SampledReference::of(tb::traj::Poly7Trajectory{}, ctrl.Ts);
  // Refined to 32 substeps (wide box), not refined (paper box), diverging, invalid (negative gain).
  const std::vector<Gains> cases = {{45.56, 5858.2, 635.24}, {200, 5000, 150}, {2000, 5000, 150}, {-1, 5000, 150}};
  tb::servo::SimOptions rec;
  rec.record_series = true;
  LanePool pool(1);
  for (const Gains& g : cases) {
    for (const bool per_sample : {false, true}) {
      const std::string what = "gains " + std::to_string(g.Kp_1s) + (per_sample ? ", per sample" : "");
      tb::servo::GainDerivatives d_direct, d_pool;
      const SimResult direct = tb::servo::simulate_with_derivatives(plant, ctrl, g, ref, {}, d_direct, per_sample);
      SimResult via_pool;
      {
        const LanePool::Use use(&pool);
        ASSERT_EQ(LanePool::current(), &pool);
        via_pool = tb::servo::simulate_with_derivatives(plant, ctrl, g, ref, {}, d_pool, per_sample);
      }
      EXPECT_EQ(LanePool::current(), nullptr);
      expect_same(via_pool, direct, what);
      EXPECT_EQ(d_pool.rms_error_m, d_direct.rms_error_m) << what;
      EXPECT_EQ(d_pool.max_error_m, d_direct.max_error_m) << what;
      EXPECT_EQ(d_pool.rms_u_V, d_direct.rms_u_V) << what;
      EXPECT_EQ(d_pool.max_abs_u_V, d_direct.max_abs_u_V) << what;
      EXPECT_EQ(d_pool.e_m, d_direct.e_m) << what;
    }
  }
  EXPECT_GT(tb::servo::simulate(plant, ctrl, cases[0], ref, {}).runs, 1) << "the first case must be refined";
  const auto tasks_before = pool.counts().tasks;
  EXPECT_EQ(tasks_before, 2 * cases.size());  // every derivative pass is one whole task
  EXPECT_EQ(pool.counts().packs, 0u);
  const SimResult series_direct = tb::servo::simulate(plant, ctrl, cases[0], ref, rec);
  SimResult series_pool;
  {
    const LanePool::Use use(&pool);
    series_pool = tb::servo::simulate(plant, ctrl, cases[0], ref, rec);
  }
  expect_same(series_pool, series_direct, "recorded");
  EXPECT_EQ(series_pool.series.e_m, series_direct.series.e_m);
  EXPECT_EQ(pool.counts().tasks, tasks_before + 1);  // a recorded series is one whole task
}

TEST(LanePool, AnExceptionOnAWorkerReachesTheCaller) {
  LanePool pool(1);
  EXPECT_THROW(pool.run([] { throw std::runtime_error("boom"); }), std::runtime_error);
  int ran = 0;
  pool.run([&] { ++ran; });  // the worker lives on
  EXPECT_EQ(ran, 1);
  EXPECT_THROW(LanePool(0), std::invalid_argument);
}

}  // namespace
