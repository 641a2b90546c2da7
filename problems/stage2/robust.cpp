#include "problems/stage2/robust.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/options.hpp"

namespace tb::stage2 {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool is_nominal(const PlantVariation& v) {
  return v.M == 1.0 && v.beta == 1.0 && v.Fc == 1.0 && v.ps == 1.0 && v.Kv == 1.0;
}
}  // namespace

namespace {

// The score of one gain set from its run on every plant of the set (in set order).
RobustnessScore score_from(const std::vector<PlantVariation>& set, const std::vector<servo::PlantParams>& plants,
                           const std::vector<const servo::SimResult*>& runs) {
  RobustnessScore s;
  double sum = 0.0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const PlantVariation& v = set[i];
    const servo::SimResult& r = *runs[i];
    PlantScore p;
    p.variation = v;
    p.failed = r.failed && !r.diverged;
    p.diverged = r.diverged;
    p.unresolved = r.unresolved;
    p.f_m = p.failed ? kNaN : stage2_objective(r, plants[i].L);
    p.rms_error_m = r.rms_error_m;
    p.max_error_m = r.max_error_m;
    p.survived_s = r.failed ? r.failure_time_s.value_or(0.0) : r.duration_s;
    s.failed += p.failed;
    s.diverged += p.diverged;
    s.unresolved += p.unresolved;
    sum += p.f_m;
    if (s.plants.empty() || !(p.f_m <= s.worst_m)) {  // NaN propagates into worst
      s.worst_m = p.f_m;
      s.worst_index = s.plants.size();
    }
    if (is_nominal(v) && std::isnan(s.nominal_m)) s.nominal_m = p.f_m;
    s.plants.push_back(std::move(p));
  }
  s.mean_m = set.empty() ? kNaN : sum / static_cast<double>(set.size());
  if (set.empty()) s.worst_m = kNaN;
  return s;
}

}  // namespace

RobustnessScore score_gains(const servo::ServoConfig& cfg, const servo::Gains& gains,
                            const servo::SampledReference& reference, const servo::SimOptions& sim,
                            const std::vector<PlantVariation>& set) {
  std::vector<servo::PlantParams> plants;
  std::vector<servo::SimResult> results;
  for (const PlantVariation& v : set) {
    plants.push_back(vary(cfg.plant, v));
    results.push_back(servo::simulate(plants.back(), cfg.controller, gains, reference, sim));
  }
  std::vector<const servo::SimResult*> runs;
  for (const auto& r : results) runs.push_back(&r);
  return score_from(set, plants, runs);
}

std::vector<RobustnessScore> score_gains(const servo::ServoConfig& cfg, std::span<const servo::Gains> gains,
                                         const servo::SampledReference& reference, const servo::SimOptions& sim,
                                         const std::vector<PlantVariation>& set) {
  std::vector<servo::PlantParams> plants;
  std::vector<std::vector<servo::SimResult>> per_plant;  // [plant][gain set]
  for (const PlantVariation& v : set) {
    plants.push_back(vary(cfg.plant, v));
    per_plant.push_back(servo::simulate_batch(plants.back(), cfg.controller, gains, reference, sim));
  }
  std::vector<RobustnessScore> out;
  out.reserve(gains.size());
  for (std::size_t g = 0; g < gains.size(); ++g) {
    std::vector<const servo::SimResult*> runs;
    for (const auto& results : per_plant) runs.push_back(&results[g]);
    out.push_back(score_from(set, plants, runs));
  }
  return out;
}

std::vector<std::vector<double>> heldout_metrics_batch(const Stage2Options& o, std::span<const double> xs,
                                                       const servo::SampledReference& reference) {
  std::vector<servo::Gains> gains;
  for (std::size_t i = 0; i + 3 <= xs.size(); i += 3) gains.push_back(gains_at(xs.subspan(i, 3)));
  std::vector<std::vector<double>> out;
  for (const RobustnessScore& s : score_gains(o.servo, gains, reference, o.sim, held_out_variations())) {
    out.push_back(heldout_metrics(s));
  }
  return out;
}

const std::vector<std::string>& heldout_metric_names() {
  static const std::vector<std::string> names{"heldout_nominal_rms_error_m", "heldout_mean_rms_error_m",
                                              "heldout_worst_rms_error_m", "heldout_diverged",
                                              "heldout_unresolved"};
  return names;
}

std::vector<double> heldout_metrics(const RobustnessScore& s) {
  return {s.nominal_m, s.mean_m, s.worst_m, static_cast<double>(s.diverged), static_cast<double>(s.unresolved)};
}

