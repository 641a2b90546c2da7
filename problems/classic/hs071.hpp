#pragma once
// Hock-Schittkowski problem 71 (Hock & Schittkowski 1981, "Test Examples for Nonlinear Programming
// Codes", Lecture Notes in Economics and Mathematical Systems 187, Springer, p. 92), the standard
// constrained smoke test of Ipopt and NLopt:
//
//   min  f = x1 x4 (x1 + x2 + x3) + x3
//   s.t. x1 x2 x3 x4 >= 25,   x1^2 + x2^2 + x3^2 + x4^2 = 40,   1 <= x_i <= 5,
//   start x0 = (1, 5, 5, 1) (f(x0) = 16, infeasible).
//
// Constraint scaling (our choice, as for the other classic problems: relative excess, so that one
// feasibility_tol = 1e-6 reads the same for both):
//   c[0] = (x1^2 + x2^2 + x3^2 + x4^2) / 40 - 1 = 0     (equality, stored first)
//   c[1] = 1 - x1 x2 x3 x4 / 25 <= 0
// Optimum f* = 17.014017289156302 at (1, 4.7429996372644171, 3.8211499841848739, 1.3794082931726724),
// with x1 at its lower bound and both constraints active (published: 17.0140173; our digits from
// Newton's method on the KKT system in 40-digit arithmetic; tests/classic re-derives them).
// Exact derivatives (evaluate_with_derivatives).

#include <span>

#include "core/options.hpp"
#include "core/problem_model.hpp"

namespace tb::classic {

/// hs071 has no options.
struct Hs071Options {
  void bind(OptionBinder&) {}
  void validate() const {}
};

class Hs071 {
 public:
  explicit Hs071(Hs071Options options = {});
  ProblemInfo info() const { return info_; }
  /// out.f, out.c = (equality, inequality) as above; no metrics.
  void evaluate(std::span<const double> x, Evaluation& out) const;
  /// evaluate() with the exact gradient and the 2 x 4 constraint Jacobian.
  void evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> grad_f,
                                 std::span<double> jac_c) const;

 private:
  ProblemInfo info_;
};

static_assert(ProblemModel<Hs071> && HasDerivatives<Hs071>);

}  // namespace tb::classic
