#!/usr/bin/env python3
"""The held-out set's Latin-hypercube part from the documented algorithm (problems/stage2/plant_variations.hpp),
with an independent std::mt19937_64 (the C++ standard's parameters, [rand.predef]: the 10000th output of a
default-constructed engine is 9981545732273789042) and tb::Rng's documented draws (core/seeding.hpp/.cpp):
  uniform01 = (next >> 11) * 2^-53;  below(n): rejection below UINT64_MAX - UINT64_MAX % n, then r % n.
Per factor (M, beta, Fc, ps, Kv): a Fisher-Yates shuffle of the strata 0..n-1 (i = n-1 down to 1, swap i with
below(i + 1)), then for point i = 0..n-1: low + width * (stratum[i] + uniform01()), width = (high - low) / n.
Prints the factors as C++ hex-float literals."""
import sys

MASK = (1 << 64) - 1

class MT19937_64:
    n, m = 312, 156
    def __init__(self, seed):
        self.mt = [0] * self.n
        self.mt[0] = seed & MASK
        for i in range(1, self.n):
            self.mt[i] = (6364136223846793005 * (self.mt[i - 1] ^ (self.mt[i - 1] >> 62)) + i) & MASK
        self.idx = self.n
    def twist(self):
        upper, lower = 0xFFFFFFFF80000000, 0x7FFFFFFF
        for i in range(self.n):
            x = (self.mt[i] & upper) | (self.mt[(i + 1) % self.n] & lower)
            xa = x >> 1
            if x & 1: xa ^= 0xB5026F5AA96619E9
            self.mt[i] = self.mt[(i + self.m) % self.n] ^ xa
        self.idx = 0
    def __call__(self):
        if self.idx >= self.n: self.twist()
        y = self.mt[self.idx]; self.idx += 1
        y ^= (y >> 29) & 0x5555555555555555
        y ^= (y << 17) & 0x71D67FFFEDA60000
        y ^= (y << 37) & 0xFFF7EEE000000000
        y ^= y >> 43
        return y & MASK

def check_engine():
    e = MT19937_64(5489)
    for _ in range(9999): e()
    assert e() == 9981545732273789042, "mt19937_64 does not match the standard's check value"

def lhs(n, seed, low=0.7, high=1.3):
    e = MT19937_64(seed)
    def uniform01(): return (e() >> 11) * 2.0 ** -53
    def below(k):
        limit = MASK - MASK % k
        while True:
            r = e()
            if r < limit: return r % k
    width = (high - low) / n
    pts = [[0.0] * 5 for _ in range(n)]
    for f in range(5):
        strata = list(range(n))
        for i in range(n - 1, 0, -1):
            j = below(i + 1)
            strata[i], strata[j] = strata[j], strata[i]
        for i in range(n):
            pts[i][f] = low + width * (strata[i] + uniform01())
    return pts

if __name__ == "__main__":
    check_engine()
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 20261219
    for p in lhs(n, seed):
        print("    {" + ", ".join(x.hex() for x in p) + "},  // " + ", ".join(f"{x:.6f}" for x in p))