RobustStage2Model::RobustStage2Model(Stage2Options options, std::shared_ptr<const traj::Trajectory> reference,
                                     std::string name)
    : options_(std::move(options)), reference_(std::move(reference)) {
  options_.validate();
  options_.sim = options_.sim_options();
  if (options_.objective != "mean" && options_.objective != "worst") {
    throw std::logic_error("RobustStage2Model: objective must be mean or worst");
  }
  info_.name = std::move(name);
  set_gain_variables(options_, info_);
  info_.n_ineq = 1;
  info_.metric_names = {"tuning_mean_f_m", "tuning_worst_f_m", "tuning_diverged", "tuning_worst_plant",
                        "substeps_per_period_max"};
  info_.final_metric_names = heldout_metric_names();
  info_.computes_in_lane_pool = true;  // every evaluation is servo::simulate*() on each tuning plant
  samples_ = sample_reference(options_, *reference_);
  tuning_ = tuning_variations(options_.tuning_samples, static_cast<std::uint64_t>(options_.tuning_seed));
  for (const PlantVariation& v : tuning_) {
    for (const PlantVariation& h : held_out_variations()) {
      if (v == h) {
        throw InputError("problem 'servo.stage2': tuning_seed " + std::to_string(options_.tuning_seed) +
                         " draws a plant of the held-out set (" + h.label + "); choose another tuning_seed");
      }
    }
    plants_.push_back(vary(options_.servo.plant, v));
  }
  info_.derivative_cost = 1.4;  // per plant as for Stage2Model: every plant costs one simulation either way
  info_.default_budget_equivalents = kDefaultBudgetEquivalents;
}

void RobustStage2Model::combine(const std::vector<servo::SimResult>& runs, Evaluation& out, std::size_t* worst) const {
  double sum = 0.0, top = -1.0, violation = 0.0, diverged = 0.0, substeps = 0.0;
  std::size_t arg = 0;
  for (std::size_t p = 0; p < runs.size(); ++p) {
    const servo::SimResult& r = runs[p];
    if (r.failed && !r.diverged) {
      out.failed = true;
      out.failure_reason = "plant '" + tuning_[p].label + "': " + r.failure_reason;
      out.f = kNaN;
      return;
    }
    const double f = stage2_objective(r, plants_[p].L);
    sum += f;
    if (f > top) {
      top = f;
      arg = p;
    }
    violation = std::max(violation, stability_violation(r));
    if (r.unresolved) out.unresolved = true;
    if (r.diverged) {
      diverged += 1.0;
      if (!out.diverged) out.failure_reason = "plant '" + tuning_[p].label + "': " + r.failure_reason;
      out.diverged = true;
    }
    substeps = std::max(substeps, static_cast<double>(r.substeps));
  }
  const double mean = sum / static_cast<double>(runs.size());
  out.f = options_.objective == "mean" ? mean : top;
  out.c.assign(1, violation);
  out.metrics = {mean, top, diverged, static_cast<double>(arg), substeps};
  if (worst) *worst = arg;
}

void RobustStage2Model::evaluate(std::span<const double> x, Evaluation& out) const {
  std::vector<servo::SimResult> runs;
  for (const auto& plant : plants_) {
    runs.push_back(servo::simulate(plant, options_.servo.controller, gains_at(x), *samples_, options_.sim));
  }
  combine(runs, out, nullptr);
}

void RobustStage2Model::evaluate_batch(std::span<const double> xs, std::span<Evaluation> outs) const {
  std::vector<servo::Gains> gains;
  for (std::size_t i = 0; i < outs.size(); ++i) gains.push_back(gains_at(xs.subspan(3 * i, 3)));
  // Plant by plant, every gain set of the batch in SIMD lanes; then regrouped per gain set.
  std::vector<std::vector<servo::SimResult>> per_point(outs.size());
  for (const auto& plant : plants_) {
    std::vector<servo::SimResult> runs =
        servo::simulate_batch(plant, options_.servo.controller, gains, *samples_, options_.sim);
    for (std::size_t i = 0; i < outs.size(); ++i) per_point[i].push_back(std::move(runs[i]));
  }
  for (std::size_t i = 0; i < outs.size(); ++i) {
    outs[i] = Evaluation{};
    combine(per_point[i], outs[i], nullptr);
  }
}

void RobustStage2Model::evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> grad_f,
                                                  std::span<double> jac_c) const {
  std::vector<servo::SimResult> runs;
  std::vector<std::array<double, 3>> grads;
  for (const auto& plant : plants_) {
    servo::GainDerivatives d;
    runs.push_back(
        servo::simulate_with_derivatives(plant, options_.servo.controller, gains_at(x), *samples_, options_.sim, d));
    const servo::SimResult& r = runs.back();
    const double k = objective_per_rms_derivative(r, stage2_objective(r, plant.L));
    grads.push_back({k * d.rms_error_m[0], k * d.rms_error_m[1], k * d.rms_error_m[2]});
  }
  std::size_t worst = 0;
  combine(runs, out, &worst);
  if (out.failed) return;
  for (std::size_t i = 0; i < 3; ++i) {
    if (options_.objective == "worst") {
      grad_f[i] = grads[worst][i];
    } else {
      double s = 0.0;
      for (const auto& g : grads) s += g[i];
      grad_f[i] = s / static_cast<double>(grads.size());
    }
  }
  for (double& v : jac_c) v = 0.0;  // piecewise constant, as in Stage2Model
}

std::vector<double> RobustStage2Model::final_metrics(std::span<const double> x) const {
  return heldout_metrics(score_gains(options_.servo, gains_at(x), *samples_, options_.sim, held_out_variations()));
}

std::vector<std::vector<double>> RobustStage2Model::final_metrics_batch(std::span<const double> xs) const {
  return heldout_metrics_batch(options_, xs, *samples_);
}

}  // namespace tb::stage2
