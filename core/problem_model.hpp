#pragma once
// What a problem author writes: a small model type checked by the ProblemModel concept.
//
//   struct MyModel {
//     tb::ProblemInfo info() const;                                          // required
//     void evaluate(std::span<const double> x, tb::Evaluation& out) const;  // required
//     void evaluate_with_derivatives(std::span<const double> x, tb::Evaluation& out,
//                                    std::span<double> grad_f, std::span<double> jac_c) const;  // optional
//     void evaluate_residuals(std::span<const double> x, tb::Evaluation& out,
//                             std::span<double> r, std::span<double> jac_r) const;            // optional
//     void repair(std::span<double> x) const;                                // optional
//     void evaluate_batch(std::span<const double> xs, std::span<tb::Evaluation> outs) const;       // optional
//   };
//
// evaluate() computes everything a point has in one call: the objective, the constraint values and
// the named metrics, because for simulation-based problems they all come from one expensive run
// (Ceres calls this an evaluation callback). The two optional evaluation members are the same pass
// with more outputs: they fill `out` with exactly the values evaluate() gives (bit for bit), plus the
// derivatives or the residuals. evaluate_batch() is evaluate() for several points in one call (e.g. one
// simulation per SIMD lane). Every member is const and must be thread-safe: tb::Problem may call it
// from several threads at once (Problem::set_threads). Solvers never see a model; they see tb::Problem, the per-run
// handle that counts, checks, enforces the budget, records the trace and supplies finite differences for models without
// derivatives.

#include <concepts>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace tb {

/// Static description of a problem instance.
struct ProblemInfo {
  std::string name;                         ///< canonical spec, e.g. "sphere:dim=10"
  std::vector<double> lower;                ///< lower bounds, one per variable (finite)
  std::vector<double> upper;                ///< upper bounds, one per variable (finite, > lower)
  std::vector<std::string> variable_names;  ///< optional; empty means x0, x1, ...
  std::size_t n_eq = 0;                     ///< equality constraints h(x) = 0, stored first in Evaluation::c
  std::size_t n_ineq = 0;                   ///< inequality constraints g(x) <= 0, stored after the equalities
  std::size_t n_residuals = 0;              ///< length of r in evaluate_residuals() (sum-of-squares form), else 0
  /// True when the residual form accounts for the constraints itself (its |r| grows with their
  /// violation), so that a least-squares solver may serve the problem although it takes no constraints;
  /// the handle still reports the violation of every point. Stage 2: a diverged run's unreached samples
  /// count as an error of the stroke, and the stability constraint measures the same thing.
  bool residuals_cover_constraints = false;
  /// The budget `tunebench solve` uses when none is given [evaluation equivalents] (0: no limit), so
  /// that a user's first run of an expensive problem ends; stage 2: 1000, the headline study's.
  double default_budget_equivalents = 0.0;
  std::vector<std::string> metric_names;  ///< names of Evaluation::metrics, in order (units in the name)
  /// Names of the final metrics (HasFinalMetrics): measured once at the end of a run, at its best
  /// point, outside the budget (e.g. a tuned controller scored on held-out plants). Empty: none.
  std::vector<std::string> final_metric_names;
  std::optional<double> known_optimum;  ///< best known objective value (published or analytic), if any
  std::vector<double> known_minimizer;  ///< a point that attains it, if known (may be empty)
  /// Tolerance on the constraint violation below which a point counts as feasible.
  double feasibility_tol = 1e-6;
  /// The problem's own start point (`start=problem` of the local solvers, core/start_point.hpp): a
  /// published or physically meaningful initial guess, inside the bounds. Empty: the problem has none.
  std::vector<double> x0;
  /// Extra cost of the derivatives, in evaluations: one evaluate_with_derivatives() costs
  /// (1 + derivative_cost) evaluate() calls, i.e. derivative_cost = t(evaluate_with_derivatives) /
  /// t(evaluate) - 1, measured by a Google Benchmark and stated (with its source) where the problem
  /// sets it. A derivative pass is counted as one evaluation plus one gradient evaluation, so
  /// Problem::evaluation_equivalents() = evaluations + derivative_cost * gradient_evaluations is the
  /// cost in evaluate() calls. Only read when the model has derivatives (>= 0, finite).
  double derivative_cost = 1.0;
  /// True when the model's evaluations do all their work in a servo::LanePool when the calling thread
  /// has one (problems/servo/lane_pool.hpp): the runner's lane sharing, which runs more runs at once
  /// than it has threads, is used only on such problems, so that no other work crowds the cores.
  bool computes_in_lane_pool = false;

