#pragma once
// The population of the pagmo algorithms that run their whole schedule in one evolve() call (gwo,
// bee_colony, ihs), rebuilt from the stream of their fitness calls, so that the paper's stopping rules
// (core/population_stopping.hpp) can be applied to them after every generation, as to Firefly, without
// changing the algorithm. pagmo keeps their state inside evolve(): GWO's a = 2 - 2 gen / gen_max, IHS's
// pitch rate and bandwidth and ABC's trial counters depend on the whole run, so running them one
// generation per evolve() call would be another algorithm.
//
// The update rules are those of pagmo 2.18 (src/algorithms/gwo.cpp, bee_colony.cpp, ihs.cpp), for a
// single-objective problem without constraints as pagmo sees it (the core penalty route):
// - gwo: every generation evaluates the NP wolves in index order and stores each one (set_xf,
//   unconditionally); a generation is NP fitness calls.
// - ihs: every generation evaluates one new harmony, which replaces the first worst member
//   (std::max_element) when it is not worse (f_worst >= f_new); a generation is one fitness call, as
//   for sea.
// - bee_colony: a generation is the employed bees (every food source i in order, except the most
//   tried one when its trials reached `limit`), the scout (that source replaced by a random point,
//   evaluated by set_x, trial reset; pagmo leaves its local fitness of the source at the old value,
//   which later greedy comparisons use, and so does the mirror), then NP onlookers chosen by pagmo's
//   roulette. Each trial point differs from its source in one coordinate only, so an onlooker's source
//   is the source, in roulette order from the previous onlooker's, that the point equals in every
//   coordinate but at most one. The greedy step keeps the point when f_new < f_source (trial reset),
//   otherwise counts a trial. The limit of the method: ABC never copies a coordinate from one source to
//   another, so two sources share a coordinate only when both were clamped onto the same bound; when
//   two sources share all coordinates but one, a trial point can fit both, and the roulette's choice is
//   not in the fitness stream. Then the mirror takes the first fitting source in roulette order and
//   counts an ambiguity (ambiguities(), reported in the run's message); from there on it may differ
//   from pagmo's population (a point that then fits no source goes to the nearest one, also counted).
//   Tests (PagmoMirror.*): with no ambiguity the mirror equals pagmo's final population bit for bit, on
//   interior and corner optima; how often the corner case is ambiguous is measured there.
// - The champion (the rules' best point) is updated as pagmo's population does: on every stored
//   point, when strictly better.
// A failed evaluation is stored with pagmo's value (kPagmoFailedFitness), as pagmo stores it.

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace tb {

class PopulationMirror {
 public:
  enum class Algorithm { gwo, bee_colony, ihs };
  /// Whether `name` (a pagmo algorithm name) is one of the mirrored ones.
  static bool mirrors(const std::string& name);
  /// x, f: pagmo's population before evolve() (as pop.get_x(), pop.get_f()[i][0]); limit: bee_colony's.
  PopulationMirror(const std::string& algorithm, std::vector<std::vector<double>> x, std::vector<double> f,
                   unsigned limit = 20);

  /// One fitness call of evolve(): x as pagmo passed it, f its objective value. Returns true when it
  /// was the last call of a generation.
  bool observe(std::span<const double> x, double f);
  /// bee_colony onlookers whose source the fitness stream did not determine (header comment); 0 means
  /// the mirror is pagmo's population.
  std::int64_t ambiguities() const { return ambiguities_; }

  const std::vector<std::vector<double>>& x() const { return x_; }
  const std::vector<double>& f() const { return f_; }
  const std::vector<double>& champion_x() const { return champion_x_; }
  double champion_f() const { return champion_f_; }
  int generations() const { return generations_; }

 private:
  void store(std::size_t i, std::span<const double> x, double f);
  void start_bee_generation();
  bool observe_bee(std::span<const double> x, double f);
  std::size_t onlooker_source(std::span<const double> x);

  Algorithm algorithm_;
  std::vector<std::vector<double>> x_;  // pagmo's population
  std::vector<double> f_;
  std::vector<double> champion_x_;
  double champion_f_ = 0.0;
  int generations_ = 0;
  std::int64_t ambiguities_ = 0;
  std::size_t next_ = 0;  // gwo: next wolf; bee_colony: next employed bee, then the onlooker scan position

  // bee_colony's own state (pagmo's local X equals x_; its local fitness can differ after a scout).
  enum class BeePhase { employed, scout, onlookers };
  unsigned limit_ = 20;
  std::vector<double> bee_fit_;
  std::vector<unsigned> trial_;
  BeePhase phase_ = BeePhase::employed;
  std::size_t most_tried_ = 0;
  bool scout_ = false;
  std::size_t onlookers_done_ = 0;
};

}  // namespace tb
