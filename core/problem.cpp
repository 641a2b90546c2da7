#include "core/problem.hpp"
#include "core/variable_names.hpp"

#include <tbb/parallel_for.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <exception>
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
  if (!info.x0.empty()) {
    if (info.x0.size() != info.lower.size()) {
      throw InputError(who + ": start point x0 has " + std::to_string(info.x0.size()) + " entries, dimension is " +
                       std::to_string(info.lower.size()));
    }
    for (std::size_t i = 0; i < info.x0.size(); ++i) {
      if (!(info.x0[i] >= info.lower[i] && info.x0[i] <= info.upper[i])) {
        throw InputError(who + ": start point x0[" + std::to_string(i) + "] = " + num(info.x0[i]) +
                         " is outside its bounds [" + num(info.lower[i]) + ", " + num(info.upper[i]) + "]");
      }
    }
  }
  if (!(info.derivative_cost >= 0.0) || !std::isfinite(info.derivative_cost)) {
    throw InputError(who + ": derivative_cost must be finite and >= 0, got " + num(info.derivative_cost));
  }
}

std::string_view to_string(FiniteDifferences fd) {
  switch (fd) {
    case FiniteDifferences::forward:
      return "forward";
    case FiniteDifferences::central:
      return "central";
  }
  return "unknown";
}

FiniteDifferences parse_finite_differences(std::string_view text, std::string_view context) {
  if (text == "forward") return FiniteDifferences::forward;
  if (text == "central") return FiniteDifferences::central;
  throw InputError(std::string(context) + ": finite differences '" + std::string(text) +
                   "' are not allowed; allowed: forward, central");
}

