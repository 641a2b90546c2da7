#pragma once
// Plant variations for robustness studies (docs/stage2.md, section "Robustness"): the real rig differs
// from the one the controller was tuned on (heavier load, softer oil, more friction, lower supply,
// weaker valve). A variation scales five plant parameters; the controller keeps its nominal model.
//
// Named sets (fixed, documented; each point is five factors for M, beta, Fc, ps and Kv1 = Kv2):
//   held-out   nominal (all 1), then each factor alone at 0.7 and 1.3 (10 points, in the order M, beta,
//              Fc, ps, Kv; 0.7 first), then a Latin-hypercube sample of 20 joint variations on
//              [0.7, 1.3]^5 from seed kHeldOutSeed: 31 plants. `tunebench robustness` scores on it, and
//              a robust stage-2 problem (objective=mean|worst) reports its answer on it.
//   tuning     a Latin-hypercube sample of n joint variations on [0.7, 1.3]^5 from a seed
//              (objective=mean|worst tunes on it; defaults n = 8, seed 1). Its points are drawn
//              independently of the held-out set's, so the two are disjoint (checked when the problem
//              is built).

#include <cstdint>
#include <string>
#include <vector>

#include "problems/servo/plant_params.hpp"

namespace tb::stage2 {

/// Factors applied to the nominal plant's parameters (1 = nominal).
struct PlantVariation {
  std::string label;  ///< e.g. "nominal", "M x0.7", "lhs 3"
  double M = 1.0, beta = 1.0, Fc = 1.0, ps = 1.0, Kv = 1.0;
  bool operator==(const PlantVariation& o) const {
    return M == o.M && beta == o.beta && Fc == o.Fc && ps == o.ps && Kv == o.Kv;
  }
};

/// Lower and upper factor of every variation set.
inline constexpr double kFactorLow = 0.7, kFactorHigh = 1.3;
/// Seed of the held-out set's Latin-hypercube part.
inline constexpr std::uint64_t kHeldOutSeed = 20261219;
/// Joint variations in the held-out set.
inline constexpr int kHeldOutJoint = 20;

/// The nominal plant with v's factors applied (M, beta, Fc, ps, Kv1 and Kv2 scaled).
servo::PlantParams vary(const servo::PlantParams& nominal, const PlantVariation& v);

/// Each of the five factors alone at `low` and at `high` (10 variations, factor by factor, low first).
std::vector<PlantVariation> one_at_a_time(double low = kFactorLow, double high = kFactorHigh);

/// A Latin-hypercube sample of n points on [low, high]^5: for every factor, point i lies in stratum
/// pi(i) of n equal strata (pi a uniform random permutation, Fisher-Yates with tb::Rng::below), at a
/// uniform position inside it; factors drawn in the order M, beta, Fc, ps, Kv. Labels "lhs 1".."lhs n".
/// The order of the draws from one tb::Rng(seed), factor by factor: the shuffle of the strata 0..n-1
/// (i = n-1 down to 1, swap i with below(i + 1)), then the positions of points 0..n-1 in turn,
/// low + (high - low) / n (pi(i) + uniform01()) (tests/stage2/lhs_reference.py draws them independently).
std::vector<PlantVariation> latin_hypercube(int n, std::uint64_t seed, double low = kFactorLow,
                                            double high = kFactorHigh);

/// The held-out set: nominal, one_at_a_time(), latin_hypercube(kHeldOutJoint, kHeldOutSeed).
const std::vector<PlantVariation>& held_out_variations();

/// The tuning set of a robust objective.
std::vector<PlantVariation> tuning_variations(int n, std::uint64_t seed);

}  // namespace tb::stage2
