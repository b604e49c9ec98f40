#pragma once
// The neighbour search's candidate test (neighbors.cpp), several candidates per
// instruction on the best SIMD target of the CPU (Highway's runtime dispatch, as in
// contact_batch.hpp). Every lane takes exactly the scalar test's steps
// (PeriodicWrap::distance_sq, then the reach), so the pairs are the same to the bit.
#include <array>
#include <cstdint>

namespace dem {

// The binned spheres, structure of arrays. Each column is readable kCandidatePadding
// entries past its last sphere: a vector may load past the end of a range.
struct CandidateColumns {
  const double* x;
  const double* y;
  const double* z;
  const double* radius;
  const std::int64_t* index;
};
inline constexpr int kCandidatePadding = 8;  // lanes of the widest target (AVX-512, doubles)

// The searching sphere, the skin and the periodic box.
struct CandidateQuery {
  double x = 0, y = 0, z = 0, radius = 0, skin = 0;
  std::int64_t index = 0;
  std::array<bool, 3> periodic{false, false, false};
  std::array<double, 3> length{1, 1, 1}, inv_length{1, 1, 1};
};

// For every candidate q of the ranges [ranges[r][0], ranges[r][1]) within reach of the
// query, writes lo << 32 | hi (lo, hi: the two spheres' indices, lower first), taking the
// reach as (r_lo + skin) + r_hi and the shortest-image separation as x_lo - x_hi. `out`
// needs room for every candidate plus kCandidatePadding. Returns how many it wrote.
int filter_candidates(const CandidateColumns& columns, const std::array<int, 2>* ranges, int range_count,
                      const CandidateQuery& query, std::uint64_t* out);

}  // namespace dem
