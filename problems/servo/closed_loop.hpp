#pragma once
// Internal: one cycle of the closed loop (plant + digital cascade controller), as a template on the
// scalar type (problems/servo/scalar.hpp), with error-controlled integration between samples. The
// public entry point is servo::simulate() (simulate.hpp); the stage-2 derivatives instantiate the
// same loop for ceres::Jet.
//
// Between samples t_k and t_{k+1} the command u_k is held, so each controller period is integrated
// afresh (u jumps at samples; no step crosses a sample), here with m equal substeps in every period.
// With tol > 0 the Rosenbrock error estimate of every substep is measured in the norm of error_norm()
// (scaled by tol) and the periods where it exceeds 1 are counted: the caller (servo::simulate) uses
// that count to decide whether the run must be checked against a finer one. Decisions use the value
// part only (the Lanes type), so a Jet's derivative is that of the fixed sequence of steps actually
// taken. After every substep the state is checked (finite; y in [0, L]; p1, p2 in [0, 2 ps]); the
// first failure ends the run, with that substep's time. For a SIMD pack every lane is its own run:
// failures, error estimates and metrics are kept per lane, and a lane that failed is masked out.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "problems/servo/controller.hpp"
#include "problems/servo/plant_kernel.hpp"
#include "problems/servo/sensors.hpp"
#include "problems/trajectory/trajectory.hpp"

