#include "solvers/pagmo/pagmo_solver.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <utility>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/bee_colony.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/compass_search.hpp>
#include <pagmo/algorithms/cstrs_self_adaptive.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/de1220.hpp>
#include <pagmo/algorithms/gaco.hpp>
#include <pagmo/algorithms/gwo.hpp>
#include <pagmo/algorithms/ihs.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/sea.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/algorithms/simulated_annealing.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/threading.hpp>
#include <pagmo/types.hpp>

#include "core/seeding.hpp"
#include "solvers/pagmo/population_mirror.hpp"

namespace tb {

const std::vector<std::string>& pagmo_algorithm_names() {
  static const std::vector<std::string> names{"de",      "sade",
                                              "de1220",  "cmaes",
                                              "xnes",    "pso",
                                              "pso_gen", "bee_colony",
                                              "gwo",     "sea",
                                              "sga",     "simulated_annealing",
                                              "ihs",     "compass_search",
                                              "gaco",    "cstrs_self_adaptive"};
  return names;
}

namespace {

bool native_constraints(const std::string& a) { return a == "gaco" || a == "cstrs_self_adaptive"; }
bool single_point(const std::string& a) { return a == "simulated_annealing" || a == "compass_search"; }
/// Run in one evolve() call: their schedule or counters live inside it (header comment); the population
/// ones are followed by a PopulationMirror.
bool whole_run(const std::string& a) { return PopulationMirror::mirrors(a) || single_point(a); }
bool valid_inner(const std::string& a) { return !single_point(a) && a != "gaco" && a != "cstrs_self_adaptive"; }

std::string inner_names() {
  std::string s;
  for (const auto& a : pagmo_algorithm_names()) {
    if (valid_inner(a)) s += (s.empty() ? "" : ", ") + a;
  }
  return s;
}

/// The options of one algorithm (not cstrs_self_adaptive's inner: bind() adds those).
void bind_algorithm(const std::string& a, PagmoOptions& o, OptionBinder& b) {
  if (a == "de") {
    b.add("F", o.F, "weight coefficient", {.min = 0.0, .max = 2.0});
    b.add("CR", o.CR, "crossover probability", {.min = 0.0, .max = 1.0});
    b.add("variant", o.de_variant, "mutation variant (pagmo de: 1..10, 2 = rand/1/exp)", {.min = 1, .max = 10});
  } else if (a == "sade") {
    b.add("variant", o.de_variant, "mutation variant (pagmo sade: 1..18)", {.min = 1, .max = 18});
    b.add("variant_adptv", o.variant_adptv, "F and CR adaptation: 1 jDE, 2 iDE", {.min = 1, .max = 2});
  } else if (a == "de1220") {
    b.add("variant_adptv", o.variant_adptv, "F and CR adaptation: 1 jDE, 2 iDE", {.min = 1, .max = 2});
  } else if (a == "cmaes") {
    b.add("cc", o.cc, "backward time horizon of the evolution path (-1: pagmo's default)", {.min = -1.0, .max = 1.0});
    b.add("cs", o.cs, "makes partly up for the small variance loss (-1: default)", {.min = -1.0, .max = 1.0});
    b.add("c1", o.c1, "learning rate of the rank-one update (-1: default)", {.min = -1.0, .max = 1.0});
    b.add("cmu", o.cmu, "learning rate of the rank-mu update (-1: default)", {.min = -1.0, .max = 1.0});
    b.add("sigma0", o.sigma0, "initial step size (fraction of the box)", {.min = 0.0, .max = 1.0});
  } else if (a == "xnes") {
    b.add("eta_mu", o.eta_mu, "learning rate of the mean (-1: default)", {.min = -1.0, .max = 1.0});
    b.add("eta_sigma", o.eta_sigma, "learning rate of the step size (-1: default)", {.min = -1.0, .max = 1.0});
    b.add("eta_b", o.eta_b, "learning rate of the covariance (-1: default)", {.min = -1.0, .max = 1.0});
    b.add("sigma0", o.xnes_sigma0, "initial step size, fraction of the box (-1: default)", {.min = -1.0, .max = 1.0});
  } else if (a == "pso" || a == "pso_gen") {
    b.add("omega", o.omega, "inertia weight (or constriction factor)", {.min = 0.0, .max = 1.0});
    b.add("eta1", o.eta1, "social component", {.min = 0.0, .max = 4.0});
    b.add("eta2", o.eta2, "cognitive component", {.min = 0.0, .max = 4.0});
    b.add("max_vel", o.max_vel, "maximum velocity (fraction of the box)", {.min = 0.0, .max = 1.0});
    b.add("variant", o.pso_variant, "pagmo pso variant 1..6 (5 = constriction factor, Clerc)", {.min = 1, .max = 6});
    b.add("neighb_type", o.neighb_type, "swarm topology: 1 gbest, 2 lbest, 3 Von Neumann, 4 adaptive random",
          {.min = 1, .max = 4});
    b.add("neighb_param", o.neighb_param, "topology parameter (lbest: neighbours)", {.min = 1});
  } else if (a == "bee_colony") {
    b.add("limit", o.limit, "trials before a food source is abandoned", {.min = 1});
  } else if (a == "sga") {
    b.add("cr", o.cr, "crossover probability", {.min = 0.0, .max = 1.0});
    b.add("eta_c", o.eta_c, "distribution index of sbx crossover", {.min = 1.0, .max = 100.0});
    b.add("m", o.m, "mutation probability", {.min = 0.0, .max = 1.0});
    b.add("param_m", o.param_m, "mutation parameter", {.min = 0.0});
    b.add("param_s", o.param_s, "selection parameter (tournament size or truncation count)", {.min = 1});
    b.add_choice("crossover", o.crossover, {"exponential", "binomial", "single", "sbx"}, "crossover operator");
    b.add_choice("mutation", o.mutation, {"polynomial", "gaussian", "uniform"}, "mutation operator");
    b.add_choice("selection", o.selection, {"tournament", "truncated"}, "selection operator");
  } else if (a == "simulated_annealing") {
    b.add("Ts", o.Ts, "starting temperature", {.min = 0.0});
    b.add("Tf", o.Tf, "final temperature", {.min = 0.0});
    b.add("n_T_adj", o.n_T_adj, "temperature adjustments (0: from the budget)", {.min = 0});
    b.add("n_range_adj", o.n_range_adj, "range adjustments per temperature", {.min = 1});
    b.add("bin_size", o.bin_size, "mutations per range adjustment", {.min = 1});
    b.add("start_range", o.start_range_sa, "starting neighbourhood (fraction of the box)", {.min = 0.0, .max = 1.0});
  } else if (a == "ihs") {
    b.add("phmcr", o.phmcr, "rate of choosing from memory", {.min = 0.0, .max = 1.0});
    b.add("ppar_min", o.ppar_min, "minimum pitch adjustment rate", {.min = 0.0, .max = 1.0});
    b.add("ppar_max", o.ppar_max, "maximum pitch adjustment rate", {.min = 0.0, .max = 1.0});
    b.add("bw_min", o.bw_min, "minimum distance bandwidth", {.min = 0.0});
    b.add("bw_max", o.bw_max, "maximum distance bandwidth", {.min = 0.0});
  } else if (a == "compass_search") {
    b.add("start_range", o.start_range, "starting step (fraction of the box)", {.min = 0.0, .max = 1.0});
    b.add("stop_range", o.stop_range, "stops when the step is below this (fraction of the box)",
          {.min = 0.0, .max = 1.0});
    b.add("reduction_coeff", o.reduction_coeff, "step reduction factor", {.min = 0.0, .max = 1.0});
  } else if (a == "gaco") {
    b.add("ker", o.ker, "solutions kept in the archive (at most the population)", {.min = 2});
    b.add("q", o.q, "convergence speed parameter", {.min = 0.0});
    b.add("oracle", o.oracle, "oracle parameter of the penalty method", {});
    b.add("acc", o.acc, "accuracy parameter of the penalty method", {.min = 0.0});
    b.add("threshold", o.threshold, "generation from which q drops to 0.01", {.min = 1});
    b.add("n_gen_mark", o.n_gen_mark, "standard-deviation convergence speed", {.min = 1});
    b.add("impstop", o.impstop, "stop after this many generations without improvement", {.min = 1});
    b.add("evalstop", o.evalstop, "stop after this many evaluations without improvement", {.min = 1});
    b.add("focus", o.focus, "focus parameter (0: none)", {.min = 0.0});
  }
}

std::uint32_t seed32(std::uint64_t run_seed, std::uint64_t stream) {
  return static_cast<std::uint32_t>(splitmix64(run_seed ^ splitmix64(stream)) >> 32);
}

// The pagmo problem: tb::Problem behind pagmo's interface. Copies share the handle (pagmo copies the
// UDP into pagmo::problem and into populations); thread_safety::none keeps pagmo from using threads.
struct TbUdp {
  Problem* p = nullptr;
  const ConstraintHandling* ch = nullptr;
  bool native = false;  // pagmo's constrained fitness vector (gaco, cstrs_self_adaptive)
  // Told of every fitness call (pagmo's point, its objective value) when set: the PopulationMirror
  // of the algorithms that run in one evolve() call. Batch calls (initial populations) are not told.
  const std::function<void(std::span<const double>, double)>* observe = nullptr;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    std::vector<double> xs(x.begin(), x.end());
    prepare(xs);
    pagmo::vector_double f = to_fitness(p->evaluate(xs));
    if (observe != nullptr && *observe) (*observe)(x, f[0]);
    return f;
  }
  bool has_batch_fitness() const { return true; }
  pagmo::vector_double batch_fitness(const pagmo::vector_double& dvs) const {
    std::vector<double> xs(dvs.begin(), dvs.end());
    const std::size_t d = p->dim();
    for (std::size_t i = 0; i < xs.size() / d; ++i) prepare(std::span<double>(xs).subspan(i * d, d));
    std::vector<EvalRecord> records;
    p->evaluate_batch(xs, records);  // StopRun passes through pagmo when the budget ends inside
    pagmo::vector_double out;
    for (const auto& r : records) {
      const auto f = to_fitness(r);
      out.insert(out.end(), f.begin(), f.end());
    }
    return out;
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {p->info().lower, p->info().upper};
  }
  pagmo::vector_double::size_type get_nec() const { return native ? p->info().n_eq : 0; }
  pagmo::vector_double::size_type get_nic() const { return native ? p->info().n_ineq : 0; }
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::none; }
  std::string get_name() const { return p ? p->info().name : "tunebench"; }

