#include "core/start_point.hpp"

#include <algorithm>

#include "core/options.hpp"
#include "core/seeding.hpp"

namespace tb {

void bind_start_option(OptionBinder& b, std::string& start) {
  b.add_choice("start", start, {"random", "problem", "center"},
               "start point: random (uniform in the box, from the run seed), problem (the problem's own x0), "
               "center (middle of the box)");
}

std::vector<double> start_point(const ProblemInfo& info, const std::string& rule, std::uint64_t seed,
                                const std::string& who) {
  const std::size_t n = info.dim();
  std::vector<double> x(n);
  if (rule == "random") {
    // A stream of its own, so that a solver that also draws from the run seed (an NLopt stochastic
    // algorithm seeded with it) does not reuse the same numbers.
    Rng rng(splitmix64(seed ^ fnv1a64("start_point")));
    for (std::size_t i = 0; i < n; ++i) x[i] = rng.uniform(info.lower[i], info.upper[i]);
  } else if (rule == "center") {
    for (std::size_t i = 0; i < n; ++i) x[i] = 0.5 * (info.lower[i] + info.upper[i]);
  } else if (rule == "problem") {
    if (info.x0.empty()) {
      throw InputError(who + ": start=problem, but problem '" + info.name +
                       "' has no start point of its own; use start=random or start=center");
    }
    x = info.x0;
  } else {
    throw InputError(who + ": start '" + rule + "' is not allowed; allowed: random, problem, center");
  }
  clamp_to_bounds(info, x);
  return x;
}

void clamp_to_bounds(const ProblemInfo& info, std::span<double> x) {
  for (std::size_t i = 0; i < x.size() && i < info.dim(); ++i) x[i] = std::clamp(x[i], info.lower[i], info.upper[i]);
}

}  // namespace tb
