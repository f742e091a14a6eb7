// Sobol' sequence: the first points against values worked out by hand from the
// definition, the direction-number table against the definition of a primitive
// polynomial, the (0, m, 2)-net and 1-D stratification properties, integration
// accuracy, determinism and argument checks.
#include "ambsynth/engine/sobol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

namespace ambsynth {
namespace {

using internal::SobolDirections;
using internal::SobolIntegers;
using internal::SobolParameters;
using internal::SobolShift;

// True when x^s + a_1 x^(s-1) + ... + a_(s-1) x + 1 over GF(2) is primitive:
// x has multiplicative order 2^s - 1 modulo it (the definition; an order that
// high is possible only for an irreducible polynomial).
bool IsPrimitive(int s, std::uint32_t a) {
  const std::uint32_t poly = (1u << s) | (a << 1) | 1u;
  const std::uint32_t period = (1u << s) - 1u;
  std::uint32_t r = 1;  // x^0
  for (std::uint32_t k = 1; k <= period; ++k) {
    r <<= 1;  // times x
    if (r & (1u << s)) r ^= poly;
    if (r == 1u) return k == period;
  }
  return false;
}

TEST(Sobol, DirectionTableIsJoeKuosPolynomialsWithValidInitialNumbers) {
  // Joe & Kuo number the dimensions 2, 3, ... by the primitive polynomials in
  // order of degree, then of a. Enumerating them from the definition gives the
  // (s, a) that new-joe-kuo-6.21201 lists for d = 2..21.
  std::vector<std::pair<int, std::uint32_t>> primitive;
  for (int s = 1; s <= 7 && primitive.size() < 20; ++s)
    for (std::uint32_t a = 0; a < (1u << (s - 1)) && primitive.size() < 20; ++a)
      if (IsPrimitive(s, a)) primitive.emplace_back(s, a);
  ASSERT_EQ(primitive.size(), 20u);
  for (int d = 2; d <= 21; ++d) {
    const auto p = SobolParameters(d);
    EXPECT_EQ(p.degree, primitive[d - 2].first) << "dimension " << d;
    EXPECT_EQ(p.a, primitive[d - 2].second) << "dimension " << d;
    ASSERT_EQ(p.m.size(), static_cast<std::size_t>(p.degree)) << "dimension " << d;
    // Sobol's conditions on the free initial numbers: m_i odd, m_i < 2^i.
    for (std::size_t i = 0; i < p.m.size(); ++i) {
      EXPECT_EQ(p.m[i] % 2, 1u) << "dimension " << d << " m_" << i + 1;
      EXPECT_LT(p.m[i], 1u << (i + 1)) << "dimension " << d << " m_" << i + 1;
    }
  }
  EXPECT_EQ(SobolParameters(1).degree, 0);  // van der Corput
  // Every direction number v_k = m_k 2^(32-k) with m_k odd: bit 32-k is set and
  // nothing below it, in every dimension (also those from the recurrence).
  for (int d = 1; d <= 21; ++d) {
    const auto v = SobolDirections(d);
    ASSERT_EQ(v.size(), 32u);
    for (int k = 1; k <= 32; ++k) {
      const std::uint32_t low = std::uint32_t{1} << (32 - k);
      EXPECT_EQ(v[k - 1] & (2 * low - 1), low) << "dimension " << d << " v_" << k;
    }
  }
}

TEST(Sobol, RecurrenceGivesHandComputedDirectionNumbers) {
  // Dimension 4 of the table: s = 3, a = 1 (x^3 + x + 1), m = 1, 3, 1. The
  // recurrence m_k = 2 a_1 m_(k-1) ^ 4 a_2 m_(k-2) ^ 8 m_(k-3) ^ m_(k-3) with
  // a_1 = 0, a_2 = 1 gives, by hand, m_4 = 4*3 ^ 8*1 ^ 1 = 12 ^ 8 ^ 1 = 5 and
  // m_5 = 4*1 ^ 8*3 ^ 3 = 4 ^ 24 ^ 3 = 31.
  const auto v4 = SobolDirections(4);
  EXPECT_EQ(v4[0], 1u << 31);
  EXPECT_EQ(v4[1], 3u << 30);
  EXPECT_EQ(v4[2], 1u << 29);
  EXPECT_EQ(v4[3], 5u << 28);
  EXPECT_EQ(v4[4], 31u << 27);
  // Dimension 2: s = 1, a = 0 (x + 1): m_k = 2 m_(k-1) ^ m_(k-1), so m = 1, 3,
  // 5, 15, 17 (by hand: 2*3 ^ 3 = 5, 2*5 ^ 5 = 15, 2*15 ^ 15 = 17).
  const auto v2 = SobolDirections(2);
  EXPECT_EQ(v2[2], 5u << 29);
  EXPECT_EQ(v2[3], 15u << 28);
  EXPECT_EQ(v2[4], 17u << 27);
}

TEST(Sobol, FirstPointsOfThePlainSequence) {
  // Worked by hand from the definition (Bratley & Fox 1988, Gray-code order):
  // x_0 = 0 and x_i = x_(i-1) ^ v_c, c = position of the lowest zero bit of
  // i - 1. Dimension 1: v = 1/2, 1/4, 1/8. Dimension 2 (m = 1, 3, 5 above):
  // v = 1/2, 3/4, 5/8. Dimension 3 (s = 2, a = 1, m = 1, 3; m_3 = 2*3 ^ 4*1 ^ 1
  // = 3): v = 1/2, 3/4, 3/8. Then, e.g. in dimension 2, x_1 = 1/2,
  // x_2 = 1/2 ^ 3/4 = 1/4, x_3 = 1/4 ^ 1/2 = 3/4, x_4 = 3/4 ^ 5/8 = 3/8, ...
  // Dimension 1 is the base-2 van der Corput sequence in Gray-code order.
  // seed 0 starts after the origin, at x_1.
  const auto p = SobolPoints(7, 3, 0);
  const std::vector<double> d1 = {0.5, 0.75, 0.25, 0.375, 0.875, 0.625, 0.125};
  const std::vector<double> d2 = {0.5, 0.25, 0.75, 0.375, 0.875, 0.125, 0.625};
  const std::vector<double> d3 = {0.5, 0.25, 0.75, 0.625, 0.125, 0.875, 0.375};
  ASSERT_EQ(p.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) {
    ASSERT_EQ(p[i].size(), 3u);
    EXPECT_EQ(p[i][0], d1[i]) << "point " << i + 1;  // exact: k / 2^32
    EXPECT_EQ(p[i][1], d2[i]) << "point " << i + 1;
    EXPECT_EQ(p[i][2], d3[i]) << "point " << i + 1;
  }
  // The origin is index 0 of the integer sequence.
  const auto origin = SobolIntegers(0, 1, 21, {});
  EXPECT_EQ(origin[0], std::vector<std::uint32_t>(21, 0u));
}

TEST(Sobol, GrayCodeRestartMatchesTheRunningSequence) {
  // Starting at index 37 computes x_37 from its Gray code directly; it and the
  // following points must equal the sequence run from the origin.
  const auto all = SobolIntegers(0, 300, 21, {});
  const auto tail = SobolIntegers(37, 263, 21, {});
  ASSERT_EQ(tail.size(), 263u);
  for (std::size_t i = 0; i < tail.size(); ++i) EXPECT_EQ(tail[i], all[37 + i]) << i;
  // The public points are indices 1..n (seed 0), scaled by 2^-32.
  const auto pub = SobolPoints(50, 21, 0);
  for (std::size_t i = 0; i < 50; ++i)
    for (std::size_t j = 0; j < 21; ++j) EXPECT_EQ(pub[i][j], all[i + 1][j] / 4294967296.0);
}

// Number of the first 2^m points (index 0 included) in each dyadic box
// [a/2^k, (a+1)/2^k) x [b/2^(m-k), (b+1)/2^(m-k)); every one must be 1.
void ExpectNet(const std::vector<std::vector<std::uint32_t>>& pts, int m, int d1, int d2) {
  ASSERT_EQ(pts.size(), std::size_t{1} << m);
  for (int k = 0; k <= m; ++k) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> boxes;
    for (const auto& x : pts) {
      const std::uint32_t a = k == 0 ? 0u : x[d1] >> (32 - k);
      const std::uint32_t b = k == m ? 0u : x[d2] >> (32 - (m - k));
      boxes.emplace(a, b);
    }
    EXPECT_EQ(boxes.size(), pts.size()) << "m " << m << " k " << k;  // 2^m boxes, one point each
  }
}

TEST(Sobol, FirstTwoDimensionsFormA0m2Net) {
  // Sobol's dimensions 1-2 are a (0, m, 2)-net for the first 2^m points
  // counting the origin (index 0); the unshifted check therefore uses the
  // internal sequence from index 0. A digital shift maps dyadic boxes onto
  // dyadic boxes, so the seeded public points (which start at index 0) keep it.
  for (int m = 4; m <= 8; ++m) {
    ExpectNet(SobolIntegers(0, 1 << m, 2, {}), m, 0, 1);
    ExpectNet(SobolIntegers(0, 1 << m, 2, SobolShift(2, 42)), m, 0, 1);
    std::vector<std::vector<std::uint32_t>> seeded;
    for (const auto& x : SobolPoints(1 << m, 2, 42))
      seeded.push_back({static_cast<std::uint32_t>(x[0] * 4294967296.0),
                        static_cast<std::uint32_t>(x[1] * 4294967296.0)});
    ExpectNet(seeded, m, 0, 1);
  }
}

// Every coordinate of every point in its own [j/2^m, (j+1)/2^m).
void ExpectStratified(const std::vector<std::vector<double>>& pts, int m, int dims) {
  ASSERT_EQ(pts.size(), std::size_t{1} << m);
  for (int j = 0; j < dims; ++j) {
    std::set<long> cells;
    for (const auto& x : pts) {
      ASSERT_GE(x[j], 0.0);
      ASSERT_LT(x[j], 1.0);
      cells.insert(static_cast<long>(std::floor(std::ldexp(x[j], m))));
    }
    EXPECT_EQ(cells.size(), pts.size()) << "m " << m << " dimension " << j + 1;
  }
}

TEST(Sobol, EveryDimensionIsStratifiedWithAndWithoutTheShift) {
  for (int m = 1; m <= 11; ++m) {
    // Unshifted: index 0 included (internal sequence).
    std::vector<std::vector<double>> plain;
    for (const auto& x : SobolIntegers(0, 1 << m, 21, {})) {
      std::vector<double> y;
      for (auto v : x) y.push_back(v / 4294967296.0);
      plain.push_back(y);
    }
    ExpectStratified(plain, m, 21);
    // Shifted: the public points as they are.
    for (std::uint64_t seed : {1u, 7u, 123456789u})
      ExpectStratified(SobolPoints(1 << m, 21, seed), m, 21);
  }
  // Why the net tests include index 0: seed 0 drops the origin, and index 2^m
  // (coordinate 1 = 1.5 / 2^m) takes the place of 0 / 2^m, so [0, 1/2^m) is
  // empty in dimension 1.
  const auto dropped = SobolPoints(16, 1, 0);
  double lowest = 1.0;
  for (const auto& x : dropped) lowest = std::min(lowest, x[0]);
  EXPECT_EQ(lowest, 1.0 / 16);
}

TEST(Sobol, IntegratesFarBetterThanPseudoRandomPoints) {
  // Integrals over [0,1)^10: sum_i x_i (exactly 5) and prod_i (1 + (x_i - 0.5))
  // (exactly 1, each factor integrates to 1). Plain Monte Carlo with 1024
  // points has standard errors sqrt(10/12/1024) = 0.0285 and
  // sqrt(((13/12)^10 - 1)/1024) = 0.0347 (E[(x + 1/2)^2] = 13/12).
  const int n = 1024, dims = 10;
  const double mc_se_sum = 0.0285, mc_se_prod = 0.0347;
  auto estimate = [&](const std::vector<std::vector<double>>& pts) {
    double sum = 0, prod = 0;
    for (const auto& x : pts) {
      double s = 0, p = 1;
      for (double v : x) {
        s += v;
        p *= 1 + (v - 0.5);
      }
      sum += s;
      prod += p;
    }
    return std::make_pair(sum / n, prod / n);
  };
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::vector<double>> random(n, std::vector<double>(dims));
  for (auto& x : random)
    for (auto& v : x) v = u(rng);
  const auto mc = estimate(random);
  EXPECT_GT(std::abs(mc.first - 5.0), 1e-3);  // about one standard error off

  // The plain sequence (seed 0).
  const auto plain = estimate(SobolPoints(n, dims, 0));
  EXPECT_NEAR(plain.first, 5.0, 1e-3);
  EXPECT_LT(std::abs(plain.first - 5.0), std::abs(mc.first - 5.0) / 10);
  EXPECT_NEAR(plain.second, 1.0, mc_se_prod / 5);

  // Shifted designs. The first 2^10 shifted points hold every coordinate once in
  // each [j/2^10, (j+1)/2^10), so each coordinate's mean is within 2^-11 of 1/2
  // and the sum's error is at most 10 * 2^-11 = 4.9e-3 for every seed. Over
  // random shifts the estimate is unbiased with RMS error 2^-10 sqrt(10/12) =
  // 8.9e-4 for the sum, some 30 times below plain Monte Carlo.
  double sq_sum = 0, sq_prod = 0;
  const int seeds = 64;
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(seeds); ++seed) {
    const auto qmc = estimate(SobolPoints(n, dims, seed));
    EXPECT_LE(std::abs(qmc.first - 5.0), 10 * std::ldexp(1.0, -11)) << "seed " << seed;
    sq_sum += (qmc.first - 5.0) * (qmc.first - 5.0);
    sq_prod += (qmc.second - 1.0) * (qmc.second - 1.0);
  }
  EXPECT_LT(std::sqrt(sq_sum / seeds), mc_se_sum / 10);
  EXPECT_LT(std::sqrt(sq_prod / seeds), mc_se_prod / 5);
}