  // Clamped into the box (pagmo's operators may step a rounding error out) and repaired if asked
  // (Baldwinian: pagmo keeps its point, the handle records the repaired one).
  void prepare(std::span<double> x) const {
    const ProblemInfo& in = p->info();
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = std::clamp(x[k], in.lower[k], in.upper[k]);
    if (ch->repair && p->model().has_repair()) {
      p->repair(x);
      for (std::size_t k = 0; k < x.size(); ++k) x[k] = std::clamp(x[k], in.lower[k], in.upper[k]);
    }
  }
  pagmo::vector_double to_fitness(const EvalRecord& r) const {
    const ProblemInfo& in = p->info();
    if (!native) {
      const double v = penalised_value(in, r, *ch);
      return {std::isfinite(v) ? std::min(v, kPagmoFailedFitness) : kPagmoFailedFitness};
    }
    pagmo::vector_double f(1 + in.n_constraints(), kPagmoFailedFitness);
    if (r.eval.failed) return f;
    f[0] = r.eval.f;
    std::copy(r.eval.c.begin(), r.eval.c.end(), f.begin() + 1);
    return f;
  }
};

/// The population's values for the stopping rules: the penalised value (pagmo's own value on the
/// penalty route; on the native route the same l1 penalty of pagmo's constraint columns).
std::vector<double> population_values(const pagmo::population& pop, const ProblemInfo& in, bool native,
                                      const ConstraintHandling& ch) {
  std::vector<double> v;
  for (const auto& f : pop.get_f()) {
    double value = f[0];
    if (native) {
      double viol = 0.0;
      for (std::size_t i = 0; i < in.n_constraints(); ++i) {
        viol += i < in.n_eq ? std::abs(f[1 + i]) : std::max(0.0, f[1 + i]);
      }
      value += ch.penalty_weight * viol;
    }
    v.push_back(value >= kPagmoFailedFitness ? std::numeric_limits<double>::infinity() : value);
  }
  return v;
}

