// The SIMD pack's max, min and clamp (problems/servo/scalar_simd.hpp: "max/min are written as selects
// with std::max/std::min's NaN behaviour (max(a, b) = a unless a < b), not as the maxpd instruction"),
// lane by lane against std::max, std::min and std::clamp on the same doubles, bit for bit: NaN in
// either operand, signed zeros in either order, ties, infinities. std::max(a, b) returns a unless
// a < b, std::min(a, b) returns a unless b < a, std::clamp(v, lo, hi) returns v unless v < lo or
// hi < v; so on NaN and on +0/-0 the first operand comes back.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "problems/servo/scalar_simd.hpp"

namespace {

using tb::servo::kPackWidth;
using tb::servo::Pack;
using Traits = tb::servo::ScalarTraits<Pack>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

Pack pack_of(const std::vector<double>& v, std::size_t first) {
  alignas(64) double lanes[kPackWidth];
  for (int i = 0; i < kPackWidth; ++i) lanes[i] = v[std::min(first + static_cast<std::size_t>(i), v.size() - 1)];
  return Pack::load_unaligned(lanes);
}

// Operand pairs: NaN first or second (and a negative NaN payload), signed zeros both ways, ties,
// infinities against NaN, ordinary values both ways.
const std::vector<std::pair<double, double>> kPairs = {
    {kNaN, 1.0},   {1.0, kNaN},    {-kNaN, -2.0},  {-2.0, -kNaN}, {kNaN, -kNaN}, {0.0, -0.0},
    {-0.0, 0.0},   {-0.0, -0.0},   {2.5, 2.5},     {1.0, 3.0},    {3.0, 1.0},    {-kInf, kNaN},
    {kNaN, kInf},  {kInf, -kInf},  {-1.0, -0.0},   {0.0, 1e-300}, {-1e-300, -0.0},
};

TEST(PackMaxMin, LaneByLaneLikeStdMaxAndStdMinOnNaNAndSignedZeros) {
  std::vector<double> a, b;
  for (const auto& [x, y] : kPairs) {
    a.push_back(x);
    b.push_back(y);
  }
  for (std::size_t first = 0; first < a.size(); first += kPackWidth) {
    const Pack pa = pack_of(a, first), pb = pack_of(b, first);
    const Pack mx = Traits::max(pa, pb), mn = Traits::min(pa, pb);
    for (int i = 0; i < kPackWidth; ++i) {
      const double x = pa.get(static_cast<std::size_t>(i)), y = pb.get(static_cast<std::size_t>(i));
      SCOPED_TRACE(testing::Message() << "lane " << i << ": a = " << x << ", b = " << y);
      EXPECT_EQ(bits(Traits::lane(mx, i)), bits(std::max(x, y))) << "max gave " << Traits::lane(mx, i);
      EXPECT_EQ(bits(Traits::lane(mn, i)), bits(std::min(x, y))) << "min gave " << Traits::lane(mn, i);
    }
  }
  // The rule spelled out on the cases that tell a select from maxpd/minpd (which return the second operand).
  const Pack nan_first = pack_of({kNaN}, 0), one = pack_of({1.0}, 0);
  EXPECT_TRUE(std::isnan(Traits::lane(Traits::max(nan_first, one), 0)));
  EXPECT_EQ(Traits::lane(Traits::max(one, nan_first), 0), 1.0);
  EXPECT_TRUE(std::isnan(Traits::lane(Traits::min(nan_first, one), 0)));
  EXPECT_EQ(Traits::lane(Traits::min(one, nan_first), 0), 1.0);
  const Pack pz = pack_of({0.0}, 0), nz = pack_of({-0.0}, 0);
  EXPECT_FALSE(std::signbit(Traits::lane(Traits::max(pz, nz), 0)));  // ties: the first operand
  EXPECT_TRUE(std::signbit(Traits::lane(Traits::max(nz, pz), 0)));
  EXPECT_FALSE(std::signbit(Traits::lane(Traits::min(pz, nz), 0)));
  EXPECT_TRUE(std::signbit(Traits::lane(Traits::min(nz, pz), 0)));
}

TEST(PackMaxMin, ClampLaneByLaneLikeStdClampOnNaNSignedZerosAndTheBounds) {
  struct Bounds {
    double lo, hi;
  };
  const Bounds bounds[] = {{-10.0, 10.0}, {0.0, 1.0}, {-0.0, 1.0}, {-1.0, 0.0}, {-1.0, -0.0}, {-0.0, 0.0}};
  const std::vector<double> xs = {kNaN, -kNaN, 0.0, -0.0, -10.0, 10.0, -11.0, 11.0, 3.0, -kInf, kInf, 1.0, -1.0};
  for (const Bounds& bd : bounds) {
    for (std::size_t first = 0; first < xs.size(); first += kPackWidth) {
      const Pack px = pack_of(xs, first);
      const Pack c = tb::servo::clamp(px, bd.lo, bd.hi);
      for (int i = 0; i < kPackWidth; ++i) {
        const double x = px.get(static_cast<std::size_t>(i));
        SCOPED_TRACE(testing::Message() << "clamp(" << x << ", " << bd.lo << ", " << bd.hi << ") lane " << i);
        const double expected = std::clamp(x, bd.lo, bd.hi);
        EXPECT_EQ(bits(Traits::lane(c, i)), bits(expected)) << "gave " << Traits::lane(c, i);
      }
    }
  }
}

}  // namespace
