#pragma once
// Internal: the pieces servo::simulate() is made of, shared with the derivative path
// (simulate_derivatives.cpp): the validated plan of a run and one run in any scalar type.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "problems/servo/closed_loop.hpp"
#include "problems/servo/simulate.hpp"

namespace tb::servo::detail {

/// What one simulation will do, after its settings were validated.
struct RunPlan {
  bool ok = false;        ///< false: the settings are invalid and res holds the failure
  LoopSettings ls;        ///< first run (m = m_min, tol > 0 when error-controlled)
  int m_max = 1;          ///< most substeps the refinement may reach
  double min_damping = 0.0;  ///< > 0: check lightly damped loops (SimOptions::min_damping)
};

/// Validates the settings and fills the run-independent fields of res (settings, sample count);
/// on invalid settings res is the failed result ("invalid settings: ...") and ok = false.
RunPlan plan_run(const PlantParams& plant, const ControllerParams& ctrl, const Gains& gains,
                 const SampledReference& reference, const SimOptions& options, SimResult& res);

struct Capture;

/// The refinement of SimOptions (runs with 2m, 4m, ... substeps after a first run that needs a check:
/// its error estimate exceeded tol, it diverged, or the loop is lightly damped at the captured states);
/// res holds the first run on entry and the run kept on exit.
void refine(const PlantParams& plant, const ControllerParams& ctrl, const Gains& gains,
            const SampledReference& reference, const SimOptions& options, const RunPlan& plan,
            const LoopStats& first, const Capture& capture, SimResult& res);

/// States kept from a run at chosen samples (for the damping check of the error control).
struct Capture {
  std::int64_t k[2] = {-1, -1};  ///< sample indices (-1: none)
  X<double> x[2]{};              ///< state at t_k
  double v_prev[2] = {0.0, 0.0}; ///< velocity at t_{k-1} [m/s]
  bool got[2] = {false, false};
};

/// The samples of largest and smallest reference velocity (where the loop moves fastest each way).
Capture peak_speed_samples(const SampledReference& reference);

// One cycle with m substeps per period into res (metrics, series, failure); returns its statistics.
template <class T>
LoopStats run_once(const PlantParams& plant, const ControllerParams& ctrl, const GainSet<T>& gains,
                   const SampledReference& reference, const LoopSettings& ls, bool record, SimResult& res,
                   LoopMetrics<T>& lm, std::vector<T>* e_k = nullptr, Capture* capture = nullptr) {
  const Kernel kern(plant);
  auto& ser = res.series;
  std::vector<double>* const columns[] = {&ser.t_s,   &ser.y_d_m, &ser.y_m,  &ser.e_m,    &ser.v_ms,  &ser.u_V,
                                          &ser.p1_Pa, &ser.p2_Pa, &ser.xv_V, &ser.q1_m3s, &ser.q2_m3s};
  for (auto* v : columns) v->clear();
  if (record) {
    for (auto* v : columns) v->reserve(static_cast<std::size_t>(ls.N + 1));
  }

  double max_q1 = 0.0, max_q2 = 0.0;
  double p1_lo = std::numeric_limits<double>::infinity(), p1_hi = -p1_lo, p2_lo = p1_lo, p2_hi = -p1_lo;
  if (e_k) e_k->clear();
  double v_last = 0.0;
  auto sink = [&](std::int64_t k, double t, const traj::RefSample& ref, const X<T>& xk, const BasicControlOutput<T>& co,
                  const Aux<T>& a0) {
    max_q1 = std::max(max_q1, std::fabs(value_of(a0.q1)));
    max_q2 = std::max(max_q2, std::fabs(value_of(a0.q2)));
    p1_lo = std::min(p1_lo, value_of(xk.p1));
    p1_hi = std::max(p1_hi, value_of(xk.p1));
    p2_lo = std::min(p2_lo, value_of(xk.p2));
    p2_hi = std::max(p2_hi, value_of(xk.p2));
    if (e_k) e_k->push_back(co.e_m);
    if (capture) {
      for (int i = 0; i < 2; ++i) {
        if (capture->k[i] == k) {
          capture->x[i] = {value_of(xk.y), value_of(xk.v), value_of(xk.p1), value_of(xk.p2), value_of(xk.xv)};
          capture->v_prev[i] = k == 0 ? value_of(xk.v) : v_last;
          capture->got[i] = true;
        }
      }
      v_last = value_of(xk.v);
    }
    if (record) {
      ser.t_s.push_back(t);
      ser.y_d_m.push_back(ref.q_m);
      ser.y_m.push_back(value_of(xk.y));
      ser.e_m.push_back(value_of(co.e_m));
      ser.v_ms.push_back(value_of(xk.v));
      ser.u_V.push_back(value_of(co.u_V));
      ser.p1_Pa.push_back(value_of(xk.p1));
      ser.p2_Pa.push_back(value_of(xk.p2));
      ser.xv_V.push_back(value_of(xk.xv));
      ser.q1_m3s.push_back(value_of(a0.q1));
      ser.q2_m3s.push_back(value_of(a0.q2));
    }
  };

  const PlantState s0 = initial_state(plant, reference.samples.front().q_m);
  const X<T> x0{T(s0.y_m), T(s0.v_ms), T(s0.p1_Pa), T(s0.p2_Pa), T(s0.xv_V)};
  lm = LoopMetrics<T>{};
  LoopStats stats;
  const LoopFailure f = run_closed_loop<T>(kern, ctrl, gains, reference.samples, ls, x0, lm, stats, sink);

  res.failed = f.failed;
  res.diverged = f.failed;
  res.failure_reason = f.reason;
  res.failure_time_s.reset();
  if (f.failed) res.failure_time_s = f.time_s;
  res.samples_done = lm.samples;
  res.substeps = ls.m;
  res.step_s = ls.Ts / ls.m;
  const double n = static_cast<double>(std::max<std::int64_t>(lm.samples, 1));
  const bool any = lm.samples > 0;
  res.max_error_m = any ? value_of(lm.max_abs_e) : 0.0;
  res.rms_error_m = any ? std::sqrt(value_of(lm.sse) / n) : 0.0;
  res.rms_u_V = any ? std::sqrt(value_of(lm.ssu) / n) : 0.0;
  res.max_abs_u_V = any ? value_of(lm.max_abs_u) : 0.0;
  res.max_flow_chamber1_m3s = any ? max_q1 : 0.0;
  res.max_flow_chamber2_m3s = any ? max_q2 : 0.0;
  res.p1_min_Pa = any ? p1_lo : 0.0;
  res.p1_max_Pa = any ? p1_hi : 0.0;
  res.p2_min_Pa = any ? p2_lo : 0.0;
  res.p2_max_Pa = any ? p2_hi : 0.0;
  return stats;
}

}  // namespace tb::servo::detail