pagmo::algorithm make_algorithm(const std::string& a, const PagmoOptions& o, unsigned gen, std::uint32_t seed,
                                std::int64_t budget, std::size_t dim, int population) {
  const double ftol = 0.0, xtol = 0.0;  // pagmo's own flatness stops off: the core rules decide
  if (a == "de")
    return pagmo::algorithm{pagmo::de(gen, o.F, o.CR, static_cast<unsigned>(o.de_variant), ftol, xtol, seed)};
  if (a == "sade") {
    return pagmo::algorithm{pagmo::sade(gen, static_cast<unsigned>(o.de_variant),
                                        static_cast<unsigned>(o.variant_adptv), ftol, xtol, true, seed)};
  }
  if (a == "de1220") {
    return pagmo::algorithm{pagmo::de1220(gen, pagmo::de1220_statics<void>::allowed_variants,
                                          static_cast<unsigned>(o.variant_adptv), ftol, xtol, true, seed)};
  }
  if (a == "cmaes") {
    return pagmo::algorithm{pagmo::cmaes(gen, o.cc, o.cs, o.c1, o.cmu, o.sigma0, ftol, xtol, true, true, seed)};
  }
  if (a == "xnes")
    return pagmo::algorithm{
        pagmo::xnes(gen, o.eta_mu, o.eta_sigma, o.eta_b, o.xnes_sigma0, ftol, xtol, true, true, seed)};
  if (a == "pso") {
    return pagmo::algorithm{pagmo::pso(gen, o.omega, o.eta1, o.eta2, o.max_vel, static_cast<unsigned>(o.pso_variant),
                                       static_cast<unsigned>(o.neighb_type), static_cast<unsigned>(o.neighb_param),
                                       true, seed)};
  }
  if (a == "pso_gen") {
    pagmo::pso_gen p(gen, o.omega, o.eta1, o.eta2, o.max_vel, static_cast<unsigned>(o.pso_variant),
                     static_cast<unsigned>(o.neighb_type), static_cast<unsigned>(o.neighb_param), true, seed);
    p.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
    return pagmo::algorithm{p};
  }
  if (a == "bee_colony") return pagmo::algorithm{pagmo::bee_colony(gen, static_cast<unsigned>(o.limit), seed)};
  if (a == "gwo") return pagmo::algorithm{pagmo::gwo(gen, seed)};
  if (a == "sea") return pagmo::algorithm{pagmo::sea(gen, seed)};
  if (a == "sga") {
    return pagmo::algorithm{pagmo::sga(gen, o.cr, o.eta_c, o.m, o.param_m, static_cast<unsigned>(o.param_s),
                                       o.crossover, o.mutation, o.selection, seed)};
  }
  if (a == "simulated_annealing") {
    unsigned n_t = static_cast<unsigned>(o.n_T_adj);
    if (n_t == 0) {
      // One evolve() costs n_T_adj * n_range_adj * bin_size * dim evaluations (pagmo's docs).
      const std::int64_t per = static_cast<std::int64_t>(o.n_range_adj) * o.bin_size * static_cast<std::int64_t>(dim);
      n_t = budget > 0 ? static_cast<unsigned>(std::max<std::int64_t>(1, (budget - 1 + per - 1) / per)) : 10u;
    }
    return pagmo::algorithm{pagmo::simulated_annealing(o.Ts, o.Tf, n_t, static_cast<unsigned>(o.n_range_adj),
                                                       static_cast<unsigned>(o.bin_size), o.start_range_sa, seed)};
  }
  if (a == "ihs") return pagmo::algorithm{pagmo::ihs(gen, o.phmcr, o.ppar_min, o.ppar_max, o.bw_min, o.bw_max, seed)};
  if (a == "compass_search") {
    const unsigned max_fevals =
        budget > 0 ? static_cast<unsigned>(std::min<std::int64_t>(budget, 4000000000)) : 100000u;
    return pagmo::algorithm{pagmo::compass_search(max_fevals, o.start_range, o.stop_range, o.reduction_coeff)};
  }
  if (a == "gaco") {
    pagmo::gaco g(gen, static_cast<unsigned>(std::min(o.ker, population)), o.q, o.oracle, o.acc,
                  static_cast<unsigned>(o.threshold), static_cast<unsigned>(o.n_gen_mark),
                  static_cast<unsigned>(o.impstop), static_cast<unsigned>(o.evalstop), o.focus, true, seed);
    g.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
    return pagmo::algorithm{g};
  }
  throw std::logic_error("pagmo: unknown algorithm " + a);
}

}  // namespace