bool all_finite(std::span<const double> v) {
  for (double d : v) {
    if (!std::isfinite(d)) return false;
  }
  return true;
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

double Problem::evaluation_equivalents() const {
  return static_cast<double>(evaluations_) + info().derivative_cost * static_cast<double>(gradient_evaluations_);
}

StopReason Problem::budget_stop() const {
  if (target_hit_) return StopReason::target_reached;
  if (budget_.max_evaluations > 0 && evaluations_ >= budget_.max_evaluations) return StopReason::max_evaluations;
  if (budget_.max_evaluation_equivalents > 0.0 && evaluation_equivalents() >= budget_.max_evaluation_equivalents) {
    return StopReason::max_evaluation_equivalents;
  }
  if (budget_.max_seconds > 0.0 && elapsed_seconds() >= budget_.max_seconds) return StopReason::max_time;
  return StopReason::none;
}

void Problem::check_budget_before() {
  const StopReason stop = budget_stop();
  if (stop != StopReason::none) throw StopRun(stop);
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

namespace {

/// Outputs pre-filled with NaN so that a model that forgets to write a value is caught (Ceres does the same).
void prepare_evaluation(const ProblemInfo& in, Evaluation& e) {
  e.f = std::numeric_limits<double>::quiet_NaN();
  e.c.assign(in.n_constraints(), std::numeric_limits<double>::quiet_NaN());
  e.metrics.clear();
  e.failed = false;
  e.diverged = false;
  e.unresolved = false;
  e.failure_reason.clear();
}

}  // namespace

EvalRecord& Problem::begin_record(std::span<const double> x) {
  if (!started_) start();  // without tb::solve's start(), the clock starts at the first evaluation
  last_complete_ = false;
  last_r_valid_ = false;
  EvalRecord& rec = last_;
  rec.x.assign(x.begin(), x.end());
  prepare_evaluation(info(), rec.eval);
  return rec;
}

const EvalRecord& Problem::finish_record(Pass pass, std::span<const double> r) {
  if (pass == Pass::residuals || (pass == Pass::derivatives && !r.empty())) {
    last_r_.assign(r.begin(), r.end());
    last_r_valid_ = true;
  }
  last_complete_ = true;  // before the observer, which may throw StopRun
  finish(last_, pass, r);
  return last_;
}

void Problem::finish(EvalRecord& rec, Pass pass, std::span<const double> r) {
  const ProblemInfo& in = info();
  ++evaluations_;
  if (in.n_constraints() > 0) ++constraint_evaluations_;
  if (pass == Pass::derivatives) ++gradient_evaluations_;
  rec.index = evaluations_;
  if (equivalents_sink_) equivalents_sink_->store(evaluation_equivalents(), std::memory_order_relaxed);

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
    for (std::size_t k = 0; k < r.size() && !rec.eval.failed; ++k) {
      if (!std::isfinite(r[k])) {
        rec.eval.failed = true;
        rec.eval.failure_reason = "non-finite residual " + std::to_string(k);
      }
    }
  }
  if (rec.eval.diverged) ++diverged_evaluations_;
  if (rec.eval.unresolved) ++unresolved_evaluations_;
  if (rec.eval.failed) {
    ++failed_evaluations_;
    rec.violation = std::numeric_limits<double>::infinity();
    rec.feasible = false;
    return;
  }
  rec.violation = constraint_violation(in, rec.eval);
  rec.feasible = rec.violation <= in.feasibility_tol && !rec.eval.unresolved;

  if (!has_best_ || better(rec, best_)) {
    best_ = rec;
    has_best_ = true;
    const TracePoint tp{evaluations_, rec.eval.f, rec.violation, elapsed_seconds(), evaluation_equivalents()};
    trace_.push_back(tp);
    if (budget_.target && rec.feasible && rec.eval.f <= *budget_.target) target_hit_ = true;
    if (observer_ && !observer_(tp)) throw StopRun(StopReason::observer);
  }
}

const EvalRecord& Problem::evaluate(std::span<const double> x) {
  check_point(x, "evaluate");
  check_budget_before();
  EvalRecord& rec = begin_record(x);
  model_.evaluate(x, rec.eval);
  return finish_record(Pass::value);
}

void Problem::set_threads(int threads) {
  if (threads < 1)
    throw std::invalid_argument("tb::Problem::set_threads: threads must be >= 1, got " + std::to_string(threads));
  threads_ = threads;
}

std::size_t Problem::evaluations_allowed(std::size_t n) const {
  std::size_t k = 0;
  for (; k < n; ++k) {
    // The same expressions as budget_stop(), at evaluations_ + k.
    const std::int64_t e = evaluations_ + static_cast<std::int64_t>(k);
    if (budget_.max_evaluations > 0 && e >= budget_.max_evaluations) break;
    const double eq = static_cast<double>(e) + info().derivative_cost * static_cast<double>(gradient_evaluations_);
    if (budget_.max_evaluation_equivalents > 0.0 && eq >= budget_.max_evaluation_equivalents) break;
  }
  return k;
}

void Problem::evaluate_batch(std::span<const double> xs, std::vector<EvalRecord>& out) {
  const ProblemInfo& in = info();
  const std::size_t d = in.dim();
  out.clear();
  if (xs.size() % d != 0) {
    throw std::invalid_argument("evaluate_batch on problem '" + in.name + "': " + std::to_string(xs.size()) +
                                " values are not a whole number of points of dimension " + std::to_string(d));
  }
  const std::size_t n = xs.size() / d;
  for (std::size_t i = 0; i < n; ++i) check_point(xs.subspan(i * d, d), "evaluate_batch");
  if (n == 0) return;
  check_budget_before();
  if (!started_) start();
  const std::size_t k = evaluations_allowed(n);

  // Dispatch: every point into its own prepared Evaluation; nothing shared is written.
  std::vector<Evaluation> evals(k);
  for (auto& e : evals) prepare_evaluation(in, e);
  const std::span<const double> xk = xs.first(k * d);
  // An exception of the model (a bug, not data) is caught where it happens, never crosses a thread,
  // and is rethrown by the recording loop at its point, after the points before it were recorded, as
  // the loop would. A model batch member that throws loses its whole chunk (its first point is blamed).
  std::vector<std::exception_ptr> errors(k);
  const bool own_batch = model_.has_batch();
  auto run_chunk = [&](std::size_t lo, std::size_t hi) {
    if (own_batch) {
      try {
        model_.evaluate_batch(xk.subspan(lo * d, (hi - lo) * d), std::span<Evaluation>(evals).subspan(lo, hi - lo));
      } catch (...) {
        errors[lo] = std::current_exception();
      }
      return;
    }
    for (std::size_t i = lo; i < hi; ++i) {
      try {
        model_.evaluate(xk.subspan(i * d, d), evals[i]);
      } catch (...) {
        errors[i] = std::current_exception();
        return;  // the loop would not have gone on
      }
    }
  };
  const std::size_t chunks = std::min<std::size_t>(static_cast<std::size_t>(threads_), k);
  if (chunks <= 1) {
    run_chunk(0, k);
  } else {
    // Contiguous chunks of (nearly) equal size, one task each; which thread runs a chunk does not
    // matter, since every point is computed on its own. The arena has at most as many threads as the
    // machine (more only oversubscribe it, and oneTBB warns).
    tbb::task_arena arena(std::min(static_cast<int>(chunks), tbb::info::default_concurrency()));
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, chunks,
                        [&](std::size_t c) { run_chunk(k * c / chunks, k * (c + 1) / chunks); });
    });
  }

  // Recording, in index order, exactly as evaluate() records.
  out.resize(k);
  last_complete_ = false;
  last_r_valid_ = false;
  for (std::size_t i = 0; i < k; ++i) {
    if (errors[i]) {
      out.resize(i);
      if (!out.empty()) {
        last_ = out.back();
        last_complete_ = true;
      }
      std::rethrow_exception(errors[i]);
    }
    EvalRecord& rec = out[i];
    rec.x.assign(xk.begin() + static_cast<std::ptrdiff_t>(i * d),
                 xk.begin() + static_cast<std::ptrdiff_t>((i + 1) * d));
    rec.eval = std::move(evals[i]);
    try {
      finish(rec, Pass::value, {});
    } catch (const StopRun&) {  // the observer asked to stop at point i
      out.resize(i + 1);
      last_ = out.back();
      last_complete_ = true;
      throw;
    }
    if (target_hit_ && i + 1 < n) {  // the loop would throw at the next point
      out.resize(i + 1);
      break;
    }
  }
  last_ = out.back();
  last_complete_ = true;
  if (out.size() < n) throw StopRun(budget_stop());
}

