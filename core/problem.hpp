#pragma once
// tb::AnyModel: a type-erased, immutable, shareable problem model (see problem_model.hpp).
// tb::Problem: the per-run handle that solvers see. It checks sizes and bounds, counts evaluations,
// turns non-finite values into failed evaluations, enforces the Budget, keeps the best point
// (feasibility first) and records the improvement trace. One handle per run: counters never leak
// between runs.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/budget.hpp"
#include "core/problem_model.hpp"

namespace tb {

/// Thrown by Problem when the budget is spent or an observer asks to stop. Solvers let it pass (or,
/// in adapters around C libraries, catch it, force the library to stop, and rethrow); tb::solve()
/// turns it into the run's stop reason.
class StopRun : public std::exception {
 public:
  explicit StopRun(StopReason reason) : reason_(reason) {}
  StopReason reason() const { return reason_; }
  const char* what() const noexcept override { return "tunebench: run stopped by its budget or observer"; }

 private:
  StopReason reason_;
};

class AnyModel {
 public:
  AnyModel() = default;
  template <ProblemModel M>
  explicit AnyModel(M model) : impl_(std::make_shared<const Impl<M>>(std::move(model))) {}

  explicit operator bool() const { return impl_ != nullptr; }
  const ProblemInfo& info() const { return impl_->info_; }
  void evaluate(std::span<const double> x, Evaluation& out) const { impl_->evaluate(x, out); }
  /// The model has evaluate_with_derivatives (HasDerivatives).
  bool has_derivatives() const { return impl_->has_derivatives(); }
  void evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> grad_f,
                                 std::span<double> jac_c) const {
    impl_->evaluate_with_derivatives(x, out, grad_f, jac_c);
  }
  /// The model has the sum-of-squares form (HasResiduals).
  bool has_residuals() const { return impl_->has_residuals(); }
  /// The residual Jacobian comes from the model (it has both forms), not from finite differences.
  bool has_residual_jacobian() const { return has_residuals() && has_derivatives(); }
  void evaluate_residuals(std::span<const double> x, Evaluation& out, std::span<double> r,
                          std::span<double> jac_r) const {
    impl_->evaluate_residuals(x, out, r, jac_r);
  }
  bool has_repair() const { return impl_->has_repair(); }
  void repair(std::span<double> x) const { impl_->repair(x); }
  /// The model has its own evaluate_batch (HasBatch).
  bool has_batch() const { return impl_->has_batch(); }
  /// xs: n points row-major; outs: n prepared evaluations. The model's evaluate_batch when it has one,
  /// else evaluate() point by point.
  void evaluate_batch(std::span<const double> xs, std::span<Evaluation> outs) const { impl_->evaluate_batch(xs, outs); }

  /// The model's final metrics at x (HasFinalMetrics; empty when it has none).
  std::vector<double> final_metrics(std::span<const double> x) const { return impl_->final_metrics(x); }
  /// final_metrics() of n points (xs row-major): the model's final_metrics_batch when it has one
  /// (HasFinalMetricsBatch), else point by point; the same values either way.
  std::vector<std::vector<double>> final_metrics_batch(std::span<const double> xs) const {
    return impl_->final_metrics_batch(xs);
  }

  /// Validates the model's ProblemInfo (bounds finite, ordered, sizes consistent). Throws InputError.
  static void validate_info(const ProblemInfo& info);