int pagmo_population(const std::string& a, std::size_t dim, std::int64_t budget) {
  if (single_point(a)) return 1;
  if (a == "cmaes" || a == "xnes")
    return std::max(5, 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(dim)))));
  const int minimum = a == "de" ? 5 : (a == "sade" || a == "de1220") ? 7 : a == "gwo" ? 3 : 2;
  std::int64_t n = std::clamp<std::int64_t>(10 * static_cast<std::int64_t>(dim), 10, 100);
  if (budget > 0) n = std::min<std::int64_t>(n, budget / 20);
  return static_cast<int>(std::max<std::int64_t>(n, minimum));
}

int pagmo_generations(const std::string& a, int population, std::int64_t budget) {
  const std::int64_t cost = a == "bee_colony" ? 2 * population : (a == "sea" || a == "ihs") ? 1 : population;
  if (budget <= 0) return (a == "sea" || a == "ihs") ? 100 * population : 100;
  const std::int64_t g = (budget - population + cost - 1) / cost;
  return static_cast<int>(std::clamp<std::int64_t>(g, 1, 1000000000));
}

void PagmoOptions::bind(OptionBinder& b) {
  b.add_choice("algorithm", algorithm, pagmo_algorithm_names(), "pagmo algorithm (its own options follow it)");
  if (algorithm == "cstrs_self_adaptive") {
    std::vector<std::string> inners;
    for (const auto& a : pagmo_algorithm_names()) {
      if (valid_inner(a)) inners.push_back(a);
    }
    b.add_choice("inner", inner, inners,
                 "population algorithm driven by cstrs_self_adaptive (one generation per iteration)");
  }
  b.add("population", population, "population size (0: from the budget, see docs/solvers.md)",
        {.min = 0, .max = 100000});
  stopping.bind(b);
  constraints.bind(b);
  bind_algorithm(algorithm == "cstrs_self_adaptive" ? inner : algorithm, *this, b);
}

