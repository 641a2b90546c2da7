#include "solvers/ipopt/ipopt_solver.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "core/point_cache.hpp"
#include "core/start_point.hpp"

namespace tb {
namespace {

/// MUMPS is not thread-safe: one Ipopt solve at a time per process (see the header).
std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

std::string status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "unknown ApplicationReturnStatus " + std::to_string(static_cast<int>(s));
}

StopReason stop_reason(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
    case Ipopt::Feasible_Point_Found:
    // "probably converged, but not to the tolerance" (the step became negligible)
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return StopReason::solver_converged;
    case Ipopt::Maximum_Iterations_Exceeded:
      return StopReason::max_iterations;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return StopReason::max_time;
    case Ipopt::User_Requested_Stop:
      return StopReason::observer;  // replaced by the real reason in run()
    default:
      return StopReason::solver_failure;
  }
}

class Tnlp final : public Ipopt::TNLP {
 public:
  Tnlp(Problem& problem, FiniteDifferences fd, std::vector<double> x0, double obj_scaling)
      : problem_(problem), cache_(problem, fd), x0_(std::move(x0)), obj_scaling_(obj_scaling) {}

  /// Used only with nlp_scaling_method = user-scaling (option scale=box).
  bool get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling, Ipopt::Index n, Ipopt::Number* x_scaling,
                              bool& use_g_scaling, Ipopt::Index, Ipopt::Number*) override {
    const ProblemInfo& in = problem_.info();
    obj_scaling = obj_scaling_;
    use_x_scaling = true;
    for (Ipopt::Index i = 0; i < n; ++i) {
      x_scaling[i] = 1.0 / (in.upper[static_cast<std::size_t>(i)] - in.lower[static_cast<std::size_t>(i)]);
    }
    use_g_scaling = false;  // the constraints are scaled to O(1) by the problems themselves
    return true;
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    const ProblemInfo& in = problem_.info();
    n = static_cast<Ipopt::Index>(in.dim());
    m = static_cast<Ipopt::Index>(in.n_constraints());
    nnz_jac_g = n * m;  // dense
    nnz_h_lag = 0;      // limited-memory Hessian
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    const ProblemInfo& in = problem_.info();
    for (Ipopt::Index i = 0; i < n; ++i) {
      x_l[i] = in.lower[static_cast<std::size_t>(i)];
      x_u[i] = in.upper[static_cast<std::size_t>(i)];
    }
    for (Ipopt::Index i = 0; i < m; ++i) {
      g_l[i] = static_cast<std::size_t>(i) < in.n_eq ? 0.0 : -2e19;  // below nlp_lower_bound_inf = -1e19: no bound
      g_u[i] = 0.0;
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool init_lambda, Ipopt::Number*) override {
    if (!init_x || init_z || init_lambda) return false;  // only a primal start is provided
    std::copy(x0_.begin(), x0_.end(), x);
    (void)n;
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) override {
    bool usable = false;
    guard_.run([&] {
      const EvalRecord& r = at(n, x, false);
      if (r.eval.failed) return;
      obj_value = r.eval.f;
      usable = true;
    });
    return usable;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) override {
    bool usable = false;
    guard_.run([&] {
      const EvalRecord& r = at(n, x, true);
      if (r.eval.failed || !all_finite(cache_.gradient())) return;
      std::copy(cache_.gradient().begin(), cache_.gradient().end(), grad_f);
      usable = true;
    });
    return usable;
  }

  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    bool usable = false;
    guard_.run([&] {
      const EvalRecord& r = at(n, x, false);
      if (r.eval.failed) return;
      std::copy(r.eval.c.begin(), r.eval.c.begin() + m, g);
      usable = true;
    });
    return usable;
  }

  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index, Ipopt::Index* iRow,
                  Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {  // the structure: dense, row-major
      for (Ipopt::Index i = 0; i < m; ++i) {
        for (Ipopt::Index j = 0; j < n; ++j) {
          iRow[i * n + j] = i;
          jCol[i * n + j] = j;
        }
      }
      return true;
    }
    bool usable = false;
    guard_.run([&] {
      const EvalRecord& r = at(n, x, true);
      if (r.eval.failed || !all_finite(cache_.jacobian())) return;
      std::copy(cache_.jacobian().begin(), cache_.jacobian().end(), values);
      usable = true;
    });
    return usable;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    // The result is the handle's best point, never Ipopt's final iterate (coin-or/Ipopt#289).
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    // false ends the solve with User_Requested_Stop: a kept exception, or the budget spent.
    return !guard_.caught() && !problem_.exhausted();
  }

  const CallbackGuard& guard() const { return guard_; }
  const PointCache& cache() const { return cache_; }
  std::int64_t iterations() const { return iterations_; }

 private:
  const EvalRecord& at(Ipopt::Index n, const Ipopt::Number* x, bool with_derivatives) {
    x_.assign(x, x + n);
    clamp_to_bounds(problem_.info(), x_);
    return cache_.at(x_, with_derivatives);
  }

  Problem& problem_;
  PointCache cache_;
  std::vector<double> x0_, x_;
  double obj_scaling_ = 1.0;
  CallbackGuard guard_;
  std::int64_t iterations_ = 0;
};

}  // namespace