 private:
  struct Concept {
    explicit Concept(ProblemInfo info) : info_(std::move(info)) { validate_info(info_); }
    virtual ~Concept() = default;
    virtual void evaluate(std::span<const double> x, Evaluation& out) const = 0;
    virtual bool has_derivatives() const = 0;
    virtual void evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> grad_f,
                                           std::span<double> jac_c) const = 0;
    virtual bool has_residuals() const = 0;
    virtual void evaluate_residuals(std::span<const double> x, Evaluation& out, std::span<double> r,
                                    std::span<double> jac_r) const = 0;
    virtual bool has_repair() const = 0;
    virtual void repair(std::span<double> x) const = 0;
    virtual bool has_batch() const = 0;
    virtual void evaluate_batch(std::span<const double> xs, std::span<Evaluation> outs) const = 0;
    virtual std::vector<double> final_metrics(std::span<const double> x) const = 0;
    virtual std::vector<std::vector<double>> final_metrics_batch(std::span<const double> xs) const = 0;
    ProblemInfo info_;
  };
  template <class M>
  struct Impl final : Concept {
    explicit Impl(M m) : Concept(m.info()), model(std::move(m)) {}
    void evaluate(std::span<const double> x, Evaluation& out) const override { model.evaluate(x, out); }
    bool has_derivatives() const override { return HasDerivatives<M>; }
    void evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> grad_f,
                                   std::span<double> jac_c) const override {
      if constexpr (HasDerivatives<M>) {
        model.evaluate_with_derivatives(x, out, grad_f, jac_c);
      } else {
        throw std::logic_error("problem '" + info_.name + "' has no derivatives");
      }
    }
    bool has_residuals() const override { return HasResiduals<M>; }
    void evaluate_residuals(std::span<const double> x, Evaluation& out, std::span<double> r,
                            std::span<double> jac_r) const override {
      if constexpr (HasResiduals<M>) {
        model.evaluate_residuals(x, out, r, jac_r);
      } else {
        throw std::logic_error("problem '" + info_.name + "' has no residual form");
      }
    }
    bool has_repair() const override { return HasRepair<M>; }
    void repair(std::span<double> x) const override {
      if constexpr (HasRepair<M>) model.repair(x);
    }
    bool has_batch() const override { return HasBatch<M>; }
    void evaluate_batch(std::span<const double> xs, std::span<Evaluation> outs) const override {
      if constexpr (HasBatch<M>) {
        model.evaluate_batch(xs, outs);
      } else {
        const std::size_t d = info_.dim();
        for (std::size_t i = 0; i < outs.size(); ++i) model.evaluate(xs.subspan(i * d, d), outs[i]);
      }
    }
    std::vector<double> final_metrics(std::span<const double> x) const override {
      if constexpr (HasFinalMetrics<M>) {
        return model.final_metrics(x);
      } else {
        return {};
      }
    }
    std::vector<std::vector<double>> final_metrics_batch(std::span<const double> xs) const override {
      if constexpr (HasFinalMetricsBatch<M>) {
        return model.final_metrics_batch(xs);
      } else {
        const std::size_t d = info_.dim();
        std::vector<std::vector<double>> out;
        for (std::size_t i = 0; d > 0 && i < xs.size() / d; ++i) out.push_back(final_metrics(xs.subspan(i * d, d)));
        return out;
      }
    }
    M model;
  };
  std::shared_ptr<const Concept> impl_;
};

/// The finite-difference scheme of the handle's fallback for models without derivatives.
///   forward: df/dx_i = (f(x + h_i e_i) - f(x)) / h_i,     h_i = sqrt(eps) max(1, |x_i|)   (n extra points)
///   central: df/dx_i = (f(x + h_i e_i) - f(x - h_i e_i)) / (2 h_i), h_i = cbrt(eps) max(1, |x_i|) (2n)
/// (eps = 2^-52; the steps of scipy.optimize.approx_derivative, after Nocedal & Wright, Numerical
/// Optimization, 2nd ed., sec. 8.1). Steps never leave the box: a forward step that would cross the
/// upper bound is taken backward; a central pair that does not fit becomes the one-sided second-order
/// formula (-3 f(x) + 4 f(x + h) - f(x + 2h)) / (2h) toward the interior. The step actually used is
/// (x + h) - x, so that rounding of x + h does not bias the quotient.
enum class FiniteDifferences { forward, central };
std::string_view to_string(FiniteDifferences fd);
/// "forward" or "central"; InputError naming `context` and the allowed values otherwise.
FiniteDifferences parse_finite_differences(std::string_view text, std::string_view context);

