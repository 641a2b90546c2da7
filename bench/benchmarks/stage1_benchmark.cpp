// One stage-1 evaluation (servo.stage1): TCH spline build from h (22x22 solve), conversion to the
// power basis, and every metric (1 ms constraint grid, 0.1 s paper grid, exact RMS), at the typical
// point h = 6/17 (uniform). Sub-steps are timed separately to show where the time goes.
// Also one derivative pass, and the epigraph form.
// Run: build/bench/benchmarks/stage1_benchmark --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <vector>

#include "core/problem_model.hpp"
#include "problems/trajectory/bspline.hpp"
#include "problems/trajectory/poly7.hpp"
#include "problems/trajectory/stage1.hpp"

namespace {

const std::vector<double> kUniformH(17, 6.0 / 17.0);

tb::traj::Stage1Settings epigraph_settings(const char* objective = "paper") {
  tb::traj::Stage1Settings s;
  s.form = "epigraph";
  s.objective = objective;
  return s;
}

// The full model evaluation as a solver sees it.
void BM_Stage1Evaluate(benchmark::State& state) {
  const tb::traj::Stage1Model model;
  tb::Evaluation out;
  for (auto _ : state) {
    model.evaluate(kUniformH, out);
    benchmark::DoNotOptimize(out.f);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Stage1Evaluate)->Unit(benchmark::kMicrosecond);

// One derivative pass (values, gradient and the 5 x 17 constraint Jacobian by ceres::Jet forward mode).
// derivative_cost of servo.stage1 = this / BM_Stage1Evaluate - 1 (ProblemInfo::derivative_cost).
void BM_Stage1EvaluateWithDerivatives(benchmark::State& state) {
  const tb::traj::Stage1Model model;
  tb::Evaluation out;
  std::vector<double> g(17), jac(5 * 17);
  for (auto _ : state) {
    model.evaluate_with_derivatives(kUniformH, out, g, jac);
    benchmark::DoNotOptimize(g.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Stage1EvaluateWithDerivatives)->Unit(benchmark::kMicrosecond);

// The epigraph form (servo.stage1:form=epigraph): 18 variables, 5 + 2 x 61 constraints.
std::vector<double> epigraph_x0() { return tb::traj::Stage1Model(epigraph_settings()).info().x0; }
void BM_Stage1EpigraphEvaluate(benchmark::State& state) {
  const tb::traj::Stage1Model model(epigraph_settings());
  const std::vector<double> x = epigraph_x0();
  tb::Evaluation out;
  for (auto _ : state) {
    model.evaluate(x, out);
    benchmark::DoNotOptimize(out.c.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Stage1EpigraphEvaluate)->Unit(benchmark::kMicrosecond);

void BM_Stage1EpigraphEvaluateWithDerivatives(benchmark::State& state) {
  const tb::traj::Stage1Model model(epigraph_settings());
  const tb::ProblemInfo info = model.info();
  const std::vector<double> x = info.x0;
  tb::Evaluation out;
  std::vector<double> g(info.dim()), jac(info.n_constraints() * info.dim());
  for (auto _ : state) {
    model.evaluate_with_derivatives(x, out, g, jac);
    benchmark::DoNotOptimize(jac.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Stage1EpigraphEvaluateWithDerivatives)->Unit(benchmark::kMicrosecond);

// The epigraph form on the 1 ms grid (objective=peak): 5 + 2 x 6001 constraints.
void BM_Stage1EpigraphPeakEvaluate(benchmark::State& state) {
  const tb::traj::Stage1Model model(epigraph_settings("peak"));
  const std::vector<double> x = model.info().x0;
  tb::Evaluation out;
  for (auto _ : state) {
    model.evaluate(x, out);
    benchmark::DoNotOptimize(out.c.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Stage1EpigraphPeakEvaluate)->Unit(benchmark::kMicrosecond);

void BM_Stage1EpigraphPeakEvaluateWithDerivatives(benchmark::State& state) {
  const tb::traj::Stage1Model model(epigraph_settings("peak"));
  const tb::ProblemInfo info = model.info();
  tb::Evaluation out;
  std::vector<double> g(info.dim()), jac(info.n_constraints() * info.dim());
  for (auto _ : state) {
    model.evaluate_with_derivatives(info.x0, out, g, jac);
    benchmark::DoNotOptimize(jac.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Stage1EpigraphPeakEvaluateWithDerivatives)->Unit(benchmark::kMicrosecond);

// Only the spline construction (knots, collocation system, LU, power-basis conversion).
void BM_TchBuild(benchmark::State& state) {
  for (auto _ : state) {
    const auto tr = tb::traj::make_tch(kUniformH);
    benchmark::DoNotOptimize(tr.piecewise().coeffs.data());
  }
}
BENCHMARK(BM_TchBuild)->Unit(benchmark::kMicrosecond);

// Only the metrics of an already built spline.
void BM_TchMetrics(benchmark::State& state) {
  const auto tr = tb::traj::make_tch(kUniformH);
  const tb::traj::Stage1Settings s;
  for (auto _ : state) {
    const auto m = tb::traj::trajectory_metrics(tr, s);
    benchmark::DoNotOptimize(m.objective_paper);
  }
}
BENCHMARK(BM_TchMetrics)->Unit(benchmark::kMicrosecond);

// The generic sampling path (virtual at() on every grid point), for comparison.
void BM_TchMetricsSampled(benchmark::State& state) {
  const auto tr = tb::traj::make_tch(kUniformH);
  const tb::traj::Stage1Settings s;
  for (auto _ : state) {
    const auto m = tb::traj::sampled_trajectory_metrics(tr, s);
    benchmark::DoNotOptimize(m.objective_paper);
  }
}
BENCHMARK(BM_TchMetricsSampled)->Unit(benchmark::kMicrosecond);

// One B-spline evaluation of q, v, a, j (what the servo simulation calls at every controller sample).
void BM_TchAt(benchmark::State& state) {
  const auto tr = tb::traj::make_tch(kUniformH);
  double t = 0.0;
  for (auto _ : state) {
    const auto r = tr.at(t);
    benchmark::DoNotOptimize(r);
    t += 0.001;
    if (t > 6.0) t = 0.0;
  }
}
BENCHMARK(BM_TchAt)->Unit(benchmark::kNanosecond);

// poly7 metrics (sampling path, RMS by 4-point Gauss-Legendre on every 1 ms cell).
void BM_Poly7Metrics(benchmark::State& state) {
  const tb::traj::Poly7Trajectory p;
  for (auto _ : state) {
    const auto m = tb::traj::trajectory_metrics(p);
    benchmark::DoNotOptimize(m.objective_paper);
  }
}
BENCHMARK(BM_Poly7Metrics)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
