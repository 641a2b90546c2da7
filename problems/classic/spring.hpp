#pragma once
// Tension/compression spring design (Belegundu 1982, PhD thesis, University of Iowa; Arora 1989,
// "Introduction to Optimum Design", McGraw-Hill): minimise the weight of a helical spring under a
// minimum deflection, shear stress, surge frequency and outer-diameter limit.
//
// Variables: x1 = d wire diameter [in], x2 = D mean coil diameter [in], x3 = N number of active
// coils (continuous, as in the literature). Bounds d in [0.05, 2], D in [0.25, 1.3], N in [2, 15].
//
//   f  = (N + 2) D d^2                                                  (proportional to mass)
//   g1 = 1 - D^3 N / (71785 d^4)                               <= 0   (deflection)
//   g2 = (4 D^2 - d D) / (12566 (D d^3 - d^4)) + 1 / (5108 d^2) - 1 <= 0   (shear stress)
//   g3 = 1 - 140.45 d / (D^2 N)                                <= 0   (surge frequency)
//   g4 = (d + D) / 1.5 - 1                                     <= 0   (outer diameter)
//
// All four are already dimensionless ratios minus one, so they are used unscaled; feasibility_tol =
// 1e-6. g2 is singular at D = d (+inf there, which tb::Problem records as a failed evaluation) and
// meaningless for D < d; no point with D <= 1.87 d can compete (f >= 0.018 there), so this is left as
// published.
//
// Optimum 0.012665232788 at (0.0516890611, 0.3567177398, 11.2889657516) with g1, g2 active
// (computed; the published best value is 0.012665). The often-quoted rounded point
// (0.051690, 0.356750, 11.287126) violates g2 by 2.2e-5 and has f = 0.0126650847 (lower than the
// optimum because it is slightly infeasible).

#include <span>

#include "core/options.hpp"
#include "core/problem_model.hpp"

namespace tb::classic {

/// The spring problem has no options.
struct SpringOptions {
  void bind(OptionBinder&) {}
  void validate() const {}
};

class Spring {
 public:
  explicit Spring(SpringOptions options = {});
  ProblemInfo info() const { return info_; }
  /// out.f = (N + 2) D d^2, out.c = (g1, g2, g3, g4), no metrics.
  void evaluate(std::span<const double> x, Evaluation& out) const;
  /// evaluate() with the exact gradient and the 4 x 3 constraint Jacobian.
  void evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> grad_f,
                                 std::span<double> jac_c) const;
  const SpringOptions& options() const { return options_; }

 private:
  SpringOptions options_;
  ProblemInfo info_;
};

static_assert(ProblemModel<Spring> && HasDerivatives<Spring>);

}  // namespace tb::classic
