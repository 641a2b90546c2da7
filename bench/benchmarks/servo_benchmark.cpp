// Wall time of one simulated 6 s cycle of the servo-positioner (poly7 reference, rig P1 plant), as stage
// 2 runs it: the reference is sampled at the controller's instants once per problem, not per
// simulation (BM_Cycle_Poly7_Empirical_SamplingIncluded measures it included). The
// default settings are error-controlled (docs/servo-model.md, section 4): in the paper's gain box one
// ROS4 substep per 1 ms period and one run; in the wide box the runs are checked against finer ones
// where the error estimate asks for it. On a shared machine read the CPU column (wall time includes
// preemption). Counters: substeps_per_period of the run kept, runs, and total_substeps_per_period (the
// cost: all runs' substeps divided by the 6000 periods). Run:
//   build/bench/benchmarks/servo_benchmark --benchmark_min_time=1
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "problems/servo/simulate.hpp"
#include "problems/trajectory/poly7.hpp"

namespace {

using tb::servo::ControllerParams;
using tb::servo::Gains;
using tb::servo::PlantParams;
using tb::servo::SimOptions;

void run_cycle(benchmark::State& state, const Gains& gains, const SimOptions& opt) {
  const PlantParams plant;
  const ControllerParams ctrl;
  const auto ref = tb::servo::SampledReference::of(tb::traj::Poly7Trajectory{}, ctrl.Ts);
  tb::servo::SimResult r;
  for (auto _ : state) {
    r = tb::servo::simulate(plant, ctrl, gains, ref, opt);
    benchmark::DoNotOptimize(r.rms_error_m);
  }
  if (r.failed) state.SkipWithError(r.failure_reason.c_str());
  state.counters["substeps_per_period"] = r.substeps;
  state.counters["runs"] = r.runs;
  state.counters["total_substeps_per_period"] = static_cast<double>(r.substeps_total) / 6000.0;
}

SimOptions with(const char* scheme, double tol, double max_step_s = 1e-3) {
  SimOptions o;
  o.scheme = scheme;
  o.tol = tol;
  o.max_step_s = max_step_s;
  return o;
}

// Paper box, default settings (the reference figure: 0.77 ms per cycle before error control).
void BM_Cycle_Poly7_Empirical(benchmark::State& state) { run_cycle(state, Gains::empirical(), {}); }
void BM_Cycle_Poly7_Optimized(benchmark::State& state) { run_cycle(state, Gains::optimized(), {}); }
// The same with error control off: one ROS4 step per period, what the default costs without its estimate.
void BM_Cycle_Poly7_Empirical_FixedROS4(benchmark::State& state) {
  run_cycle(state, Gains::empirical(), with("ros4", 0.0));
}
// ROS3 with error control: its estimate asks for finer runs even in the paper box.
void BM_Cycle_Poly7_Empirical_ROS3(benchmark::State& state) {
  run_cycle(state, Gains::empirical(), with("ros3", 1e-4));
}
void BM_Cycle_Poly7_Empirical_FixedROS3(benchmark::State& state) {
  run_cycle(state, Gains::empirical(), with("ros3", 0.0));
}

// Sampling the reference included (what one `tunebench simulate` pays).
void BM_Cycle_Poly7_Empirical_SamplingIncluded(benchmark::State& state) {
  const tb::traj::Poly7Trajectory ref;
  for (auto _ : state) {
    auto r = tb::servo::simulate({}, {}, Gains::empirical(), ref, {});
    benchmark::DoNotOptimize(r.rms_error_m);
  }
}

// With the per-sample series recorded (what --csv needs); includes allocating 11 x 6001 doubles.
void BM_Cycle_Poly7_Empirical_Recorded(benchmark::State& state) {
  SimOptions o;
  o.record_series = true;
  run_cycle(state, Gains::empirical(), o);
}

// Wide box (docs/stage2.md), default settings: gain sets where one step per period is wrong.
void BM_Cycle_Poly7_Wide_FireflyExploit(benchmark::State& state) { run_cycle(state, {45.56, 5858.2, 635.24}, {}); }
void BM_Cycle_Poly7_Wide_StickSlip(benchmark::State& state) {
  run_cycle(state, {9.2971069147308434, 14800.931993709048, 100.61990922369066}, {});
}
void BM_Cycle_Poly7_Wide_LimitCycle(benchmark::State& state) {
  run_cycle(state, {1880.3735035614507, 3880.9251121043681, 64.713401538391977}, {});
}

// One stage-2 gradient: values and d(metrics)/d(Kp, Kd, lambda) from one forward-mode (ceres::Jet) run.
// Compare with BM_Cycle_Poly7_Empirical: the ratio is the cost of a gradient in evaluation equivalents.
void run_gradient(benchmark::State& state, const Gains& gains) {
  const auto ref = tb::servo::SampledReference::of(tb::traj::Poly7Trajectory{}, ControllerParams{}.Ts);
  tb::servo::GainDerivatives d;
  for (auto _ : state) {
    auto r = tb::servo::simulate_with_derivatives({}, {}, gains, ref, {}, d);
    benchmark::DoNotOptimize(d.rms_error_m[0]);
  }
}
void BM_Gradient_Poly7_Empirical(benchmark::State& state) { run_gradient(state, Gains::empirical()); }
void BM_Gradient_Poly7_Optimized(benchmark::State& state) { run_gradient(state, Gains::optimized()); }

// The two paths over one set of gain sets: one by one through simulate() (Scalar) or through
// simulate_batch (Batch: simulate_batch_width() per SIMD pack). items_per_second: simulations per second.
void run_scalar(benchmark::State& state, const tb::servo::SampledReference& ref, const std::vector<Gains>& gains) {
  for (auto _ : state) {
    for (const Gains& g : gains) {
      auto r = tb::servo::simulate({}, {}, g, ref, {});
      benchmark::DoNotOptimize(r.rms_error_m);
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(gains.size()));
}
void run_batch(benchmark::State& state, const tb::servo::SampledReference& ref, const std::vector<Gains>& gains) {
  for (auto _ : state) {
    auto r = tb::servo::simulate_batch({}, {}, gains, ref, {});
    benchmark::DoNotOptimize(r.front().rms_error_m);
  }
  state.counters["lanes"] = tb::servo::simulate_batch_width();
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(gains.size()));
}

// N gain sets drawn uniformly from the paper box (seed 1), simulated one by one (Scalar) or through
// simulate_batch (Batch: simulate_batch_width() per SIMD pack). items_per_second: simulations per
// second; compare Batch/N with Scalar/N.
std::vector<Gains> paper_box_sample(int n) {
  std::mt19937_64 rng(1);
  std::vector<Gains> g;
  for (int i = 0; i < n; ++i) {
    g.push_back({std::uniform_real_distribution<double>(15.0, 250.0)(rng),
                 std::uniform_real_distribution<double>(500.0, 4100.0)(rng),
                 std::uniform_real_distribution<double>(30.0, 350.0)(rng)});
  }
  return g;
}
// The same in the wide box, log-uniform (seed 1): about half of the runs are refined, some diverge.
std::vector<Gains> wide_box_sample(int n) {
  std::mt19937_64 rng(1);
  auto lu = [&](double lo, double hi) {
    return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
  };
  std::vector<Gains> g;
  for (int i = 0; i < n; ++i) g.push_back({lu(1.0, 2000.0), lu(100.0, 50000.0), lu(1.0, 3000.0)});
  return g;
}
void BM_Scalar_Poly7_WideBox(benchmark::State& state) {
  run_scalar(state, tb::servo::SampledReference::of(tb::traj::Poly7Trajectory{}, ControllerParams{}.Ts),
             wide_box_sample(static_cast<int>(state.range(0))));
}
void BM_Batch_Poly7_WideBox(benchmark::State& state) {
  run_batch(state, tb::servo::SampledReference::of(tb::traj::Poly7Trajectory{}, ControllerParams{}.Ts),
            wide_box_sample(static_cast<int>(state.range(0))));
}
// The study's noisy instance (1 um encoder, 1 um position noise, 0.2 bar pressure noise, noise seed 1)
// at N gain sets within +-10 % of the wide-box optimum (41.8, 5812.7, 601.7) (seed 1), where a solver
// spends its budget: one by one (Scalar) or through simulate_batch (Batch).
std::vector<Gains> near_wide_optimum_sample(int n) {
  std::mt19937_64 rng(1);
  auto around = [&](double v) { return v * std::uniform_real_distribution<double>(0.9, 1.1)(rng); };
  std::vector<Gains> g;
  for (int i = 0; i < n; ++i) g.push_back({around(41.8), around(5812.7), around(601.7)});
  return g;
}
tb::servo::SampledReference noisy_poly7_reference() {
  auto ref = tb::servo::SampledReference::of(tb::traj::Poly7Trajectory{}, ControllerParams{}.Ts);
  tb::servo::SensorParams sensors;
  sensors.quantum_m = 1e-6;
  sensors.noise_y_m = 1e-6;
  sensors.noise_p_Pa = 2e4;
  ref.set_sensors(sensors);
  return ref;
}
void BM_Scalar_Poly7_WideSensors(benchmark::State& state) {
  run_scalar(state, noisy_poly7_reference(), near_wide_optimum_sample(static_cast<int>(state.range(0))));
}
void BM_Batch_Poly7_WideSensors(benchmark::State& state) {
  run_batch(state, noisy_poly7_reference(), near_wide_optimum_sample(static_cast<int>(state.range(0))));
}
void BM_Scalar_Poly7_PaperBox(benchmark::State& state) {
  run_scalar(state, tb::servo::SampledReference::of(tb::traj::Poly7Trajectory{}, ControllerParams{}.Ts),
             paper_box_sample(static_cast<int>(state.range(0))));
}
void BM_Batch_Poly7_PaperBox(benchmark::State& state) {
  run_batch(state, tb::servo::SampledReference::of(tb::traj::Poly7Trajectory{}, ControllerParams{}.Ts),
            paper_box_sample(static_cast<int>(state.range(0))));
}

// The explicit RK4 reference at 1e-5 s, for scale.
void BM_Cycle_Poly7_Empirical_RK4_1e5(benchmark::State& state) {
  run_cycle(state, Gains::empirical(), with("rk4", 0.0, 1e-5));
}

}  // namespace

BENCHMARK(BM_Cycle_Poly7_Empirical)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Cycle_Poly7_Optimized)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Cycle_Poly7_Empirical_FixedROS4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Cycle_Poly7_Empirical_ROS3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Cycle_Poly7_Empirical_FixedROS3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Cycle_Poly7_Empirical_SamplingIncluded)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Cycle_Poly7_Empirical_Recorded)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Gradient_Poly7_Empirical)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Gradient_Poly7_Optimized)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Cycle_Poly7_Wide_FireflyExploit)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cycle_Poly7_Wide_StickSlip)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cycle_Poly7_Wide_LimitCycle)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Cycle_Poly7_Empirical_RK4_1e5)->Unit(benchmark::kMillisecond)->Iterations(5);

BENCHMARK(BM_Scalar_Poly7_PaperBox)->Arg(1)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Batch_Poly7_PaperBox)->Arg(1)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Scalar_Poly7_WideBox)->Arg(16)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Batch_Poly7_WideBox)->Arg(16)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Scalar_Poly7_WideSensors)->Arg(16)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Batch_Poly7_WideSensors)->Arg(16)->Unit(benchmark::kMillisecond)->Iterations(2);

BENCHMARK_MAIN();