void PagmoOptions::validate() const {
  const std::string who = "solver 'pagmo:algorithm=" + algorithm + "'";
  stopping.validate();
  constraints.validate();
  if (algorithm == "cstrs_self_adaptive" && !valid_inner(inner)) {
    throw InputError(who + ": inner=" + inner + " is not a population algorithm; allowed: " + inner_names());
  }
  if (single_point(algorithm) && (stopping.cv_tol > 0.0 || stopping.move_tol > 0.0)) {
    throw InputError(who + ": cv_tol and move_tol apply to a population, and " + algorithm +
                     " moves a single point; allowed: cv_tol=0, move_tol=0");
  }
  if (single_point(algorithm) && stopping.max_generations > 0) {
    throw InputError(who + ": max_generations does not apply to a single-point method; allowed: 0");
  }
  if (algorithm == "sga" && param_s > population && population > 0) {
    throw InputError(who + ": param_s=" + std::to_string(param_s) +
                     " must be <= population=" + std::to_string(population));
  }
}

PagmoSolver::PagmoSolver(PagmoOptions options) : options_(std::move(options)) { options_.validate(); }

std::string PagmoSolver::spec() const { return canonical_spec("pagmo", options_); }

Capabilities PagmoSolver::capabilities() const {
  Capabilities c;
  const bool native = native_constraints(options_.algorithm);
  c.native_equality = native;
  c.native_inequality = native;
  c.penalty_constraints = !native;
  c.stochastic = options_.algorithm != "compass_search";
  c.population_based = !single_point(options_.algorithm);
  return c;
}

