#include "ambsynth/engine/sobol.h"

#include <fmt/format.h>

#include <array>
#include <cstddef>
#include <stdexcept>
#include <utility>

namespace ambsynth {
namespace {

constexpr int kMaxDims = 21;
constexpr int kBits = 32;

struct Row {
  int d, s;
  std::uint32_t a;
  std::array<std::uint32_t, 7> m;  // m_1..m_s, rest unused
};

// Joe & Kuo, new-joe-kuo-6.21201, lines for d = 2..21 (columns d, s, a, m_i),
// from https://web.maths.unsw.edu.au/~fkuo/sobol/ (checked against two
// independent public copies of the file).
constexpr std::array<Row, kMaxDims - 1> kJoeKuo = {{
    {2, 1, 0, {1}},
    {3, 2, 1, {1, 3}},
    {4, 3, 1, {1, 3, 1}},
    {5, 3, 2, {1, 1, 1}},
    {6, 4, 1, {1, 1, 3, 3}},
    {7, 4, 4, {1, 3, 5, 13}},
    {8, 5, 2, {1, 1, 5, 5, 17}},
    {9, 5, 4, {1, 1, 5, 5, 5}},
    {10, 5, 7, {1, 1, 7, 11, 19}},
    {11, 5, 11, {1, 1, 5, 1, 1}},
    {12, 5, 13, {1, 1, 1, 3, 11}},
    {13, 5, 14, {1, 3, 5, 5, 31}},
    {14, 6, 1, {1, 3, 3, 9, 7, 49}},
    {15, 6, 13, {1, 1, 1, 15, 21, 21}},
    {16, 6, 16, {1, 3, 1, 13, 27, 49}},
    {17, 6, 19, {1, 1, 1, 15, 7, 5}},
    {18, 6, 22, {1, 3, 1, 15, 13, 25}},
    {19, 6, 25, {1, 1, 5, 5, 19, 61}},
    {20, 7, 1, {1, 3, 7, 11, 23, 15, 103}},
    {21, 7, 4, {1, 3, 7, 13, 13, 15, 69}},
}};

void CheckDims(int dims) {
  if (dims < 1 || dims > kMaxDims)
    throw std::invalid_argument(
        fmt::format("Sobol sequence: dims must be 1..{} (got {})", kMaxDims, dims));
}

// Position (1-based) of the lowest zero bit of i: the direction number that
// changes between Gray codes of i and i + 1.
int LowestZeroBit(std::uint64_t i) {
  int c = 1;
  while (i & 1u) {
    i >>= 1;
    ++c;
  }
  return c;
}

}  // namespace

namespace internal {

SobolDimension SobolParameters(int dim) {
  CheckDims(dim);
  SobolDimension p;
  if (dim == 1) {
    p.m.assign(kBits, 1u);  // van der Corput: no recurrence needed
    return p;
  }
  const Row& r = kJoeKuo[static_cast<std::size_t>(dim - 2)];
  p.degree = r.s;
  p.a = r.a;
  p.m.assign(r.m.begin(), r.m.begin() + r.s);
  return p;
}

std::vector<std::uint32_t> SobolDirections(int dim) {
  const SobolDimension p = SobolParameters(dim);
  std::vector<std::uint32_t> v(kBits + 1);  // v[1..32]; v[0] unused
  if (dim == 1) {
    for (int k = 1; k <= kBits; ++k) v[k] = std::uint32_t{1} << (kBits - k);
  } else {
    const int s = p.degree;
    for (int k = 1; k <= s; ++k) v[k] = p.m[k - 1] << (kBits - k);
    // Bratley & Fox's recurrence on v_k = m_k / 2^k:
    //   v_k = a_1 v_(k-1) ^ ... ^ a_(s-1) v_(k-s+1) ^ v_(k-s) ^ (v_(k-s) / 2^s).
    for (int k = s + 1; k <= kBits; ++k) {
      std::uint32_t x = v[k - s] ^ (v[k - s] >> s);
      for (int i = 1; i <= s - 1; ++i)
        if ((p.a >> (s - 1 - i)) & 1u) x ^= v[k - i];
      v[k] = x;
    }
  }
  v.erase(v.begin());
  return v;
}

std::vector<std::vector<std::uint32_t>> SobolIntegers(std::int64_t first, int n, int dims,
                                                      const std::vector<std::uint32_t>& shift) {
  CheckDims(dims);
  if (n < 0) throw std::invalid_argument(fmt::format("Sobol sequence: n < 0 ({})", n));
  if (first < 0 || first + n > (std::int64_t{1} << kBits))
    throw std::invalid_argument("Sobol sequence: indices must be in 0..2^32-1");
  if (!shift.empty() && static_cast<int>(shift.size()) != dims)
    throw std::invalid_argument("Sobol sequence: shift needs one value per dimension");

  std::vector<std::vector<std::uint32_t>> v(static_cast<std::size_t>(dims));
  for (int j = 0; j < dims; ++j) v[j] = SobolDirections(j + 1);

  // Point `first` directly from its Gray code (bit k-1 set: v_k is in the XOR),
  // then each next point by one XOR.
  std::vector<std::uint32_t> x(static_cast<std::size_t>(dims), 0u);
  const auto start = static_cast<std::uint64_t>(first);
  const std::uint64_t gray = start ^ (start >> 1);
  for (int j = 0; j < dims; ++j) {
    for (int k = 1; k <= kBits; ++k)
      if ((gray >> (k - 1)) & 1u) x[j] ^= v[j][k - 1];
    if (!shift.empty()) x[j] ^= shift[j];
  }
  std::vector<std::vector<std::uint32_t>> points;
  points.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    points.push_back(x);
    const std::uint64_t index = start + static_cast<std::uint64_t>(i);
    if (i + 1 < n) {
      const int c = LowestZeroBit(index);
      for (int j = 0; j < dims; ++j) x[j] ^= v[j][c - 1];
    }
  }
  return points;
}

std::vector<std::uint32_t> SobolShift(int dims, std::uint64_t seed) {
  CheckDims(dims);
  std::uint64_t state = seed;
  std::vector<std::uint32_t> shift(static_cast<std::size_t>(dims));
  for (auto& s : shift) {
    // splitmix64 (Steele, Lea & Flood 2014; Vigna's reference constants).
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    s = static_cast<std::uint32_t>(z >> 32);
  }
  return shift;
}

}  // namespace internal

std::vector<std::vector<double>> SobolPoints(int n, int dims, std::uint64_t seed) {
  CheckDims(dims);
  if (n < 0) throw std::invalid_argument(fmt::format("Sobol sequence: n < 0 ({})", n));
  const auto ints = seed == 0
                        ? internal::SobolIntegers(1, n, dims, {})
                        : internal::SobolIntegers(0, n, dims, internal::SobolShift(dims, seed));
  constexpr double kScale = 1.0 / 4294967296.0;  // 2^-32: k / 2^32 is exact in a double
  std::vector<std::vector<double>> points;
  points.reserve(ints.size());
  for (const auto& p : ints) {
    std::vector<double> x(p.size());
    for (std::size_t j = 0; j < p.size(); ++j) x[j] = p[j] * kScale;
    points.push_back(std::move(x));
  }
  return points;
}

}  // namespace ambsynth