namespace tb::servo::detail {

/// Absolute error scales of the error norm, per state component, multiplied by tol: the estimate of
/// every substep must satisfy |err_j| <= tol * scale_j. They are the sizes at which an error starts
/// to matter for the metrics (tracking error of order 1e-4 m and its rates), not the sizes of the
/// states themselves (the position is about 0.1 m, the pressures a few MPa): see docs/servo-model.md.
struct ErrorScales {
  double y_m = 1e-4;   ///< position [m]
  double v_ms = 1e-2;  ///< velocity [m/s]
  double p_Pa = 1e6;   ///< chamber pressures [Pa]
  double xv_V = 1.0;   ///< valve opening [V]
};

struct LoopSettings {
  StepScheme scheme = StepScheme::ros4;
  double Ts = 1e-3;    ///< controller period [s]
  std::int64_t N = 0;  ///< last sample index (samples k = 0..N)
  int m = 1;           ///< substeps per period
  double tol = 0.0;    ///< > 0: measure the error estimate of every substep against it
  ErrorScales scales;
  /// Sensor errors per sample (N + 1 entries per non-empty series), or nullptr: the controller reads the
  /// exact state (problems/servo/sensors.hpp).
  const SensorErrors* sensors = nullptr;
};

/// Time before a failure that the failure margins leave out [s]: the descent into the failing
/// oscillation trough (docs/servo-model.md, section 4, "Verdicts").
inline constexpr double kFailureWindow_s = 2e-3;

/// Work statistics of one run, and how close it came to the failure bounds.
struct LoopStats {
  std::int64_t periods = 0;           ///< periods integrated
  std::int64_t substeps = 0;          ///< substeps taken
  std::int64_t stressed_periods = 0;  ///< periods with an error estimate above tol (tol > 0 only)
  double max_estimate = 0.0;          ///< largest error-estimate norm of a substep (1 = tol)
  /// Smallest distance of a chamber pressure to [0, 2 ps] over every substep [Pa], and of the position
  /// to [0, L] [m]; for a run that failed, over the substeps before the kFailureWindow_s that precede
  /// the failing period (infinite when there were none).
  double margin_p_Pa = HUGE_VAL;
  double margin_y_m = HUGE_VAL;
};

/// What ended a run early.
struct LoopFailure {
  bool failed = false;
  std::string reason;
  double time_s = 0.0;      ///< time of the substep (or sample) where the failure was detected
  std::int64_t sample = 0;  ///< the period's sample index k
};

/// Metrics accumulated over the samples simulated (docs/servo-model.md, section 3), per lane.
template <class T>
struct LoopMetrics {
  // T(0.0), not T{0.0}: braces would pick an xsimd batch's initializer-list constructor (lane 0 only).
  T max_abs_e = T(0.0);                    ///< max_k |e_k| [m]
  T sse = T(0.0);                          ///< sum_k e_k^2 [m^2]
  T ssu = T(0.0);                          ///< sum_k u_k^2 [V^2]
  T max_abs_u = T(0.0);                    ///< max_k |u_k| [V]
  std::int64_t samples[width_of<T>] = {};  ///< samples that entered the metrics, per lane
};

/// The state of one lane as doubles (for messages and the damping check).
template <class T>
inline X<double> lane_state(const X<T>& x, int j) {
  using Tr = ScalarTraits<T>;
  return {Tr::lane(x.y, j), Tr::lane(x.v, j), Tr::lane(x.p1, j), Tr::lane(x.p2, j), Tr::lane(x.xv, j)};
}

/// Lanes whose state passes the range check: finite, y in [0, L], p1 and p2 in [0, pmax].
template <class T>
inline MaskOf<T> state_ok(const X<T>& x, double L, double pmax) {
  using Tr = ScalarTraits<T>;
  const LanesOf<T> y = lanes_of(x.y), p1 = lanes_of(x.p1), p2 = lanes_of(x.p2);
  // The range tests also reject NaN in y, p1, p2.
  return (y >= 0.0) && (y <= L) && (p1 >= 0.0) && (p1 <= pmax) && (p2 >= 0.0) && (p2 <= pmax) &&
         Tr::finite(lanes_of(x.v)) && Tr::finite(lanes_of(x.xv));
}

/// Which check a state that failed state_ok() failed ("non-finite", "y", "p1", "p2"), or nullptr.
inline const char* first_bad_component(const X<double>& x, double L, double pmax) {
  if (!(std::isfinite(x.y) && std::isfinite(x.v) && std::isfinite(x.p1) && std::isfinite(x.p2) &&
        std::isfinite(x.xv))) {
    return "non-finite";
  }
  if (!(x.y >= 0.0 && x.y <= L)) return "y";
  if (!(x.p1 >= 0.0 && x.p1 <= pmax)) return "p1";
  if (!(x.p2 >= 0.0 && x.p2 <= pmax)) return "p2";
  return nullptr;
}

/// The failure message for a state that failed the range check.
inline std::string describe_failure(const X<double>& x, const char* bad, double L, double pmax) {
  char buf[256];
  const std::string what(bad);
  if (what == "y") {
    std::snprintf(buf, sizeof buf, "position y = %.6g m left the stroke [0, L = %.6g m]", x.y, L);
  } else if (what == "p1" || what == "p2") {
    std::snprintf(buf, sizeof buf, "pressure %s = %.6g Pa left [0, 2 ps = %.6g Pa]", bad, what == "p1" ? x.p1 : x.p2,
                  pmax);
  } else {
    std::snprintf(buf, sizeof buf,
                  "non-finite plant state (y = %.6g m, v = %.6g m/s, p1 = %.6g Pa, p2 = %.6g Pa, xv = %.6g V)", x.y,
                  x.v, x.p1, x.p2, x.xv);
  }
  return buf;
}

/// Where a lane failed inside a period.
struct PeriodFailure {
  int substep = -1;  ///< 0-based substep whose state failed the range check
  std::string reason;
};

/// Integrates the periods of one run with m equal substeps each.
class PeriodIntegrator {
 public:
  PeriodIntegrator(const Kernel& k, const LoopSettings& s) : k_(k), s_(s), stepper_(k, s.scheme, s.Ts / s.m) {
    if (s.tol > 0.0) {
      w_[0] = 1.0 / (s.tol * s.scales.y_m);
      w_[1] = 1.0 / (s.tol * s.scales.v_ms);
      w_[2] = w_[3] = 1.0 / (s.tol * s.scales.p_Pa);
      w_[4] = 1.0 / (s.tol * s.scales.xv_V);
    }
  }