/// Constraint violation of an evaluation: the largest of |h_i| over the equalities and max(0, g_j)
/// over the inequalities (l-infinity norm; chosen so that the feasibility tolerance reads in the
/// constraint's own scale). +inf for a failed evaluation.
double constraint_violation(const ProblemInfo& info, const Evaluation& e);

/// One entry of the improvement trace (IOHprofiler/COCO style: logged whenever the best improves).
struct TracePoint {
  std::int64_t evaluation = 0;  ///< 1-based number of the objective evaluation that improved the best
  double best_f = 0.0;          ///< objective of the best point so far
  double best_violation = 0.0;  ///< its constraint violation
  double elapsed_s = 0.0;       ///< wall time since the run started [s]
  /// Evaluation equivalents spent up to and including that evaluation: evaluations + derivative_cost x
  /// gradient evaluations (the cost axis on which gradient and derivative-free solvers compare).
  double evaluation_equivalents = 0.0;
};

/// An evaluated point as the handle records it.
struct EvalRecord {
  std::vector<double> x;
  Evaluation eval;
  double violation = 0.0;  ///< constraint_violation(info, eval)
  bool feasible = false;   ///< violation <= info.feasibility_tol, not failed and not unresolved
  std::int64_t index = 0;  ///< 1-based evaluation number
};

/// Feasibility-first order (Deb 2000): feasible beats infeasible; among feasible points the lower f;
/// among infeasible ones the lower violation; failed evaluations are worst.
bool better(const EvalRecord& a, const EvalRecord& b);

/// One generation of a population solver, as the handle logs it (PopulationMonitor::after_generation):
/// the data of the paper's stopping criteria, so that any threshold of them can be studied afterwards
/// on a full-budget run ("shadow mode": where would the CV or best-distance rule have stopped?).
struct GenerationRecord {
  std::int64_t generation = 0;   ///< 1-based
  std::int64_t evaluations = 0;  ///< objective evaluations when the generation ended
  double cv = 0.0;               ///< coefficient of variation of the population's (penalised) values
  double best_move = 0.0;        ///< distance of the generation's best from the previous one's (normalised
                                 ///< space; +inf for the first generation)
  double best_f = 0.0;           ///< the handle's best objective value at that moment
  double best_violation = 0.0;   ///< and its constraint violation
};

/// Called whenever the best point improves; return false to stop the run.
using Observer = std::function<bool(const TracePoint&)>;

/// Not copyable and not movable: a copy would fork the counters and the best point (two handles
/// spending one budget), and a moved-from handle would still count. Pass it by reference.
class Problem {
 public:
  explicit Problem(AnyModel model, Budget budget = {}, Observer observer = {});
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;
  Problem(Problem&&) = delete;
  Problem& operator=(Problem&&) = delete;

  /// Starts the run's clock (Budget::max_seconds, TracePoint::elapsed_s). tb::solve() calls it right
  /// before Solver::run, so building the handle and the model never counts against the time budget;
  /// without a call the clock starts at the first evaluation. A second call restarts it (it does not
  /// reset the counters: a new run gets a new handle).
  void start();

  const ProblemInfo& info() const { return model_.info(); }
  std::size_t dim() const { return model_.info().dim(); }
  const AnyModel& model() const { return model_; }
  const Budget& budget() const { return budget_; }

  /// Evaluates objective, constraints and metrics at x (one objective evaluation and, when the problem
  /// has constraints, one constraint evaluation). x must have dim() finite entries inside the bounds
  /// (std::invalid_argument otherwise: a solver bug, not a user error). Throws StopRun before
  /// evaluating when the budget is spent, and after the evaluation that reaches the target.
  const EvalRecord& evaluate(std::span<const double> x);

