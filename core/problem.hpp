#pragma once
// tb::AnyModel: a type-erased, immutable, shareable problem model (see problem_model.hpp).
// tb::Problem: the per-run handle that solvers see. It checks sizes and bounds, counts evaluations,
// turns non-finite values into failed evaluations, enforces the Budget, keeps the best point
// (feasibility first) and records the improvement trace. One handle per run: counters never leak
// between runs.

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
  bool has_gradient() const { return impl_->has_gradient(); }
  void gradient(std::span<const double> x, std::span<double> g) const { impl_->gradient(x, g); }
  bool has_residuals() const { return impl_->has_residuals(); }
  void residuals(std::span<const double> x, std::span<double> r) const { impl_->residuals(x, r); }
  bool has_repair() const { return impl_->has_repair(); }
  void repair(std::span<double> x) const { impl_->repair(x); }

  /// Validates the model's ProblemInfo (bounds finite, ordered, sizes consistent). Throws InputError.
  static void validate_info(const ProblemInfo& info);

 private:
  struct Concept {
    explicit Concept(ProblemInfo info) : info_(std::move(info)) { validate_info(info_); }
    virtual ~Concept() = default;
    virtual void evaluate(std::span<const double> x, Evaluation& out) const = 0;
    virtual bool has_gradient() const = 0;
    virtual void gradient(std::span<const double> x, std::span<double> g) const = 0;
    virtual bool has_residuals() const = 0;
    virtual void residuals(std::span<const double> x, std::span<double> r) const = 0;
    virtual bool has_repair() const = 0;
    virtual void repair(std::span<double> x) const = 0;
    ProblemInfo info_;
  };
  template <class M>
  struct Impl final : Concept {
    explicit Impl(M m) : Concept(m.info()), model(std::move(m)) {}
    void evaluate(std::span<const double> x, Evaluation& out) const override { model.evaluate(x, out); }
    bool has_gradient() const override { return HasGradient<M>; }
    void gradient(std::span<const double> x, std::span<double> g) const override {
      if constexpr (HasGradient<M>) {
        model.gradient(x, g);
      } else {
        throw std::logic_error("problem '" + info_.name + "' has no gradient");
      }
    }
    bool has_residuals() const override { return HasResiduals<M>; }
    void residuals(std::span<const double> x, std::span<double> r) const override {
      if constexpr (HasResiduals<M>) {
        model.residuals(x, r);
      } else {
        throw std::logic_error("problem '" + info_.name + "' has no residual form");
      }
    }
    bool has_repair() const override { return HasRepair<M>; }
    void repair(std::span<double> x) const override {
      if constexpr (HasRepair<M>) model.repair(x);
    }
    M model;
  };
  std::shared_ptr<const Concept> impl_;
};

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
};

/// An evaluated point as the handle records it.
struct EvalRecord {
  std::vector<double> x;
  Evaluation eval;
  double violation = 0.0;  ///< constraint_violation(info, eval)
  bool feasible = false;   ///< violation <= info.feasibility_tol and not failed
  std::int64_t index = 0;  ///< 1-based evaluation number
};

/// Feasibility-first order (Deb 2000): feasible beats infeasible; among feasible points the lower f;
/// among infeasible ones the lower violation; failed evaluations are worst.
bool better(const EvalRecord& a, const EvalRecord& b);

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
  /// Exact gradient of the objective (counted separately). Requires model().has_gradient().
  void gradient(std::span<const double> x, std::span<double> g);
  /// Residual vector r (size info().n_residuals) of the sum-of-squares form; counted as an evaluation.
  void residuals(std::span<const double> x, std::span<double> r);
  /// Applies the model's repair hook, if any (not counted: it evaluates nothing).
  void repair(std::span<double> x) const { model_.repair(x); }

  /// True once the budget is spent (a solver may check this to end a generation cleanly).
  bool exhausted() const;

  std::int64_t evaluations() const { return evaluations_; }
  std::int64_t constraint_evaluations() const { return constraint_evaluations_; }
  std::int64_t gradient_evaluations() const { return gradient_evaluations_; }
  std::int64_t failed_evaluations() const { return failed_evaluations_; }
  /// Evaluations whose simulation diverged (Evaluation::diverged; not counted as failed).
  std::int64_t diverged_evaluations() const { return diverged_evaluations_; }
  /// Wall time since start() (or the first evaluation) [s]; 0 before.
  double elapsed_seconds() const;
  /// Best evaluated point so far (feasibility first); has_best() is false until one non-failed
  /// evaluation happened.
  bool has_best() const { return has_best_; }
  const EvalRecord& best() const { return best_; }
  const std::vector<TracePoint>& trace() const { return trace_; }
  /// The most recent evaluation (for adapters whose library asks for f and c in separate callbacks).
  const EvalRecord& last() const { return last_; }

 private:
  void check_point(std::span<const double> x, const char* what) const;
  void check_budget_before();

  AnyModel model_;
  Budget budget_;
  Observer observer_;
  std::chrono::steady_clock::time_point start_;
  bool started_ = false;
  std::int64_t evaluations_ = 0;
  std::int64_t constraint_evaluations_ = 0;
  std::int64_t gradient_evaluations_ = 0;
  std::int64_t failed_evaluations_ = 0;
  std::int64_t diverged_evaluations_ = 0;
  bool has_best_ = false;
  bool target_hit_ = false;
  EvalRecord best_;
  EvalRecord last_;
  std::vector<TracePoint> trace_;
};

}  // namespace tb
