#include "core/solver.hpp"

#include <chrono>
#include <limits>

#include "core/options.hpp"
#include "core/seeding.hpp"

namespace tb {

std::string_view to_string(Status status) {
  switch (status) {
    case Status::success:
      return "success";
    case Status::infeasible:
      return "infeasible";
    case Status::failure:
      return "failure";
  }
  return "unknown";
}

void check_fits(const Solver& solver, const AnyModel& model) {
  const ProblemInfo& info = model.info();
  const Capabilities caps = solver.capabilities();
  const std::string who = "solver '" + solver.spec() + "' on problem '" + info.name + "'";
  const std::string hint = caps.refusal_hint.empty() ? "" : "; " + caps.refusal_hint;
  if (caps.needs_model_derivatives && !model.has_derivatives()) {
    throw InputError(who +
                     ": the solver needs the model's own derivatives (evaluate_with_derivatives) and the "
                     "problem has none; it is not run on finite differences" +
                     hint);
  }
  if (caps.needs_residuals && !model.has_residuals()) {
    throw InputError(who + ": the solver needs the least-squares (residual) form and the problem has none" + hint);
  }
  const bool through_residuals = caps.needs_residuals && info.residuals_cover_constraints;
  const bool eq_ok = info.n_eq == 0 || caps.native_equality || caps.penalty_constraints || through_residuals;
  const bool ineq_ok = info.n_ineq == 0 || caps.native_inequality || caps.penalty_constraints || through_residuals;
  if (!eq_ok || !ineq_ok) {
    throw InputError(who + ": the problem has constraints the solver cannot handle" + hint);
  }
}

Result solve(Solver& solver, Problem& problem, const RunContext& context) {
  const ProblemInfo& info = problem.info();
  check_fits(solver, problem.model());

  const Capabilities caps = solver.capabilities();
  const bool through_residuals = caps.needs_residuals && info.residuals_cover_constraints;
  Result r;
  if (info.n_constraints() > 0) {
    const bool native = (info.n_eq == 0 || caps.native_equality) && (info.n_ineq == 0 || caps.native_inequality);
    r.constraint_handling = through_residuals ? "residuals" : native ? "native" : "penalty";
  }
  r.problem = info.name;
  r.solver = solver.spec();
  r.seed = context.seed;
  r.metric_names = info.metric_names;
  r.metric_names.insert(r.metric_names.end(), info.final_metric_names.begin(), info.final_metric_names.end());
  const auto t0 = std::chrono::steady_clock::now();
  if (context.threads < 1)
    throw InputError("solver '" + solver.spec() + "': threads must be >= 1, got " + std::to_string(context.threads));
  problem.set_threads(context.threads);
  problem.start();  // the time budget runs from here, not from when the handle was built
  try {
    const SolverReport rep = solver.run(problem, context);
    r.stop_reason = rep.reason;
    r.message = rep.message;
    r.iterations = rep.iterations;
  } catch (const StopRun& stop) {
    r.stop_reason = stop.reason();
    r.message = "stopped by " + std::string(to_string(stop.reason()));
    r.iterations = solver.iterations_done();
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  r.evaluations = problem.evaluations();
  r.constraint_evaluations = problem.constraint_evaluations();
  r.gradient_evaluations = problem.gradient_evaluations();
  r.finite_difference_gradients = problem.finite_difference_gradients();
  r.evaluation_equivalents = problem.evaluation_equivalents();
  r.failed_evaluations = problem.failed_evaluations();
  r.diverged_evaluations = problem.diverged_evaluations();
  r.unresolved_evaluations = problem.unresolved_evaluations();
  r.trace = problem.trace();
  r.generations = problem.generations();
  if (problem.has_best()) {
    const EvalRecord& b = problem.best();
    r.x = b.x;
    r.f = b.eval.f;
    r.constraint_violation = b.violation;
    r.feasible = b.feasible;
    r.metrics = b.eval.metrics;
    if (!problem.info().final_metric_names.empty()) {
      // Measured once, at the best point, outside the budget (HasFinalMetrics). A metric the model
      // could not compute is NaN (written as null).
      r.metrics.resize(problem.info().metric_names.size(), std::numeric_limits<double>::quiet_NaN());
      std::vector<double> fm = problem.model().final_metrics(b.x);
      fm.resize(problem.info().final_metric_names.size(), std::numeric_limits<double>::quiet_NaN());
      r.metrics.insert(r.metrics.end(), fm.begin(), fm.end());
    }
    r.status = b.feasible ? Status::success : Status::infeasible;
  } else {
    r.status = Status::failure;
    if (r.message.empty()) r.message = "no successful evaluation";
    r.f = std::numeric_limits<double>::quiet_NaN();
    r.constraint_violation = std::numeric_limits<double>::infinity();
  }
  return r;
}

Result solve_seeded(Solver& solver, const AnyModel& model, const Budget& budget, std::uint64_t campaign_seed,
                    std::uint64_t repetition, int threads, std::atomic<double>* equivalents_done) {
  Problem problem(model, budget);
  problem.publish_equivalents(equivalents_done);
  RunContext ctx;
  ctx.threads = threads;
  ctx.seed = derive_seed(campaign_seed, model.info().name, solver.spec(), repetition);
  return solve(solver, problem, ctx);
}

}  // namespace tb
