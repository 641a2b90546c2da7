#include "solvers/pagmo/population_mirror.hpp"

#include <algorithm>

namespace tb {

bool PopulationMirror::mirrors(const std::string& name) {
  return name == "gwo" || name == "bee_colony" || name == "ihs";
}

PopulationMirror::PopulationMirror(const std::string& algorithm, std::vector<std::vector<double>> x,
                                   std::vector<double> f, unsigned limit)
    : x_(std::move(x)), f_(std::move(f)), limit_(limit) {
  if (algorithm == "gwo") {
    algorithm_ = Algorithm::gwo;
  } else if (algorithm == "bee_colony") {
    algorithm_ = Algorithm::bee_colony;
  } else if (algorithm == "ihs") {
    algorithm_ = Algorithm::ihs;
  } else {
    throw std::logic_error("PopulationMirror: no mirror for pagmo " + algorithm);
  }
  if (x_.empty() || x_.size() != f_.size()) throw std::logic_error("PopulationMirror: empty or ragged population");
  // pagmo's champion after the population was built: the first strictly best member.
  std::size_t best = 0;
  for (std::size_t i = 1; i < f_.size(); ++i) {
    if (f_[i] < f_[best]) best = i;
  }
  champion_x_ = x_[best];
  champion_f_ = f_[best];
  if (algorithm_ == Algorithm::bee_colony) {
    bee_fit_ = f_;
    trial_.assign(x_.size(), 0u);
    start_bee_generation();
  }
}

void PopulationMirror::store(std::size_t i, std::span<const double> x, double f) {
  x_[i].assign(x.begin(), x.end());
  f_[i] = f;
  if (f < champion_f_) {
    champion_x_ = x_[i];
    champion_f_ = f;
  }
}

bool PopulationMirror::observe(std::span<const double> x, double f) {
  switch (algorithm_) {
    case Algorithm::gwo:
      store(next_, x, f);
      if (++next_ < x_.size()) return false;
      next_ = 0;
      ++generations_;
      return true;
    case Algorithm::ihs: {
      const std::size_t worst = static_cast<std::size_t>(std::max_element(f_.begin(), f_.end()) - f_.begin());
      if (f_[worst] >= f) store(worst, x, f);
      ++generations_;
      return true;
    }
    case Algorithm::bee_colony:
      return observe_bee(x, f);
  }
  return false;
}

void PopulationMirror::start_bee_generation() {
  most_tried_ = 0;
  for (std::size_t i = 1; i < trial_.size(); ++i) {
    if (trial_[i] > trial_[most_tried_]) most_tried_ = i;
  }
  scout_ = trial_[most_tried_] >= limit_;
  phase_ = BeePhase::employed;
  next_ = scout_ && most_tried_ == 0 ? 1 : 0;
  onlookers_done_ = 0;
}

std::size_t PopulationMirror::onlooker_source(std::span<const double> x) {
  const std::size_t n = x_.size();
  std::size_t chosen = n, candidates = 0, nearest = next_, nearest_differ = x.size() + 1;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t j = (next_ + k) % n;
    std::size_t differ = 0;
    for (std::size_t c = 0; c < x.size(); ++c) differ += x[c] != x_[j][c];
    // A fitting source in the same state as the first one (point, pagmo's fitness, trials) is no other
    // choice: either gives the same run.
    if (differ <= 1 &&
        (chosen == n || x_[j] != x_[chosen] || bee_fit_[j] != bee_fit_[chosen] || trial_[j] != trial_[chosen])) {
      if (chosen == n) chosen = j;
      ++candidates;
    }
    if (differ < nearest_differ) {
      nearest = j;
      nearest_differ = differ;
    }
  }
  if (candidates == 1) return chosen;
  ++ambiguities_;
  // Several sources fit (they share all coordinates but one: both on the same bounds): the first in
  // roulette order. None fits (only after an earlier ambiguity went the wrong way): the nearest source.
  return candidates > 1 ? chosen : nearest;
}

bool PopulationMirror::observe_bee(std::span<const double> x, double f) {
  const auto greedy = [&](std::size_t i) {
    if (f < bee_fit_[i]) {
      bee_fit_[i] = f;
      store(i, x, f);
      trial_[i] = 0;
    } else {
      ++trial_[i];
    }
  };
  const std::size_t n = x_.size();
  switch (phase_) {
    case BeePhase::employed: {
      greedy(next_);
      ++next_;
      if (scout_ && next_ == most_tried_) ++next_;
      if (next_ >= n) {
        phase_ = scout_ ? BeePhase::scout : BeePhase::onlookers;
        next_ = 0;
      }
      return false;
    }
    case BeePhase::scout:
      // pagmo: X[mi] random, pop.set_x(mi) (evaluated, stored), trial reset; its local fitness stays.
      store(most_tried_, x, f);
      trial_[most_tried_] = 0;
      phase_ = BeePhase::onlookers;
      return false;
    case BeePhase::onlookers: {
      const std::size_t s = onlooker_source(x);
      greedy(s);
      next_ = (s + 1) % n;
      if (++onlookers_done_ < n) return false;
      ++generations_;
      start_bee_generation();
      return true;
    }
  }
  return false;
}

}  // namespace tb
