#pragma once
// The solver interface and the one central place that runs a solver on a problem: tb::solve().

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/problem.hpp"

namespace tb {

/// What a solver needs and does; checked by tb::solve() before a run instead of letting a solver fail.
struct Capabilities {
  /// Calls Problem::evaluate_with_derivatives; the handle's finite differences stand in for a model
  /// without derivatives.
  bool uses_derivatives = false;
  /// Refuses finite differences: the model itself must have evaluate_with_derivatives (Ipopt).
  bool needs_model_derivatives = false;
  bool needs_residuals = false;      ///< calls Problem::evaluate_residuals (least-squares solvers)
  bool native_equality = false;      ///< handles equality constraints itself
  bool native_inequality = false;    ///< handles inequality constraints itself
  bool penalty_constraints = false;  ///< handles constraints through core/constraint_handling.hpp
  bool stochastic = false;           ///< uses RunContext::seed
  bool population_based = false;     ///< applies core/population_stopping.hpp
  /// Its start point is drawn from RunContext::seed (start=random), so runs with other seeds start
  /// elsewhere (what restarts need from a deterministic local solver).
  bool random_start = false;
  /// Its runs take turns in a process (a library that is not thread-safe: Ipopt with MUMPS holds a
  /// process-wide mutex for the whole solve). The runner starts such a run only when no other is in
  /// flight, so that the others' threads do not wait for the mutex.
  bool serialised = false;
  /// Appended to a refusal by tb::solve(), e.g. the list of problems a least-squares solver serves.
  std::string refusal_hint;
};

/// Everything a run gets besides the problem: its seed (the only source of randomness allowed) and
/// the threads of its batch evaluations (tb::solve() sets Problem::set_threads from it; results never
/// depend on it).
struct RunContext {
  std::uint64_t seed = 0;
  int threads = 1;
};

/// What Solver::run reports when it returns normally (budget stops arrive as StopRun instead).
struct SolverReport {
  StopReason reason = StopReason::solver_converged;
  std::string message;
  std::int64_t iterations = 0;  ///< generations or iterations the solver completed
};

class Solver {
 public:
  virtual ~Solver() = default;
  /// Canonical spec, "name:key=value,..." with every option, so it identifies the configuration.
  virtual std::string spec() const = 0;
  virtual Capabilities capabilities() const = 0;
  /// Runs on the problem. Throws StopRun (from Problem) when the budget ends; throws only for
  /// programming errors otherwise. Returns normally when the solver's own stopping rule fires.
  virtual SolverReport run(Problem& problem, const RunContext& context) = 0;
  /// Iterations completed so far (read by tb::solve() when the run ended by StopRun).
  virtual std::int64_t iterations_done() const { return 0; }
};

enum class Status {
  success,     ///< a feasible point was found
  infeasible,  ///< points were evaluated but none is feasible
  failure,     ///< no usable point (every evaluation failed, or the solver failed)
};
std::string_view to_string(Status status);

/// Result of one run. The best point is the handle's (feasibility first), never a solver's claim.
struct Result {
  std::string problem;  ///< canonical problem spec
  std::string solver;   ///< canonical solver spec
  std::uint64_t seed = 0;
  Status status = Status::failure;
  std::string message;
  StopReason stop_reason = StopReason::none;
  /// How the solver met the problem's constraints: "none" (the problem has none), "native" (the solver
  /// takes them itself), "penalty" (core/constraint_handling.hpp), "residuals" (a least-squares form
  /// that accounts for them, ProblemInfo::residuals_cover_constraints). From Capabilities.
  std::string constraint_handling = "none";
  std::vector<double> x;
  double f = 0.0;
  double constraint_violation = 0.0;
  bool feasible = false;
  std::vector<std::string> metric_names;
  std::vector<double> metrics;  ///< of the best point
  std::int64_t evaluations = 0;
  std::int64_t constraint_evaluations = 0;
  std::int64_t gradient_evaluations = 0;         ///< model derivative passes (Problem::gradient_evaluations)
  std::int64_t finite_difference_gradients = 0;  ///< gradients formed by finite differences (points in evaluations)
  /// evaluations + derivative_cost * gradient_evaluations (Problem::evaluation_equivalents), the cost at
  /// which gradient and derivative-free solvers compare.
  double evaluation_equivalents = 0.0;
  std::int64_t failed_evaluations = 0;    ///< evaluations with no usable value (bug, bad input)
  std::int64_t diverged_evaluations = 0;  ///< evaluations whose simulation diverged (ranked, not failed)
  std::int64_t unresolved_evaluations = 0;  ///< evaluations whose simulation missed its accuracy targets (never feasible)
  std::int64_t iterations = 0;
  double wall_seconds = 0.0;
  std::vector<TracePoint> trace;
  std::vector<GenerationRecord> generations;  ///< population solvers: one record per generation
};

/// InputError when the solver's capabilities do not fit the problem (derivatives, residual form,
/// constraints); what solve() checks first, callable before a campaign starts (bench/runner/suite.cpp).
void check_fits(const Solver& solver, const AnyModel& model);

/// Checks capabilities against the problem (check_fits: InputError when they do not fit), runs the solver, turns a
/// StopRun into the stop reason and builds the Result from the handle.
Result solve(Solver& solver, Problem& problem, const RunContext& context);

/// The one way a run is seeded: a fresh Problem handle on `model` with `budget`, and the run seed
/// derive_seed(campaign_seed, problem spec, solver spec, repetition) (core/seeding.hpp). `equivalents_done`,
/// when given, follows the handle's evaluation equivalents (Problem::publish_equivalents).
Result solve_seeded(Solver& solver, const AnyModel& model, const Budget& budget, std::uint64_t campaign_seed,
                    std::uint64_t repetition = 0, int threads = 1, std::atomic<double>* equivalents_done = nullptr);

}  // namespace tb
