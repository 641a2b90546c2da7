// The piston's force balance with unequal areas A1 != A2 (problems/servo/plant.hpp, docs/servo-model.md
// section 1): M dv/dt = A1 p1 - A2 p2 - B v - Fc tanh(v / vs). The rig's defaults have A1 = A2, where a
// force balance that mixes the areas up (A1 (p1 - p2), A2 p1 - A1 p2, ...) gives the same numbers; here
// the areas differ by a factor 2 and every expectation is written out by hand. Dyadic parameters
// (A1 = 2^-11 m^2, A2 = 2^-12 m^2, M = 8 kg, v = 2^-5 m/s) make the saturated-friction case exact.
#include <cmath>

#include <gtest/gtest.h>

#include "problems/servo/plant.hpp"

namespace {

using tb::servo::PlantParams;
using tb::servo::PlantState;

PlantParams unequal_areas() {
  PlantParams p;
  p.A1 = 0x1p-11;  // 4.8828125e-4 m^2
  p.A2 = 0x1p-12;  // 2.44140625e-4 m^2
  p.M = 8.0;
  p.B = 500.0;
  p.Fc = 143.0;
  p.vs = 1e-3;
  return p;
}

TEST(PlantForceBalance, UnequalAreasSaturatedFrictionByHand) {
  const PlantParams p = unequal_areas();
  const PlantState x{0.1, 0x1p-5, 3.0e6, 2.0e6, 0.0};  // v = 0.03125 m/s: tanh(31.25) = 1 in double
  // A1 p1 = 1464.84375 N, A2 p2 = 488.28125 N, B v = 15.625 N, Fc = 143 N:
  // dv/dt = (1464.84375 - 488.28125 - 15.625 - 143) / 8 = 817.9375 / 8 = 102.2421875 m/s^2.
  EXPECT_DOUBLE_EQ(tb::servo::hydraulic_force(p, x), 1464.84375 - 488.28125);
  EXPECT_DOUBLE_EQ(tb::servo::plant_rates(p, x, 0.0).dv, 102.2421875);
}

TEST(PlantForceBalance, UnequalAreasRetractingInTheSmoothFrictionZoneByHand) {
  const PlantParams p = unequal_areas();
  const PlantState x{0.05, -5e-4, 1.2e6, 2.6e6, 0.0};
  // A1 p1 = 585.9375 N, A2 p2 = 634.765625 N, B v = -0.25 N, Fc tanh(-0.5) = -143 * 0.46211715726000974 N.
  const double expected = (585.9375 - 634.765625 + 0.25 + 143.0 * 0.46211715726000974) / 8.0;  // 2.18808 m/s^2
  EXPECT_NEAR(tb::servo::plant_rates(p, x, 0.0).dv, expected, 1e-13 * std::abs(expected));
  EXPECT_DOUBLE_EQ(tb::servo::hydraulic_force(p, x), 585.9375 - 634.765625);
}

TEST(PlantForceBalance, InitialStateBalancesTheAreasSoThePistonStartsAtRest) {
  // p1 = (ps + p0) / 2 = 2.55e6 Pa, p2 = p1 A1 / A2 = 5.1e6 Pa: A1 p1 - A2 p2 = 0, and at v = 0 the
  // friction is tanh(0) = 0, so dv/dt = 0 exactly.
  const PlantParams p = unequal_areas();
  const PlantState x = tb::servo::initial_state(p, 0.1);
  EXPECT_DOUBLE_EQ(x.p1_Pa, 2.55e6);
  EXPECT_DOUBLE_EQ(x.p2_Pa, 5.1e6);
  EXPECT_EQ(tb::servo::hydraulic_force(p, x), 0.0);
  EXPECT_EQ(tb::servo::plant_rates(p, x, 0.0).dv, 0.0);
}

TEST(PlantForceBalance, UnequalAreasInTheChamberRatesAndTheJacobianByHand) {
  const PlantParams p = unequal_areas();
  const PlantState x{0.1, 0x1p-5, 3.0e6, 2.0e6, 0.0};  // closed valve: Q1 = Q2 = 0
  const auto r = tb::servo::plant_rates(p, x, 0.0);
  // V1 = V10 + A1 y, V2 = V20 + A2 (L - y); dp1 = beta / V1 (0 - A1 v), dp2 = beta / V2 (A2 v - 0).
  const double V1 = 3.0e-5 + 0x1p-11 * 0.1, V2 = 3.0e-5 + 0x1p-12 * (0.2 - 0.1);
  EXPECT_NEAR(r.dp1, -1e9 / V1 * 0x1p-11 * 0x1p-5, 1e-12 * 1e9 / V1 * 0x1p-16);
  EXPECT_NEAR(r.dp2, 1e9 / V2 * 0x1p-12 * 0x1p-5, 1e-12 * 1e9 / V2 * 0x1p-17);
  // Row v of the Jacobian: d(dv/dt)/dp1 = A1 / M, d(dv/dt)/dp2 = -A2 / M.
  const auto J = tb::servo::plant_jacobian(p, x, 0.0);
  EXPECT_DOUBLE_EQ(J(1, 2), 0x1p-11 / 8.0);
  EXPECT_DOUBLE_EQ(J(1, 3), -0x1p-12 / 8.0);
}

}  // namespace
