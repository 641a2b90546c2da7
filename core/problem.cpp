#include "core/problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/options.hpp"

namespace tb {
namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

void AnyModel::validate_info(const ProblemInfo& info) {
  const std::string who = "problem '" + info.name + "'";
  if (info.lower.empty()) throw InputError(who + ": dimension must be >= 1");
  if (info.lower.size() != info.upper.size()) {
    throw InputError(who + ": " + std::to_string(info.lower.size()) + " lower bounds but " +
                     std::to_string(info.upper.size()) + " upper bounds");
  }
  for (std::size_t i = 0; i < info.lower.size(); ++i) {
    const double lo = info.lower[i], hi = info.upper[i];
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      throw InputError(who + ": bounds of variable " + std::to_string(i) + " must be finite, got [" + num(lo) + ", " +
                       num(hi) + "]");
    }
    if (!(lo < hi)) {
      throw InputError(who + ": bounds of variable " + std::to_string(i) + " are inverted or empty: lower " + num(lo) +
                       " must be < upper " + num(hi));
    }
  }
  if (!info.variable_names.empty() && info.variable_names.size() != info.lower.size()) {
    throw InputError(who + ": " + std::to_string(info.variable_names.size()) + " variable names for dimension " +
                     std::to_string(info.lower.size()));
  }
  if (!info.known_minimizer.empty() && info.known_minimizer.size() != info.lower.size()) {
    throw InputError(who + ": known minimizer has the wrong dimension");
  }
  if (!(info.feasibility_tol >= 0.0)) throw InputError(who + ": feasibility_tol must be >= 0");
}

double constraint_violation(const ProblemInfo& info, const Evaluation& e) {
  if (e.failed) return std::numeric_limits<double>::infinity();
  double v = 0.0;
  for (std::size_t i = 0; i < e.c.size(); ++i) {
    const double ci = i < info.n_eq ? std::abs(e.c[i]) : std::max(0.0, e.c[i]);
    v = std::max(v, ci);
  }
  return v;
}

bool better(const EvalRecord& a, const EvalRecord& b) {
  if (a.eval.failed != b.eval.failed) return !a.eval.failed;
  if (a.eval.failed) return false;
  if (a.feasible != b.feasible) return a.feasible;
  if (a.feasible) return a.eval.f < b.eval.f;
  return a.violation < b.violation;
}

Problem::Problem(AnyModel model, Budget budget, Observer observer)
    : model_(std::move(model)), budget_(budget), observer_(std::move(observer)) {
  if (!model_) throw std::invalid_argument("tb::Problem: empty model");
  budget_.validate();
}

void Problem::start() {
  start_ = std::chrono::steady_clock::now();
  started_ = true;
}

double Problem::elapsed_seconds() const {
  if (!started_) return 0.0;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool Problem::exhausted() const {
  if (target_hit_) return true;
  if (budget_.max_evaluations > 0 && evaluations_ >= budget_.max_evaluations) return true;
  if (budget_.max_seconds > 0.0 && elapsed_seconds() >= budget_.max_seconds) return true;
  return false;
}

void Problem::check_budget_before() {
  if (target_hit_) throw StopRun(StopReason::target_reached);
  if (budget_.max_evaluations > 0 && evaluations_ >= budget_.max_evaluations) throw StopRun(StopReason::max_evaluations);
  if (budget_.max_seconds > 0.0 && elapsed_seconds() >= budget_.max_seconds) throw StopRun(StopReason::max_time);
}

void Problem::check_point(std::span<const double> x, const char* what) const {
  const ProblemInfo& in = info();
  if (x.size() != in.dim()) {
    throw std::invalid_argument(std::string(what) + " on problem '" + in.name + "': point has " +
                                std::to_string(x.size()) + " entries, the problem has dimension " +
                                std::to_string(in.dim()));
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw std::invalid_argument(std::string(what) + " on problem '" + in.name + "': x[" + std::to_string(i) +
                                  "] is not finite");
    }
    // Bounds are hard: a solver must clip. A relative slack of 1e-12 absorbs round-off in
    // de-normalisation (lo + t (hi - lo) with t = 1).
    const double slack = 1e-12 * std::max(1.0, std::abs(in.upper[i] - in.lower[i]));
    if (x[i] < in.lower[i] - slack || x[i] > in.upper[i] + slack) {
      throw std::invalid_argument(std::string(what) + " on problem '" + in.name + "': x[" + std::to_string(i) +
                                  "] = " + num(x[i]) + " is outside its bounds [" + num(in.lower[i]) + ", " +
                                  num(in.upper[i]) + "]");
    }
  }
}

