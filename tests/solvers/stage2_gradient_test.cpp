// Gradient solvers on stage 2 (servo.stage2:trajectory=poly7, paper box) with the model's exact
// derivatives (forward-mode AD through the simulation), against Firefly.
//
// Reference: the best RMS error Firefly finds, 6.772950369615118e-05 m, at the box corner (Kp, Kd,
// lambda) = (250, 4100, 350): the same value in each of 10 runs of `tunebench solve --problem
// servo.stage2:trajectory=poly7 --solver firefly --seed k`, k = 1..10 (default Firefly settings,
// 1854-2327 evaluations each). It comes from another solver, before and outside this test.
#include <cmath>

#include <gtest/gtest.h>

#include "tests/solvers/test_support.hpp"

namespace {

constexpr double kBestFirefly_m = 6.772950369615118e-05;

// From random starts (seeds 1..5), each solver ends within 1 % of Firefly's best with the model's
// gradient (no finite differences) and far fewer evaluations. Observed: 5/5 for each.
//   - SLSQP with the gains mapped onto the unit box (scale=box): in the raw gains its first
//     quasi-Newton step is tiny and meets xtol_rel at once;
//   - Ipopt with its default box and objective scaling (the objective is 1e-4 m);
//   - Ceres on the residual form with its default bound transform.
TEST(Stage2Gradient, SlsqpIpoptAndCeresWithExactDerivativesReachFireflysBestWithinOnePercent) {
  for (const char* solver : {"nlopt:algorithm=LD_SLSQP,scale=box", "ipopt", "ceres"}) {
    int ok = 0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      SCOPED_TRACE(std::string(solver) + " seed " + std::to_string(seed));
      const tb::Result r = tb::test::run("servo.stage2:trajectory=poly7", solver, seed);  // start=random
      ASSERT_EQ(r.status, tb::Status::success) << r.message;
      ok += r.f <= 1.01 * kBestFirefly_m;
      EXPECT_EQ(r.finite_difference_gradients, 0);
      EXPECT_GT(r.gradient_evaluations, 0);
      EXPECT_LT(r.evaluations, 1000);  // Firefly needed about 2000
    }
    EXPECT_GE(ok, 4) << solver;
  }
}

// The model's gradient (AD) against central differences of the model's own evaluate(), at an interior
// point of the paper box.
TEST(Stage2Gradient, TheModelGradientAgreesWithFiniteDifferencesOfTheHandle) {
  const tb::AnyModel m = tb::test::problems().make("servo.stage2:trajectory=poly7");
  const std::vector<double> x{120.0, 2500.0, 200.0};
  tb::Evaluation e;
  std::vector<double> g(3), jac(3);
  m.evaluate_with_derivatives(x, e, g, jac);
  for (std::size_t i = 0; i < 3; ++i) {
    std::vector<double> up = x, dn = x;
    const double h = 1e-6 * x[i];
    up[i] += h;
    dn[i] -= h;
    tb::Evaluation a, b;
    m.evaluate(up, a);
    m.evaluate(dn, b);
    const double fd = (a.f - b.f) / (2 * h);
    EXPECT_NEAR(g[i], fd, 1e-4 * std::fabs(fd)) << "gain " << i;
    EXPECT_EQ(jac[i], 0.0);  // the stability constraint is piecewise constant
  }
}

}  // namespace
