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

// The derivatives of the metrics from a Jet run's accumulated metrics (and per-sample errors).
void fill_derivatives(const detail::LoopMetrics<Jet3>& lm, const std::vector<Jet3>& e, bool per_sample,
                      GainDerivatives& d) {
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
}

GainSet<Jet3> jet_gains(const Gains& gains) {
  return {Jet3(gains.Kp_1s, 0), Jet3(gains.Kd_Nsm, 1), Jet3(gains.lambda_1s, 2)};
}

// One Jet run at the substep count a refinement settled on (res: that refinement's result, whose values
// the Jet run repeats), as in simulate_with_derivatives after its double refinement.
void jet_run_at_substeps(const PlantParams& plant, const ControllerParams& ctrl, const Gains& gains,
                         const SampledReference& reference, const detail::RunPlan& plan, const SimResult& res,
                         bool per_sample, GainDerivatives& d) {
  detail::LoopSettings ls = plan.ls;
  ls.m = res.substeps;
  ls.tol = 0.0;
  SimResult jet_run = res;
  detail::LoopMetrics<Jet3> lm;
  std::vector<Jet3> e;
  detail::run_once<Jet3>(plant, ctrl, jet_gains(gains), reference, ls, false, jet_run, lm, per_sample ? &e : nullptr);
  fill_derivatives(lm, e, per_sample, d);
}

}  // namespace

SimResult simulate_with_derivatives(const PlantParams& plant, const ControllerParams& ctrl, const Gains& gains,
                                    const SampledReference& reference, const SimOptions& options, GainDerivatives& d,
                                    bool per_sample) {
  if (LanePool* pool = LanePool::current()) {
    if (!options.record_series) {
      // The plain, error-controlled simulation first, in the pool's lanes: its result is the one the Jet
      // first run and the double refinement below give (the Jet's values are the double run's, bit for bit).
      // When it needed more than one run, the derivative pass is only the Jet run at its substep count, and
      // the first Jet run and the scalar refinement are saved; else the pass is the Jet first run, as below.
      const auto wall0 = std::chrono::steady_clock::now();
      SimResult plain = pool->simulate(plant, ctrl, std::span<const Gains>(&gains, 1), reference, options)[0];
      if (plain.runs > 1) {
        d = GainDerivatives{};
        pool->run([&] {
          SimResult scratch;
          const detail::RunPlan plan = detail::plan_run(plant, ctrl, gains, reference, options, scratch);
          jet_run_at_substeps(plant, ctrl, gains, reference, plan, plain, per_sample, d);
        });
        plain.sim_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        return plain;
      }
    }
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
  const GainSet<Jet3> g = jet_gains(gains);
  detail::LoopMetrics<Jet3> lm;
  std::vector<Jet3> e;
  // First run in Jet (its values are the double run's): kept when it needs no check.
  detail::Capture capture = detail::peak_speed_samples(reference);
  const detail::LoopStats first = detail::run_once<Jet3>(plant, ctrl, g, reference, plan.ls, options.record_series, res,
                                                         lm, per_sample ? &e : nullptr, &capture);
  SimResult checked = res;
  detail::refine(plant, ctrl, gains, reference, options, plan, first, capture, checked);
  res = std::move(checked);
  if (res.runs > 1) {
    // The substep count comes from the double refinement; then one Jet run with that count.
    jet_run_at_substeps(plant, ctrl, gains, reference, plan, res, per_sample, d);
  } else {
    fill_derivatives(lm, e, per_sample, d);
  }
  res.sim_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace tb::servo