const EvalRecord& Problem::evaluate(std::span<const double> x) {
  if (!started_) start();
  check_point(x, "evaluate");
  check_budget_before();
  const ProblemInfo& in = info();

  EvalRecord& rec = last_;
  rec.x.assign(x.begin(), x.end());
  rec.eval.f = std::numeric_limits<double>::quiet_NaN();
  // Pre-filled with NaN so that a model that forgets to write a value is caught (Ceres does the same).
  rec.eval.c.assign(in.n_constraints(), std::numeric_limits<double>::quiet_NaN());
  rec.eval.metrics.clear();
  rec.eval.failed = false;
  rec.eval.diverged = false;
  rec.eval.failure_reason.clear();
  model_.evaluate(x, rec.eval);
  ++evaluations_;
  if (in.n_constraints() > 0) ++constraint_evaluations_;
  rec.index = evaluations_;

  if (rec.eval.c.size() != in.n_constraints()) {
    throw std::logic_error("problem '" + in.name + "': model returned " + std::to_string(rec.eval.c.size()) +
                           " constraint values, info() declares " + std::to_string(in.n_constraints()));
  }
  if (!rec.eval.metrics.empty() && rec.eval.metrics.size() != in.metric_names.size()) {
    throw std::logic_error("problem '" + in.name + "': model returned " + std::to_string(rec.eval.metrics.size()) +
                           " metrics, info() names " + std::to_string(in.metric_names.size()));
  }
  if (!rec.eval.failed) {
    if (!std::isfinite(rec.eval.f)) {
      rec.eval.failed = true;
      rec.eval.failure_reason = "non-finite objective value";
    } else {
      for (std::size_t i = 0; i < rec.eval.c.size(); ++i) {
        if (!std::isfinite(rec.eval.c[i])) {
          rec.eval.failed = true;
          rec.eval.failure_reason = "non-finite value of constraint " + std::to_string(i);
          break;
        }
      }
    }
  }
  if (rec.eval.diverged) ++diverged_evaluations_;
  if (rec.eval.failed) {
    ++failed_evaluations_;
    rec.violation = std::numeric_limits<double>::infinity();
    rec.feasible = false;
    return rec;
  }
  rec.violation = constraint_violation(in, rec.eval);
  rec.feasible = rec.violation <= in.feasibility_tol;

  if (!has_best_ || better(rec, best_)) {
    best_ = rec;
    has_best_ = true;
    const TracePoint tp{evaluations_, rec.eval.f, rec.violation, elapsed_seconds()};
    trace_.push_back(tp);
    if (budget_.target && rec.feasible && rec.eval.f <= *budget_.target) target_hit_ = true;
    if (observer_ && !observer_(tp)) throw StopRun(StopReason::observer);
  }
  return rec;
}

void Problem::gradient(std::span<const double> x, std::span<double> g) {
  if (!started_) start();
  check_point(x, "gradient");
  if (g.size() != dim()) {
    throw std::invalid_argument("gradient on problem '" + info().name + "': output has " + std::to_string(g.size()) +
                                " entries, expected " + std::to_string(dim()));
  }
  check_budget_before();
  std::fill(g.begin(), g.end(), std::numeric_limits<double>::quiet_NaN());
  model_.gradient(x, g);
  ++gradient_evaluations_;
}

void Problem::residuals(std::span<const double> x, std::span<double> r) {
  if (!started_) start();
  check_point(x, "residuals");
  if (r.size() != info().n_residuals) {
    throw std::invalid_argument("residuals on problem '" + info().name + "': output has " + std::to_string(r.size()) +
                                " entries, expected " + std::to_string(info().n_residuals));
  }
  check_budget_before();
  std::fill(r.begin(), r.end(), std::numeric_limits<double>::quiet_NaN());
  model_.residuals(x, r);
  ++evaluations_;
}

}  // namespace tb
