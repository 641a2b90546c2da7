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

/// A first run whose margin to a failure bound is below this fraction of the bound's range (2 ps for
/// the pressures, L for the position) is checked against finer runs, as a run that may have crossed it.
inline constexpr double kCheckMarginFraction = 0.05;
/// A diverging run's failure time is accepted from this many substeps per period on (a substep of
/// 62.5 us at Ts = 1 ms), and only when three successive runs agree.
inline constexpr int kMinFailureSubsteps = 16;
/// A diverging run is never feasible: its refinement stops at this many substeps per period (or
/// max_substeps when lower), and it is unresolved when its failure time is not settled by then.
inline constexpr int kMaxFailureSubsteps = 512;

/// What one simulation will do, after its settings were validated.
struct RunPlan {
  bool ok = false;           ///< false: the settings are invalid and res holds the failure
  LoopSettings ls;           ///< first run (m = m_min, tol > 0 when error-controlled)
  int m_max = 1;             ///< most substeps the refinement may reach
  double min_damping = 0.0;  ///< > 0: check lightly damped loops (SimOptions::min_damping)
};

/// Validates the settings and fills the run-independent fields of res (settings, sample count);
/// on invalid settings res is the failed result ("invalid settings: ...") and ok = false.
RunPlan plan_run(const PlantParams& plant, const ControllerParams& ctrl, const Gains& gains,
                 const SampledReference& reference, const SimOptions& options, SimResult& res);

struct Capture;

/// Whether a first run (res, with its statistics and captured states) must be checked against finer
/// ones: its error estimate exceeded tol, it diverged, or the loop is lightly damped at the captured
/// states (sets res.loop_mode_modulus). Also sets res.runs = 1 and the first run's work counts.
bool needs_check(const PlantParams& plant, const ControllerParams& ctrl, const Gains& gains,
                 const SampledReference& reference, const RunPlan& plan, const LoopStats& first, const Capture& capture,
                 SimResult& res);

/// The substeps of the first refinement after a first run that needs a check: one level below the
/// power-of-two multiple of m0 at or under m0 est^(1/q) (q the order of the scheme's error estimate,
/// est its largest norm in the first run: the count that would bring every substep's estimate to
/// tol; the metrics usually meet rtol there or one level up), and at least 2 m0; at most m_max.
int first_refinement(const RunPlan& plan, const LoopStats& first);

/// Takes `next` (a run with more substeps of the last, and its statistics) as the newest
/// refinement of res, against `prev` (the run before it). Returns true when the refinement ends: the
/// runs agree (SimOptions, step 3), or their change is too large to vanish before m_max substeps
/// (res stays unresolved). Else prev becomes the new run, and res is marked unresolved until a later
/// refinement agrees.
bool accept_refinement(const SimOptions& options, int m_max, SimResult& res, SimResult& prev, SimResult&& next,
                       const LoopStats& st);

/// The refinement of SimOptions (runs with 2m, 4m, ... substeps after a first run that needs a check:
/// its error estimate exceeded tol, it diverged, or the loop is lightly damped at the captured states);
/// res holds the first run on entry and the run kept on exit.
void refine(const PlantParams& plant, const ControllerParams& ctrl, const Gains& gains,
            const SampledReference& reference, const SimOptions& options, const RunPlan& plan, const LoopStats& first,
            const Capture& capture, SimResult& res);

/// States kept from a run at chosen samples (for the damping check of the error control).
struct Capture {
  std::int64_t k[2] = {-1, -1};   ///< sample indices (-1: none)
  X<double> x[2]{};               ///< state at t_k
  double v_prev[2] = {0.0, 0.0};  ///< velocity at t_{k-1} [m/s]
  bool got[2] = {false, false};
};

/// The samples of largest and smallest reference velocity (where the loop moves fastest each way).
Capture peak_speed_samples(const SampledReference& reference);

