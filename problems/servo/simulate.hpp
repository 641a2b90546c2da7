#pragma once
// Closed-loop simulation of one cycle: plant (docs/servo-model.md, section 1) + digital cascade controller (section 2)
// following a reference trajectory, with the metrics of docs/stage2.md.
//
// Timing: the controller samples at t_k = k Ts, k = 0..N, N = T / Ts (T = trajectory duration, rounded
// to the nearest integer number of periods when within 1e-6 of one, else truncated). At t_k it reads
// the plant state, computes u_k, and the plant is integrated over [t_k, t_{k+1}] with u_k held. Every
// metric is taken over the N + 1 samples only (state at t_k, u_k including u_N), so it does not depend
// on the integration scheme beyond the scheme's accuracy.

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "problems/servo/controller.hpp"
#include "problems/servo/plant.hpp"
#include "problems/servo/plant_params.hpp"
#include "problems/servo/sensors.hpp"
#include "problems/trajectory/trajectory.hpp"

namespace tb {
class OptionBinder;
}

namespace tb::servo {

/// Most substeps one controller period may be split into (sim.max_step and sim.max_substeps).
inline constexpr int kMaxStepsPerPeriod = 100'000;

/// Integration and recording settings (keys sim.scheme, sim.tol, sim.rtol, sim.ttol, sim.min_damping,
/// sim.max_step, sim.max_substeps, sim.record). Error control (docs/servo-model.md, section 4): the
/// metrics users read are what is controlled, to the accuracy targets rtol (relative, every metric)
/// and ttol (absolute, the failure time), and so is the verdict (completed or diverged):
///  1. the cycle is integrated with m = ceil(Ts / max_step) equal substeps in every controller period,
///     measuring the embedded Rosenbrock error estimate of every substep against tol and the smallest
///     distance of the state to the failure bounds (the margins);
///  2. the run is kept unless some substep's estimate exceeded tol, the run diverged, the loop is
///     lightly damped (min_damping) or a margin is small; otherwise
///  3. the cycle is integrated again with 2m, 4m, ... substeps until the last two runs agree: both
///     complete with every metric changed by at most 3 rtol (the finer run's error is then at most
///     rtol for a convergence order of 2 or more), or both diverge with failure times at most ttol
///     apart; and in both cases the finer run's margins exceed twice their change (no substep of the
///     true solution can have crossed a bound that the runs did not). The finer run is kept.
///  4. A run for which max_substeps ends the refinement first is kept as `unresolved`: its verdict or
///     metrics do not meet the targets, and stage 2 never counts it feasible.
/// The embedded estimate alone is not a reliable guide in this closed loop (the controller amplifies
/// errors near a stability boundary, and the friction transition defeats it), so it only decides
/// whether to check; the check compares what users read: the metrics, the failure time and the margins.
struct SimOptions {
  /// "ros4" (default: L-stable 4th-order Rosenbrock with an embedded 3rd-order error estimate, exact
  /// Jacobian), "ros3" (L-stable 3rd-order Rosenbrock, embedded 2nd order) or "rk4" (explicit
  /// reference; fixed substeps only).
  std::string scheme = "ros4";
  /// Tolerance of the embedded error estimate per substep (dimensionless; it multiplies the
  /// per-component scales of detail::ErrorScales). 0 switches error control off: every period then
  /// takes ceil(Ts / max_step) equal substeps and no run is repeated.
  double tol = 1e-4;
  /// Relative accuracy target of every metric (max and RMS error, RMS and peak u, peak flows, pressure
  /// ranges). The spec asks 1e-4 in the paper's gain box and 1e-3 over the wide box and under plant
  /// variations (stage 2 picks the target of its box, problems/stage2/stage2.hpp).
  double rtol = 1e-4;
  /// Accuracy target of the failure time of a diverging run [s].
  double ttol_s = 1e-3;
  /// A run is also checked when the loop is lightly damped: when its least-damped mode faster than
  /// 0.2 rad per period (linearized at the samples of peak reference speed) decays by less than this
  /// fraction per controller period. One step per period then damps the loop's own oscillation, which
  /// the error estimate cannot see. 0 switches this check off.
  double min_damping = 0.03;
  /// Largest integration substep [s]: each controller period has at least ceil(Ts / max_step) equal
  /// substeps (exactly that many when tol = 0).
  double max_step_s = 1.0e-3;
  /// Most substeps per period that the refinement may reach; a run whose last two runs still disagree
  /// there is kept and reported as unresolved (SimResult::unresolved).
  int max_substeps = 2048;
  /// Keep the per-sample series (t, y_d, y, e, u, p1, p2, flows) in SimResult::series.
  bool record_series = false;

