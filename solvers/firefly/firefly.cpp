#include "solvers/firefly/firefly.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/seeding.hpp"

namespace tb {

void FireflyOptions::apply_paper_preset() {
  variant = "sequential";
  population = 15;
  alpha0 = 1.0;
  alpha_decay = 0.99;
  beta0 = 0.5;
  gamma = 0.2;
  best_step = true;
  stopping.max_generations = 10;
  stopping.cv_tol = 1e-4;
  stopping.move_tol = 1e-6;
  stopping.move_window = 3;
}

void FireflyOptions::bind(OptionBinder& b) {
  b.add_preset(
      "preset", {"paper"}, [this](const std::string&) { apply_paper_preset(); },
      "paper: n=15, alpha0=1, beta0=0.5, gamma=0.2, alpha_decay=0.99, max_generations=10 (applied first)");
  b.add_choice("variant", variant, {"sequential", "synchronous"},
               "sequential: paper Fig. 3, move and re-evaluate at once; synchronous: Yang's frozen-population variant");
  b.add("population", population, "number of fireflies", {.min = 2, .max = kMaxFireflyPopulation});
  b.add("alpha0", alpha0, "initial randomisation (normalised space)", {.min = 0.0});
  b.add("alpha_decay", alpha_decay, "alpha multiplier per generation", {.min = 0.0, .max = 1.0});
  b.add("beta0", beta0, "attractiveness at distance 0", {.min = 0.0, .max = 1.0});
  b.add("beta_min", beta_min, "attractiveness floor (synchronous variant only)", {.min = 0.0, .max = 1.0});
  b.add("gamma", gamma, "light absorption coefficient (normalised space)", {.min = 0.0});
  b.add("best_step", best_step, "best firefly takes a random step after each generation");
  stopping.bind(b);
  constraints.bind(b);
}

void FireflyOptions::validate() const {
  if (population < 2 || population > kMaxFireflyPopulation) {
    throw InputError("solver 'firefly': population must be in [2, " + std::to_string(kMaxFireflyPopulation) +
                     "], got " + std::to_string(population));
  }
  if (beta_min > beta0) throw InputError("solver 'firefly': beta_min must be <= beta0");
  stopping.validate();
  constraints.validate();
}

void firefly_move(std::span<double> xi, std::span<const double> xj, double beta0, double gamma, double alpha,
                  std::span<const double> eps) {
  double r2 = 0.0;
  for (std::size_t k = 0; k < xi.size(); ++k) r2 += (xi[k] - xj[k]) * (xi[k] - xj[k]);
  const double beta = beta0 * std::exp(-gamma * r2);
  for (std::size_t k = 0; k < xi.size(); ++k) {
    xi[k] = std::clamp(xi[k] + beta * (xj[k] - xi[k]) + alpha * eps[k], 0.0, 1.0);
  }
}

FireflySolver::FireflySolver(FireflyOptions options) : options_(std::move(options)) { options_.validate(); }

std::string FireflySolver::spec() const { return canonical_spec("firefly", options_); }

Capabilities FireflySolver::capabilities() const {
  Capabilities c;
  c.penalty_constraints = true;
  c.stochastic = true;
  c.population_based = true;
  return c;
}

namespace {

// A population member: normalised position and penalised value.
struct Firefly {
  std::vector<double> t;  // position in [0, 1]^d
  double value = 0.0;     // penalised objective (+inf for a failed evaluation)
};

class Evaluator {
 public:
  Evaluator(Problem& p, const ConstraintHandling& ch) : p_(p), ch_(ch), x_(p.dim()) {}

  // Maps t to the problem's space, repairs if asked (writing the repaired point back into t), evaluates.
  double operator()(std::vector<double>& t) {
    to_problem_space(t, x_);
    return penalised_value(p_.info(), p_.evaluate(x_), ch_);
  }

  // The same for the fireflies `which` of pop, in one Problem::evaluate_batch: the values are those of
  // the loop `for i in which: pop[i].value = (*this)(pop[i].t)` (repair is a pure function of the point,
  // so repairing all first changes nothing), and the budget stops the batch where it would stop the loop.
  void batch(std::vector<Firefly>& pop, const std::vector<std::size_t>& which) {
    const std::size_t d = x_.size();
    xs_.resize(which.size() * d);
    for (std::size_t j = 0; j < which.size(); ++j) {
      to_problem_space(pop[which[j]].t, std::span<double>(xs_).subspan(j * d, d));
    }
    p_.evaluate_batch(xs_, records_);  // throws StopRun after recording, if the budget ends inside
    for (std::size_t j = 0; j < which.size(); ++j) pop[which[j]].value = penalised_value(p_.info(), records_[j], ch_);
  }

