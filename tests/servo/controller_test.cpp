// The cascade control law of docs/servo-model.md, section 2, checked against the formulas written out here and against
// its design property (paper eq. 10): with an exact model and an ideal valve, the commanded u makes the
// plant's force rate equal dF_Hd - Kp (F_H - F_Hd).
#include <cmath>
#include <utility>

#include <gtest/gtest.h>

#include "problems/servo/controller.hpp"
#include "problems/servo/plant.hpp"

namespace {

using tb::servo::ControlInput;
using tb::servo::ControllerParams;
using tb::servo::Gains;
using tb::servo::ValveBranch;

// The law written out independently, for one explicitly chosen branch.
double expected_u(const ControllerParams& c, const Gains& g, const ControlInput& in, bool extend, double* N_out) {
  const auto& r = in.ref;
  const double L = g.lambda_1s;
  const double e = in.y_m - r.q_m, de = in.v_ms - r.v_ms, dde = in.a_hat_ms2 - r.a_ms2;
  const double FHd = c.M * (r.a_ms2 - L * de) + c.B * (r.v_ms - L * e) - g.Kd_Nsm * (de + L * e);
  const double dFHd = c.M * (r.j_ms3 - L * dde) + c.B * (r.a_ms2 - L * de) - g.Kd_Nsm * (dde + L * de);
  const double V1 = c.V10 + c.A1 * in.y_m, V2 = c.V20 + c.A2 * (c.L - in.y_m);
  const double f1 = c.beta / V1, f2 = c.beta / V2;
  const double FH = c.A1 * in.p1_Pa - c.A2 * in.p2_Pa;
  const double N = dFHd - g.Kp_1s * (FH - FHd) + (c.A1 * c.A1 * f1 + c.A2 * c.A2 * f2) * in.v_ms;
  const double g1 = extend ? std::sqrt(std::max(c.ps - in.p1_Pa, 1e3)) : std::sqrt(std::max(in.p1_Pa - c.p0, 1e3));
  const double g2 = extend ? std::sqrt(std::max(in.p2_Pa - c.p0, 1e3)) : std::sqrt(std::max(c.ps - in.p2_Pa, 1e3));
  if (N_out) *N_out = N;
  return std::clamp(N / (c.A1 * f1 * c.Kv1 * g1 + c.A2 * f2 * c.Kv2 * g2), -c.u_max, c.u_max);
}

TEST(Controller, ZeroErrorAtRestGivesZeroCommand) {
  const ControllerParams c;
  const ControlInput in{0.1, 0.0, 2.55e6, 2.55e6, 0.0, {0.1, 0.0, 0.0, 0.0}};
  const auto o = tb::servo::control_law(c, Gains::empirical(), in);
  EXPECT_EQ(o.N, 0.0);
  EXPECT_EQ(o.u_V, 0.0);
  EXPECT_EQ(o.branch(), ValveBranch::extend);  // N = 0 takes the u >= 0 branch
  EXPECT_DOUBLE_EQ(o.g1, std::sqrt(5e6 - 2.55e6));
  EXPECT_DOUBLE_EQ(o.g2, std::sqrt(2.55e6 - 1e5));
}

TEST(Controller, BranchFollowsSignOfN) {
  const ControllerParams c;
  const Gains g = Gains::empirical();
  // Zero tracking error: N is dominated by -Kp (F_H - F_Hd), so the sign of the measured force decides.
  // Unequal pressures make the two branches' square roots differ.
  int seen_extend = 0, seen_retract = 0;
  for (const auto& [p1, p2] : {std::pair{3.2e6, 1.4e6}, std::pair{1.4e6, 3.2e6}}) {
    const ControlInput in{0.13, 0.01, p1, p2, 0.02, {0.13, 0.01, 0.02, -0.1}};
    const auto o = tb::servo::control_law(c, g, in);
    double N = 0.0;
    expected_u(c, g, in, true, &N);
    const bool extend = N >= 0.0;
    (extend ? seen_extend : seen_retract)++;
    const double u = expected_u(c, g, in, extend, nullptr);
    EXPECT_NEAR(o.N, N, 1e-9 * std::fabs(N));
    EXPECT_EQ(o.branch(), extend ? ValveBranch::extend : ValveBranch::retract);
    EXPECT_NEAR(o.u_V, u, 1e-12 + 1e-9 * std::fabs(u));
    EXPECT_EQ(std::signbit(o.u_V), std::signbit(o.N));  // D > 0 on both branches
    EXPECT_GT(o.D, 0.0);
    // The other branch would give a clearly different value.
    EXPECT_GT(std::fabs(expected_u(c, g, in, !extend, nullptr) - u), 1e-2 * std::fabs(u));
    if (extend) {
      EXPECT_DOUBLE_EQ(o.g1, std::sqrt(5e6 - p1));
      EXPECT_DOUBLE_EQ(o.g2, std::sqrt(p2 - 1e5));
    } else {
      EXPECT_DOUBLE_EQ(o.g1, std::sqrt(p1 - 1e5));
      EXPECT_DOUBLE_EQ(o.g2, std::sqrt(5e6 - p2));
    }
  }
  EXPECT_EQ(seen_extend, 1);
  EXPECT_EQ(seen_retract, 1);
}

TEST(Controller, SquareRootFloorAndClamp) {
  const ControllerParams c;
  const Gains g = Gains::empirical();
  // 1 cm behind the reference with p1 = ps and p2 = p0: the law asks to extend (N > 0) although neither
  // metering edge has a pressure drop; both square-root arguments are floored at 1e3 Pa, D stays > 0.
  const ControlInput in{0.09, 0.0, 5e6, 1e5, 0.0, {0.1, 0.0, 0.0, 0.0}};
  const auto o = tb::servo::control_law(c, g, in);
  EXPECT_GT(o.N, 0.0);
  EXPECT_EQ(o.branch(), ValveBranch::extend);
  EXPECT_DOUBLE_EQ(o.g1, std::sqrt(1e3));
  EXPECT_DOUBLE_EQ(o.g2, std::sqrt(1e3));
  EXPECT_GT(o.D, 0.0);
  EXPECT_TRUE(std::isfinite(o.u_raw_V));
  EXPECT_GT(o.u_raw_V, c.u_max);
  EXPECT_EQ(o.u_V, c.u_max);  // clamped
}

// Feedback linearisation (paper eqs. 2, 9, 10): with the controller's model equal to the plant and an ideal
// valve, the plant's dF_H/dt under the commanded u equals dF_Hd - Kp (F_H - F_Hd).
TEST(Controller, ImposesTheForceDynamicsOfEq10) {
  tb::servo::PlantParams p;
  p.tau_v = 0.0;
  const ControllerParams c = ControllerParams::matching(p);
  for (double dy : {-3e-5, 4e-5}) {
    const tb::servo::PlantState x{0.12 + dy, 0.02, 3.0e6, 2.1e6, 0.0};
    const ControlInput in{x.y_m, x.v_ms, x.p1_Pa, x.p2_Pa, 0.05, {0.12, 0.021, 0.04, 0.2}};
    for (const Gains& g : {Gains::empirical(), Gains::optimized()}) {
      const auto o = tb::servo::control_law(c, g, in);
      ASSERT_LT(std::fabs(o.u_V), c.u_max);
      const auto r = tb::servo::plant_rates(p, x, o.u_V);
      const double dFH = p.A1 * r.dp1 - p.A2 * r.dp2;
      const double target = o.dF_Hd_Ns - g.Kp_1s * (o.F_H_N - o.F_Hd_N);
      EXPECT_NEAR(dFH, target, 1e-8 * (std::fabs(target) + 1e3));
    }
  }
}

// Non-zero position, velocity and acceleration errors, every intermediate of docs/servo-model.md, section 2 by hand:
//   gains Kp = 100 1/s, Kd = 2000 N s/m, lambda = 50 1/s; nominal M = 10 kg, B = 500 N s/m
//   reference q = 0.1 m, v = 0.01 m/s, a = 0.2 m/s^2, j = -3 m/s^3; measured y = 0.1004 m, v = 0.013 m/s,
//   a_hat = 0.5 m/s^2, so e = 4e-4 m, de = 3e-3 m/s, dde = 0.3 m/s^2
//   v_r = 0.01 - 50 * 4e-4 = -0.01        a_r = 0.2 - 50 * 3e-3 = 0.05       j_r = -3 - 50 * 0.3 = -18
//   z = 3e-3 + 50 * 4e-4 = 0.023           dz = 0.3 + 50 * 3e-3 = 0.45
//   F_Hd  = 10 * 0.05 + 500 * (-0.01) - 2000 * 0.023 = 0.5 - 5 - 46 = -50.5 N
//   dF_Hd = 10 * (-18) + 500 * 0.05 - 2000 * 0.45 = -180 + 25 - 900 = -1055 N/s
//   F_H = A (p1 - p2) = 4.908738521234052e-4 m^2 * 1e6 Pa = 490.8738521234052 N (A = pi/4 0.025^2)
TEST(Controller, NonZeroErrorsGiveTheHandComputedForces) {
  const ControllerParams c;
  const Gains g{100.0, 2000.0, 50.0};
  const ControlInput in{0.1004, 0.013, 3.0e6, 2.0e6, 0.5, {0.1, 0.01, 0.2, -3.0}};
  const auto o = tb::servo::control_law(c, g, in);
  EXPECT_NEAR(o.e_m, 4e-4, 1e-15);
  EXPECT_NEAR(o.de_ms, 3e-3, 1e-15);
  EXPECT_NEAR(o.dde_ms2, 0.3, 1e-14);
  EXPECT_NEAR(o.z_ms, 0.023, 1e-14);
  EXPECT_NEAR(o.F_Hd_N, -50.5, 1e-10);
  EXPECT_NEAR(o.dF_Hd_Ns, -1055.0, 1e-9);
  EXPECT_NEAR(o.F_H_N, 490.8738521234052, 1e-9);
  // N = dF_Hd - Kp (F_H - F_Hd) + (A1^2 f1 + A2^2 f2) v: the first two terms by hand, the last from the
  // volumes V1 = V10 + A y, V2 = V20 + A (L - y).
  const double A = 4.908738521234052e-4;
  const double f1 = 1e9 / (3e-5 + A * 0.1004), f2 = 1e9 / (3e-5 + A * (0.2 - 0.1004));
  const double N = -1055.0 - 100.0 * (490.8738521234052 + 50.5) + (A * A * f1 + A * A * f2) * 0.013;
  EXPECT_NEAR(o.N, N, 1e-9 * std::fabs(N));
  // The velocity term (about +7.9e4 N/s) outweighs the force error (-5.4e4 N/s): N > 0, so the extend
  // branch: g1 = sqrt(ps - p1), g2 = sqrt(p2 - p0).
  EXPECT_GT(o.N, 0.0);
  EXPECT_EQ(o.branch(), ValveBranch::extend);
  const double D = A * f1 * 1.886e-8 * std::sqrt(5e6 - 3.0e6) + A * f2 * 1.886e-8 * std::sqrt(2.0e6 - 1e5);
  EXPECT_NEAR(o.D, D, 1e-12 * D);
  EXPECT_NEAR(o.u_V, N / D, 1e-12 * std::fabs(N / D));
}

// A rod-side area half the piston's (an asymmetric cylinder, which the rig's equal default areas cannot
// tell apart from a swapped one): the measured force and the volumes by hand,
//   F_H = A1 p1 - A2 p2 = 4.908738521234052e-4 * 3e6 - 2.454369260617026e-4 * 2e6 = 1472.6215563702156 - 490.8738521234052
//       = 981.7477042468104 N,  V1 = V10 + A1 y,  V2 = V20 + A2 (L - y).
TEST(Controller, UnequalAreasGiveTheHandComputedForce) {
  ControllerParams c;
  c.A2 = 0.5 * c.A1;
  const Gains g{100.0, 2000.0, 50.0};
  const ControlInput in{0.1004, 0.013, 3.0e6, 2.0e6, 0.5, {0.1, 0.01, 0.2, -3.0}};
  const auto o = tb::servo::control_law(c, g, in);
  EXPECT_NEAR(o.F_H_N, 981.7477042468104, 1e-9);
  const double A1 = 4.908738521234052e-4, A2 = 2.454369260617026e-4;
  const double f1 = 1e9 / (3e-5 + A1 * 0.1004), f2 = 1e9 / (3e-5 + A2 * (0.2 - 0.1004));
  const double N = -1055.0 - 100.0 * (981.7477042468104 + 50.5) + (A1 * A1 * f1 + A2 * A2 * f2) * 0.013;
  EXPECT_NEAR(o.N, N, 1e-9 * std::fabs(N));
}

// The sampled controller feeds the backward difference of the measured velocity into the law: the
// same numbers as above, reached through two samples 1 ms apart (0.0125 m/s -> 0.013 m/s: a_hat = 0.5).
TEST(Controller, CascadeControllerUsesTheBackwardDifferenceOfTheSampledVelocity) {
  const ControllerParams c;
  const Gains g{100.0, 2000.0, 50.0};
  tb::servo::CascadeController ctl(c, g);
  const tb::traj::RefSample ref{0.1, 0.01, 0.2, -3.0};
  const auto first = ctl.update(0.1004, 0.0125, 3.0e6, 2.0e6, ref);
  EXPECT_EQ(first.dde_ms2, 0.0);  // k = 0: a_hat = a_d
  const auto o = ctl.update(0.1004, 0.013, 3.0e6, 2.0e6, ref);
  EXPECT_NEAR(o.dde_ms2, 0.3, 1e-9);
  EXPECT_NEAR(o.F_Hd_N, -50.5, 1e-10);
  EXPECT_NEAR(o.dF_Hd_Ns, -1055.0, 1e-6);
}

TEST(Controller, BackwardDifferenceAcceleration) {
  ControllerParams c;
  c.Ts = 1e-3;
  // Kp = Kd = 0, lambda = 100: dF_Hd = M (j_d - lambda dde) + B (a_d - lambda de) exposes a_hat.
  const Gains g{0.0, 0.0, 100.0};
  tb::servo::CascadeController ctl(c, g);
  const tb::traj::RefSample ref{0.1, 0.0, 0.5, 0.0};
  const auto o0 = ctl.update(0.1, 0.0, 2.55e6, 2.55e6, ref);  // k = 0: a_hat = a_d, so dde = 0
  EXPECT_NEAR(o0.dF_Hd_Ns, c.B * 0.5, 1e-9);
  const auto o1 = ctl.update(0.1, 0.002, 2.55e6, 2.55e6, ref);  // a_hat = 0.002 / 1e-3 = 2
  EXPECT_NEAR(o1.dF_Hd_Ns, c.M * (-100.0 * (2.0 - 0.5)) + c.B * (0.5 - 100.0 * 0.002), 1e-9);
  const auto o2 = ctl.update(0.1, 0.002, 2.55e6, 2.55e6, ref);  // a_hat = 0
  EXPECT_NEAR(o2.dF_Hd_Ns, c.M * (-100.0 * (0.0 - 0.5)) + c.B * (0.5 - 100.0 * 0.002), 1e-9);
}

}  // namespace
