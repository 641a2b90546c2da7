#include "core/point_cache.hpp"

#include <algorithm>

namespace tb {

bool PointCache::holds(std::span<const double> x) const {
  return valid_ && rec_.x.size() == x.size() && std::equal(x.begin(), x.end(), rec_.x.begin());
}

const EvalRecord& PointCache::at(std::span<const double> x, bool with_derivatives) {
  ++requests_;
  if (holds(x) && (!with_derivatives || has_derivatives_)) {
    ++hits_;
    return rec_;
  }
  const bool same = holds(x);
  if (!same) {
    valid_ = false;
    has_derivatives_ = has_residuals_ = has_residual_jacobian_ = false;
  }
  const ProblemInfo& in = problem_.info();
  if (with_derivatives) {
    grad_.assign(in.dim(), 0.0);
    jac_.assign(in.n_constraints() * in.dim(), 0.0);
    rec_ = problem_.evaluate_with_derivatives(x, grad_, jac_, fd_);
    has_derivatives_ = true;
  } else {
    rec_ = problem_.evaluate(x);
  }
  valid_ = true;
  return rec_;
}

const EvalRecord& PointCache::residuals_at(std::span<const double> x, bool with_jacobian) {
  ++requests_;
  if (holds(x) && has_residuals_ && (!with_jacobian || has_residual_jacobian_)) {
    ++hits_;
    return rec_;
  }
  if (!holds(x)) {
    valid_ = false;
    has_derivatives_ = has_residuals_ = has_residual_jacobian_ = false;
  }
  const ProblemInfo& in = problem_.info();
  r_.assign(in.n_residuals, 0.0);
  jac_r_.assign(with_jacobian ? in.n_residuals * in.dim() : 0, 0.0);
  rec_ = problem_.evaluate_residuals(x, r_, jac_r_, fd_);
  has_residuals_ = true;
  has_residual_jacobian_ = with_jacobian;
  valid_ = true;
  return rec_;
}

}  // namespace tb
