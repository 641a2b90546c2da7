// The pagmo adapter: every algorithm reaches stated targets on sphere and rastrigin (f* = 0) at stated rates on
// seeds 301..310 (the targets were set from runs on seeds 201..210; the defaults are pagmo's own, not
// tuned); same seed, same result, on 1 and 4 threads; the budget is never exceeded; the constraint
// route is reported; the paper's stopping rules end a run generation by generation; stage 2 smoke.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "core/seeding.hpp"
#include "tests/solvers/test_support.hpp"

namespace {

tb::Result run_on(const tb::AnyModel& model, const std::string& solver, std::uint64_t seed, std::int64_t budget,
                  int threads = 1) {
  const auto s = tb::test::solvers().make(solver);
  tb::Problem p(model, tb::Budget{.max_evaluations = budget});
  return tb::solve(*s, p,
                   tb::RunContext{.seed = tb::derive_seed(seed, model.info().name, s->spec(), 0), .threads = threads});
}

tb::Result run_pagmo(const std::string& problem, const std::string& solver, std::uint64_t seed, std::int64_t budget,
                     int threads = 1) {
  return run_on(tb::test::problems().make(problem), solver, seed, budget, threads);
}

// Target f on sphere:dim=5 after 10000 evaluations and the least number of seeds of 301..310 that
// reach it. Measured on seeds 201..210 (worst f of the ten in the comment): the strong algorithms reach
// 1e-6 on all ten; the others stall above it within this budget with pagmo's defaults (pso, pso_gen,
// sea, sga, gaco, simulated_annealing; compass_search stops itself at its stop_range=0.01).
struct Expectation {
  double target;
  int min_successes;
};
const std::map<std::string, Expectation> kSphere5 = {
    {"de", {1e-6, 9}},                   // worst 9.8e-9
    {"sade", {1e-6, 9}},                 // 3.9e-16
    {"de1220", {1e-6, 9}},               // 3.6e-17
    {"cmaes", {1e-6, 9}},                // 3.4e-119
    {"xnes", {1e-6, 9}},                 // 2.0e-52
    {"pso", {1.0, 9}},                   // 0.10
    {"pso_gen", {1.0, 9}},               // 0.17
    {"bee_colony", {1e-6, 9}},           // 5.6e-10
    {"gwo", {1e-6, 9}},                  // 3.5e-117
    {"sea", {1e-2, 9}},                  // 7.2e-4
    {"sga", {5e-2, 9}},                  // 3.7e-3
    {"simulated_annealing", {0.3, 9}},   // 0.031
    {"ihs", {1e-6, 9}},                  // 1.1e-8
    {"compass_search", {0.2, 9}},        // 0.016
    {"gaco", {1e-2, 9}},                 // 7.2e-4
    {"cstrs_self_adaptive", {1e-6, 9}},  // 4.6e-9 (runs its inner de: sphere has no constraints)
};

// Every pagmo algorithm on `problem` with 10000 evaluations on the held-out seeds 301..310: at least
// min_successes of them reach f <= target, and none exceeds the budget.
void expect_held_out_targets(const std::string& problem, const std::map<std::string, Expectation>& expected) {
  ASSERT_EQ(expected.size(), tb::pagmo_algorithm_names().size());
  for (const auto& a : tb::pagmo_algorithm_names()) {
    const Expectation& e = expected.at(a);
    int ok = 0;
    for (std::uint64_t seed = 301; seed <= 310; ++seed) {
      const auto r = run_pagmo(problem, "pagmo:algorithm=" + a, seed, 10000);
      EXPECT_LE(r.evaluations, 10000) << a;
      ok += r.f <= e.target;
    }
    EXPECT_GE(ok, e.min_successes) << a << " on " << problem << ": " << ok << " of 10 seeds reached f <= " << e.target;
  }
}

TEST(Pagmo, EveryAlgorithmReachesItsStatedSphereTargetOnHeldOutSeeds) {
  expect_held_out_targets("sphere:dim=5", kSphere5);
}

// Rastrigin in 5 variables (f* = 0 at the origin; the local minima nearest it have f close to 1, 2, 3,
// ...) after 10000 evaluations. The rule: on 50 tuning seeds (201..250) the target is the 90th
// percentile of the final f rounded up to the next 1-2-5 value, and at least 7 of the 10 held-out
// seeds 301..310 must reach it (at a success probability of 0.9 that fails with probability 0.013).
// A first try that set the targets from the worst of only ten tuning seeds failed on the held-out
// seeds for cmaes and bee_colony: ten seeds do not pin a tail. 90th percentile of the 50 in the
// comment. gwo's 1e-100 is its pull towards the origin, where rastrigin's optimum happens to lie.
const std::map<std::string, Expectation> kRastrigin5 = {
    {"de", {5.0, 7}},                    // 3.48 (1.6 .. 4.0: local minima)
    {"sade", {5e-9, 7}},                 // 2.2e-9
    {"de1220", {5e-5, 7}},               // 3.5e-5
    {"cmaes", {20.0, 7}},                // 10.1
    {"xnes", {10.0, 7}},                 // 8.16
    {"pso", {20.0, 7}},                  // 15.6
    {"pso_gen", {20.0, 7}},              // 14.7
    {"bee_colony", {2e-2, 7}},           // 0.0166
    {"gwo", {1e-6, 7}},                  // 9.1e-99 (one of the 50 at 9.95)
    {"sea", {0.1, 7}},                   // 0.0756
    {"sga", {2.0, 7}},                   // 1.14
    {"simulated_annealing", {10.0, 7}},  // 9.5
    {"ihs", {2e-6, 7}},                  // 1.38e-6
    {"compass_search", {10.0, 7}},       // 5.26
    {"gaco", {20.0, 7}},                 // 10.5
    {"cstrs_self_adaptive", {5.0, 7}},   // 3.57
};

TEST(Pagmo, EveryAlgorithmReachesItsStatedRastriginTargetOnHeldOutSeeds) {
  expect_held_out_targets("rastrigin:dim=5", kRastrigin5);
}

// Rosenbrock (f* = 0 at (1, 1)) in 2 variables, 10000 evaluations, f <= 1e-6 and x within 1e-2 of
// (1, 1). On seeds 201..210 de, sade, de1220 and cmaes reached it on all ten, xnes on 7 (it ends away
// from (1, 1) on the others), hence its lower threshold.
TEST(Pagmo, RosenbrockTwoReachesTheOptimumOnHeldOutSeeds) {
  const std::map<std::string, int> min_successes = {{"de", 9}, {"sade", 9}, {"de1220", 9}, {"cmaes", 9}, {"xnes", 5}};
  for (const auto& [a, min_ok] : min_successes) {
    int ok = 0;
    for (std::uint64_t seed = 301; seed <= 310; ++seed) {
      const auto r = run_pagmo("rosenbrock:dim=2", "pagmo:algorithm=" + a, seed, 10000);
      ok += r.f <= 1e-6 && std::abs(r.x[0] - 1.0) < 1e-2 && std::abs(r.x[1] - 1.0) < 1e-2;
    }
    EXPECT_GE(ok, min_ok) << a << ": " << ok << " of 10";
  }
}

TEST(Pagmo, SameSeedSameResultOnOneAndFourThreadsAnotherSeedDiffers) {
  for (const auto& a : tb::pagmo_algorithm_names()) {
    SCOPED_TRACE(a);
    const std::string solver = "pagmo:algorithm=" + a;
    const auto r1 = run_pagmo("pressure_vessel", solver, 7, 1237, 1);
    const auto r4 = run_pagmo("pressure_vessel", solver, 7, 1237, 4);
    const auto other = run_pagmo("pressure_vessel", solver, 8, 1237, 1);
    EXPECT_EQ(r1.x, r4.x);
    EXPECT_EQ(r1.f, r4.f);
    EXPECT_EQ(r1.evaluations, r4.evaluations);
    EXPECT_EQ(r1.iterations, r4.iterations);
    ASSERT_EQ(r1.trace.size(), r4.trace.size());
    for (std::size_t i = 0; i < r1.trace.size(); ++i) {
      EXPECT_EQ(r1.trace[i].evaluation, r4.trace[i].evaluation);
      EXPECT_EQ(r1.trace[i].best_f, r4.trace[i].best_f);
    }
    if (a != "compass_search") {
      EXPECT_NE(r1.x, other.x);  // compass_search is deterministic given its start
    }
  }
}

TEST(Pagmo, TheBudgetIsNeverExceededAndIsSpentExactlyWhenTheRunIsLonger) {
  for (const auto& a : tb::pagmo_algorithm_names()) {
    for (std::int64_t budget : {57, 1000}) {
      const bool single = a == "compass_search" || a == "simulated_annealing";
      const auto r =
          run_pagmo("rosenbrock:dim=3", "pagmo:algorithm=" + a + (single ? "" : ",max_generations=100000"), 3, budget);
      EXPECT_LE(r.evaluations, budget) << a;
      if (!single && a != "cstrs_self_adaptive") {
        EXPECT_EQ(r.evaluations, budget) << a;  // a longer run than the budget: stopped by it
        EXPECT_EQ(r.stop_reason, tb::StopReason::max_evaluations) << a;
      }
    }
  }
}

// A budget in evaluation equivalents sizes the run as the same number of evaluations does (pagmo takes
// no gradients: an evaluation is one equivalent). Before, only max_evaluations was read, so under an
// equivalents budget cmaes and xnes ran pagmo's unbudgeted 100 generations (707 of 1000 evaluations on
// dimension 3) and gwo and ihs scheduled 100 generations.
TEST(Pagmo, AnEquivalentsBudgetSizesTheRunLikeAnEvaluationBudget) {
  EXPECT_EQ(tb::derivative_free_evaluations(tb::Budget{.max_evaluation_equivalents = 1000.7}), 1000);
  EXPECT_EQ(tb::derivative_free_evaluations(tb::Budget{.max_evaluations = 900, .max_evaluation_equivalents = 1000}),
            900);
  EXPECT_EQ(tb::derivative_free_evaluations(tb::Budget{.max_seconds = 5.0}), 0);
  const tb::AnyModel model = tb::test::problems().make("rosenbrock:dim=3");
  for (const char* a : {"cmaes", "xnes", "gwo", "ihs", "de"}) {
    SCOPED_TRACE(a);
    const auto s = tb::test::solvers().make(std::string("pagmo:algorithm=") + a);
    tb::Problem by_evaluations(model, tb::Budget{.max_evaluations = 1000});
    tb::Problem by_equivalents(model, tb::Budget{.max_evaluation_equivalents = 1000});
    const tb::RunContext c{.seed = 11};
    const auto e = tb::solve(*s, by_evaluations, c);
    const auto q = tb::solve(*s, by_equivalents, c);
    EXPECT_GE(e.evaluations, 990);  // the budget is spent, up to the last partial generation
    EXPECT_EQ(q.evaluations, e.evaluations);
    EXPECT_EQ(q.f, e.f);
    EXPECT_EQ(q.x, e.x);
  }
}

TEST(Pagmo, ConstraintRouteIsReported) {
  for (const auto& a : tb::pagmo_algorithm_names()) {
    const bool native = a == "gaco" || a == "cstrs_self_adaptive";
    const auto r = run_pagmo("spring", "pagmo:algorithm=" + a, 4, 3000);
    EXPECT_EQ(r.constraint_handling, native ? "native" : "penalty") << a;
    EXPECT_EQ(run_pagmo("sphere:dim=2", "pagmo:algorithm=" + a, 4, 300).constraint_handling, "none") << a;
  }
}

TEST(Pagmo, NativeConstraintsReachTheSpringOptimum) {
  // spring: f* = 0.012665 (Arora); cstrs_self_adaptive and gaco within 5 % on at least 7 of seeds
  // 301..310 (a threshold set before any run on these seeds, not from a measurement).
  for (const char* a : {"cstrs_self_adaptive", "gaco"}) {
    int ok = 0;
    for (std::uint64_t seed = 301; seed <= 310; ++seed) {
      const auto r = run_pagmo("spring", std::string("pagmo:algorithm=") + a, seed, 20000);
      ok += r.feasible && r.f <= 0.012665 * 1.05;
    }
    EXPECT_GE(ok, 7) << a << ": " << ok << " of 10";
  }
}

TEST(Pagmo, PaperStoppingRulesEndTheRunGenerationByGeneration) {
  for (const char* a : {"de", "cmaes", "pso_gen", "cstrs_self_adaptive"}) {
    SCOPED_TRACE(a);
    const auto r = run_pagmo("sphere:dim=3", std::string("pagmo:algorithm=") + a + ",cv_tol=1e-3", 5, 100000);
    EXPECT_EQ(r.stop_reason, tb::StopReason::population_cv);
    EXPECT_LT(r.evaluations, 100000);
    ASSERT_EQ(static_cast<std::int64_t>(r.generations.size()), r.iterations);
    EXPECT_LT(r.generations.back().cv, 1e-3);
    for (std::size_t i = 0; i + 1 < r.generations.size(); ++i) EXPECT_GE(r.generations[i].cv, 1e-3);
    const auto g = run_pagmo("sphere:dim=3", std::string("pagmo:algorithm=") + a + ",max_generations=7", 5, 100000);
    EXPECT_EQ(g.stop_reason, tb::StopReason::max_generations);
    EXPECT_EQ(g.iterations, 7);
  }
  // The single-point methods refuse the population rules.
  EXPECT_THROW(tb::test::solvers().make("pagmo:algorithm=compass_search,cv_tol=1e-3"), tb::InputError);
  EXPECT_THROW(tb::test::solvers().make("pagmo:algorithm=compass_search,max_generations=5"), tb::InputError);
}

// gwo, bee_colony and ihs run in one evolve() call; their population is mirrored from the fitness calls
// (PagmoMirror.* checks the mirror against pagmo) and the same rules end them at a generation's end:
// the evaluations are the initial population plus whole generations (gwo: population per generation,
// ihs: one), and the logged CV and best moves are those of the rule.
TEST(Pagmo, PaperStoppingRulesEndTheOneCallAlgorithmsAtAGenerationsEnd) {
  const int np = tb::pagmo_population("gwo", 3, 100000);
  for (const char* a : {"gwo", "ihs"}) {
    SCOPED_TRACE(a);
    const auto r = run_pagmo("sphere:dim=3", std::string("pagmo:algorithm=") + a + ",cv_tol=0.05", 5, 100000);
    EXPECT_EQ(r.stop_reason, tb::StopReason::population_cv);
    ASSERT_EQ(static_cast<std::int64_t>(r.generations.size()), r.iterations);
    ASSERT_GT(r.iterations, 1);
    EXPECT_EQ(r.evaluations, np + r.iterations * (std::string(a) == "gwo" ? np : 1));
    EXPECT_LT(r.generations.back().cv, 0.05);
    for (std::size_t i = 0; i + 1 < r.generations.size(); ++i) EXPECT_GE(r.generations[i].cv, 0.05) << i;
    for (std::size_t i = 0; i < r.generations.size(); ++i) {
      EXPECT_EQ(r.generations[i].evaluations,
                np + static_cast<std::int64_t>(i + 1) * (std::string(a) == "gwo" ? np : 1));
    }
  }
  for (const char* a : {"gwo", "bee_colony", "ihs"}) {
    SCOPED_TRACE(a);
    // The best-move rule: the best moved less than 1e-3 (normalised) in 3 consecutive generations.
    const auto m = run_pagmo("sphere:dim=3", std::string("pagmo:algorithm=") + a + ",move_tol=1e-3", 5, 100000);
    EXPECT_EQ(m.stop_reason, tb::StopReason::best_stagnation);
    EXPECT_LT(m.evaluations, 100000);
    ASSERT_GE(m.generations.size(), 3u);
    for (std::size_t i = m.generations.size() - 3; i < m.generations.size(); ++i) {
      EXPECT_LT(m.generations[i].best_move, 1e-3);
    }
    const auto g = run_pagmo("sphere:dim=3", std::string("pagmo:algorithm=") + a + ",max_generations=7", 5, 100000);
    EXPECT_EQ(g.stop_reason, tb::StopReason::max_generations);
    EXPECT_EQ(g.iterations, 7);
    EXPECT_EQ(g.generations.size(), 7u);
  }
}

TEST(Pagmo, PopulationAndGenerationsFollowTheBudget) {
  EXPECT_EQ(tb::pagmo_population("de", 5, 10000), 50);     // 10 d
  EXPECT_EQ(tb::pagmo_population("de", 20, 1000), 50);     // budget / 20
  EXPECT_EQ(tb::pagmo_population("de", 1, 60), 5);         // de's minimum
  EXPECT_EQ(tb::pagmo_population("cmaes", 10, 0), 10);     // 4 + floor(3 ln 10)
  EXPECT_EQ(tb::pagmo_generations("de", 50, 10000), 199);  // (10000 - 50) / 50, rounded up
  EXPECT_EQ(tb::pagmo_generations("bee_colony", 50, 10050), 100);
  EXPECT_EQ(tb::pagmo_generations("sea", 50, 10050), 10000);
  EXPECT_EQ(tb::pagmo_generations("de", 50, 0), 100);
}

TEST(Pagmo, OptionsAreThoseOfTheChosenAlgorithm) {
  EXPECT_EQ(tb::test::solvers().make("pagmo:algorithm=de,F=0.5")->spec(),
            "pagmo:algorithm=de,population=0,max_generations=0,cv_tol=0,cv_floor=1e-12,move_tol=0,move_window=3,"
            "penalty=1e+04,repair=true,F=0.5,CR=0.9,variant=2");
  try {
    tb::test::solvers().make("pagmo:algorithm=de,omega=0.5");  // a pso option
    FAIL();
  } catch (const tb::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("omega"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("CR"), std::string::npos) << e.what();  // the valid keys are listed
  }
  EXPECT_THROW(tb::test::solvers().make("pagmo:algorithm=de,inner=sade"), tb::InputError);
  EXPECT_THROW(tb::test::solvers().make("pagmo:algorithm=cstrs_self_adaptive,inner=gaco"), tb::InputError);
  EXPECT_THROW(tb::test::solvers().make("pagmo:algorithm=nsga2"), tb::InputError);
  const auto spec = tb::test::solvers().make("pagmo:algorithm=cstrs_self_adaptive,inner=pso,omega=0.6")->spec();
  EXPECT_EQ(tb::test::solvers().make(spec)->spec(), spec);  // the canonical spec parses back to itself
  EXPECT_NE(spec.find("omega=0.6"), std::string::npos);
}

// servo.stage2 smoke: a small budget, the stability constraint through each route.
TEST(Pagmo, StageTwoSmoke) {
  const tb::AnyModel model = tb::test::problems().make("servo.stage2");  // built once: it runs stage 1
  for (const char* a : {"de", "cmaes", "cstrs_self_adaptive"}) {
    SCOPED_TRACE(a);
    const auto r = run_on(model, std::string("pagmo:algorithm=") + a, 1, 60);
    // cstrs_self_adaptive memoises fitness by decision vector, so its generations may cost fewer than
    // a population each: its run may end (max_generations from the budget) below the budget.
    if (std::string(a) == "cstrs_self_adaptive") {
      EXPECT_LE(r.evaluations, 60);
      EXPECT_GT(r.evaluations, 10);
    } else {
      EXPECT_EQ(r.evaluations, 60);
    }
    EXPECT_EQ(r.status, tb::Status::success);
    EXPECT_EQ(r.constraint_handling, std::string(a) == "cstrs_self_adaptive" ? "native" : "penalty");
    tb::Evaluation e;
    e.c.assign(model.info().n_constraints(), 0.0);
    model.evaluate(r.x, e);
    EXPECT_EQ(e.f, r.f);  // the reported point's objective, re-evaluated
    EXPECT_GT(r.f, 0.0);
  }
}

// de and cmaes on the stage-2 paper box (poly7): the optimum is the box corner (250, 4100, 350) (every
// solver ends there; docs/stage2.md), so the reference is the model's own value at that corner. 1000
// evaluations, seeds 311..313 (not used for anything else).
TEST(Pagmo, DeAndCmaesReachTheStageTwoPaperBoxOptimumWithinOnePercent) {
  const tb::AnyModel model = tb::test::problems().make("servo.stage2:trajectory=poly7");
  tb::Evaluation corner;
  model.evaluate(std::vector<double>{250.0, 4100.0, 350.0}, corner);
  ASSERT_FALSE(corner.diverged);
  for (const char* a : {"de", "cmaes"}) {
    for (std::uint64_t seed = 311; seed <= 313; ++seed) {
      SCOPED_TRACE(std::string(a) + " seed " + std::to_string(seed));
      const auto r = run_on(model, std::string("pagmo:algorithm=") + a, seed, 1000);
      EXPECT_TRUE(r.feasible);
      EXPECT_LE(r.f, 1.01 * corner.f);
    }
  }
}

}  // namespace