void IpoptOptions::bind(OptionBinder& b) {
  b.add("tol", tol, "Ipopt's convergence tolerance (scaled NLP error)", {.min = 0});
  b.add("max_iter", max_iter, "Ipopt's iteration limit", {.min = 0});
  b.add("print_level", print_level, "Ipopt's output, 0 (silent) .. 12", {.min = 0, .max = 12});
  b.add_choice("mu_strategy", mu_strategy, {"monotone", "adaptive"}, "update of the barrier parameter");
  b.add("lbfgs_memory", lbfgs_memory, "pairs kept by the limited-memory Hessian (limited_memory_max_history)",
        {.min = 1});
  b.add_choice(
      "scale", scale, {"box", "none"},
      "box: x scaled by 1/(upper - lower), f by 1/|f(x0)| when |f(x0)| < 1 (Ipopt user scaling); none: Ipopt's own");
  local_options.bind(b);
}

void IpoptOptions::validate() const {
  if (!(tol > 0.0)) throw InputError("solver 'ipopt': option 'tol' must be > 0");
  local_options.finite_differences();
}

IpoptSolver::IpoptSolver(IpoptOptions options, std::string served)
    : options_(std::move(options)), served_(std::move(served)) {
  options_.validate();
}

std::string IpoptSolver::spec() const { return canonical_spec("ipopt", options_); }

Capabilities IpoptSolver::capabilities() const {
  Capabilities c;
  c.uses_derivatives = true;
  c.needs_model_derivatives = true;
  c.native_equality = true;
  c.native_inequality = true;
  c.random_start = options_.local_options.start == "random";
  c.serialised = true;  // ipopt_mutex(): MUMPS is not thread-safe
  c.refusal_hint = "problems with derivatives, which Ipopt serves: " + served_;
  return c;
}

SolverReport IpoptSolver::run(Problem& problem, const RunContext& context) {
  const ProblemInfo& info = problem.info();
  std::vector<double> x0 = start_point(info, options_.local_options.start, context.seed, "solver '" + spec() + "'");

  const std::lock_guard<std::mutex> lock(ipopt_mutex());
  double obj_scaling = 1.0;
  if (options_.scale == "box") {
    // A small |f| at the start point is scaled up to 1 (Ipopt evaluates the start first anyway; the cache
    // answers that request); objectives of size 1 and more are left to Ipopt's gradient-based scaling.
    const EvalRecord& r0 = problem.evaluate(x0);
    if (!r0.eval.failed && std::isfinite(r0.eval.f) && r0.eval.f != 0.0 && std::fabs(r0.eval.f) < 1.0) {
      obj_scaling = 1.0 / std::fabs(r0.eval.f);
    }
  }
  Ipopt::SmartPtr<Tnlp> tnlp = new Tnlp(problem, options_.local_options.finite_differences(), x0, obj_scaling);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication();
  Ipopt::OptionsList& o = *app->Options();
  o.SetStringValue("option_file_name", "");  // never read an ipopt.opt from the working directory
  o.SetIntegerValue("print_level", options_.print_level);
  o.SetStringValue("sb", "yes");  // no banner
  o.SetStringValue("hessian_approximation", "limited-memory");
  o.SetIntegerValue("limited_memory_max_history", options_.lbfgs_memory);
  o.SetNumericValue("bound_relax_factor", 0.0);
  o.SetNumericValue("tol", options_.tol);
  o.SetIntegerValue("max_iter", options_.max_iter);
  o.SetStringValue("mu_strategy", options_.mu_strategy);
  if (options_.scale == "box") o.SetStringValue("nlp_scaling_method", "user-scaling");
  if (info.n_constraints() > 0) o.SetNumericValue("constr_viol_tol", 0.1 * info.feasibility_tol);
  const Ipopt::ApplicationReturnStatus init = app->Initialize();
  if (init != Ipopt::Solve_Succeeded) {
    throw std::runtime_error("Ipopt Initialize failed: " + status_name(init));
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
  iterations_ = tnlp->iterations();

  tnlp->guard().rethrow_if_any();  // budget and observer stops, and exceptions from the problem, unchanged
  if (status == Ipopt::User_Requested_Stop) {
    const StopReason why = problem.budget_stop();
    if (why != StopReason::none) throw StopRun(why);
  }
  SolverReport rep;
  rep.reason = stop_reason(status);
  if (status == Ipopt::User_Requested_Stop) rep.reason = StopReason::solver_failure;  // not ours: unexpected
  rep.iterations = iterations_;
  rep.message = "Ipopt " + status_name(status) + " after " + std::to_string(iterations_) + " iterations (" +
                std::to_string(tnlp->cache().hits()) + " of " + std::to_string(tnlp->cache().requests()) +
                " point requests answered from the memo)";
  return rep;
}

}  // namespace tb
