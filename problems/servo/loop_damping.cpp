#include "problems/servo/loop_damping.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include <Eigen/Eigenvalues>

#include "problems/servo/scalar_jet.hpp"

namespace tb::servo::detail {

namespace {
// Substeps of the linearized period: h = Ts / 4 resolves the hydraulic mode (about 800 rad/s) with
// omega h = 0.2, so the map is that of the plant, not of a coarse step (8 substeps change the moduli
// of the tested cases in the fifth digit).
constexpr int kLinearizationSubsteps = 4;
// Modes slower than this phase advance per period are left out: one step per period integrates
// them accurately (omega h < 0.2).
constexpr double kMinPhase_rad = 0.2;
}  // namespace

double oscillatory_mode_modulus(const Kernel& kernel, const ControllerParams& ctrl, const GainSet<double>& gains,
                                const X<double>& s, double v_prev, const traj::RefSample& ref) {
  using J = ceres::Jet<double, 6>;
  X<J> x{J(s.y, 0), J(s.v, 1), J(s.p1, 2), J(s.p2, 3), J(s.xv, 4)};
  const J vp(v_prev, 5);
  const X<J> x0 = x;
  const GainSet<J> g{J(gains.Kp_1s), J(gains.Kd_Nsm), J(gains.lambda_1s)};
  const J a_hat = (x.v - vp) * (1.0 / ctrl.Ts);
  const BasicControlOutput<J> co = control_law(ctrl, g, BasicControlInput<J>{x.y, x.v, x.p1, x.p2, a_hat, ref});
  const J u = kernel.sat(co.u_V);
  if (kernel.ideal) x.xv = u;
  const Stepper step(kernel, StepScheme::ros4, ctrl.Ts / kLinearizationSubsteps);
  Aux<J> aux;
  for (int i = 0; i < kLinearizationSubsteps; ++i) step.step(x, u, aux);
  // Rows: y, v, p1, p2, xv at t_{k+1} and the new v_prev = v_k. Pressures are scaled to MPa so that
  // the matrix is balanced (the eigenvalues do not depend on the scaling).
  const J* rows[6] = {&x.y, &x.v, &x.p1, &x.p2, &x.xv, &x0.v};
  const double scale[6] = {1.0, 1.0, 1e-6, 1e-6, 1.0, 1.0};
  Eigen::Matrix<double, 6, 6> P;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) P(r, c) = rows[r]->v[c] * scale[r] / scale[c];
  }
  if (!P.allFinite()) return HUGE_VAL;
  const Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> es(P, false);
  if (es.info() != Eigen::Success) return HUGE_VAL;
  double worst = 0.0;
  for (int i = 0; i < 6; ++i) {
    const std::complex<double> z = es.eigenvalues()[i];
    if (std::abs(std::arg(z)) >= kMinPhase_rad) worst = std::max(worst, std::abs(z));
  }
  return worst;
}

}  // namespace tb::servo::detail