SolverReport PagmoSolver::run(Problem& problem, const RunContext& context) {
  const PagmoOptions& o = options_;
  const std::string& a = o.algorithm;
  const std::string& stepped = a == "cstrs_self_adaptive" ? o.inner : a;  // the algorithm of one generation
  const std::size_t d = problem.dim();
  const std::int64_t budget = derivative_free_evaluations(problem.budget());  // evaluations or equivalents
  const int n = o.population > 0 ? o.population : pagmo_population(stepped, d, budget);
  const int gens = o.stopping.max_generations > 0 ? o.stopping.max_generations : pagmo_generations(stepped, n, budget);
  const bool native = native_constraints(a);
  generations_ = 0;

  std::function<void(std::span<const double>, double)> observe;  // set below for the mirrored algorithms
  TbUdp udp;
  udp.p = &problem;
  udp.ch = &o.constraints;
  udp.native = native;
  udp.observe = &observe;
  pagmo::problem prob{udp};
  if (native && problem.info().n_constraints() > 0) {
    prob.set_c_tol(pagmo::vector_double(problem.info().n_constraints(), problem.info().feasibility_tol));
  }
  const std::uint32_t algo_seed = seed32(context.seed, 1), pop_seed = seed32(context.seed, 2);

  SolverReport rep;
  try {
    // The initial population in one batch (pagmo's population constructor with a bfe).
    pagmo::population pop{prob, pagmo::bfe{pagmo::member_bfe{}}, static_cast<pagmo::population::size_type>(n),
                          pop_seed};
    const ProblemInfo& in = problem.info();
    PopulationStopping rules = o.stopping;
    rules.max_generations = gens;
    PopulationMonitor monitor(rules, &problem);
    std::vector<double> best_t(d);
    // The rules after a generation, as for Firefly: the population's values and the best point so far
    // in bounds-normalised coordinates.
    const auto rules_after_generation = [&](std::span<const double> values, std::span<const double> best) {
      for (std::size_t k = 0; k < d; ++k) best_t[k] = (best[k] - in.lower[k]) / (in.upper[k] - in.lower[k]);
      return monitor.after_generation(values, best_t);
    };
    const auto stopped = [&](StopReason reason) {
      rep.reason = reason;
      rep.iterations = generations_;
      rep.message = "pagmo " + a + " stopped after " + std::to_string(generations_) +
                    " generations: " + std::string(to_string(reason));
      return rep;
    };
    if (single_point(a)) {
      pagmo::algorithm algo = make_algorithm(a, o, static_cast<unsigned>(gens), algo_seed, budget, d, n);
      pop = algo.evolve(pop);
      rep.reason = StopReason::solver_converged;
      rep.message = "pagmo " + a + " finished its run";
      return rep;
    }
    if (whole_run(a)) {
      // One evolve() of all generations; the mirror rebuilds the population from the fitness calls and
      // the rules are applied at the end of every generation (a stop leaves evolve() by an exception).
      struct RulesMet {
        StopReason reason;
      };
      std::vector<double> f0;
      for (const auto& f : pop.get_f()) f0.push_back(f[0]);
      PopulationMirror mirror(a, pop.get_x(), std::move(f0), static_cast<unsigned>(o.limit));
      observe = [&](std::span<const double> x, double f) {
        if (!mirror.observe(x, f)) return;
        generations_ = mirror.generations();
        std::vector<double> values;
        for (double v : mirror.f())
          values.push_back(v >= kPagmoFailedFitness ? std::numeric_limits<double>::infinity() : v);
        if (const auto stop = rules_after_generation(values, mirror.champion_x())) throw RulesMet{*stop};
      };
      pagmo::algorithm algo = make_algorithm(a, o, static_cast<unsigned>(gens), algo_seed, budget, d, n);
      StopReason reason = StopReason::max_generations;  // if evolve() returns: the rules end the last generation
      bool budget_ended = false;
      try {
        pop = algo.evolve(pop);
      } catch (const RulesMet& met) {
        reason = met.reason;
      } catch (const StopRun& stop) {
        reason = stop.reason();  // the budget: reported as tb::solve() reports it, with the mirror's count below
        budget_ended = true;
        rep.reason = reason;
        rep.iterations = generations_;
        rep.message = "stopped by " + std::string(to_string(reason));
      }
      observe = nullptr;
      if (!budget_ended) stopped(reason);
      if (mirror.ambiguities() > 0) {
        rep.message += "; the population mirror met " + std::to_string(mirror.ambiguities()) +
                       " onlookers whose food source was not determined (solvers/pagmo/population_mirror.hpp)";
      }
      return rep;
    }
    // Generation by generation: one evolve() of one generation, then the paper's rules.
    pagmo::algorithm algo = [&] {
      if (a != "cstrs_self_adaptive") return make_algorithm(a, o, 1u, algo_seed, budget, d, n);
      // pagmo refuses cstrs_self_adaptive on a problem without constraints ("needs a constrained
      // problem"); there it would only run its inner algorithm, so that is what runs.
      if (in.n_constraints() == 0) return make_algorithm(o.inner, o, 1u, seed32(context.seed, 3), budget, d, n);
      // pagmo's recommended use: the inner algorithm runs one generation per iteration; ours keeps
      // its memory (memory=true) across our one-iteration evolve() calls.
      pagmo::algorithm inner = make_algorithm(o.inner, o, 1u, seed32(context.seed, 3), budget, d, n);
      return pagmo::algorithm{pagmo::cstrs_self_adaptive(1u, inner, algo_seed)};
    }();
    while (true) {
      pop = algo.evolve(pop);
      ++generations_;
      const auto values = population_values(pop, in, native, o.constraints);
      if (const auto stop = rules_after_generation(values, pop.champion_x())) return stopped(*stop);
    }
  } catch (const StopRun&) {
    throw;
  } catch (const std::invalid_argument& e) {
    // pagmo refuses a configuration (e.g. a population too small for the algorithm).
    // pagmo's messages span several lines ("function: ...", "where: ...", "what: ..."): keep "what".
    std::string what = e.what();
    if (const auto k = what.find("what: "); k != std::string::npos) what = what.substr(k + 6);
    std::replace(what.begin(), what.end(), '\n', ' ');
    throw InputError("solver '" + spec() + "': pagmo refused the run: " + what);
  }
}

