// The held-out set's 20 Latin-hypercube plants (problems/stage2/plant_variations.hpp) pinned to values
// computed independently of plant_variations.cpp:
//   - kHeldOutLhs: written by tests/stage2/lhs_reference.py, a Python implementation of the documented
//     algorithm with its own std::mt19937_64 (checked against the C++ standard's 10000th-output value)
//     and tb::Rng's documented draws (`python3 tests/stage2/lhs_reference.py 20 20261219` reprints them);
//   - reference_lhs() below: the same documented algorithm written out here on tb::Rng (the stream,
//     not the sampler under test).
// All 20 x 5 factors are compared exactly, and the stratification is checked: each factor's 20 values
// lie one in each twentieth of [0.7, 1.3], at a jittered (not a common) position inside it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "core/seeding.hpp"
#include "problems/stage2/plant_variations.hpp"

namespace {

using tb::stage2::PlantVariation;
using Factors = std::array<double, 5>;  // M, beta, Fc, ps, Kv

// lhs_reference.py 20 20261219: lhs 1 .. lhs 20, factors M, beta, Fc, ps, Kv.
const Factors kHeldOutLhs[20] = {
    {0x1.15818fdb65b2cp+0, 0x1.a520b7ae8757ep-1, 0x1.b553415474e74p-1, 0x1.448143ea06ea4p+0, 0x1.fdd061b250baap-1},  // 1.084008, 0.822515, 0.854151, 1.267597, 0.995730
    {0x1.2919b9c4cd4b8p+0, 0x1.335adfbbb0d96p+0, 0x1.706f0e5a1d134p-1, 0x1.b52cb6ce2ba5fp-1, 0x1.7cc67fa964a88p-1},  // 1.160549, 1.200605, 0.719597, 0.853857, 0.743702
    {0x1.b23a168abb937p-1, 0x1.2715ff19f8eeep+0, 0x1.3ef987b5d85bep+0, 0x1.1dd8f521fc9f9p+0, 0x1.1e5edc3d20558p+0},  // 0.848099, 1.152679, 1.245995, 1.116592, 1.118635
    {0x1.fb27dd2dcbe10p-1, 0x1.03e61d72eea9ap+0, 0x1.305d10d0e6cb9p+0, 0x1.f5f97384935bbp-1, 0x1.02f175ba1f86fp+0},  // 0.990539, 1.015230, 1.188920, 0.980419, 1.011497
    {0x1.366603bc9cbf9p+0, 0x1.0e9f94b661d71p+0, 0x1.96b5fe6b370ccp-1, 0x1.38dce9f4da776p+0, 0x1.0e171095c3e9ep+0},  // 1.212494, 1.057123, 0.794357, 1.222121, 1.055039
    {0x1.1f53d35561e11p+0, 0x1.3c4035afdf1f0p+0, 0x1.7b3254eb91d37p-1, 0x1.27ae612994ba4p+0, 0x1.28cf4407d0b6cp+0},  // 1.122373, 1.235355, 0.740618, 1.155005, 1.159413
    {0x1.48578761534b3p+0, 0x1.e184b9807577cp-1, 0x1.e1566119ac419p-1, 0x1.cf947caf73df7p-1, 0x1.4726d26c7548ap+0},  // 1.282586, 0.940466, 0.940112, 0.905430, 1.277936
    {0x1.b7b957e08bc5ap-1, 0x1.7820e7bc72252p-1, 0x1.ad025744f6322p-1, 0x1.af35fb0eaa808p-1, 0x1.6f5dff10551acp-1},  // 0.858836, 0.734626, 0.837908, 0.842209, 0.717514
    {0x1.1d08a3749d4c0p+0, 0x1.261005a224ec4p+0, 0x1.d3d4936d1e136p-1, 0x1.d95f66fc882e9p-1, 0x1.3543f79045facp+0},  // 1.113413, 1.148682, 0.913731, 0.924556, 1.208068
    {0x1.0d9653769b28bp+0, 0x1.3fa95de372898p+0, 0x1.0f2fc3fe87194p+0, 0x1.0cdb4da3e58cbp+0, 0x1.be1d9d2ed2431p-1},  // 1.053075, 1.248678, 1.059323, 1.050221, 0.871320
    {0x1.7c95b091ef5d2p-1, 0x1.667e363226058p-1, 0x1.3c120a04438c9p+0, 0x1.0657650cb3204p+0, 0x1.3a4efeeb96a30p+0},  // 0.743330, 0.700182, 1.234650, 1.024771, 1.227768
    {0x1.699faab4b55c9p-1, 0x1.1cf3e568a8732p+0, 0x1.f7588f58cd642p-1, 0x1.1f1bf9444979ep+0, 0x1.da8d87b5331e9p-1},  // 0.706296, 1.113097, 0.983098, 1.121521, 0.926861
    {0x1.935bf220e689ap-1, 0x1.d8066316a1235p-1, 0x1.274fc8c69805ep+0, 0x1.3269358d6439ep+0, 0x1.f04dbe8d29abap-1},  // 0.787811, 0.921924, 1.153561, 1.196918, 0.969343
    {0x1.4426fd652148cp+0, 0x1.8ca27f138d126p-1, 0x1.20e87c038bfefp+0, 0x1.7ccf819df7518p-1, 0x1.2637165950940p+0},  // 1.266220, 0.774677, 1.128547, 0.743771, 1.149278
    {0x1.d0c4bac714a3cp-1, 0x1.cd42a9a7e1a5ap-1, 0x1.07795e453e783p+0, 0x1.10956ba703db8p+0, 0x1.b2265a91b19aep-1},  // 0.907751, 0.900899, 1.029196, 1.064780, 0.847949
    {0x1.e29fe9c54d6c0p-1, 0x1.fee268acf0d40p-1, 0x1.174359c6c7c89p+0, 0x1.88faf3f24d19ep-1, 0x1.9cbd94e77c4fep-1},  // 0.942626, 0.997821, 1.090871, 0.767540, 0.806134
    {0x1.d47d244efab71p-1, 0x1.ba43ab674b517p-1, 0x1.90f920ee9139bp-1, 0x1.9f43a5e650df0p-1, 0x1.ce897d86819ccp-1},  // 0.915017, 0.863798, 0.783151, 0.811063, 0.903393
    {0x1.04ac1d8e4c7f6p+0, 0x1.14b71b7068b06p+0, 0x1.c4cc6730d47dcp-1, 0x1.69ca32795b32bp-1, 0x1.121537fe7826ap+0},  // 1.018251, 1.080919, 0.884372, 0.706621, 1.070636
    {0x1.956fbdeea7f4cp-1, 0x1.4b0e42fbcfe9bp+0, 0x1.477c8ebe34fc4p+0, 0x1.e6e669df14b24p-1, 0x1.90e4a2f4de597p-1},  // 0.791868, 1.293186, 1.279244, 0.950977, 0.782994
    {0x1.353bd354854fcp+0, 0x1.9d95fab63ffeep-1, 0x1.1352a425195eap+0, 0x1.459878904ad52p+0, 0x1.438acbf91a8b8p+0},  // 1.207944, 0.807785, 1.075480, 1.271858, 1.263837
};

Factors factors_of(const PlantVariation& v) { return {v.M, v.beta, v.Fc, v.ps, v.Kv}; }

// The documented algorithm: for each factor in the order M, beta, Fc, ps, Kv, a Fisher-Yates shuffle of
// the strata 0..n-1 (i from n-1 down to 1, swapped with rng.below(i + 1)), then point i at
// low + width * (stratum_i + rng.uniform01()), width = (high - low) / n.
std::vector<Factors> reference_lhs(int n, std::uint64_t seed, double low, double high) {
  std::vector<Factors> out(static_cast<std::size_t>(n));
  tb::Rng rng(seed);
  const double width = (high - low) / n;
  for (std::size_t f = 0; f < 5; ++f) {
    std::vector<std::size_t> perm(static_cast<std::size_t>(n));
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    for (std::size_t i = perm.size() - 1; i > 0; --i) std::swap(perm[i], perm[rng.below(i + 1)]);
    for (std::size_t i = 0; i < out.size(); ++i) out[i][f] = low + width * (static_cast<double>(perm[i]) + rng.uniform01());
  }
  return out;
}

TEST(HeldOutLatinHypercube, TwentyJointPlantsAreTheDocumentedDrawsFromTheHeldOutSeed) {
  const auto& h = tb::stage2::held_out_variations();
  ASSERT_EQ(h.size(), 31u);
  const std::vector<Factors> mine = reference_lhs(20, tb::stage2::kHeldOutSeed, 0.7, 1.3);
  for (std::size_t i = 0; i < 20; ++i) {
    const PlantVariation& v = h[11 + i];
    EXPECT_EQ(v.label, "lhs " + std::to_string(i + 1));
    const Factors got = factors_of(v);
    for (std::size_t f = 0; f < 5; ++f) {
      EXPECT_EQ(got[f], kHeldOutLhs[i][f]) << "lhs " << i + 1 << " factor " << f << " (Python reference)";
      EXPECT_EQ(got[f], mine[i][f]) << "lhs " << i + 1 << " factor " << f << " (reference on tb::Rng)";
    }
  }
}

TEST(HeldOutLatinHypercube, EachFactorHasOneValueInEveryTwentiethOfTheRangeAtAJitteredPosition) {
  const auto& h = tb::stage2::held_out_variations();
  ASSERT_EQ(h.size(), 31u);
  const double width = 0.6 / 20;
  for (std::size_t f = 0; f < 5; ++f) {
    std::vector<int> count(20, 0);
    std::vector<double> offsets;
    for (std::size_t i = 11; i < 31; ++i) {
      const double x = factors_of(h[i])[f];
      ASSERT_GE(x, 0.7);
      ASSERT_LT(x, 1.3);
      const double u = (x - 0.7) / width;  // stratum index + position inside it
      const int s = std::min(19, static_cast<int>(std::floor(u)));
      ++count[static_cast<std::size_t>(s)];
      offsets.push_back(u - s);
    }
    for (int s = 0; s < 20; ++s) EXPECT_EQ(count[static_cast<std::size_t>(s)], 1) << "factor " << f << " stratum " << s;
    // Uniform positions inside the strata: 20 different offsets, not one common point such as the centre.
    std::sort(offsets.begin(), offsets.end());
    EXPECT_EQ(std::adjacent_find(offsets.begin(), offsets.end(),
                                 [](double a, double b) { return std::abs(a - b) < 1e-9; }),
              offsets.end())
        << "factor " << f << ": two points at the same position inside their strata";
    EXPECT_GT(offsets.back() - offsets.front(), 0.5) << "factor " << f;
  }
}

}  // namespace