  /// Integrates x over one period with the valve target held, in the lanes `alive`. a0 receives the
  /// auxiliaries of f at the start. Returns the lanes whose state failed the range check after some
  /// substep (pf[j] says which and why); a lane's error estimates count up to its failing substep, as
  /// if it ran alone, and stats[j] counts the lane's own work.
  /// margin_p and margin_y receive each lane's smallest distance to the pressure and position bounds
  /// over the period's substeps before its failure (+inf where there were none).
  template <class T>
  MaskOf<T> period(X<T>& x, const T& s, Aux<T>& a0, const MaskOf<T>& alive, LoopStats* stats, PeriodFailure* pf,
                   LanesOf<T>& margin_p, LanesOf<T>& margin_y) const {
    using Tr = ScalarTraits<T>;
    using L = LanesOf<T>;
    using M = MaskOf<T>;
    constexpr int W = width_of<T>;
    const bool estimate = s_.tol > 0.0;
    const double* w = estimate ? w_ : nullptr;
    const double pmax = 2.0 * k_.ps;
    Aux<T> tmp;
    L emax(0.0);
    M failed(false);
    margin_p = L(HUGE_VAL);
    margin_y = L(HUGE_VAL);
    for (int i = 0; i < s_.m; ++i) {
      const L e = stepper_.step(x, s, i == 0 ? a0 : tmp, w);
      const M live = alive && !failed;
      if (estimate) emax = select(live, max_of(emax, e), emax);
      const M newly = live && !state_ok(x, k_.L, pmax);
      {
        const L y = lanes_of(x.y), p1 = lanes_of(x.p1), p2 = lanes_of(x.p2);
        const L dp = min_of(min_of(p1, L(pmax - p1)), min_of(p2, L(pmax - p2)));
        const L dy = min_of(y, L(k_.L - y));
        const M keep = live && !newly;
        margin_p = select(keep, min_of(margin_p, dp), margin_p);
        margin_y = select(keep, min_of(margin_y, dy), margin_y);
      }
      if (Tr::any(newly)) {
        for (int j = 0; j < W; ++j) {
          if (!Tr::lane_mask(newly, j)) continue;
          const X<double> xj = lane_state(x, j);
          pf[j].substep = i;
          pf[j].reason = describe_failure(xj, first_bad_component(xj, k_.L, pmax), k_.L, pmax);
        }
        failed = failed || newly;
        if (!Tr::any(alive && !failed)) break;
      }
    }
    for (int j = 0; j < W; ++j) {
      if (!Tr::lane_mask(alive, j)) continue;
      LoopStats& st = stats[j];
      ++st.periods;
      st.substeps += Tr::lane_mask(failed, j) ? pf[j].substep + 1 : s_.m;
      if (estimate) {
        const double ej = ScalarTraits<L>::lane(emax, j);
        if (ej > 1.0) ++st.stressed_periods;
        st.max_estimate = std::max(st.max_estimate, ej);
      }
    }
    return failed;
  }

  double step_s() const { return s_.Ts / s_.m; }