namespace {

void check_output(const ProblemInfo& in, const char* what, const char* name, std::size_t got, std::size_t expected,
                  bool may_be_empty) {
  if (got == expected || (may_be_empty && got == 0)) return;
  throw std::invalid_argument(std::string(what) + " on problem '" + in.name + "': " + name + " has " +
                              std::to_string(got) + " entries, expected " + std::to_string(expected));
}

bool same_point(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
}

/// One finite-difference stencil along coordinate i: the values x_i takes (inside [lo, hi]) and the
/// weights with f'(x_i) ~ base_weight f(x) + sum_k weights[k] f(x with x_i = points[k]).
struct Stencil {
  double base_weight = 0.0;
  double points[2] = {0.0, 0.0};
  double weights[2] = {0.0, 0.0};
  int n = 0;
};

Stencil make_stencil(double xi, double lo, double hi, FiniteDifferences fd) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  Stencil s;
  if (fd == FiniteDifferences::forward) {
    const double h = std::sqrt(eps) * std::max(1.0, std::abs(xi));
    double xp = xi + h;
    if (xp > hi) xp = xi - h;                          // backward at the upper bound
    if (xp < lo) xp = (hi - xi >= xi - lo) ? hi : lo;  // box narrower than h: the farther bound
    const double step = xp - xi;                       // the step actually taken
    s.n = 1;
    s.points[0] = xp;
    s.weights[0] = 1.0 / step;
    s.base_weight = -1.0 / step;
    return s;
  }
  const double h = std::cbrt(eps) * std::max(1.0, std::abs(xi));
  if (xi - h >= lo && xi + h <= hi) {
    const double xp = xi + h, xm = xi - h;
    s.n = 2;
    s.points[0] = xp;
    s.points[1] = xm;
    s.weights[0] = 1.0 / (xp - xm);
    s.weights[1] = -1.0 / (xp - xm);
    return s;
  }
  // One-sided second-order formula toward the interior, on the nodes 0, h1, h2 (exact for quadratics):
  //   f'(0) ~ -(h1 + h2)/(h1 h2) f0 + h2/(h1 (h2 - h1)) f1 - h1/(h2 (h2 - h1)) f2.
  const double dir = (hi - xi >= xi - lo) ? 1.0 : -1.0;
  const double room = dir > 0 ? hi - xi : xi - lo;
  const double hh = std::min(h, 0.5 * room);
  const double x1 = std::clamp(xi + dir * hh, lo, hi), x2 = std::clamp(xi + 2.0 * dir * hh, lo, hi);
  const double h1 = x1 - xi, h2 = x2 - xi;
  s.n = 2;
  s.points[0] = x1;
  s.points[1] = x2;
  s.base_weight = -(h1 + h2) / (h1 * h2);
  s.weights[0] = h2 / (h1 * (h2 - h1));
  s.weights[1] = -h1 / (h2 * (h2 - h1));
  return s;
}

}  // namespace

