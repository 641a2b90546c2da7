#include "problems/stage2/stage2.hpp"

#include <cmath>
#include <limits>

#include "core/options.hpp"

namespace tb::stage2 {

void Stage2Options::bind(OptionBinder& b) {
  b.add_choice("trajectory", trajectory, {"tch", "poly7"}, "reference: tch (stage-1 result) or poly7");
  b.add("stage1", stage1, "TCH durations: firefly (stage 1 on the fly), uniform, or a stage-1 result JSON file");
  b.add("stage1_seed", stage1_seed, "campaign seed of the on-the-fly stage-1 run", {.min = 0});
  b.add_choice("bounds", bounds, {"paper", "wide"},
               "gain bounds: paper [15,250]x[500,4100]x[30,350] or wide [1,2000]x[100,50000]x[1,3000]");
  servo.bind(b);
  sim.bind(b, "sim.");
}

void Stage2Options::validate() const {
  const std::string bad = servo.validate();
  if (!bad.empty()) throw InputError("problem 'servo.stage2': " + bad);
}

const std::vector<std::string>& stage2_metric_names() {
  static const std::vector<std::string> names{
      "rms_error_m",  "max_error_m", "rms_u_V",   "max_abs_u_V", "max_flow_chamber1_m3s", "max_flow_chamber2_m3s",
      "p1_min_Pa",    "p1_max_Pa",   "p2_min_Pa", "p2_max_Pa"};
  return names;
}

Stage2Model::Stage2Model(Stage2Options options, std::shared_ptr<const traj::Trajectory> reference, std::string name)
    : options_(std::move(options)), reference_(std::move(reference)) {
  options_.validate();
  info_.name = std::move(name);
  if (options_.bounds == "paper") {
    info_.lower = {15.0, 500.0, 30.0};
    info_.upper = {250.0, 4100.0, 350.0};
  } else {
    info_.lower = {1.0, 100.0, 1.0};
    info_.upper = {2000.0, 50000.0, 3000.0};
  }
  info_.variable_names = {"Kp_1s", "Kd_Nsm", "lambda_1s"};
  info_.metric_names = stage2_metric_names();
  // N = T / Ts, rounded as servo::simulate rounds it (nearest integer within 1e-6, else truncated).
  const double periods = reference_->duration_s() / options_.servo.controller.Ts;
  const double nearest = std::round(periods);
  const double N = std::abs(periods - nearest) <= 1e-6 ? nearest : std::floor(periods);
  info_.n_residuals = static_cast<std::size_t>(N) + 1;
}

servo::SimResult Stage2Model::simulate(std::span<const double> x, bool record_series) const {
  servo::Gains g;
  g.Kp_1s = x[0];
  g.Kd_Nsm = x[1];
  g.lambda_1s = x[2];
  servo::SimOptions sim = options_.sim;
  sim.record_series = record_series;
  return servo::simulate(options_.servo.plant, options_.servo.controller, g, *reference_, sim);
}

namespace {
void fill_evaluation(const servo::SimResult& r, Evaluation& out) {
  out.metrics = {r.rms_error_m,  r.max_error_m, r.rms_u_V,   r.max_abs_u_V, r.max_flow_chamber1_m3s,
                 r.max_flow_chamber2_m3s, r.p1_min_Pa, r.p1_max_Pa, r.p2_min_Pa, r.p2_max_Pa};
  if (r.failed) {
    out.failed = true;
    out.failure_reason = r.failure_reason;
    out.f = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  out.f = r.rms_error_m;
}
}  // namespace

void Stage2Model::evaluate(std::span<const double> x, Evaluation& out) const { fill_evaluation(simulate(x, false), out); }

void Stage2Model::evaluate_residuals(std::span<const double> x, Evaluation& out, std::span<double> r,
                                     std::span<double> /*jac_r*/) const {
  const servo::SimResult sim = simulate(x, true);
  fill_evaluation(sim, out);
  const double scale = 1.0 / std::sqrt(static_cast<double>(r.size()));
  const std::size_t n = std::min(r.size(), sim.series.e_m.size());
  for (std::size_t k = 0; k < n; ++k) r[k] = sim.series.e_m[k] * scale;
  // Samples a failed simulation did not reach stay NaN: the handle records a failed evaluation.
  for (std::size_t k = n; k < r.size(); ++k) r[k] = std::numeric_limits<double>::quiet_NaN();
}

}  // namespace tb::stage2
