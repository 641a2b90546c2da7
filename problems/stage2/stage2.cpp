#include "problems/stage2/stage2.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/options.hpp"
#include "problems/stage2/robust.hpp"

namespace tb::stage2 {

void Stage2Options::bind(OptionBinder& b) {
  b.add_choice("trajectory", trajectory, {"tch", "poly7"}, "reference: tch (stage-1 result) or poly7");
  b.add("stage1", stage1, "TCH durations: firefly (stage 1 on the fly), uniform, or a stage-1 result JSON file");
  b.add("stage1_seed", stage1_seed, "campaign seed of the on-the-fly stage-1 run", {.min = 0});
  b.add_choice("bounds", bounds, {"paper", "wide"},
               "gain bounds: paper [15,250]x[500,4100]x[30,350] or wide [1,2000]x[100,50000]x[1,3000]");
  b.add_choice("objective", objective, {"nominal", "mean", "worst"},
               "nominal: RMS error on the one plant; mean | worst: over the tuning set of plant variations "
               "(robust tuning, scored on the held-out set)");
  b.add("tuning_samples", tuning_samples, "plants in the tuning set (objective = mean | worst)",
        {.min = 1, .max = 1000});
  b.add("tuning_seed", tuning_seed, "seed of the tuning set's Latin hypercube", {.min = 0});
  b.add("heldout", heldout, "score the best point once on the held-out plant variations (final metrics heldout_*)");
  servo.bind(b);
  sim.bind(b, "sim.",
           "0 = the spec's target for this problem: 1e-4 in the paper box without sensor errors, else 1e-3 (wide box, "
           "sensor errors, plant variations)");
  // Keys added after results were published: absent from canonical specs (and run seeds) at their defaults.
  for (const auto& [key, value] : {std::pair<const char*, const char*>{"objective", "nominal"},
                                   {"tuning_samples", "8"},
                                   {"tuning_seed", "1"},
                                   {"heldout", "false"},
                                   {"sensor.quantum", "0"},
                                   {"sensor.noise_y", "0"},
                                   {"sensor.noise_p", "0"},
                                   {"sensor.noise_seed", "1"}}) {
    b.omit_from_canonical_when(key, value);
  }
}

servo::SimOptions Stage2Options::sim_options() const {
  servo::SimOptions s = sim;
  const servo::SensorParams& se = servo.sensor;
  const bool sensors = se.quantum_m > 0.0 || se.noise_y_m > 0.0 || se.noise_p_Pa > 0.0;
  // Robust tuning simulates plant variations: the spec's target there is 1e-3.
  if (s.rtol == 0.0) s.rtol = bounds == "paper" && !sensors && objective == "nominal" ? kPaperBoxRtol : kWideRtol;
  return s;
}

void Stage2Options::validate() const {
  const std::string bad = servo.validate();
  if (!bad.empty()) throw InputError("problem 'servo.stage2': " + bad);
}

const std::vector<std::string>& stage2_metric_names() {
  static const std::vector<std::string> names{"rms_error_m",
                                              "max_error_m",
                                              "rms_u_V",
                                              "max_abs_u_V",
                                              "max_flow_chamber1_m3s",
                                              "max_flow_chamber2_m3s",
                                              "p1_min_Pa",
                                              "p1_max_Pa",
                                              "p2_min_Pa",
                                              "p2_max_Pa",
                                              "survived_s",
                                              "substeps_per_period",
                                              "integration_runs",
                                              "refinement_change"};
  return names;
}

servo::Gains gains_at(std::span<const double> x) { return {x[0], x[1], x[2]}; }

double stage2_objective(const servo::SimResult& r, double L_m) {
  if (!r.failed) return r.rms_error_m;
  // A run that diverged counts every sample it did not reach as an error of the stroke L (the largest
  // error the model admits, y in [0, L]): the objective then decreases the longer the run survives,
  // like the stability constraint, and matches the residuals of evaluate_residuals().
  const double n = static_cast<double>(r.samples_done);
  const double N1 = static_cast<double>(r.samples_planned);
  return std::sqrt((r.rms_error_m * r.rms_error_m * n + (N1 - n) * L_m * L_m) / N1);
}

double stability_violation(const servo::SimResult& r) {
  const double T = r.duration_s;
  const double survived = r.failed ? r.failure_time_s.value_or(0.0) : T;
  const double v = T > 0.0 ? 1.0 - survived / T : 0.0;
  // An unresolved run may diverge: it is never feasible, at least one sample's worth of the cycle off.
  if (r.unresolved) return std::max(v, 1.0 / static_cast<double>(std::max<std::int64_t>(r.samples_planned, 1)));
  return v;
}

std::shared_ptr<const servo::SampledReference> sample_reference(const Stage2Options& o, const traj::Trajectory& ref) {
  // Sampled once: every simulation of the problem reads the same N + 1 reference samples and the same
  // sensor errors (common random numbers).
  auto sampled = servo::SampledReference::of(ref, o.servo.controller.Ts);
  if (!sampled.problem.empty()) throw InputError("problem 'servo.stage2': reference: " + sampled.problem);
  sampled.set_sensors(o.servo.sensor);
  return std::make_shared<const servo::SampledReference>(std::move(sampled));
}

void set_gain_variables(const Stage2Options& o, ProblemInfo& info) {
  if (o.bounds == "paper") {
    info.lower = {15.0, 500.0, 30.0};
    info.upper = {250.0, 4100.0, 350.0};
  } else {
    info.lower = {1.0, 100.0, 1.0};
    info.upper = {2000.0, 50000.0, 3000.0};
  }
  info.variable_names = {"Kp_1s", "Kd_Nsm", "lambda_1s"};
  // Start point: the empirical gains of [10] (200, 5000, 150), clipped into the box (the paper box's Kd
  // ends at 4100).
  const servo::Gains e = servo::Gains::empirical();
  const double g0[3] = {e.Kp_1s, e.Kd_Nsm, e.lambda_1s};
  info.x0.clear();
  for (std::size_t i = 0; i < 3; ++i) info.x0.push_back(std::clamp(g0[i], info.lower[i], info.upper[i]));
}

double objective_per_rms_derivative(const servo::SimResult& r, double f) {
  const double n = static_cast<double>(r.samples_done), N1 = static_cast<double>(r.samples_planned);
  return f > 0.0 ? n * r.rms_error_m / (N1 * f) : 0.0;
}

Stage2Model::Stage2Model(Stage2Options options, std::shared_ptr<const traj::Trajectory> reference, std::string name)
    : options_(std::move(options)), reference_(std::move(reference)) {
  options_.validate();
  options_.sim = options_.sim_options();
  if (options_.objective != "nominal") {
    throw std::logic_error("Stage2Model: objective=" + options_.objective + " is RobustStage2Model's");
  }
  info_.name = std::move(name);
  set_gain_variables(options_, info_);
  info_.n_ineq = 1;  // stability: 1 - t_fail / T <= 0
  info_.metric_names = stage2_metric_names();
  if (options_.heldout) info_.final_metric_names = heldout_metric_names();
  samples_ = sample_reference(options_, *reference_);
  info_.n_residuals = samples_->samples.size();
  info_.residuals_cover_constraints = true;  // see evaluate_residuals()
  // One derivative pass (ceres::Jet through the simulation) costs 2.4 evaluations in the paper box (CPU time, 1945 us
  // against 802 us): bench/benchmarks/servo_benchmark, BM_Gradient_Poly7_Empirical against BM_Cycle_Poly7_Empirical.
  info_.derivative_cost = 1.4;
  info_.computes_in_lane_pool = true;  // every evaluation is servo::simulate*()
  info_.default_budget_equivalents = kDefaultBudgetEquivalents;
}

servo::SimResult Stage2Model::simulate(std::span<const double> x, bool record_series) const {
  servo::SimOptions sim = options_.sim;
  sim.record_series = record_series;
  return servo::simulate(options_.servo.plant, options_.servo.controller, gains_at(x), *samples_, sim);
}

std::vector<double> Stage2Model::final_metrics(std::span<const double> x) const {
  if (!options_.heldout) return {};
  return heldout_metrics(score_gains(options_.servo, gains_at(x), *samples_, options_.sim, held_out_variations()));
}

std::vector<std::vector<double>> Stage2Model::final_metrics_batch(std::span<const double> xs) const {
  if (!options_.heldout) return std::vector<std::vector<double>>(xs.size() / 3);
  return heldout_metrics_batch(options_, xs, *samples_);
}

void Stage2Model::fill(const servo::SimResult& r, Evaluation& out) const {
  const double T = r.duration_s;
  const double survived = r.failed ? r.failure_time_s.value_or(0.0) : T;
  out.metrics = {r.rms_error_m,
                 r.max_error_m,
                 r.rms_u_V,
                 r.max_abs_u_V,
                 r.max_flow_chamber1_m3s,
                 r.max_flow_chamber2_m3s,
                 r.p1_min_Pa,
                 r.p1_max_Pa,
                 r.p2_min_Pa,
                 r.p2_max_Pa,
                 survived,
                 static_cast<double>(r.substeps),
                 static_cast<double>(r.runs),
                 r.refinement_change};
  if (r.failed && !r.diverged) {  // invalid settings: nothing was simulated
    out.failed = true;
    out.failure_reason = r.failure_reason;
    out.f = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  out.f = stage2_objective(r, options_.servo.plant.L);
  out.c.assign(1, stability_violation(r));
  out.unresolved = r.unresolved;
  if (r.diverged) {
    out.diverged = true;
    out.failure_reason = r.failure_reason;
  }
}

void Stage2Model::evaluate(std::span<const double> x, Evaluation& out) const { fill(simulate(x, false), out); }

void Stage2Model::evaluate_batch(std::span<const double> xs, std::span<Evaluation> outs) const {
  std::vector<servo::Gains> gains;
  gains.reserve(outs.size());
  for (std::size_t i = 0; i < outs.size(); ++i) gains.push_back(gains_at(xs.subspan(3 * i, 3)));
  const std::vector<servo::SimResult> runs =
      servo::simulate_batch(options_.servo.plant, options_.servo.controller, gains, *samples_, options_.sim);
  for (std::size_t i = 0; i < outs.size(); ++i) {
    outs[i] = Evaluation{};
    fill(runs[i], outs[i]);
  }
}

void Stage2Model::evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> grad_f,
                                            std::span<double> jac_c) const {
  servo::GainDerivatives d;
  const servo::SimResult r = servo::simulate_with_derivatives(options_.servo.plant, options_.servo.controller,
                                                              gains_at(x), *samples_, options_.sim, d);
  fill(r, out);
  if (out.failed) return;
  const double k = objective_per_rms_derivative(r, out.f);
  for (std::size_t i = 0; i < 3; ++i) grad_f[i] = k * d.rms_error_m[i];
  // The stability constraint 1 - t_fail / T is piecewise constant in the gains (t_fail moves by whole
  // substeps): its derivative is 0 wherever it exists.
  for (double& v : jac_c) v = 0.0;
}

void Stage2Model::evaluate_residuals(std::span<const double> x, Evaluation& out, std::span<double> r,
                                     std::span<double> jac_r) const {
  servo::GainDerivatives d;
  servo::SimOptions sim = options_.sim;
  sim.record_series = true;
  const bool jacobian = !jac_r.empty();
  // Values only (Ceres' step evaluations): the plain simulation, which gives the same values bit for bit
  // at a third of the cost of the derivative run.
  const servo::SimResult res =
      jacobian ? servo::simulate_with_derivatives(options_.servo.plant, options_.servo.controller, gains_at(x),
                                                  *samples_, sim, d, true)
               : servo::simulate(options_.servo.plant, options_.servo.controller, gains_at(x), *samples_, sim);
  fill(res, out);
  const double scale = 1.0 / std::sqrt(static_cast<double>(r.size()));
  const std::size_t n = std::min(r.size(), res.series.e_m.size());
  // r_k = e_k / sqrt(N + 1), so that |r| = f; samples a diverged run did not reach count as the stroke
  // L (see objective()), with zero derivative.
  for (std::size_t k = 0; k < r.size(); ++k) r[k] = (k < n ? res.series.e_m[k] : options_.servo.plant.L) * scale;
  if (jacobian) {
    for (std::size_t k = 0; k < r.size(); ++k) {
      for (std::size_t i = 0; i < 3; ++i) jac_r[k * 3 + i] = k < d.e_m.size() ? d.e_m[k][i] * scale : 0.0;
    }
  }
}

}  // namespace tb::stage2
