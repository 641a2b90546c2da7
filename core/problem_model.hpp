#pragma once
// What a problem author writes: a small model type checked by the ProblemModel concept.
//
//   struct MyModel {
//     tb::ProblemInfo info() const;                                   // required
//     void evaluate(std::span<const double> x, tb::Evaluation& out) const;  // required
//     void gradient(std::span<const double> x, std::span<double> g) const;  // optional
//     void residuals(std::span<const double> x, std::span<double> r) const; // optional
//   };
//
// evaluate() computes everything a point has in one call: the objective, the constraint values and
// the named metrics, because for simulation-based problems they all come from one expensive run
// (Ceres calls this an evaluation callback). Solvers never see a model; they see tb::Problem, the
// per-run handle that counts, checks, enforces the budget and records the trace.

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
  std::string name;                    ///< canonical spec, e.g. "sphere:dim=10"
  std::vector<double> lower;           ///< lower bounds, one per variable (finite)
  std::vector<double> upper;           ///< upper bounds, one per variable (finite, > lower)
  std::vector<std::string> variable_names;  ///< optional; empty means x0, x1, ...
  std::size_t n_eq = 0;                ///< equality constraints h(x) = 0, stored first in Evaluation::c
  std::size_t n_ineq = 0;              ///< inequality constraints g(x) <= 0, stored after the equalities
  std::size_t n_residuals = 0;         ///< length of residuals() when the model has the sum-of-squares form
  std::vector<std::string> metric_names;    ///< names of Evaluation::metrics, in order (units in the name)
  std::optional<double> known_optimum;      ///< best known objective value (published or analytic), if any
  std::vector<double> known_minimizer;      ///< a point that attains it, if known (may be empty)
  /// Tolerance on the constraint violation below which a point counts as feasible.
  double feasibility_tol = 1e-6;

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
  bool diverged = false;  ///< the simulation behind this point diverged (data, counted on its own)
  std::string failure_reason;  ///< why it failed or diverged (empty otherwise)
};

template <class M>
concept ProblemModel = requires(const M& m, std::span<const double> x, Evaluation& out) {
  { m.info() } -> std::convertible_to<ProblemInfo>;
  { m.evaluate(x, out) };
};

template <class M>
concept HasGradient = requires(const M& m, std::span<const double> x, std::span<double> g) {
  { m.gradient(x, g) };
};

template <class M>
concept HasResiduals = requires(const M& m, std::span<const double> x, std::span<double> r) {
  { m.residuals(x, r) };
};

/// Optional repair hook used by the constraint-handling wrapper (core/constraint_handling.hpp):
/// maps x (inside the bounds) to a nearby point that satisfies the equality constraints, in place.
template <class M>
concept HasRepair = requires(const M& m, std::span<double> x) {
  { m.repair(x) };
};

}  // namespace tb