const EvalRecord& Problem::evaluate_with_derivatives(std::span<const double> x, std::span<double> grad_f,
                                                     std::span<double> jac_c, FiniteDifferences fd) {
  const ProblemInfo& in = info();
  check_point(x, "evaluate_with_derivatives");
  check_output(in, "evaluate_with_derivatives", "grad_f", grad_f.size(), in.dim(), false);
  check_output(in, "evaluate_with_derivatives", "jac_c", jac_c.size(), in.n_constraints() * in.dim(),
               in.n_constraints() == 0);
  if (model_.has_derivatives()) {
    check_budget_before();
    std::fill(grad_f.begin(), grad_f.end(), std::numeric_limits<double>::quiet_NaN());
    std::fill(jac_c.begin(), jac_c.end(), std::numeric_limits<double>::quiet_NaN());
    EvalRecord& rec = begin_record(x);
    model_.evaluate_with_derivatives(x, rec.eval, grad_f, jac_c);
    return finish_record(Pass::derivatives);
  }
  finite_difference_gradient(x, grad_f, jac_c, fd);
  return base_;
}

void Problem::finite_difference_gradient(std::span<const double> x, std::span<double> grad_f, std::span<double> jac_c,
                                         FiniteDifferences fd) {
  const ProblemInfo& in = info();
  const std::size_t n = in.dim(), m = in.n_constraints();
  if (!(last_complete_ && same_point(last_.x, x))) evaluate(x);
  base_ = last_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::fill(grad_f.begin(), grad_f.end(), nan);
  std::fill(jac_c.begin(), jac_c.end(), nan);
  if (base_.eval.failed) return;
  std::vector<double> xp(x.begin(), x.end());
  std::vector<double> acc_c(m);
  for (std::size_t i = 0; i < n; ++i) {
    const Stencil st = make_stencil(x[i], in.lower[i], in.upper[i], fd);
    double acc_f = st.base_weight * base_.eval.f;
    for (std::size_t k = 0; k < m; ++k) acc_c[k] = st.base_weight * base_.eval.c[k];
    bool ok = true;
    for (int j = 0; j < st.n; ++j) {
      xp[i] = st.points[j];
      const EvalRecord& e = evaluate(xp);
      if (e.eval.failed) {
        ok = false;
        continue;
      }
      acc_f += st.weights[j] * e.eval.f;
      for (std::size_t k = 0; k < m; ++k) acc_c[k] += st.weights[j] * e.eval.c[k];
    }
    xp[i] = x[i];
    grad_f[i] = ok ? acc_f : nan;
    if (!jac_c.empty()) {
      for (std::size_t k = 0; k < m; ++k) jac_c[k * n + i] = ok ? acc_c[k] : nan;
    }
  }
  ++finite_difference_gradients_;
}

