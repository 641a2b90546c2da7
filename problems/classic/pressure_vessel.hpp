#pragma once
// Pressure vessel design (Sandgren 1990, J. Mech. Des. 112(2):223-229; Kannan & Kramer 1994,
// J. Mech. Des. 116(2):405-411): a cylindrical vessel capped by hemispherical heads, minimising the
// cost of material, forming and welding.
//
// Variables (inches): x1 = Ts shell thickness, x2 = Th head thickness, x3 = R inner radius,
// x4 = L length of the cylindrical section. Bounds: Ts, Th in [0.0625, 6.1875]; R, L in [10, 200].
//
//   f  = 0.6224 Ts R L + 1.7781 Th R^2 + 3.1661 Ts^2 L + 19.84 Ts^2 R            (cost, $)
//   g1 = -Ts + 0.0193 R                     <= 0   (shell thickness for the hoop stress)     [in]
//   g2 = -Th + 0.00954 R                    <= 0   (head thickness)                          [in]
//   g3 = (1296000 - pi R^2 L - 4/3 pi R^3) / 1296000 <= 0  (volume >= 750 ft^3)    [relative]
//   g4 = (L - 240) / 240                    <= 0   (length limit)                      [relative]
//
// Constraint scaling (our choice): the published g3 is in in^3 (order 1e6) and g4 in inches. We
// divide g3 by the required volume 1296000 in^3 and g4 by 240 in, and keep g1, g2 in inches (the
// thicknesses are of order 1 in). Then a violation of 1e-6 in any active constraint buys a cost
// reduction of the same order (about 7e-3, 3e-3 and 5e-3 $ for g1, g2, g3 at the optimum, i.e.
// ~1e-6 relative), so one feasibility_tol (1e-6) is fair to all four. g4 is never active with
// L <= 200 but is kept for fidelity to the published formulation.
//
// discrete=false (default): the continuous form. Optimum 5885.332773616 at
//   (0.778168641375, 0.384649162628, 40.319618724099, 200): g1, g2, g3 and the bound L <= 200 are
//   active (see docs/classic-problems.md for the derivation; published 5885.332774).
// discrete=true: the classic mixed form. Ts and Th are rounded UP to the next multiple of 0.0625 in
//   inside evaluate() (values within 1e-9 of a step, relative to the step, count as on the step, so
//   that 0.8125000000000001 stays 0.8125). Optimum 6059.714335048 at
//   (0.8125, 0.4375, 42.098445595855, 176.636595842439) (published 6059.714335).

#include <span>

#include "core/options.hpp"
#include "core/problem_model.hpp"

namespace tb::classic {

struct PressureVesselOptions {
  bool discrete = false;  ///< round Ts, Th up to multiples of 0.0625 in inside the evaluation
  void bind(OptionBinder& b) {
    b.add("discrete", discrete, "round shell and head thickness up to multiples of 0.0625 in (mixed form)");
  }
  void validate() const {}
};

class PressureVessel {
 public:
  static constexpr double kThicknessStep_in = 0.0625;     ///< plate thickness increment [in]
  static constexpr double kRequiredVolume_in3 = 1296000;  ///< 750 ft^3 [in^3]
  static constexpr double kMaxLength_in = 240.0;          ///< length limit of g4 [in]

  explicit PressureVessel(PressureVesselOptions options = {});
  ProblemInfo info() const { return info_; }
  /// out.f = cost, out.c = (g1, g2, g3, g4) scaled as above, out.metrics = (shell thickness used [in],
  /// head thickness used [in], inner volume [in^3]); the thicknesses differ from x1, x2 only in
  /// the discrete form.
  void evaluate(std::span<const double> x, Evaluation& out) const;
  /// evaluate() with the exact gradient and the 4 x 4 constraint Jacobian. In the discrete form the
  /// rounded thicknesses are piecewise constant in x1, x2: their derivative is 0 (exact between the
  /// steps, undefined on them); gradient solvers are not meant for that form.
  void evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> grad_f,
                                 std::span<double> jac_c) const;
  /// The thickness evaluate() uses for a variable value t [in]: t itself, or t rounded up to the
  /// next multiple of kThicknessStep_in when discrete.
  double thickness_used(double t_in) const;
  /// The published cost function (no rounding).
  static double cost(double ts_in, double th_in, double r_in, double l_in);
  const PressureVesselOptions& options() const { return options_; }

 private:
  PressureVesselOptions options_;
  ProblemInfo info_;
};

static_assert(ProblemModel<PressureVessel> && HasDerivatives<PressureVessel>);

}  // namespace tb::classic
