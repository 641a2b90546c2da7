// servo::simulate_batch: many gain sets on one plant and reference, one per lane of a SIMD pack.
//
// Each gain set gets exactly the runs simulate() would give it: the first run of every gain set is
// taken kPackWidth at a time in the lanes of a pack; then the gain sets that need a check go through
// their refinement levels (each its own first refinement, then doubling), those due at the same
// substep count together, again a pack at a time, and each leaves the refinement when its own runs
// agree. The
// lanes of a pack never share a decision: failures, error estimates, metrics and the damping check
// are per lane. So result i equals simulate(plant, controller, gains[i], reference, options) in
// every field but the wall time, bit for bit (tests/servo/simd_test.cpp).

#include <algorithm>
#include <chrono>
#include <vector>

#include "problems/servo/lane_pool.hpp"
#include "problems/servo/scalar_simd.hpp"
#include "problems/servo/simulate_impl.hpp"

namespace tb::servo {
namespace {

constexpr int W = kPackWidth;

GainSet<Pack> pack_gains(std::span<const Gains> gains, const std::vector<std::size_t>& idx, std::size_t from) {
  alignas(64) double kp[W], kd[W], lam[W];
  for (int j = 0; j < W; ++j) {
    // Lanes past the end repeat the last gain set; their results are dropped.
    const Gains& g = gains[idx[std::min(from + static_cast<std::size_t>(j), idx.size() - 1)]];
    kp[j] = g.Kp_1s;
    kd[j] = g.Kd_Nsm;
    lam[j] = g.lambda_1s;
  }
  return {Pack::load_aligned(kp), Pack::load_aligned(kd), Pack::load_aligned(lam)};
}

}  // namespace

int simulate_batch_width() { return W; }

std::vector<SimResult> simulate_batch(const PlantParams& plant, const ControllerParams& ctrl,
                                      std::span<const Gains> gains, const SampledReference& reference,
                                      const SimOptions& options) {
  if (LanePool* pool = LanePool::current()) return pool->simulate(plant, ctrl, gains, reference, options);
  std::vector<SimResult> out(gains.size());
  if (options.record_series) {
    // The per-sample series are kept for one simulation at a time.
    for (std::size_t i = 0; i < gains.size(); ++i) out[i] = simulate(plant, ctrl, gains[i], reference, options);
    return out;
  }
  std::vector<detail::RunPlan> plans(gains.size());
  std::vector<std::size_t> valid;
  for (std::size_t i = 0; i < gains.size(); ++i) {
    plans[i] = detail::plan_run(plant, ctrl, gains[i], reference, options, out[i]);
    if (plans[i].ok) valid.push_back(i);
  }
  if (valid.empty()) return out;
  // Every valid plan is the same (it depends on the plant, controller, reference and options only).
  const detail::RunPlan& plan = plans[valid.front()];
  const detail::Capture peaks = detail::peak_speed_samples(reference);

  // Runs the gain sets idx at m substeps, a pack at a time, into res[i] (starting from the copy
  // `from[i]` of each result) with their statistics; returns the wall time per gain set.
  auto run_packs = [&](const std::vector<std::size_t>& idx, const detail::LoopSettings& ls, std::vector<SimResult>& res,
                       std::vector<detail::LoopStats>& stats, std::vector<detail::Capture>* captures) {
    detail::LoopMetrics<Pack> lm;
    for (std::size_t from = 0; from < idx.size(); from += W) {
      SimResult lane_res[W];
      detail::LoopStats lane_stats[W];
      detail::Capture lane_cap[W];
      for (int j = 0; j < W; ++j) {
        lane_res[j] = res[idx[std::min(from + j, idx.size() - 1)]];
        lane_cap[j] = peaks;
      }
      detail::run_lanes<Pack>(plant, ctrl, pack_gains(gains, idx, from), reference, ls, false, lane_res, lane_stats, lm,
                              nullptr, captures ? lane_cap : nullptr);
      for (int j = 0; j < W && from + j < idx.size(); ++j) {
        const std::size_t i = idx[from + j];
        res[i] = std::move(lane_res[j]);
        stats[i] = lane_stats[j];
        if (captures) (*captures)[i] = lane_cap[j];
      }
    }
  };

  const auto wall0 = std::chrono::steady_clock::now();
  std::vector<detail::LoopStats> stats(gains.size());
  std::vector<detail::Capture> captures(gains.size());
  run_packs(valid, plan.ls, out, stats, &captures);

  // The refinement: each gain set has its own next substep count (its first refinement from its first
  // run, then doubling); the sets due at the lowest count run together, a pack at a time.
  std::vector<std::size_t> pending;
  std::vector<int> next_m(gains.size(), 0);
  for (std::size_t i : valid) {
    if (detail::needs_check(plant, ctrl, gains[i], reference, plan, stats[i], captures[i], out[i])) {
      out[i].unresolved = true;
      if (plan.ls.m < plan.m_max) {
        pending.push_back(i);
        next_m[i] = detail::first_refinement(plan, stats[i]);
      }
    }
  }
  std::vector<SimResult> prev(gains.size()), next(gains.size());
  for (std::size_t i : pending) prev[i] = out[i];
  detail::LoopSettings ls = plan.ls;
  ls.tol = 0.0;
  while (!pending.empty()) {
    ls.m = next_m[pending.front()];
    for (std::size_t i : pending) ls.m = std::min(ls.m, next_m[i]);
    std::vector<std::size_t> due, still;
    for (std::size_t i : pending) (next_m[i] == ls.m ? due : still).push_back(i);
    for (std::size_t i : due) next[i] = out[i];
    run_packs(due, ls, next, stats, nullptr);
    for (std::size_t i : due) {
      if (!detail::accept_refinement(options, plan.m_max, out[i], prev[i], std::move(next[i]), stats[i]) &&
          ls.m < plan.m_max) {
        next_m[i] = std::min(2 * ls.m, plan.m_max);
        still.push_back(i);
      }
    }
    std::sort(still.begin(), still.end());
    pending = std::move(still);
  }
  // Wall time: the whole batch's, shared evenly (lanes run together and cannot be timed apart).
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  for (std::size_t i : valid) out[i].sim_seconds = wall / static_cast<double>(valid.size());
  return out;
}

}  // namespace tb::servo