  std::size_t dim() const { return lower.size(); }
  std::size_t n_constraints() const { return n_eq + n_ineq; }
};

/// Everything one evaluation of a point yields. A model fills f, c (size n_eq + n_ineq) and metrics
/// (size metric_names.size(), or leaves it empty). A model that cannot evaluate the point (a
/// point at all (a bug, bad input, a singular system) sets failed = true and a reason; that is data,
/// not an error. A simulation that diverged is NOT a failed evaluation: the model reports finite f and c
/// (e.g. a stability constraint 1 - t_fail/T, so solvers can rank diverging points by how long they
/// survived), sets diverged = true, and the handle counts it separately.
struct Evaluation {
  double f = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> c;
  std::vector<double> metrics;
  bool failed = false;
  bool diverged = false;       ///< the simulation behind this point diverged (data, counted on its own)
  /// The simulation behind this point could not be resolved to its accuracy targets (its verdict or
  /// metrics may be off): counted on its own, and never feasible whatever c says.
  bool unresolved = false;
  std::string failure_reason;  ///< why it failed or diverged (empty otherwise)
};

template <class M>
concept ProblemModel = requires(const M& m, std::span<const double> x, Evaluation& out) {
  { m.info() } -> std::convertible_to<ProblemInfo>;
  {m.evaluate(x, out)};
};

/// Value, objective gradient and constraint Jacobian from one pass. `out` is filled exactly as
/// evaluate() fills it (same values); grad_f has dim() entries; jac_c has n_constraints() x dim()
/// entries, row-major (row i = constraint i, equalities first, as in Evaluation::c). Where the model
/// is not differentiable (a max, an |.|, a kink) it returns one documented one-sided or active-branch
/// derivative. A point the model cannot evaluate sets out.failed as evaluate() would; the derivative
/// outputs are then undefined (the handle ignores them).
template <class M>
concept HasDerivatives = requires(const M& m, std::span<const double> x, Evaluation& out, std::span<double> grad_f,
                                  std::span<double> jac_c) {
  {m.evaluate_with_derivatives(x, out, grad_f, jac_c)};
};

/// The sum-of-squares form: `out` filled exactly as evaluate() fills it, r with n_residuals entries
/// such that |r|^2 is a strictly increasing function of f (f itself, or f^2 for an RMS objective), and,
/// when jac_r is non-empty, the residual Jacobian (n_residuals x dim, row-major). tb::Problem passes a
/// non-empty jac_r only to models that also satisfy HasDerivatives; for the others it forms the
/// Jacobian by finite differences of evaluate_residuals().
template <class M>
concept HasResiduals = requires(const M& m, std::span<const double> x, Evaluation& out, std::span<double> r,
                                std::span<double> jac_r) {
  {m.evaluate_residuals(x, out, r, jac_r)};
};

/// Optional repair hook used by the constraint-handling wrapper (core/constraint_handling.hpp):
/// maps x (inside the bounds) to a nearby point that satisfies the equality constraints, in place.
template <class M>
concept HasRepair = requires(const M& m, std::span<double> x) {
  {m.repair(x)};
};

/// Several points in one call: xs holds n points row-major (n x dim), outs has n entries, each
/// prepared as for evaluate() (c sized and NaN-filled, metrics empty, flags clear). outs[i] must be
/// exactly what evaluate() gives at point i (bit for bit), whatever the other points of the call and
/// their number: tb::Problem splits a batch into chunks (one per thread), so a result may not depend on
/// the chunk it was computed in. tb::Problem::evaluate_batch uses it when present.
template <class M>
concept HasBatch = requires(const M& m, std::span<const double> xs, std::span<Evaluation> outs) {
  {m.evaluate_batch(xs, outs)};
};

/// Metrics measured once per run at its best point, after the solver stopped, and not counted as
/// evaluations (ProblemInfo::final_metric_names, in order): what a study wants to know about the answer
/// that the objective does not say, at a cost no solver should pay per evaluation.
template <class M>
concept HasFinalMetrics = requires(const M& m, std::span<const double> x) {
  { m.final_metrics(x) } -> std::convertible_to<std::vector<double>>;
};

/// The final metrics of n points at once (xs row-major, n x dim): entry i equals final_metrics() of
/// point i bit for bit (a model that simulates can share SIMD lanes among the points).
template <class M>
concept HasFinalMetricsBatch = requires(const M& m, std::span<const double> xs) {
  { m.final_metrics_batch(xs) } -> std::convertible_to<std::vector<std::vector<double>>>;
};

}  // namespace tb
