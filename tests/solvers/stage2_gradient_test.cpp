// Gradient solvers on stage 2 (servo.stage2:trajectory=poly7, paper box) through the finite-difference
// fallback (the stage-2 model has no derivatives of its own yet), against Firefly.
//
// Reference: the best RMS error Firefly finds, 6.772950369615118e-05 m, at the box corner (Kp, Kd,
// lambda) = (250, 4100, 350): the same value in each of 10 runs of `tunebench solve --problem
// servo.stage2:trajectory=poly7 --solver firefly --seed k`, k = 1..10 (default Firefly settings,
// 1854-2327 evaluations each). It comes from another solver, before and outside this test.
#include <gtest/gtest.h>

#include "tests/solvers/test_support.hpp"

namespace {

constexpr double kBestFirefly_m = 6.772950369615118e-05;

TEST(Stage2Gradient, SlsqpAndMmaOnFiniteDifferencesReachFireflysBestWithinOnePercent) {
  // SLSQP with the gains mapped onto the unit box (scale=box): in the raw gains its first quasi-Newton
  // step is ~1e-7 and meets xtol_rel at once (NLOPT_XTOL_REACHED after 3 calls, 2-4 times Firefly's error).
  for (const char* solver : {"nlopt:algorithm=LD_SLSQP,scale=box", "nlopt:algorithm=LD_MMA"}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      SCOPED_TRACE(std::string(solver) + " seed " + std::to_string(seed));
      const tb::Result r = tb::test::run("servo.stage2:trajectory=poly7", solver, seed);  // start=random
      ASSERT_EQ(r.status, tb::Status::success) << r.message;
      EXPECT_LE(r.f, 1.01 * kBestFirefly_m) << r.message;
      EXPECT_GT(r.finite_difference_gradients, 0);
      EXPECT_EQ(r.gradient_evaluations, 0);
      EXPECT_LT(r.evaluations, 500);  // Firefly needed about 2000
    }
  }
}

}  // namespace
