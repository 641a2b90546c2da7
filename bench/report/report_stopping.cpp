#include "bench/report/report_stopping.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace tb::report {

bool stop_point_feasible(const StopRun& r) {
  if (!r.stop) return r.end_feasible;
  return r.end_feasible && r.stop->violation <= r.end_violation;
}

StopSummary summarize_stops(const std::vector<StopRun>& runs, double target, double delta) {
  if (runs.empty()) throw std::invalid_argument("summarize_stops: no runs");
  StopSummary s;
  s.runs = runs.size();
  std::vector<double> saved, e_stops, penalty, relative, effort;
  for (const auto& r : runs) {
    const double e_stop = r.stop ? r.stop->evaluations : r.end_evaluations;
    if (r.stop) ++s.fired;
    e_stops.push_back(e_stop);
    saved.push_back(r.end_evaluations > 0 ? 1.0 - e_stop / r.end_evaluations : 0.0);
    const bool end_ok = r.end_feasible && r.end_f.has_value();
    const bool stop_ok = stop_point_feasible(r) && r.end_f.has_value();
    const double f_stop = r.stop ? r.stop->f : (r.end_f ? *r.end_f : 0.0);
    if (end_ok && stop_ok) {
      const double d = f_stop - *r.end_f;
      penalty.push_back(d);
      if (*r.end_f != 0.0) relative.push_back(d / std::fabs(*r.end_f));
    }
    if (r.stop && end_ok && (!stop_ok || f_stop - *r.end_f > delta * std::fabs(f_stop))) ++s.premature;
    if (end_ok && *r.end_f <= target) ++s.success_without;
    if (stop_ok && f_stop <= target) {
      ++s.success_with;
      // Reached the target by the stop: the trace's first hit is at or before E_stop.
      if (r.hit_evaluation && *r.hit_evaluation > 0) effort.push_back((e_stop - *r.hit_evaluation) / *r.hit_evaluation);
    }
  }
  s.saved_mean = mean(saved);
  s.saved_median = median(saved);
  s.e_stop_median = median(e_stops);
  s.penalty_runs = penalty.size();
  const double nan = std::nan("");
  s.penalty_median = penalty.empty() ? nan : median(penalty);
  s.penalty_mean = penalty.empty() ? nan : mean(penalty);
  s.penalty_max = penalty.empty() ? nan : *std::max_element(penalty.begin(), penalty.end());
  s.penalty_relative_median = relative.empty() ? nan : median(relative);
  s.wilson_without = wilson_interval(s.success_without, s.runs);
  s.wilson_with = wilson_interval(s.success_with, s.runs);
  s.effort_runs = effort.size();
  if (!effort.empty()) s.additional_effort_mean = mean(effort);
  return s;
}

StopVerdict pool_stops(const std::vector<PairStops>& pairs, double delta) {
  StopVerdict v;
  std::vector<double> saved_fired, relative;
  double e_budget = 0.0, e_stop = 0.0;
  for (const PairStops& p : pairs) {
    if (p.runs.empty()) continue;
    ++v.pairs;
    const StopSummary s = summarize_stops(p.runs, p.target, delta);
    v.runs += s.runs;
    v.fired += s.fired;
    v.premature += s.premature;
    v.success_without += s.success_without;
    v.success_with += s.success_with;
    if (s.fired > 0) ++v.pairs_fired;
    if (s.success_with < s.success_without) {
      v.losses.push_back({p.problem, p.solver, s.success_without - s.success_with});
      v.successes_lost += v.losses.back().lost;
    }
    for (const StopRun& r : p.runs) {
      e_budget += r.end_evaluations;
      e_stop += r.stop ? r.stop->evaluations : r.end_evaluations;
      if (!r.stop) continue;
      saved_fired.push_back(r.end_evaluations > 0 ? 1.0 - r.stop->evaluations / r.end_evaluations : 0.0);
      const bool end_ok = r.end_feasible && r.end_f.has_value();
      if (end_ok && stop_point_feasible(r) && *r.end_f != 0.0) {
        relative.push_back((r.stop->f - *r.end_f) / std::fabs(*r.end_f));
      }
    }
  }
  if (v.pairs == 0) throw std::invalid_argument("pool_stops: no runs");
  const double nan = std::nan("");
  v.saved_mean_fired = saved_fired.empty() ? nan : mean(saved_fired);
  v.saved_share = e_budget > 0 ? 1.0 - e_stop / e_budget : 0.0;
  v.penalty_relative_median = relative.empty() ? nan : median(relative);
  v.penalty_relative_max = relative.empty() ? nan : *std::max_element(relative.begin(), relative.end());
  return v;
}

std::string verdict_sentence(const std::string& criterion, double threshold, const StopVerdict& v) {
  char head[512];
  std::snprintf(head, sizeof head, "The %s stop at %g ", criterion.c_str(), threshold);
  std::string s = head;
  if (v.fired == 0) {
    return s + "never fires in the " + std::to_string(v.runs) + " runs of " + std::to_string(v.pairs) +
           " solver x problem pairs that log generations: it saves nothing and costs nothing.";
  }
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "fires in %zu of %zu runs (%zu of %zu solver x problem pairs), saving %.0f %% of their evaluations "
                "on average (%.0f %% of all %zu runs' evaluations), with %zu premature stop%s; success at the "
                "problems' hardest targets: %zu of %zu runs without the stop, %zu with it",
                v.fired, v.runs, v.pairs_fired, v.pairs, 100.0 * v.saved_mean_fired, 100.0 * v.saved_share, v.runs,
                v.premature, v.premature == 1 ? "" : "s", v.success_without, v.runs, v.success_with);
  s += buf;
  if (v.losses.empty()) {
    return s + ". It saves evaluations without losing accuracy.";
  }
  const std::size_t lost = v.successes_lost;
  s += ". It loses " + std::to_string(lost) + " success" + (lost == 1 ? "" : "es") + " on " +
       std::to_string(v.losses.size()) + " pair" + (v.losses.size() == 1 ? "" : "s") + ": ";
  for (std::size_t i = 0; i < v.losses.size(); ++i) {
    if (i > 0) s += "; ";
    s += "`" + v.losses[i].solver + "` on `" + v.losses[i].problem + "` (" + std::to_string(v.losses[i].lost) + ")";
  }
  return s + ".";
}

}  // namespace tb::report
