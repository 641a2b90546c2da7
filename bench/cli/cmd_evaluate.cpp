// `tunebench evaluate`: one point of a problem, everything the model says about it: objective,
// constraints (by kind), violation, feasibility, metrics and, with --gradient, the objective gradient
// and the constraint Jacobian (from the model, or by the handle's finite differences, and it says which).

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "bench/cli/commands.hpp"
#include "bench/cli/number_list.hpp"
#include "bench/common/registration.hpp"
#include "core/options.hpp"
#include "core/problem.hpp"
#include "core/variable_names.hpp"

namespace tb::cli {
namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// The point from --x, checked against the problem (count, finiteness, bounds) with messages naming
/// the variable, its value and its bounds.
std::vector<double> checked_point(const ProblemInfo& info, const std::string& text) {
  std::vector<double> x = parse_number_list(text, "--x");
  if (x.size() != info.dim()) {
    throw InputError("--x: " + std::to_string(x.size()) + " values, but problem '" + info.name + "' has " +
                     std::to_string(info.dim()) + " variables");
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) throw InputError("--x: " + variable_name(info, i) + " = " + num(x[i]) + " is not finite");
    if (x[i] < info.lower[i] || x[i] > info.upper[i]) {
      throw InputError("--x: " + variable_name(info, i) + " = " + num(x[i]) + " is outside its bounds [" +
                       num(info.lower[i]) + ", " + num(info.upper[i]) + "]");
    }
  }
  return x;
}

}  // namespace

int run_evaluate(const EvaluateArgs& args) {
  ProblemRegistry problems("problem");
  register_problems(problems);
  const AnyModel model = problems.make(args.problem);
  const ProblemInfo& info = model.info();
  const std::vector<double> x = checked_point(info, args.x);
  const FiniteDifferences fd = parse_finite_differences(args.fd, "--fd");

  Problem problem(model);
  std::vector<double> grad(info.dim()), jac(info.n_constraints() * info.dim());
  const EvalRecord rec = args.gradient ? problem.evaluate_with_derivatives(x, grad, jac, fd) : problem.evaluate(x);
  const std::string source = !args.gradient            ? ""
                             : model.has_derivatives() ? "model (evaluate_with_derivatives)"
                                                       : "finite differences (" + std::string(to_string(fd)) +
                                                             "; the problem has no derivatives)";

  nlohmann::ordered_json j;
  j["problem"] = info.name;
  nlohmann::ordered_json xs = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < x.size(); ++i) xs[variable_name(info, i)] = x[i];
  j["x"] = xs;
  j["f"] = number(rec.eval.f);
  j["failed"] = rec.eval.failed;
  if (rec.eval.failed || rec.eval.diverged) j["failure_reason"] = rec.eval.failure_reason;
  j["diverged"] = rec.eval.diverged;
  j["unresolved"] = rec.eval.unresolved;
  std::vector<nlohmann::json> eq, ineq;
  for (std::size_t i = 0; i < rec.eval.c.size(); ++i) (i < info.n_eq ? eq : ineq).push_back(number(rec.eval.c[i]));
  j["equalities"] = eq;      // h(x) = 0
  j["inequalities"] = ineq;  // g(x) <= 0
  j["violation"] = number(rec.violation);
  j["feasible"] = rec.feasible;
  j["feasibility_tol"] = info.feasibility_tol;
  nlohmann::ordered_json m = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < rec.eval.metrics.size() && i < info.metric_names.size(); ++i) {
    m[info.metric_names[i]] = number(rec.eval.metrics[i]);
  }
  j["metrics"] = m;
  if (args.gradient) {
    j["derivatives"] = source;
    std::vector<nlohmann::json> g;
    for (double v : grad) g.push_back(number(v));
    j["gradient"] = g;
    std::vector<nlohmann::json> rows;
    for (std::size_t k = 0; k < info.n_constraints(); ++k) {
      std::vector<nlohmann::json> row;
      for (std::size_t i = 0; i < info.dim(); ++i) row.push_back(number(jac[k * info.dim() + i]));
      rows.push_back(row);
    }
    j["constraint_jacobian"] = rows;  // row k = constraint k (equalities first)
  }
  j["evaluations"] = problem.evaluations();

  if (args.json) {
    std::cout << j.dump(2) << '\n';
  } else {
    std::printf("problem      %s\n", human_spec(info.name).c_str());  // short numbers; the JSON has the canonical spec
    std::printf("f            %.17g%s\n", rec.eval.f,
                rec.eval.failed ? (" (failed: " + rec.eval.failure_reason + ")").c_str() : "");
    for (std::size_t i = 0; i < rec.eval.c.size(); ++i) {
      std::printf("  c[%zu]%s %.10g\n", i, i < info.n_eq ? " (=0) " : " (<=0)", rec.eval.c[i]);
    }
    std::printf("violation    %.3g (%s, tolerance %g)\n", rec.violation, rec.feasible ? "feasible" : "infeasible",
                info.feasibility_tol);
    for (std::size_t i = 0; i < rec.eval.metrics.size() && i < info.metric_names.size(); ++i) {
      std::printf("  %-24s %.10g\n", info.metric_names[i].c_str(), rec.eval.metrics[i]);
    }
    if (args.gradient) {
      std::printf("derivatives  %s\n", source.c_str());
      std::printf("gradient     [");
      for (std::size_t i = 0; i < grad.size(); ++i) std::printf("%s%.10g", i ? ", " : "", grad[i]);
      std::printf("]\n");
      for (std::size_t k = 0; k < info.n_constraints(); ++k) {
        std::printf("  dc[%zu]/dx   [", k);
        for (std::size_t i = 0; i < info.dim(); ++i) std::printf("%s%.10g", i ? ", " : "", jac[k * info.dim() + i]);
        std::printf("]\n");
      }
    }
    std::printf("evaluations  %lld\n", static_cast<long long>(problem.evaluations()));
  }
  return rec.eval.failed ? 3 : 0;
}

}  // namespace tb::cli