  /// Evaluates n = xs.size() / dim() points given row-major (point i is xs[i*dim(), (i+1)*dim())), as
  /// the loop `for i: evaluate(point i)` would, with the same counters, best point, trace, failed and
  /// diverged counts, observer calls and StopRun, bit for bit, for any threads() (each point is computed
  /// independently; the results are recorded afterwards in index order by this thread).
  ///   - Every point is checked first (std::invalid_argument, nothing evaluated).
  ///   - Budget: when it is already spent, StopRun is thrown at once. Otherwise the evaluation and
  ///     evaluation-equivalent limits are applied before dispatch: only the first k <= n points that
  ///     the budget still allows are evaluated. The time limit is checked once, before dispatch (a
  ///     batch that started in time is finished).
  ///   - After recording, when k < n or when the target was reached (or the observer asked to stop)
  ///     at a point i < n - 1, StopRun is thrown, where the loop would have thrown it; points after i
  ///     may have been computed but are discarded, neither counted nor recorded.
  ///   - How the caller learns how many were evaluated: `out` holds exactly the records of the
  ///     evaluated points, in order (out.size() == n on a normal return, < n when StopRun was thrown).
  /// The model's own evaluate_batch (HasBatch) is used when it has one, in one contiguous chunk per
  /// thread. last() is the record of the last evaluated point afterwards. An exception of the model (a
  /// bug) is caught in the thread that raised it and rethrown here after the points before it were
  /// recorded, as the loop would (a model batch member that throws loses its whole chunk).
  void evaluate_batch(std::span<const double> xs, std::vector<EvalRecord>& out);

  /// Threads that evaluate_batch may use (oneTBB, an arena of this size; default 1 = the calling
  /// thread only). The model must be thread-safe (its const members); every bundled model is. Results
  /// never depend on it. std::invalid_argument unless >= 1.
  void set_threads(int threads);
  int threads() const { return threads_; }

  /// Value, objective gradient (dim() entries) and constraint Jacobian (n_constraints() x dim(),
  /// row-major) at x. With model derivatives: one pass, counted as one objective evaluation and one
  /// gradient evaluation, and recorded (best point, trace, failures, diverged count, target, observer)
  /// exactly as evaluate() records it. Without: the finite-difference fallback `fd` (see
  /// FiniteDifferences), every point of it an evaluate() (counted, budgeted, recorded); its base value
  /// is the most recent evaluation when that was at the same x (bitwise), so asking for derivatives
  /// after the value costs only the perturbed points. jac_c may be empty when there are no
  /// constraints. The derivative outputs may hold non-finite entries (a failed point, a model that
  /// gave them): callers check (all_finite). Returns the record of x itself, valid until the next call.
  const EvalRecord& evaluate_with_derivatives(std::span<const double> x, std::span<double> grad_f,
                                              std::span<double> jac_c,
                                              FiniteDifferences fd = FiniteDifferences::forward);

  /// The sum-of-squares form at x (requires model().has_residuals()): r (info().n_residuals entries)
  /// and, when jac_r is non-empty, its Jacobian (n_residuals x dim(), row-major), from the model when
  /// it has derivatives (one pass: one evaluation + one gradient evaluation) or else by finite
  /// differences of the residuals (`fd`, counted as evaluations). Recorded exactly as evaluate(); a
  /// non-finite residual makes the evaluation failed. Returns the record of x, valid until the next call.
  const EvalRecord& evaluate_residuals(std::span<const double> x, std::span<double> r, std::span<double> jac_r = {},
                                       FiniteDifferences fd = FiniteDifferences::forward);

  /// Applies the model's repair hook, if any (not counted: it evaluates nothing).
  void repair(std::span<double> x) const { model_.repair(x); }

  /// True once the budget is spent (a solver may check this to end a generation cleanly).
  bool exhausted() const { return budget_stop() != StopReason::none; }
  /// Why the budget is spent (target reached, evaluations, equivalents, time), or StopReason::none: the
  /// reason the next evaluation would throw StopRun with (for adapters that stop a library themselves).
  StopReason budget_stop() const;