  /// Keys scheme, tol, rtol, ttol, min_damping, max_step, max_substeps, record (each prefixed by `prefix`).
  /// With `rtol_auto_doc`, rtol also accepts 0, documented with that text (a caller that picks the target
  /// itself, such as stage 2 by its gain box, and resolves 0 before simulating).
  void bind(tb::OptionBinder& b, const std::string& prefix, const char* rtol_auto_doc = nullptr);
  void bind(tb::OptionBinder& b) { bind(b, ""); }
};

/// Per-sample series, k = 0..N (only the samples simulated before a failure).
struct SimSeries {
  std::vector<double> t_s;     ///< sample time [s]
  std::vector<double> y_d_m;   ///< reference position [m]
  std::vector<double> y_m;     ///< plant position [m]
  std::vector<double> e_m;     ///< y - y_d [m]
  std::vector<double> v_ms;    ///< plant velocity [m/s]
  std::vector<double> u_V;     ///< controller output u_k (after its clamp) [V]
  std::vector<double> p1_Pa;   ///< chamber-1 pressure [Pa]
  std::vector<double> p2_Pa;   ///< chamber-2 pressure [Pa]
  std::vector<double> xv_V;    ///< valve opening at t_k (ideal valve: sat(u_k)) [V]
  std::vector<double> q1_m3s;  ///< valve flow into chamber 1 at t_k [m^3/s]
  std::vector<double> q2_m3s;  ///< valve flow out of chamber 2 at t_k [m^3/s]
  std::size_t size() const { return t_s.size(); }
};

/// The running metric sums of a run after sample k (error control: the part of two diverging runs
/// before their failures is compared at a sample both reached).
struct MetricCheckpoint {
  std::int64_t k = 0;        ///< sample index (the sums cover samples 0..k)
  double sse_m2 = 0.0;       ///< sum of e^2 [m^2]
  double ssu_V2 = 0.0;       ///< sum of u^2 [V^2]
  double max_abs_e_m = 0.0;  ///< max |e| [m]
  double max_abs_u_V = 0.0;  ///< max |u| [V]
};
/// Samples between two checkpoints.
inline constexpr std::int64_t kCheckpointStride = 50;

/// Outcome of one closed-loop simulation. Metrics cover the samples simulated before a failure
/// (all N + 1 when it did not fail; zero when not even sample 0 was valid).
struct SimResult {
  double max_error_m = 0.0;                 ///< max_k |e_k| [m]
  double rms_error_m = 0.0;                 ///< sqrt(mean_k e_k^2) [m] (paper eq. 23)
  double rms_u_V = 0.0;                     ///< sqrt(mean_k u_k^2) [V]
  double max_abs_u_V = 0.0;                 ///< max_k |u_k| [V]
  double max_flow_chamber1_m3s = 0.0;       ///< max_k |Q1(t_k)| [m^3/s]
  double max_flow_chamber2_m3s = 0.0;       ///< max_k |Q2(t_k)| [m^3/s]
  double p1_min_Pa = 0.0, p1_max_Pa = 0.0;  ///< chamber-1 pressure range over the samples [Pa]
  double p2_min_Pa = 0.0, p2_max_Pa = 0.0;  ///< chamber-2 pressure range over the samples [Pa]

  bool failed = false;                   ///< diverged, left the physical range, or invalid settings
  bool diverged = false;                 ///< failed because the state left the physical range or became
                                         ///< non-finite (data: the stability constraint ranks it), not
                                         ///< because of invalid settings
  std::string failure_reason;            ///< empty unless failed
  std::optional<double> failure_time_s;  ///< time of the substep where the failure was detected [s]

  double sim_seconds = 0.0;           ///< wall time of the simulation itself, all runs [s]
  std::int64_t samples_planned = 0;   ///< N + 1
  std::int64_t samples_done = 0;      ///< samples that entered the metrics
  int substeps = 0;                   ///< substeps per controller period of the run kept
  double step_s = 0.0;                ///< its integration substep [s] (Ts / substeps)
  int runs = 0;                       ///< cycles integrated (1 + refinements)
  std::int64_t substeps_total = 0;    ///< substeps over all runs (the cost)
  std::int64_t stressed_periods = 0;  ///< periods of the first run whose error estimate exceeded tol
  double refinement_change = 0.0;     ///< largest relative change of a metric between the last two runs
                                      ///< that both completed (0 after one run); a third of it bounds the
                                      ///< error left for a convergence order of 2 or more
  double failure_time_change_s = 0.0;  ///< change of the failure time between the last two runs that both
                                       ///< diverged [s] (0 otherwise)
  /// True when max_substeps ended the refinement before the last two runs agreed (SimOptions, step 4):
  /// the verdict, the failure time or a metric may be off by more than the targets. Never set with
  /// error control off (tol = 0), where no accuracy is claimed.
  bool unresolved = false;
  /// Earliest failure time of any run of the refinement [s] (empty when none diverged): for an
  /// unresolved run, the time up to which survival is vouched for.
  std::optional<double> earliest_failure_s;
  /// Smallest distance of a chamber pressure to its bounds [0, 2 ps] over the substeps of the run kept
  /// [Pa], and of the position to [0, L] [m]; for a run that diverged, over its substeps before the 2 ms
  /// that precede the failing period (infinite when there were none).
  double margin_p_Pa = HUGE_VAL;
  double margin_y_m = HUGE_VAL;
  /// The running metrics at every kCheckpointStride-th sample (k = 49, 99, ...) of the run kept.
  std::vector<MetricCheckpoint> checkpoints;
  /// Consecutive refinements whose runs agreed (a diverging run is accepted after two: three runs
  /// with the same verdict, failure time and common part).
  int agreements = 0;
  /// Largest |z| of the loop's modes faster than 0.2 rad per period, linearized at the peak-speed
  /// samples of the first run (0: not computed, i.e. error control off or the run was checked anyway).
  double loop_mode_modulus = 0.0;

