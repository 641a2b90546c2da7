// servo::simulate_with_derivatives: the closed loop in ceres::Jet<double, 3>, one derivative per gain.

#include <chrono>
#include <cmath>

#include "problems/servo/lane_pool.hpp"
#include "problems/servo/scalar_jet.hpp"
#include "problems/servo/simulate_impl.hpp"

namespace tb::servo {
namespace {

using Jet3 = ceres::Jet<double, 3>;

std::array<double, 3> grad(const Jet3& x) { return {x.v[0], x.v[1], x.v[2]}; }

// d sqrt(s / n) = ds / (2 n sqrt(s / n)); 0 where s = 0 (a zero RMS has no finite derivative).
std::array<double, 3> rms_grad(const Jet3& sum_sq, double n) {
  const double r = std::sqrt(sum_sq.a / n);
  if (!(r > 0.0)) return {0.0, 0.0, 0.0};
  const double k = 0.5 / (n * r);
  return {k * sum_sq.v[0], k * sum_sq.v[1], k * sum_sq.v[2]};
}

}  // namespace

SimResult simulate_with_derivatives(const PlantParams& plant, const ControllerParams& ctrl, const Gains& gains,
                                    const SampledReference& reference, const SimOptions& options, GainDerivatives& d,
                                    bool per_sample) {
  if (LanePool* pool = LanePool::current()) {
    // No lanes for the derivative pass: a whole task on one of the pool's workers.
    SimResult res;
    pool->run([&] { res = simulate_with_derivatives(plant, ctrl, gains, reference, options, d, per_sample); });
    return res;
  }
  const auto wall0 = std::chrono::steady_clock::now();
  d = GainDerivatives{};
  SimResult res;
  const detail::RunPlan plan = detail::plan_run(plant, ctrl, gains, reference, options, res);
  if (!plan.ok) return res;
  const GainSet<Jet3> g{Jet3(gains.Kp_1s, 0), Jet3(gains.Kd_Nsm, 1), Jet3(gains.lambda_1s, 2)};
  detail::LoopMetrics<Jet3> lm;
  std::vector<Jet3> e;
  // First run in Jet (its values are the double run's): kept when it needs no check.
  detail::Capture capture = detail::peak_speed_samples(reference);
  const detail::LoopStats first = detail::run_once<Jet3>(plant, ctrl, g, reference, plan.ls, options.record_series, res,
                                                         lm, per_sample ? &e : nullptr, &capture);
  SimResult checked = res;
  detail::refine(plant, ctrl, gains, reference, options, plan, first, capture, checked);
  if (checked.runs > 1) {
    // The substep count comes from the double refinement; then one Jet run with that count.
    res = std::move(checked);
    detail::LoopSettings ls = plan.ls;
    ls.m = res.substeps;
    ls.tol = 0.0;
    SimResult jet_run = res;
    detail::run_once<Jet3>(plant, ctrl, g, reference, ls, false, jet_run, lm, per_sample ? &e : nullptr);
  } else {
    res = std::move(checked);
  }
  if (lm.samples[0] > 0) {
    const double n = static_cast<double>(lm.samples[0]);
    d.rms_error_m = rms_grad(lm.sse, n);
    d.rms_u_V = rms_grad(lm.ssu, n);
    d.max_error_m = grad(lm.max_abs_e);
    d.max_abs_u_V = grad(lm.max_abs_u);
  }
  if (per_sample) {
    d.e_m.reserve(e.size());
    for (const Jet3& ek : e) d.e_m.push_back(grad(ek));
  }
  res.sim_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace tb::servo