  std::int64_t evaluations() const { return evaluations_; }
  std::int64_t constraint_evaluations() const { return constraint_evaluations_; }
  /// Model derivative passes (evaluate_with_derivatives, or residuals with their model Jacobian).
  std::int64_t gradient_evaluations() const { return gradient_evaluations_; }
  /// Gradients or Jacobians formed by finite differences (their points are counted in evaluations()).
  std::int64_t finite_difference_gradients() const { return finite_difference_gradients_; }
  /// evaluations() + info().derivative_cost * gradient_evaluations(): the cost in evaluate() calls.
  double evaluation_equivalents() const;
  /// After every recorded evaluation, evaluation_equivalents() is stored into `*sink` (nullptr: nowhere), so
  /// that another thread can follow the run's progress (the runner's ETA, bench/runner/run_eta.hpp).
  void publish_equivalents(std::atomic<double>* sink) { equivalents_sink_ = sink; }
  std::int64_t failed_evaluations() const { return failed_evaluations_; }
  /// Evaluations whose simulation diverged (Evaluation::diverged; not counted as failed).
  std::int64_t diverged_evaluations() const { return diverged_evaluations_; }
  /// Evaluations whose simulation could not be resolved to its accuracy targets (Evaluation::unresolved;
  /// never feasible).
  std::int64_t unresolved_evaluations() const { return unresolved_evaluations_; }
  /// Wall time since start() (or the first evaluation) [s]; 0 before.
  double elapsed_seconds() const;
  /// Best evaluated point so far (feasibility first); has_best() is false until one non-failed
  /// evaluation happened.
  bool has_best() const { return has_best_; }
  const EvalRecord& best() const { return best_; }
  const std::vector<TracePoint>& trace() const { return trace_; }
  /// Appends a generation to the log (population solvers, through PopulationMonitor).
  void record_generation(double cv, double best_move);
  const std::vector<GenerationRecord>& generations() const { return generations_; }
  /// The most recent evaluation (for adapters whose library asks for f and c in separate callbacks).
  const EvalRecord& last() const { return last_; }

 private:
  enum class Pass { value, derivatives, residuals };
  void check_point(std::span<const double> x, const char* what) const;
  void check_budget_before();
  /// Clears last_ for a new evaluation at x (outputs pre-filled with NaN).
  EvalRecord& begin_record(std::span<const double> x);
  /// Counts, validates and records last_ after the model filled it (the common part of every pass).
  const EvalRecord& finish_record(Pass pass, std::span<const double> r = {});
  /// finish_record on any record (last_ or an entry of a batch).
  void finish(EvalRecord& rec, Pass pass, std::span<const double> r);
  /// How many of the next n evaluations the evaluation and evaluation-equivalent limits allow.
  std::size_t evaluations_allowed(std::size_t n) const;
  void finite_difference_gradient(std::span<const double> x, std::span<double> grad_f, std::span<double> jac_c,
                                  FiniteDifferences fd);
  void finite_difference_residual_jacobian(std::span<const double> x, std::span<const double> r0,
                                           std::span<double> jac_r, FiniteDifferences fd);

  AnyModel model_;
  Budget budget_;
  Observer observer_;
  std::atomic<double>* equivalents_sink_ = nullptr;
  std::chrono::steady_clock::time_point start_;
  bool started_ = false;
  int threads_ = 1;
  std::int64_t evaluations_ = 0;
  std::int64_t constraint_evaluations_ = 0;
  std::int64_t gradient_evaluations_ = 0;
  std::int64_t finite_difference_gradients_ = 0;
  std::int64_t failed_evaluations_ = 0;
  std::int64_t diverged_evaluations_ = 0;
  std::int64_t unresolved_evaluations_ = 0;
  bool has_best_ = false;
  bool target_hit_ = false;
  EvalRecord best_;
  EvalRecord last_;
  bool last_complete_ = false;  ///< last_ is a fully recorded evaluation of last_.x (reusable as an FD base)
  std::vector<double> last_r_;  ///< residuals of last_ when it was a residual pass
  bool last_r_valid_ = false;
  EvalRecord base_;  ///< the record of x during a finite-difference pass
  std::vector<TracePoint> trace_;
  std::vector<GenerationRecord> generations_;
};

/// True when every entry is finite (adapters check derivative outputs with it).
bool all_finite(std::span<const double> v);

}  // namespace tb