TEST(Sobol, DeterministicPerSeedAndChecksArguments) {
  EXPECT_EQ(SobolPoints(100, 5, 0), SobolPoints(100, 5, 0));
  EXPECT_EQ(SobolPoints(100, 5, 9), SobolPoints(100, 5, 9));
  EXPECT_NE(SobolPoints(100, 5, 9), SobolPoints(100, 5, 10));
  EXPECT_NE(SobolPoints(100, 5, 9), SobolPoints(100, 5, 0));
  // A design with fewer variables is the leading coordinates of a larger one.
  const auto big = SobolPoints(20, 21, 3), small = SobolPoints(20, 4, 3);
  for (std::size_t i = 0; i < 20; ++i)
    EXPECT_EQ(small[i], std::vector<double>(big[i].begin(), big[i].begin() + 4));
  EXPECT_TRUE(SobolPoints(0, 3, 0).empty());
  EXPECT_THROW(SobolPoints(10, 0, 0), std::invalid_argument);
  EXPECT_THROW(SobolPoints(10, 22, 0), std::invalid_argument);
  EXPECT_THROW(SobolPoints(-1, 3, 0), std::invalid_argument);
  EXPECT_THROW(SobolIntegers(0, 3, 2, {1u}), std::invalid_argument);  // shift size
  EXPECT_THROW(SobolIntegers(std::int64_t{1} << 32, 1, 2, {}), std::invalid_argument);
}

}  // namespace
}  // namespace ambsynth
