#include "problems/servo/simulate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "core/options.hpp"
#include "problems/servo/loop_damping.hpp"
#include "problems/servo/lane_pool.hpp"
#include "problems/servo/simulate_impl.hpp"

namespace tb::servo {

void SimOptions::bind(tb::OptionBinder& b, const std::string& prefix, const char* rtol_auto_doc) {
  b.add_choice(prefix + "scheme", scheme, {"ros4", "ros3", "rk4"},
               "plant integrator: ros4 (L-stable 4th-order Rosenbrock, default), ros3 (L-stable 3rd-order "
               "Rosenbrock) or rk4 (explicit reference, fixed substeps, needs max_step < 1.9e-4 s)");
  b.add(prefix + "tol", tol,
        "tolerance of the embedded error estimate per substep; above it the run is checked against finer ones "
        "(0 = fixed substeps of max_step, no check; rk4: always fixed)",
        {.min = 0.0, .max = 1.0});
  const std::string rtol_doc =
      "relative accuracy target of every metric (error control: refinement until the estimated error is within it)";
  if (rtol_auto_doc) {
    b.add(prefix + "rtol", rtol, rtol_doc + "; " + rtol_auto_doc, {.min = 0.0, .max = 1.0});
  } else {
    b.add(prefix + "rtol", rtol, rtol_doc, {.min = 1e-12, .max = 1.0});
  }
  b.add(prefix + "ttol", ttol_s, "accuracy target of the failure time of a diverging run [s]", {.min = 1e-9, .max = 1e3});
  b.add(prefix + "min_damping", min_damping,
        "least decay per controller period of the loop's oscillatory modes (linearized at the peak-speed samples) "
        "below which a run is checked against finer ones (0 = no such check)",
        {.min = 0.0, .max = 1.0});
  b.add(prefix + "max_step", max_step_s, "largest integration substep [s]; substeps per period >= ceil(Ts / max_step)",
        {.min = 1e-8, .max = 0.1});
  b.add(prefix + "max_substeps", max_substeps, "most substeps per controller period the refinement may reach",
        {.min = 1, .max = kMaxStepsPerPeriod});
  b.add(prefix + "record", record_series, "keep the per-sample series (needed for CSV output)");
}

namespace {

std::string fmt_g(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Largest number of samples one simulation may take, and largest number of integration substeps of
// one run (about 10 s of work with RK4): settings beyond them are refused, not run for minutes.
constexpr std::int64_t kMaxSamples = 10'000'000;
constexpr double kMaxRunSubsteps = 1e8;

double relative_change(double a, double b) {
  const double scale = std::max(std::fabs(a), std::fabs(b));
  return scale > 0.0 ? std::fabs(a - b) / scale : 0.0;
}

// The largest relative change of a metric between two runs of the same cycle that both completed.
double metric_change(const SimResult& a, const SimResult& b) {
  const double pairs[][2] = {{a.max_error_m, b.max_error_m},
                             {a.rms_error_m, b.rms_error_m},
                             {a.rms_u_V, b.rms_u_V},
                             {a.max_abs_u_V, b.max_abs_u_V},
                             {a.max_flow_chamber1_m3s, b.max_flow_chamber1_m3s},
                             {a.max_flow_chamber2_m3s, b.max_flow_chamber2_m3s},
                             {a.p1_min_Pa, b.p1_min_Pa},
                             {a.p1_max_Pa, b.p1_max_Pa},
                             {a.p2_min_Pa, b.p2_min_Pa},
                             {a.p2_max_Pa, b.p2_max_Pa}};
  double worst = 0.0;
  for (const auto& p : pairs) worst = std::max(worst, relative_change(p[0], p[1]));
  return worst;
}

// The finer run's margin to a failure bound is settled when it exceeds twice its change from the
// coarser run. A margin that moves by half of itself or more between two runs says that a finer run may
// cross the bound where these did not (an earlier oscillation trough, a dip between substeps:
// docs/servo-model.md, section 4, "Verdicts"). An infinite margin (no substep to judge) is settled only
// when both are infinite.
bool margin_resolved(double coarse, double fine) {
  if (std::isinf(fine) && std::isinf(coarse)) return true;
  return fine > 2.0 * std::fabs(coarse - fine);
}

bool margins_resolved(const SimResult& coarse, const SimResult& fine) {
  return margin_resolved(coarse.margin_p_Pa, fine.margin_p_Pa) && margin_resolved(coarse.margin_y_m, fine.margin_y_m);
}

// The largest relative change of the running metrics (RMS and peak error, RMS and peak command) of two
// diverging runs at the last checkpoint that both reached kFailureWindow_s before their failing
// periods: the part of the cycle both simulated before they left the physical range (0 when there is
// no such checkpoint).
double common_part_change(const SimResult& a, const SimResult& b) {
  const auto window = static_cast<std::int64_t>(std::ceil(detail::kFailureWindow_s / a.controller.Ts - 1e-9));
  const std::int64_t last = std::min(a.samples_done, b.samples_done) - 1 - window;
  const MetricCheckpoint* ca = nullptr;
  for (auto it = a.checkpoints.rbegin(); it != a.checkpoints.rend() && !ca; ++it) {
    if (it->k <= last) ca = &*it;
  }
  if (!ca) return 0.0;
  const MetricCheckpoint* cb = nullptr;
  for (const MetricCheckpoint& c : b.checkpoints) {
    if (c.k == ca->k) cb = &c;
  }
  if (!cb) return 0.0;
  const double n = static_cast<double>(ca->k + 1);
  return std::max({relative_change(std::sqrt(ca->sse_m2 / n), std::sqrt(cb->sse_m2 / n)),
                   relative_change(std::sqrt(ca->ssu_V2 / n), std::sqrt(cb->ssu_V2 / n)),
                   relative_change(ca->max_abs_e_m, cb->max_abs_e_m), relative_change(ca->max_abs_u_V, cb->max_abs_u_V)});
}

}  // namespace

SampledReference SampledReference::of(const traj::Trajectory& reference, double Ts) {
  SampledReference s;
  s.name = reference.name();
  s.duration_s = reference.duration_s();
  s.Ts = Ts;
  const double T = s.duration_s;
  if (!(std::isfinite(T) && T >= 0.0)) {
    s.problem = "trajectory duration is not a finite value >= 0";
    return s;
  }
  if (!(std::isfinite(Ts) && Ts > 0.0)) {
    s.problem = "sampling period Ts must be finite and > 0, got " + fmt_g(Ts);
    return s;
  }
  const double periods = T / Ts;
  if (!(periods < static_cast<double>(kMaxSamples))) {
    s.problem = "T / Ts = " + fmt_g(periods) + " samples is more than the limit of " + std::to_string(kMaxSamples);
    return s;
  }
  const double nearest = std::round(periods);
  const auto N = static_cast<std::int64_t>(std::fabs(periods - nearest) < 1e-6 ? nearest : std::floor(periods));
  s.samples.reserve(static_cast<std::size_t>(N + 1));
  double vmax = -HUGE_VAL, vmin = HUGE_VAL;
  for (std::int64_t k = 0; k <= N; ++k) {
    s.samples.push_back(reference.at(static_cast<double>(k) * Ts));
    const double v = s.samples.back().v_ms;
    if (v > vmax) {
      vmax = v;
      s.k_fastest_up = k;
    }
    if (v < vmin) {
      vmin = v;
      s.k_fastest_down = k;
    }
  }
  return s;
}

SimResult simulate(const PlantParams& plant, const ControllerParams& ctrl, const Gains& gains,
                   const traj::Trajectory& reference, const SimOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  SimResult r = simulate(plant, ctrl, gains, SampledReference::of(reference, ctrl.Ts), options);
  r.sim_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

namespace detail {

RunPlan plan_run(const PlantParams& plant, const ControllerParams& ctrl, const Gains& gains,
                 const SampledReference& reference, const SimOptions& options, SimResult& res) {
  RunPlan plan;
  res.plant = plant;
  res.controller = ctrl;
  res.gains = gains;
  res.options = options;
  res.trajectory_name = reference.name;
  res.duration_s = reference.duration_s;

  auto fail_setup = [&](std::string why) -> RunPlan {
    res.failed = true;
    res.failure_reason = "invalid settings: " + std::move(why);
    res.failure_time_s = 0.0;
    return plan;
  };

  if (auto why = plant.validate(); !why.empty()) return fail_setup(why);
  if (auto why = ctrl.validate(); !why.empty()) return fail_setup(why);
  if (!(std::isfinite(gains.Kp_1s) && std::isfinite(gains.Kd_Nsm) && std::isfinite(gains.lambda_1s))) {
    return fail_setup("gains must be finite");
  }
  const auto scheme = scheme_from_string(options.scheme);
  if (!scheme) return fail_setup("unknown scheme '" + options.scheme + "'; valid: ros4, ros3, rk4");
  if (!(std::isfinite(options.max_step_s) && options.max_step_s > 0.0)) {
    return fail_setup("sim.max_step must be finite and > 0, got " + fmt_g(options.max_step_s));
  }
  if (!(std::isfinite(options.tol) && options.tol >= 0.0)) {
    return fail_setup("sim.tol must be finite and >= 0, got " + fmt_g(options.tol));
  }
  if (!(std::isfinite(options.rtol) && options.rtol > 0.0)) {
    return fail_setup("sim.rtol must be finite and > 0, got " + fmt_g(options.rtol));
  }
  if (!(std::isfinite(options.ttol_s) && options.ttol_s > 0.0)) {
    return fail_setup("sim.ttol must be finite and > 0, got " + fmt_g(options.ttol_s));
  }
  // rk4 has no error estimate: it always takes fixed substeps of max_step (tol is ignored).
  const double tol = *scheme == Scheme::rk4 ? 0.0 : options.tol;
  if (!reference.problem.empty()) return fail_setup(reference.problem);
  const double Ts = ctrl.Ts;
  if (reference.Ts != Ts) {
    return fail_setup("the reference was sampled at Ts = " + fmt_g(reference.Ts) + " s, the controller runs at " +
                      fmt_g(Ts) + " s");
  }
  const auto N = static_cast<std::int64_t>(reference.samples.size()) - 1;
  const double steps_d = std::ceil(Ts / options.max_step_s - 1e-9);
  if (!(steps_d <= static_cast<double>(kMaxStepsPerPeriod))) {
    return fail_setup("Ts / sim.max_step = " + fmt_g(steps_d) + " substeps per period is more than the limit of " +
                      std::to_string(kMaxStepsPerPeriod));
  }
  const int m_min = std::max(1, static_cast<int>(steps_d));
  if (static_cast<double>(N) * m_min > kMaxRunSubsteps) {
    return fail_setup(fmt_g(static_cast<double>(N) * m_min) + " integration substeps in one run (" + std::to_string(N) +
                      " periods x " + std::to_string(m_min) + " substeps) is more than the limit of " +
                      fmt_g(kMaxRunSubsteps) + "; raise sim.max_step");
  }
  // The refinement stops at max_substeps, and at the run length limit (a long cycle is then unresolved
  // sooner rather than running for minutes).
  int m_max = m_min;
  if (tol > 0.0) {
    const double by_length = N > 0 ? std::floor(kMaxRunSubsteps / static_cast<double>(N)) : kMaxStepsPerPeriod;
    m_max = std::max(m_min, static_cast<int>(std::min<double>({static_cast<double>(options.max_substeps),
                                                                static_cast<double>(kMaxStepsPerPeriod), by_length})));
  }
  const double h = Ts / m_min;
  if (*scheme == Scheme::rk4) {
    // RK4 is stable on the negative real axis up to |lambda h| = 2.785; the friction eigenvalue near v = 0 is
    // -(B + Fc / vs) / M. Beyond that the explicit scheme produces numbers that mean nothing.
    const double lam = (plant.B + plant.Fc / plant.vs) / plant.M;
    const double h_max = 2.7 / lam;
    if (h > h_max) {
      return fail_setup("rk4 step " + fmt_g(h) + " s exceeds its stability limit of about " + fmt_g(h_max) +
                        " s for this plant (friction stiffness); lower sim.max_step or use ros4");
    }
  }
  if (reference.sensors.active()) {
    const auto n = reference.samples.size();
    const auto& se = reference.sensors;
    if (!(std::isfinite(se.quantum_m) && se.quantum_m >= 0.0))
      return fail_setup("sensor quantum must be finite and >= 0");
    for (const auto* v : {&se.y_m, &se.p1_Pa, &se.p2_Pa}) {
      if (!v->empty() && v->size() != n) {
        return fail_setup("sensor errors hold " + std::to_string(v->size()) + " samples, the reference " +
                          std::to_string(n));
      }
    }
    plan.ls.sensors = &reference.sensors;
  }
  res.samples_planned = N + 1;
  plan.ls.scheme = *scheme == Scheme::ros3  ? StepScheme::ros3
                   : *scheme == Scheme::rk4 ? StepScheme::rk4
                                            : StepScheme::ros4;
  plan.ls.Ts = Ts;
  plan.ls.N = N;
  plan.ls.m = m_min;
  plan.ls.tol = tol;
  plan.m_max = m_max;
  if (!(std::isfinite(options.min_damping) && options.min_damping >= 0.0 && options.min_damping <= 1.0)) {
    return fail_setup("sim.min_damping must lie in [0, 1], got " + fmt_g(options.min_damping));
  }
  plan.min_damping = tol > 0.0 ? options.min_damping : 0.0;
  plan.ok = true;
  return plan;
}

Capture peak_speed_samples(const SampledReference& reference) {
  Capture c;
  c.k[0] = reference.k_fastest_up;
  c.k[1] = reference.k_fastest_down;
  return c;
}

bool needs_check(const PlantParams& plant, const ControllerParams& ctrl, const Gains& gains,
                 const SampledReference& reference, const RunPlan& plan, const LoopStats& first, const Capture& capture,
                 SimResult& res) {
  res.runs = 1;
  res.substeps_total = first.substeps;
  res.stressed_periods = first.stressed_periods;
  if (res.failed) res.earliest_failure_s = res.failure_time_s;
  if (!(plan.ls.tol > 0.0)) return false;
  if (first.stressed_periods > 0 || res.failed) return true;
  // Close to a failure bound: between the substeps of one run the state may have crossed it.
  if (res.margin_p_Pa < kCheckMarginFraction * 2.0 * plant.ps || res.margin_y_m < kCheckMarginFraction * plant.L) {
    return true;
  }
  if (!(plan.min_damping > 0.0)) return false;
  const Kernel kern(plant);
  for (int i = 0; i < 2; ++i) {
    if (!capture.got[i]) continue;
    const double z = oscillatory_mode_modulus(kern, ctrl, gain_set(gains), capture.x[i], capture.v_prev[i],
                                              reference.samples[static_cast<std::size_t>(capture.k[i])]);
    res.loop_mode_modulus = std::max(res.loop_mode_modulus, z);
  }
  return res.loop_mode_modulus > 1.0 - plan.min_damping;
}

int first_refinement(const RunPlan& plan, const LoopStats& first) {
  const int m0 = plan.ls.m;
  const int q = plan.ls.scheme == StepScheme::ros3 ? Ros3Coeffs::estimate_order : Ros4Coeffs::estimate_order;
  const double wanted = m0 * std::pow(std::max(first.max_estimate, 1.0), 1.0 / q);
  int level = m0;
  while (level <= plan.m_max / 2 && 2.0 * level <= wanted) level *= 2;
  return std::min(std::max(2 * m0, level / 2), plan.m_max);
}

bool accept_refinement(const SimOptions& options, int m_max, SimResult& res, SimResult& prev, SimResult&& next,
                       const LoopStats& st) {
  const int runs = res.runs + 1;
  const std::int64_t total = res.substeps_total + st.substeps;
  const std::int64_t stressed = res.stressed_periods;
  double change = 0.0, time_change = 0.0;
  bool agree = false;
  if (prev.failed == next.failed) {
    bool time_agrees = true;
    if (next.failed) {
      time_change = std::fabs(*prev.failure_time_s - *next.failure_time_s);
      time_agrees = time_change <= options.ttol_s;
      change = common_part_change(prev, next);
    } else {
      change = metric_change(prev, next);
    }
    agree = time_agrees && change <= options.rtol && margins_resolved(prev, next);
  }
  std::optional<double> earliest = res.earliest_failure_s;
  if (next.failed && (!earliest || *next.failure_time_s < *earliest)) earliest = next.failure_time_s;
  const int agreements = agree ? prev.agreements + 1 : 0;
  res = std::move(next);
  res.runs = runs;
  res.substeps_total = total;
  res.stressed_periods = stressed;
  res.refinement_change = change;
  res.failure_time_change_s = time_change;
  res.earliest_failure_s = earliest;
  res.agreements = agreements;
  // A completed run is accepted on one agreement; a diverging one on two, from kMinFailureSubsteps on.
  const bool done = agree && (!res.failed || (agreements >= 2 && res.substeps >= kMinFailureSubsteps));
  res.unresolved = !done;
  if (done) return true;
  // A diverging run stops at kMaxFailureSubsteps (it is never feasible; unresolved when unsettled).
  if (res.failed && res.substeps >= kMaxFailureSubsteps) return true;
  // Hopeless: the metrics still change so much that even at order 3 (each doubling divides the change
  // by 8) the agreement would come only after m_max.
  if (change > options.rtol) {
    const double levels = std::ceil(std::log(change / options.rtol) / std::log(8.0));
    if (static_cast<double>(res.substeps) * std::exp2(levels) > static_cast<double>(m_max)) return true;
  }
  prev = res;
  return false;
}

void refine(const PlantParams& plant, const ControllerParams& ctrl, const Gains& gains,
            const SampledReference& reference, const SimOptions& options, const RunPlan& plan, const LoopStats& first,
            const Capture& capture, SimResult& res) {
  if (!needs_check(plant, ctrl, gains, reference, plan, first, capture, res)) return;
  // Check against finer runs (2m, 4m, ...) until two agree on what the user reads.
  LoopSettings ls = plan.ls;
  ls.tol = 0.0;
  SimResult prev = res;
  res.unresolved = true;
  LoopMetrics<double> lm;
  for (int m = first_refinement(plan, first); ls.m < plan.m_max; m = std::min(2 * ls.m, plan.m_max)) {
    ls.m = m;
    SimResult next = res;
    const LoopStats st = run_once<double>(plant, ctrl, gain_set(gains), reference, ls, options.record_series, next, lm);
    if (accept_refinement(options, plan.m_max, res, prev, std::move(next), st)) break;
  }
}

}  // namespace detail

SimResult simulate(const PlantParams& plant, const ControllerParams& ctrl, const Gains& gains,
                   const SampledReference& reference, const SimOptions& options) {
  if (LanePool* pool = LanePool::current()) {
    return std::move(pool->simulate(plant, ctrl, std::span<const Gains>(&gains, 1), reference, options).front());
  }
  const auto wall0 = std::chrono::steady_clock::now();
  SimResult res;
  const detail::RunPlan plan = detail::plan_run(plant, ctrl, gains, reference, options, res);
  if (plan.ok) {
    detail::LoopMetrics<double> lm;
    detail::Capture capture = detail::peak_speed_samples(reference);
    const detail::LoopStats first = detail::run_once<double>(plant, ctrl, gain_set(gains), reference, plan.ls,
                                                             options.record_series, res, lm, nullptr, &capture);
    detail::refine(plant, ctrl, gains, reference, options, plan, first, capture, res);
  }
  res.sim_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace tb::servo