 private:
  const Kernel& k_;
  const LoopSettings& s_;
  Stepper stepper_;
  double w_[5] = {0.0, 0.0, 0.0, 0.0, 0.0};  // 1 / (tol scale_j)
};

/// Runs one cycle in every lane of T; reference[k] is the reference at t_k (N + 1 samples).
/// `sink(k, t, ref, x_k, control_output, aux_k, lanes)` is called for every sample that enters the
/// metrics of the lanes `lanes` (x_k: the state at t_k, aux_k: the flows at t_k). A lane that fails
/// stops counting (its values go on being computed and are ignored); the run ends when every lane has
/// failed or the cycle is complete. fail[j] and stats[j] (width_of<T> entries) receive each lane's
/// failure, if any, and work.
template <class T, class Sink>
void run_closed_loop(const Kernel& kern, const ControllerParams& ctrl, const GainSet<T>& gains,
                     const std::vector<traj::RefSample>& reference, const LoopSettings& ls, const X<T>& x0,
                     LoopMetrics<T>& metrics, LoopStats* stats, LoopFailure* fail, Sink&& sink) {
  using Tr = ScalarTraits<T>;
  using M = MaskOf<T>;
  constexpr int W = width_of<T>;
  BasicCascadeController<T> controller(ctrl, gains);
  PeriodIntegrator integ(kern, ls);
  X<T> x = x0;
  const double pmax = 2.0 * kern.ps;
  M alive = state_ok(x, kern.L, pmax);
  // Per-period margins of the last periods (ring), and the minimum over the periods before them: a
  // failing lane's margins leave out its failing period and the kFailureWindow_s before it.
  using L = LanesOf<T>;
  const int window = 1 + static_cast<int>(std::ceil(kFailureWindow_s / ls.Ts - 1e-9));
  std::vector<L> ring_p(static_cast<std::size_t>(window), L(HUGE_VAL)), ring_y(ring_p);
  L settled_p(HUGE_VAL), settled_y(HUGE_VAL);
  for (int j = 0; j < W; ++j) {
    if (Tr::lane_mask(alive, j)) continue;
    const X<double> xj = lane_state(x, j);
    fail[j] = {true, "initial state: " + describe_failure(xj, first_bad_component(xj, kern.L, pmax), kern.L, pmax), 0.0,
               0};
  }
  if (!Tr::any(alive)) return;
  PeriodFailure pf[W];
  for (std::int64_t k = 0; k <= ls.N; ++k) {
    const double t = static_cast<double>(k) * ls.Ts;
    const traj::RefSample& ref = reference[static_cast<std::size_t>(k)];
    BasicControlOutput<T> co;
    if (ls.sensors) {
      // The controller reads the sensors; the metrics take the true tracking error.
      const SensorErrors& se = *ls.sensors;
      const auto ki = static_cast<std::size_t>(k);
      T y_meas = se.y_m.empty() ? x.y : T(x.y + se.y_m[ki]);
      if (se.quantum_m > 0.0) y_meas = Tr::quantize(y_meas, se.quantum_m);
      const T p1_meas = se.p1_Pa.empty() ? x.p1 : T(x.p1 + se.p1_Pa[ki]);
      const T p2_meas = se.p2_Pa.empty() ? x.p2 : T(x.p2 + se.p2_Pa[ki]);
      co = controller.update(y_meas, x.v, p1_meas, p2_meas, ref);
      co.e_m = x.y - ref.q_m;
    } else {
      co = controller.update(x.y, x.v, x.p1, x.p2, ref);
    }
    const M bad_u = alive && !Tr::finite(lanes_of(co.u_V));
    if (Tr::any(bad_u)) {
      char when[96];
      std::snprintf(when, sizeof when, " at t = %.6g s (sample %lld)", t, static_cast<long long>(k));
      for (int j = 0; j < W; ++j) {
        if (Tr::lane_mask(bad_u, j)) fail[j] = {true, std::string("controller output is not finite") + when, t, k};
      }
      alive = alive && !bad_u;
      if (!Tr::any(alive)) break;
    }
    // One lane runs only while it is alive (the loop ends at its failure): a constant mask lets the
    // compiler drop the lane selects of the plain simulation.
    const M on = W == 1 ? M(true) : alive;
    const T s = kern.sat(co.u_V);
    if (kern.ideal) x.xv = s;
    const X<T> xk = x;  // state at t_k (valve opening for the coming period)
    Aux<T> a0;
    M failed(false);
    if (k < ls.N) {
      L mp, my;
      failed = integ.period(x, s, a0, on, stats, pf, mp, my);
      const auto slot = static_cast<std::size_t>(k % window);
      settled_p = min_of(settled_p, ring_p[slot]);
      settled_y = min_of(settled_y, ring_y[slot]);
      ring_p[slot] = mp;
      ring_y[slot] = my;
    } else {
      X<T> d;
      kern.eval(x, s, d, a0);  // flows at the last sample
    }
    metrics.max_abs_e = select(on, max_of(metrics.max_abs_e, abs_of(co.e_m)), metrics.max_abs_e);
    metrics.sse = select(on, T(metrics.sse + co.e_m * co.e_m), metrics.sse);
    metrics.ssu = select(on, T(metrics.ssu + co.u_V * co.u_V), metrics.ssu);
    metrics.max_abs_u = select(on, max_of(metrics.max_abs_u, abs_of(co.u_V)), metrics.max_abs_u);
    for (int j = 0; j < W; ++j) metrics.samples[j] += Tr::lane_mask(on, j) ? 1 : 0;
    sink(k, t, ref, xk, co, a0, on);
    if (Tr::any(failed)) {
      for (int j = 0; j < W; ++j) {
        if (!Tr::lane_mask(failed, j)) continue;
        stats[j].margin_p_Pa = ScalarTraits<L>::lane(settled_p, j);
        stats[j].margin_y_m = ScalarTraits<L>::lane(settled_y, j);
        LoopFailure& fj = fail[j];
        fj.failed = true;
        fj.time_s = t + (pf[j].substep + 1) * integ.step_s();
        fj.sample = k;
        char when[96];
        std::snprintf(when, sizeof when, " at t = %.6g s (in the period after sample %lld)", fj.time_s,
                      static_cast<long long>(k));
        fj.reason = pf[j].reason + when;
      }
      alive = alive && !failed;
      if (!Tr::any(alive)) break;
    }
  }
  L all_p = settled_p, all_y = settled_y;
  for (std::size_t i = 0; i < ring_p.size(); ++i) {
    all_p = min_of(all_p, ring_p[i]);
    all_y = min_of(all_y, ring_y[i]);
  }
  for (int j = 0; j < W; ++j) {
    if (fail[j].failed) continue;
    stats[j].margin_p_Pa = ScalarTraits<L>::lane(all_p, j);
    stats[j].margin_y_m = ScalarTraits<L>::lane(all_y, j);
  }
}

}  // namespace tb::servo::detail
