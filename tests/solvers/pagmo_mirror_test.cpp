// PopulationMirror against pagmo itself: after evolve() of g generations of gwo, bee_colony and ihs,
// the population rebuilt from the fitness calls must equal pagmo's returned population (every x and f,
// bit for bit) and its champion, for g = 1..12 (each g puts a different generation boundary last), on
// problems chosen to reach the mirror's hard cases: a shifted sphere whose optimum is a box corner
// (points clamped onto the bounds, where two bee_colony sources can share coordinates), a staircase
// function with many ties (IHS's first-worst rule, bee_colony's strict greedy step), and rastrigin.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/bee_colony.hpp>
#include <pagmo/algorithms/gwo.hpp>
#include <pagmo/algorithms/ihs.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "solvers/pagmo/population_mirror.hpp"

namespace {

using Objective = std::function<double(const std::vector<double>&)>;

struct ObservedUdp {
  std::size_t dim = 3;
  const Objective* objective = nullptr;
  tb::PopulationMirror** mirror = nullptr;  // the mirror of the running evolve(), if any
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    const double f = (*objective)(x);
    if (*mirror != nullptr) (*mirror)->observe(x, f);
    return {f};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dim, -1.0), pagmo::vector_double(dim, 1.0)};
  }
};

pagmo::algorithm make(const std::string& a, unsigned gen, unsigned seed, unsigned limit) {
  if (a == "gwo") return pagmo::algorithm{pagmo::gwo(gen, seed)};
  if (a == "bee_colony") return pagmo::algorithm{pagmo::bee_colony(gen, limit, seed)};
  return pagmo::algorithm{pagmo::ihs(gen, 0.85, 0.35, 0.99, 1e-5, 1.0, seed)};
}

/// Runs of g = 1..12 generations on 4 seeds; returns how many of the 48 runs reported an ambiguity.
int expect_mirror_equals_pagmo(const std::string& a, const Objective& objective, std::size_t dim, unsigned limit) {
  int ambiguous = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    for (unsigned gen = 1; gen <= 12; ++gen) {
      SCOPED_TRACE(a + " seed " + std::to_string(seed) + " generations " + std::to_string(gen));
      tb::PopulationMirror* active = nullptr;
      pagmo::problem prob{ObservedUdp{dim, &objective, &active}};
      pagmo::population pop{prob, 8u, 100u + seed};
      std::vector<double> f0;
      for (const auto& f : pop.get_f()) f0.push_back(f[0]);
      tb::PopulationMirror mirror(a, pop.get_x(), f0, limit);
      active = &mirror;
      pop = make(a, gen, seed, limit).evolve(pop);
      active = nullptr;
      EXPECT_EQ(mirror.generations(), static_cast<int>(gen));
      EXPECT_EQ(mirror.x().size(), pop.size());
      if (mirror.x().size() != pop.size()) continue;
      if (mirror.ambiguities() > 0) {
        ++ambiguous;
        continue;  // the mirror said it may differ
      }
      for (std::size_t i = 0; i < pop.size(); ++i) {
        EXPECT_EQ(mirror.x()[i], pop.get_x()[i]) << "member " << i;
        EXPECT_EQ(mirror.f()[i], pop.get_f()[i][0]) << "member " << i;
      }
      EXPECT_EQ(mirror.champion_x(), pop.champion_x());
      EXPECT_EQ(mirror.champion_f(), pop.champion_f()[0]);
    }
  }
  return ambiguous;
}

// Optimum at the corner (1, 1, 1) of [-1, 1]^3, outside the box's interior: most trial points are clamped.
const Objective kCornerSphere = [](const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += (v - 2.0) * (v - 2.0);
  return s;
};
// A staircase: values on a grid of 0.25, so many members tie.
const Objective kStairs = [](const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::floor(4.0 * s) / 4.0;
};
const Objective kRastrigin = [](const std::vector<double>& x) {
  double s = 10.0 * static_cast<double>(x.size());
  for (double v : x) s += 25.0 * v * v - 10.0 * std::cos(2.0 * M_PI * 5.0 * v);
  return s;
};

TEST(PagmoMirror, GwoPopulationEqualsPagmos) {
  EXPECT_EQ(expect_mirror_equals_pagmo("gwo", kCornerSphere, 3, 20), 0);
  EXPECT_EQ(expect_mirror_equals_pagmo("gwo", kStairs, 3, 20), 0);
  EXPECT_EQ(expect_mirror_equals_pagmo("gwo", kRastrigin, 5, 20), 0);
}

TEST(PagmoMirror, IhsPopulationEqualsPagmos) {
  EXPECT_EQ(expect_mirror_equals_pagmo("ihs", kCornerSphere, 3, 20), 0);
  EXPECT_EQ(expect_mirror_equals_pagmo("ihs", kStairs, 3, 20), 0);
  EXPECT_EQ(expect_mirror_equals_pagmo("ihs", kRastrigin, 5, 20), 0);
}

TEST(PagmoMirror, BeeColonyPopulationEqualsPagmosUnlessItReportsAnAmbiguity) {
  // limit 1 and 2: a scout nearly every generation (the skipped employed bee, the stale fitness);
  // 20: pagmo's default, no scout within 12 generations. On the interior optima no two sources share a
  // coordinate, so the mirror is exact; at the corner optimum it must be exact whenever it reports no
  // ambiguity (checked inside), and the share of ambiguous runs is printed.
  for (unsigned limit : {1u, 2u, 20u}) {
    SCOPED_TRACE("limit " + std::to_string(limit));
    EXPECT_EQ(expect_mirror_equals_pagmo("bee_colony", kStairs, 3, limit), 0);
    EXPECT_EQ(expect_mirror_equals_pagmo("bee_colony", kRastrigin, 5, limit), 0);
    const int corner = expect_mirror_equals_pagmo("bee_colony", kCornerSphere, 3, limit);
    std::printf("bee_colony, limit %u, corner optimum: %d of 48 runs with an ambiguous onlooker\n", limit, corner);
  }
}

TEST(PagmoMirror, OtherAlgorithmsAreRefused) {
  EXPECT_TRUE(tb::PopulationMirror::mirrors("gwo"));
  EXPECT_FALSE(tb::PopulationMirror::mirrors("de"));
  EXPECT_THROW(tb::PopulationMirror("de", {{0.0}}, {0.0}), std::logic_error);
}

}  // namespace
