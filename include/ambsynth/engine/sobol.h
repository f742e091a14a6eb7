// Sobol' low-discrepancy sequence for designs of experiments (up to 21
// variables).
//
// Construction: Joe & Kuo's direction numbers "new-joe-kuo-6.21201" (S. Joe and
// F. Y. Kuo, Constructing Sobol sequences with better two-dimensional
// projections, SIAM J. Sci. Comput. 30, 2635-2654, 2008), the first 21
// dimensions, embedded as a table (primitive polynomial degree s, its
// coefficients a, initial m_1..m_s). Dimension 1 is the base-2 van der Corput
// sequence (all m_i = 1). Points are generated in Gray-code order (Antonov &
// Saleev; Bratley & Fox, ACM TOMS 14, 88-100, 1988) with 32-bit integers, so
// every coordinate is k / 2^32 exactly, in [0, 1), and at most 2^32 points exist.
//
// Index 0 of the sequence is the origin. The first 2^m points (indices 0 ..
// 2^m - 1) form a (t, m, s)-net: one point in each [j/2^m, (j+1)/2^m) per
// coordinate, and in dimensions 1-2 one point in every dyadic box of area 2^-m.
//
// Which indices SobolPoints returns:
//   - seed 0: indices 1 .. n (the plain sequence after the origin, which is a
//     corner of the box and a poor design point). Dropping the origin costs the
//     exact balance of the first 2^m points: index 2^m replaces index 0 (Owen,
//     "On dropping the first Sobol' point", 2022). The net tests therefore check
//     internal::SobolIntegers with index 0 included.
//   - seed > 0: indices 0 .. n - 1, each coordinate's 32-bit integer XORed with
//     its own value from a splitmix64 generator seeded by `seed` (a random
//     digital shift). The shifted origin is an ordinary random point, so nothing
//     is dropped and the first 2^m points keep the net and stratification
//     properties (a digital shift maps dyadic boxes onto dyadic boxes).
//     Different seeds give different but equally uniform designs.
#pragma once

#include <cstdint>
#include <vector>

namespace ambsynth {

/// n points of the Sobol' sequence in [0,1)^dims (dims 1..21), as described
/// above; point i has `dims` coordinates. Throws std::invalid_argument for dims
/// outside 1..21 or n < 0.
std::vector<std::vector<double>> SobolPoints(int n, int dims, std::uint64_t seed);

namespace internal {

/// Generator parameters of one dimension (1-based): the primitive polynomial
/// x^s + a_1 x^(s-1) + ... + a_(s-1) x + 1 (a's bits are a_1..a_(s-1), most
/// significant first) and the initial odd m_1..m_s with m_i < 2^i. Dimension 1
/// has s = 0 (van der Corput). Throws std::invalid_argument outside 1..21.
struct SobolDimension {
  int degree = 0;
  std::uint32_t a = 0;
  std::vector<std::uint32_t> m;
};
SobolDimension SobolParameters(int dim);

/// The 32 direction numbers v_1..v_32 of a dimension (1-based) as 32-bit
/// integers: v_k = m_k * 2^(32-k).
std::vector<std::uint32_t> SobolDirections(int dim);

/// Points `first` .. `first` + n - 1 of the sequence (index 0 is the origin) as
/// 32-bit integers (coordinate = value / 2^32), each XORed with shift[j] (shift
/// empty: no shift; otherwise one value per dimension). Throws
/// std::invalid_argument for bad dims, n < 0, first < 0, indices past 2^32 - 1
/// or a shift of the wrong size.
std::vector<std::vector<std::uint32_t>> SobolIntegers(std::int64_t first, int n, int dims,
                                                      const std::vector<std::uint32_t>& shift);

/// The digital shift SobolPoints uses for `seed` > 0: the upper 32 bits of
/// successive splitmix64 outputs, one per dimension.
std::vector<std::uint32_t> SobolShift(int dims, std::uint64_t seed);

}  // namespace internal

}  // namespace ambsynth