/// One cycle with m substeps per period in every lane of T: res[j], stats[j] and (if given) capture[j]
/// (width_of<T> entries each) receive lane j's metrics, failure and work. The per-sample outputs (the
/// series when `record`, e_k) exist for one lane only (width_of<T> == 1).
template <class T>
void run_lanes(const PlantParams& plant, const ControllerParams& ctrl, const GainSet<T>& gains,
               const SampledReference& reference, const LoopSettings& ls, bool record, SimResult* res, LoopStats* stats,
               LoopMetrics<T>& lm, std::vector<T>* e_k = nullptr, Capture* capture = nullptr) {
  using Tr = ScalarTraits<T>;
  using L = LanesOf<T>;
  using M = MaskOf<T>;
  constexpr int W = width_of<T>;
  static_assert(W >= 1);
  const Kernel kern(plant);
  SimSeries* ser = W == 1 ? &res[0].series : nullptr;
  std::vector<double>* const columns[] = {&res[0].series.t_s,    &res[0].series.y_d_m, &res[0].series.y_m,
                                          &res[0].series.e_m,    &res[0].series.v_ms,  &res[0].series.u_V,
                                          &res[0].series.p1_Pa,  &res[0].series.p2_Pa, &res[0].series.xv_V,
                                          &res[0].series.q1_m3s, &res[0].series.q2_m3s};
  for (auto* v : columns) v->clear();
  if (record && ser) {
    for (auto* v : columns) v->reserve(static_cast<std::size_t>(ls.N + 1));
  } else {
    record = false;
  }
  if (W > 1) e_k = nullptr;

  const double inf = std::numeric_limits<double>::infinity();
  L max_q1(0.0), max_q2(0.0), p1_lo(inf), p1_hi(-inf), p2_lo(inf), p2_hi(-inf);
  if (e_k) e_k->clear();
  L v_last(0.0);
  for (int j = 0; j < W; ++j) {
    res[j].checkpoints.clear();
    res[j].checkpoints.reserve(static_cast<std::size_t>(ls.N / kCheckpointStride + 1));
  }
  auto sink = [&](std::int64_t k, double t, const traj::RefSample& ref, const X<T>& xk, const BasicControlOutput<T>& co,
                  const Aux<T>& a0, const M& alive) {
    if ((k + 1) % kCheckpointStride == 0) {
      using LT = ScalarTraits<L>;
      const L sse = lanes_of(lm.sse), ssu = lanes_of(lm.ssu), me = lanes_of(lm.max_abs_e), mu = lanes_of(lm.max_abs_u);
      for (int j = 0; j < W; ++j) {
        if (!Tr::lane_mask(alive, j)) continue;
        res[j].checkpoints.push_back({k, LT::lane(sse, j), LT::lane(ssu, j), LT::lane(me, j), LT::lane(mu, j)});
      }
    }
    max_q1 = select(alive, max_of(max_q1, abs_of(lanes_of(a0.q1))), max_q1);
    max_q2 = select(alive, max_of(max_q2, abs_of(lanes_of(a0.q2))), max_q2);
    const L p1 = lanes_of(xk.p1), p2 = lanes_of(xk.p2);
    p1_lo = select(alive, min_of(p1_lo, p1), p1_lo);
    p1_hi = select(alive, max_of(p1_hi, p1), p1_hi);
    p2_lo = select(alive, min_of(p2_lo, p2), p2_lo);
    p2_hi = select(alive, max_of(p2_hi, p2), p2_hi);
    if (e_k) e_k->push_back(co.e_m);
    if (capture) {
      for (int i = 0; i < 2; ++i) {
        if (capture[0].k[i] != k) continue;
        for (int j = 0; j < W; ++j) {
          if (!Tr::lane_mask(alive, j)) continue;
          capture[j].x[i] = lane_state(xk, j);
          capture[j].v_prev[i] = k == 0 ? Tr::lane(xk.v, j) : ScalarTraits<L>::lane(v_last, j);
          capture[j].got[i] = true;
        }
      }
      v_last = lanes_of(xk.v);
    }
    if (record) {
      ser->t_s.push_back(t);
      ser->y_d_m.push_back(ref.q_m);
      ser->y_m.push_back(Tr::lane(xk.y, 0));
      ser->e_m.push_back(Tr::lane(co.e_m, 0));
      ser->v_ms.push_back(Tr::lane(xk.v, 0));
      ser->u_V.push_back(Tr::lane(co.u_V, 0));
      ser->p1_Pa.push_back(Tr::lane(xk.p1, 0));
      ser->p2_Pa.push_back(Tr::lane(xk.p2, 0));
      ser->xv_V.push_back(Tr::lane(xk.xv, 0));
      ser->q1_m3s.push_back(Tr::lane(a0.q1, 0));
      ser->q2_m3s.push_back(Tr::lane(a0.q2, 0));
    }
  };

  const PlantState s0 = initial_state(plant, reference.samples.front().q_m);
  const X<T> x0{T(s0.y_m), T(s0.v_ms), T(s0.p1_Pa), T(s0.p2_Pa), T(s0.xv_V)};
  lm = LoopMetrics<T>{};
  LoopFailure fail[W];
  for (int j = 0; j < W; ++j) stats[j] = LoopStats{};
  run_closed_loop<T>(kern, ctrl, gains, reference.samples, ls, x0, lm, stats, fail, sink);

  using LT = ScalarTraits<L>;
  for (int j = 0; j < W; ++j) {
    SimResult& r = res[j];
    const LoopFailure& f = fail[j];
    r.failed = f.failed;
    r.diverged = f.failed;
    r.failure_reason = f.reason;
    r.failure_time_s.reset();
    if (f.failed) r.failure_time_s = f.time_s;
    r.samples_done = lm.samples[j];
    r.margin_p_Pa = stats[j].margin_p_Pa;
    r.margin_y_m = stats[j].margin_y_m;
    r.substeps = ls.m;
    r.step_s = ls.Ts / ls.m;
    const double n = static_cast<double>(std::max<std::int64_t>(lm.samples[j], 1));
    const bool any = lm.samples[j] > 0;
    r.max_error_m = any ? Tr::lane(lm.max_abs_e, j) : 0.0;
    r.rms_error_m = any ? std::sqrt(Tr::lane(lm.sse, j) / n) : 0.0;
    r.rms_u_V = any ? std::sqrt(Tr::lane(lm.ssu, j) / n) : 0.0;
    r.max_abs_u_V = any ? Tr::lane(lm.max_abs_u, j) : 0.0;
    r.max_flow_chamber1_m3s = any ? LT::lane(max_q1, j) : 0.0;
    r.max_flow_chamber2_m3s = any ? LT::lane(max_q2, j) : 0.0;
    r.p1_min_Pa = any ? LT::lane(p1_lo, j) : 0.0;
    r.p1_max_Pa = any ? LT::lane(p1_hi, j) : 0.0;
    r.p2_min_Pa = any ? LT::lane(p2_lo, j) : 0.0;
    r.p2_max_Pa = any ? LT::lane(p2_hi, j) : 0.0;
  }
}

/// One cycle of one simulation (a double or a Jet) into res; returns its statistics.
template <class T>
LoopStats run_once(const PlantParams& plant, const ControllerParams& ctrl, const GainSet<T>& gains,
                   const SampledReference& reference, const LoopSettings& ls, bool record, SimResult& res,
                   LoopMetrics<T>& lm, std::vector<T>* e_k = nullptr, Capture* capture = nullptr) {
  static_assert(width_of<T> == 1);
  LoopStats stats;
  run_lanes<T>(plant, ctrl, gains, reference, ls, record, &res, &stats, lm, e_k, capture);
  return stats;
}

}  // namespace tb::servo::detail