  // Settings used, copied for reporting.
  PlantParams plant;
  ControllerParams controller;
  Gains gains;
  SimOptions options;
  std::string trajectory_name;
  double duration_s = 0.0;  ///< trajectory duration T [s]

  SimSeries series;  ///< empty unless options.record_series
};

/// A reference trajectory sampled at the controller's instants t_k = k Ts, k = 0..N, N = T / Ts (rounded
/// to the nearest integer when within 1e-6 of one, else truncated). Problems that simulate the same
/// reference many times sample it once (the controller reads nothing else of it).
struct SampledReference {
  std::string name;                      ///< the trajectory's name
  double duration_s = 0.0;               ///< T [s]
  double Ts = 0.0;                       ///< sampling period [s]
  std::vector<traj::RefSample> samples;  ///< N + 1 samples (empty when T / Ts is not usable)
  std::string problem;                   ///< why the trajectory could not be sampled (empty when it could)
  std::int64_t k_fastest_up = -1;        ///< sample of the largest reference velocity
  std::int64_t k_fastest_down = -1;      ///< sample of the smallest (most negative) reference velocity
  /// What the sensors add at each sample (problems/servo/sensors.hpp); inactive by default. It lives
  /// here because, like the reference, it is an input of the loop per sample, fixed per problem instance.
  SensorErrors sensors;

  /// Draws the sensor errors of `params` for these samples (replacing any drawn before).
  void set_sensors(const SensorParams& params) { sensors = params.draw(samples.size()); }

  /// Samples `reference` at period Ts; never throws for bad numbers (see `problem`).
  static SampledReference of(const traj::Trajectory& reference, double Ts);
};

/// Simulates one cycle of `reference` in closed loop. Never throws for bad numbers: invalid settings, a
/// state that leaves y in [0, L] or a pressure in [0, 2 ps], or a non-finite state end the run early
/// with failed = true, a reason and the failure time.
SimResult simulate(const PlantParams& plant, const ControllerParams& controller, const Gains& gains,
                   const traj::Trajectory& reference, const SimOptions& options = {});
/// The same on a reference sampled beforehand (its Ts must be the controller's).
SimResult simulate(const PlantParams& plant, const ControllerParams& controller, const Gains& gains,
                   const SampledReference& reference, const SimOptions& options = {});

/// simulate() for many gain sets on one plant and reference, several at a time: one simulation per
/// lane of a SIMD pack (xsimd; simulate_batch_width() lanes: 2 with SSE2, the x86-64 baseline, 4 with
/// AVX2, 8 with AVX-512). Result i equals simulate(plant, controller, gains[i], reference, options)
/// bit for bit in every field except sim_seconds, which is the batch's wall time divided evenly.
/// Runs that need the error control's refinement are refined together, level by level. With
/// options.record_series the gain sets are simulated one at a time (the series are per simulation).
std::vector<SimResult> simulate_batch(const PlantParams& plant, const ControllerParams& controller,
                                      std::span<const Gains> gains, const SampledReference& reference,
                                      const SimOptions& options = {});
/// Simulations per SIMD pack in simulate_batch() (fixed when tunebench is compiled).
int simulate_batch_width();

/// Exact derivatives of the metrics with respect to the gains (Kp [1/s], Kd [N s/m], lambda [1/s]),
/// from forward-mode automatic differentiation (ceres::Jet) through the same simulation: plant,
/// controller, the Rosenbrock steps with their Jacobian, and the metrics. The substep count is the one
/// the double simulation chooses (on values only), so these are the derivatives of the sequence of
/// steps actually taken. What is returned at kinks: problems/servo/scalar_jet.hpp.
struct GainDerivatives {
  std::array<double, 3> rms_error_m{};  ///< d rms_error / d (Kp, Kd, lambda)
  std::array<double, 3> max_error_m{};  ///< d max_error (the sample where the max is attained)
  std::array<double, 3> rms_u_V{};
  std::array<double, 3> max_abs_u_V{};
  /// d e_k / d gains for every sample simulated (only when asked for): the Jacobian of the residuals.
  std::vector<std::array<double, 3>> e_m;
};

/// simulate() plus the derivatives. The result's values are those of simulate() with the same
/// arguments, bit for bit. With per_sample, d.e_m has one row per sample simulated.
SimResult simulate_with_derivatives(const PlantParams& plant, const ControllerParams& controller, const Gains& gains,
                                    const SampledReference& reference, const SimOptions& options, GainDerivatives& d,
                                    bool per_sample = false);

}  // namespace tb::servo