const EvalRecord& Problem::evaluate_residuals(std::span<const double> x, std::span<double> r, std::span<double> jac_r,
                                              FiniteDifferences fd) {
  const ProblemInfo& in = info();
  check_point(x, "evaluate_residuals");
  if (!model_.has_residuals()) throw std::logic_error("problem '" + in.name + "' has no residual form");
  check_output(in, "evaluate_residuals", "r", r.size(), in.n_residuals, false);
  check_output(in, "evaluate_residuals", "jac_r", jac_r.size(), in.n_residuals * in.dim(), true);
  const bool want_jacobian = !jac_r.empty();
  if (!want_jacobian || model_.has_derivatives()) {
    check_budget_before();
    std::fill(r.begin(), r.end(), std::numeric_limits<double>::quiet_NaN());
    std::fill(jac_r.begin(), jac_r.end(), std::numeric_limits<double>::quiet_NaN());
    EvalRecord& rec = begin_record(x);
    model_.evaluate_residuals(x, rec.eval, r, jac_r);
    return finish_record(want_jacobian ? Pass::derivatives : Pass::residuals, r);
  }
  if (last_complete_ && last_r_valid_ && same_point(last_.x, x)) {
    std::copy(last_r_.begin(), last_r_.end(), r.begin());
  } else {
    evaluate_residuals(x, r, {}, fd);
  }
  base_ = last_;
  finite_difference_residual_jacobian(x, r, jac_r, fd);
  return base_;
}

void Problem::finite_difference_residual_jacobian(std::span<const double> x, std::span<const double> r0,
                                                  std::span<double> jac_r, FiniteDifferences fd) {
  const ProblemInfo& in = info();
  const std::size_t n = in.dim(), m = in.n_residuals;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::fill(jac_r.begin(), jac_r.end(), nan);
  if (base_.eval.failed) return;
  std::vector<double> xp(x.begin(), x.end()), rp(m), acc(m);
  for (std::size_t i = 0; i < n; ++i) {
    const Stencil st = make_stencil(x[i], in.lower[i], in.upper[i], fd);
    for (std::size_t k = 0; k < m; ++k) acc[k] = st.base_weight * r0[k];
    bool ok = true;
    for (int j = 0; j < st.n; ++j) {
      xp[i] = st.points[j];
      const EvalRecord& e = evaluate_residuals(xp, rp, {}, fd);
      if (e.eval.failed) {
        ok = false;
        continue;
      }
      for (std::size_t k = 0; k < m; ++k) acc[k] += st.weights[j] * rp[k];
    }
    xp[i] = x[i];
    for (std::size_t k = 0; k < m; ++k) jac_r[k * n + i] = ok ? acc[k] : nan;
  }
  ++finite_difference_gradients_;
}

void Problem::record_generation(double cv, double best_move) {
  GenerationRecord g;
  g.generation = static_cast<std::int64_t>(generations_.size()) + 1;
  g.evaluations = evaluations_;
  g.cv = cv;
  g.best_move = best_move;
  g.best_f = has_best_ ? best_.eval.f : std::numeric_limits<double>::quiet_NaN();
  g.best_violation = has_best_ ? best_.violation : std::numeric_limits<double>::infinity();
  generations_.push_back(g);
}

std::string variable_name(const ProblemInfo& info, std::size_t i) {
  // append, not "x" + to_string: GCC 12 -O3 warns falsely (-Wrestrict) about the latter (GCC bug 105651)
  return info.variable_names.empty() ? std::string("x").append(std::to_string(i)) : info.variable_names[i];
}

}  // namespace tb
