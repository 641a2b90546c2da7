// pagmo's simulated annealing sized from the budget (docs/solvers.md: n_T_adj=0 becomes
// ceil((budget - 1) / (n_range_adj bin_size d))): one evolve() evaluates the start point once and then
// n_T_adj * n_range_adj * bin_size * d mutations (pagmo's simulated_annealing: every temperature, every
// range adjustment, every bin, one mutation per coordinate). At a budget of k * per + 1, per =
// n_range_adj bin_size d, the rule gives n_T_adj = k exactly, so the run spends the whole budget and ends
// by itself (solver_converged), never cut by the budget; one temperature more would need per
// evaluations beyond the budget, and the run would be stopped by it (max_evaluations).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "core/seeding.hpp"
#include "tests/solvers/test_support.hpp"

namespace {

struct AnnealingCase {
  std::string problem;
  std::string options;  // appended to pagmo:algorithm=simulated_annealing
  std::int64_t per;     // n_range_adj * bin_size * d, by hand
  std::int64_t k;       // temperature adjustments the budget k * per + 1 pays for
};

TEST(PagmoAnnealing, BudgetOfKTimesPerPlusOneRunsExactlyKTemperaturesAndEndsByItself) {
  const AnnealingCase cases[] = {
      {"sphere:dim=3", "", 1 * 20 * 3, 1},                           // defaults n_range_adj=1, bin_size=20
      {"sphere:dim=3", "", 1 * 20 * 3, 5},                           // 301 evaluations
      {"rosenbrock:dim=2", ",n_range_adj=2,bin_size=5", 2 * 5 * 2, 3},  // 61 evaluations
      {"sphere:dim=4", ",n_range_adj=3,bin_size=2", 3 * 2 * 4, 7},      // 169 evaluations
  };
  for (const AnnealingCase& c : cases) {
    const std::int64_t budget = c.k * c.per + 1;
    const std::string spec = "pagmo:algorithm=simulated_annealing" + c.options;
    SCOPED_TRACE(spec + " on " + c.problem + ", budget " + std::to_string(budget));
    const tb::AnyModel model = tb::test::problems().make(c.problem);
    const auto solver = tb::test::solvers().make(spec);
    tb::Problem p(model, tb::Budget{.max_evaluations = budget});
    const tb::Result r = tb::solve(*solver, p, tb::RunContext{.seed = tb::derive_seed(5, model.info().name, spec, 0)});
    EXPECT_EQ(r.evaluations, 1 + c.k * c.per);  // the start point, then k temperatures of per mutations
    // Ended by itself: a count equal to the budget could also be a longer run cut by the budget.
    EXPECT_EQ(std::string(tb::to_string(r.stop_reason)), std::string(tb::to_string(tb::StopReason::solver_converged)))
        << r.message;
  }
}

}  // namespace
