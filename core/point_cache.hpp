#pragma once
// A one-point memo in front of tb::Problem for adapters whose library asks for the objective, the
// constraints and their derivatives in separate callbacks at the same x: NLopt calls the objective and
// each constraint function separately, Ipopt calls eval_f, eval_g, eval_grad_f and eval_jac_g (and its
// new_x flag cannot be trusted for this, pagmo's note), Ceres asks for residuals and later for the
// Jacobian at the accepted point. Without the memo every callback would run the simulation again.
//
// The memo keeps the most recent point (compared bit for bit) with what was computed there: the record
// (value, constraints, metrics), and, if asked, the gradient and constraint Jacobian, or the residuals
// and their Jacobian. A request it can answer costs nothing and is not counted; otherwise it goes to
// the handle, so Problem::evaluations() counts distinct simulations. Asking for derivatives at a point
// whose value is already known runs the derivative pass there (counted as one evaluation and one
// gradient evaluation), or, for finite differences, only the perturbed points (the handle reuses the
// base value).

#include <cstdint>
#include <span>
#include <vector>

#include "core/problem.hpp"

namespace tb {

class PointCache {
 public:
  PointCache(Problem& problem, FiniteDifferences fd) : problem_(problem), fd_(fd) {}

  /// The record at x, and gradient()/jacobian() there when with_derivatives.
  const EvalRecord& at(std::span<const double> x, bool with_derivatives);
  /// Objective gradient (dim entries) at the point of the last at(x, true).
  std::span<const double> gradient() const { return grad_; }
  /// Constraint Jacobian (n_constraints x dim, row-major) at the point of the last at(x, true).
  std::span<const double> jacobian() const { return jac_; }

  /// The residuals at x, and residual_jacobian() there when with_jacobian.
  const EvalRecord& residuals_at(std::span<const double> x, bool with_jacobian);
  std::span<const double> residuals() const { return r_; }
  std::span<const double> residual_jacobian() const { return jac_r_; }

  Problem& problem() { return problem_; }
  std::int64_t requests() const { return requests_; }
  /// Requests answered from the memo (no simulation).
  std::int64_t hits() const { return hits_; }

 private:
  bool holds(std::span<const double> x) const;

  Problem& problem_;
  FiniteDifferences fd_;
  bool valid_ = false;
  EvalRecord rec_;
  bool has_derivatives_ = false;
  std::vector<double> grad_, jac_;
  bool has_residuals_ = false, has_residual_jacobian_ = false;
  std::vector<double> r_, jac_r_;
  std::int64_t requests_ = 0;
  std::int64_t hits_ = 0;
};

}  // namespace tb