 private:
  void to_problem_space(std::vector<double>& t, std::span<double> x) const {
    const ProblemInfo& in = p_.info();
    for (std::size_t k = 0; k < t.size(); ++k) {
      x[k] = std::clamp(in.lower[k] + t[k] * (in.upper[k] - in.lower[k]), in.lower[k], in.upper[k]);
    }
    if (ch_.repair && p_.model().has_repair()) {
      p_.repair(x);
      for (std::size_t k = 0; k < t.size(); ++k) {
        x[k] = std::clamp(x[k], in.lower[k], in.upper[k]);
        t[k] = (x[k] - in.lower[k]) / (in.upper[k] - in.lower[k]);
      }
    }
  }

  Problem& p_;
  const ConstraintHandling& ch_;
  std::vector<double> x_;
  std::vector<double> xs_;
  std::vector<EvalRecord> records_;
};

void rank(std::vector<Firefly>& pop) {
  // Stable: ties keep their order, so the ranking is deterministic.
  std::stable_sort(pop.begin(), pop.end(), [](const Firefly& a, const Firefly& b) { return a.value < b.value; });
}

}  // namespace

SolverReport FireflySolver::run(Problem& problem, const RunContext& context) {
  const FireflyOptions& o = options_;
  const std::size_t d = problem.dim();
  const std::size_t n = static_cast<std::size_t>(o.population);
  const Budget& budget = problem.budget();
  if (o.stopping.max_generations == 0 && derivative_free_evaluations(budget) == 0 && budget.max_seconds == 0.0) {
    throw InputError("solver 'firefly': max_generations=0 needs an evaluation or time budget, or the run never ends");
  }
  Rng rng(context.seed);
  Evaluator eval(problem, o.constraints);
  PopulationMonitor monitor(o.stopping, &problem);
  generations_ = 0;

  std::vector<Firefly> pop(n);
  for (auto& f : pop) {
    f.t.resize(d);
    for (auto& tk : f.t) tk = rng.uniform01();
  }
  std::vector<std::size_t> moved(n);
  std::iota(moved.begin(), moved.end(), std::size_t{0});
  eval.batch(pop, moved);  // the initial population: independent points, one batch
  rank(pop);

  std::vector<double> eps(d);
  auto draw = [&](double half_width) {
    for (auto& e : eps) e = rng.uniform(-half_width, half_width);
  };
  std::vector<double> values(n);
  double alpha = o.alpha0;
  const bool sequential = o.variant == "sequential";
  std::vector<Firefly> old;

  while (true) {
    if (sequential) {
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j) {
          if (pop[j].value < pop[i].value) {
            draw(1.0);
            firefly_move(pop[i].t, pop[j].t, o.beta0, o.gamma, alpha, eps);
            pop[i].value = eval(pop[i].t);
          }
        }
      }
    } else {
      old = pop;
      moved.clear();
      for (std::size_t i = 0; i < n; ++i) {
        bool is_moved = false;
        for (std::size_t j = 0; j < n; ++j) {
          if (old[j].value < old[i].value) {
            double r2 = 0.0;
            for (std::size_t k = 0; k < d; ++k) r2 += (pop[i].t[k] - old[j].t[k]) * (pop[i].t[k] - old[j].t[k]);
            const double beta = o.beta_min + (o.beta0 - o.beta_min) * std::exp(-o.gamma * r2);
            draw(0.5);
            for (std::size_t k = 0; k < d; ++k) {
              pop[i].t[k] = std::clamp((1.0 - beta) * pop[i].t[k] + beta * old[j].t[k] + alpha * eps[k], 0.0, 1.0);
            }
            is_moved = true;
          }
        }
        if (is_moved) moved.push_back(i);
      }
      // Every move reads only the frozen population (old), so the moved fireflies are independent
      // points: one batch per generation.
      eval.batch(pop, moved);
    }
    rank(pop);
    if (o.best_step && alpha > 0.0) {
      draw(sequential ? 1.0 : 0.5);
      for (std::size_t k = 0; k < d; ++k) pop[0].t[k] = std::clamp(pop[0].t[k] + alpha * eps[k], 0.0, 1.0);
      pop[0].value = eval(pop[0].t);
      rank(pop);
    }
    alpha *= o.alpha_decay;
    ++generations_;

    for (std::size_t i = 0; i < n; ++i) values[i] = pop[i].value;
    // The best of this generation (after ranking), as the paper's criterion reads: "the distance between
    // the best solutions of consecutive generations". The best ever evaluated is kept by the handle.
    if (const auto stop = monitor.after_generation(values, pop[0].t)) {
      SolverReport rep;
      rep.reason = *stop;
      rep.iterations = generations_;
      rep.message = "firefly stopped after " + std::to_string(generations_) +
                    " generations: " + std::string(to_string(*stop)) + " (population CV " +
                    std::to_string(monitor.last_cv()) + ")";
      return rep;
    }
  }
}

}  // namespace tb
