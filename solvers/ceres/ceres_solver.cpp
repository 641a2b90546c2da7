#include "solvers/ceres/ceres_solver.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <vector>

#include "core/point_cache.hpp"
#include "core/start_point.hpp"

namespace tb {
namespace {

struct Shared {
  Problem& problem;
  PointCache cache;
  CallbackGuard guard;
  std::vector<double> x;
  Shared(Problem& p, FiniteDifferences fd) : problem(p), cache(p, fd) {}
};

class ResidualCost final : public ceres::CostFunction {
 public:
  explicit ResidualCost(Shared& s) : s_(s) {
    set_num_residuals(static_cast<int>(s.problem.info().n_residuals));
    mutable_parameter_block_sizes()->push_back(static_cast<std::int32_t>(s.problem.dim()));
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    bool usable = false;
    const std::size_t n = s_.problem.dim();
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    s_.guard.run([&] {
      s_.x.assign(parameters[0], parameters[0] + n);
      clamp_to_bounds(s_.problem.info(), s_.x);
      const EvalRecord& r = s_.cache.residuals_at(s_.x, want_jacobian);
      if (r.eval.failed) return;
      const auto res = s_.cache.residuals();
      std::copy(res.begin(), res.end(), residuals);
      if (want_jacobian) {
        const auto jac = s_.cache.residual_jacobian();
        if (!all_finite(jac)) return;
        std::copy(jac.begin(), jac.end(), jacobians[0]);  // both row-major, residual i at row i
      }
      usable = true;
    });
    return usable;
  }

 private:
  Shared& s_;
};

class StopCallback final : public ceres::IterationCallback {
 public:
  explicit StopCallback(Shared& s) : s_(s) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return (s_.guard.caught() || s_.problem.exhausted()) ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  Shared& s_;
};

}  // namespace

void CeresOptions::bind(OptionBinder& b) {
  b.add_choice("trust_region", trust_region, {"levenberg_marquardt", "dogleg"}, "trust-region strategy");
  b.add("max_iterations", max_iterations, "Ceres max_num_iterations", {.min = 1});
  b.add("function_tolerance", function_tolerance, "stop when the relative cost change is below", {.min = 0});
  b.add("gradient_tolerance", gradient_tolerance, "stop when the projected gradient max-norm is below", {.min = 0});
  b.add("parameter_tolerance", parameter_tolerance, "stop when the relative step is below", {.min = 0});
  local_options.bind(b);
}

void CeresOptions::validate() const { local_options.finite_differences(); }

CeresSolver::CeresSolver(CeresOptions options, std::string served) : options_(std::move(options)), served_(std::move(served)) {
  options_.validate();
}

std::string CeresSolver::spec() const { return canonical_spec("ceres", options_); }

Capabilities CeresSolver::capabilities() const {
  Capabilities c;
  c.uses_derivatives = true;
  c.needs_residuals = true;
  c.random_start = options_.local_options.start == "random";
  c.refusal_hint = "problems with a residual form, which Ceres serves: " + served_;
  return c;
}

SolverReport CeresSolver::run(Problem& problem, const RunContext& context) {
  const ProblemInfo& info = problem.info();
  std::vector<double> x = start_point(info, options_.local_options.start, context.seed, "solver '" + spec() + "'");
  Shared shared(problem, options_.local_options.finite_differences());
  ResidualCost cost(shared);
  StopCallback callback(shared);

  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem lsq(po);
  lsq.AddResidualBlock(&cost, nullptr, x.data());
  for (std::size_t i = 0; i < info.dim(); ++i) {
    lsq.SetParameterLowerBound(x.data(), static_cast<int>(i), info.lower[i]);
    lsq.SetParameterUpperBound(x.data(), static_cast<int>(i), info.upper[i]);
  }
  ceres::Solver::Options so;
  so.trust_region_strategy_type =
      options_.trust_region == "dogleg" ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options_.max_iterations;
  so.function_tolerance = options_.function_tolerance;
  so.gradient_tolerance = options_.gradient_tolerance;
  so.parameter_tolerance = options_.parameter_tolerance;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &lsq, &summary);
  iterations_ = static_cast<std::int64_t>(summary.iterations.size());

  shared.guard.rethrow_if_any();  // budget and observer stops, and exceptions from the problem, unchanged
  if (summary.termination_type == ceres::USER_FAILURE) {
    const StopReason why = problem.budget_stop();
    if (why != StopReason::none) throw StopRun(why);
  }
  SolverReport rep;
  switch (summary.termination_type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS: rep.reason = StopReason::solver_converged; break;
    case ceres::NO_CONVERGENCE:
      rep.reason = summary.iterations.size() > static_cast<std::size_t>(options_.max_iterations) ? StopReason::max_iterations
                                                                                                  : StopReason::max_time;
      break;
    default: rep.reason = StopReason::solver_failure; break;  // FAILURE, USER_FAILURE
  }
  rep.iterations = iterations_;
  rep.message = std::string("Ceres ") + ceres::TerminationTypeToString(summary.termination_type) + ": " +
                summary.message + " (" + std::to_string(shared.cache.hits()) + " of " +
                std::to_string(shared.cache.requests()) + " point requests answered from the memo)";
  return rep;
}

}  // namespace tb