RegistryEntry<std::unique_ptr<Solver>> pagmo_registry_entry() {
  RegistryEntry<std::unique_ptr<Solver>> e;
  e.name = "pagmo";
  e.summary =
      "pagmo 2.18 metaheuristics (de, sade, de1220, cmaes, xnes, pso, pso_gen, bee_colony, gwo, sea, sga, "
      "simulated_annealing, ihs, compass_search, gaco, cstrs_self_adaptive:inner=NAME)";
  const std::string context = "solver 'pagmo'";
  e.options = [context] {
    // The common options once, then each algorithm's own, marked with its name.
    std::vector<OptionDoc> docs;
    {
      PagmoOptions o;
      OptionBinder b(context);
      o.bind(b);
      for (auto& d : b.describe()) {
        if (d.key == "algorithm" || d.key == "population" || d.key == "inner") docs.push_back(d);
      }
      OptionBinder common(context);
      o.stopping.bind(common);
      o.constraints.bind(common);
      for (auto& d : common.describe()) docs.push_back(d);
    }
    for (const auto& a : pagmo_algorithm_names()) {
      PagmoOptions o;
      OptionBinder b(context);
      bind_algorithm(a, o, b);
      for (auto d : b.describe()) {
        d.key += "[" + a + "]";  // "F[de]": key F, with algorithm=de (the spec key is F)
        docs.push_back(d);
      }
    }
    return docs;
  };
  e.make = [context](const std::vector<std::pair<std::string, std::string>>& kv) -> std::unique_ptr<Solver> {
    // algorithm (and inner) first: they decide which options exist.
    PagmoOptions o;
    for (const auto& [k, v] : kv) {
      if (k == "algorithm" || k == "inner") {
        OptionBinder pre(context);
        pre.add_choice("algorithm", o.algorithm, pagmo_algorithm_names(), "");
        std::vector<std::string> inners;
        for (const auto& a : pagmo_algorithm_names()) inners.push_back(a);
        pre.add_choice("inner", o.inner, inners, "");
        pre.set(k, v);
      }
    }
    OptionBinder b(context + " (algorithm=" + o.algorithm + ")");
    o.bind(b);
    b.apply(kv);
    o.validate();
    return std::make_unique<PagmoSolver>(o);
  };
  return e;
}

}  // namespace tb
