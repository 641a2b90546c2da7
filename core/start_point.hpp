#pragma once
// Where a local solver starts: the `start` option shared by every local adapter (NLopt, Ipopt, Ceres).
//
//   start=random  (default) uniform in the box, drawn from the run's seed only (RunContext::seed), so
//                 that repetitions and restarts start at independent points and the same seed gives
//                 the same point on any machine;
//   start=problem the problem's own start point ProblemInfo::x0 (an error naming the problem when it
//                 has none);
//   start=center  the middle of the box, (lower + upper) / 2.
//
// random is the default because a fixed start makes a local solver's result a single number that says
// nothing about how often it succeeds: over seeds, the success rate and the spread are measured.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/problem_model.hpp"

namespace tb {

class OptionBinder;

/// Adds the option key `start` (one of random|problem|center, default whatever `start` holds).
void bind_start_option(OptionBinder& b, std::string& start);

/// The start point of a run under `rule` ("random", "problem" or "center"). `who` names the solver in
/// errors (InputError: unknown rule, or start=problem on a problem without x0, naming the problem).
/// The random point is uniform in [lower, upper) per coordinate from a generator seeded with a stream
/// derived from `seed` alone (tb::Rng, platform-independent).
std::vector<double> start_point(const ProblemInfo& info, const std::string& rule, std::uint64_t seed,
                                const std::string& who);

/// x clamped into the box, in place (adapters call it on every point a library hands them).
void clamp_to_bounds(const ProblemInfo& info, std::span<double> x);

}  // namespace tb
