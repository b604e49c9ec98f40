// The candidate test, compiled once per SIMD target by Highway (foreach_target re-includes
// this file), the best one picked at run time.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "dem/candidate_filter.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "dem/candidate_filter.hpp"

HWY_BEFORE_NAMESPACE();
namespace dem {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using DI = hn::RebindToSigned<D>;
using DU = hn::RebindToUnsigned<D>;
using V = hn::Vec<D>;
// a vector may load and store this many lanes past a range's end (SVE or RVV could be wider)
static_assert(HWY_MAX_BYTES / sizeof(double) <= kCandidatePadding, "widen kCandidatePadding");

// PeriodicWrap::wrap_component, lane by lane, in the same operations.
HWY_INLINE V wrap_component(V v, double length, double inv_length) {
  const D d;
  const V half = hn::Set(d, 0.5 * length), len = hn::Set(d, length);
  v = hn::Sub(v, hn::IfThenElseZero(hn::Gt(v, half), len));
  v = hn::Add(v, hn::IfThenElseZero(hn::Lt(v, hn::Neg(half)), len));
  const auto outside = hn::Or(hn::Gt(v, half), hn::Lt(v, hn::Neg(half)));
  if (HWY_UNLIKELY(!hn::AllFalse(d, outside))) {
    const V whole = hn::Floor(hn::Add(hn::Mul(v, hn::Set(d, inv_length)), hn::Set(d, 0.5)));
    v = hn::IfThenElse(outside, hn::Sub(v, hn::Mul(len, whole)), v);
  }
  return v;
}

HWY_INLINE V separation(V xi, V xb, hn::Mask<D> i_first, const CandidateQuery& q, int axis) {
  const V v = hn::IfThenElse(i_first, hn::Sub(xi, xb), hn::Sub(xb, xi));
  return q.periodic[axis] ? wrap_component(v, q.length[axis], q.inv_length[axis]) : v;
}

int filter_candidates_here(const CandidateColumns& c, const std::array<int, 2>* ranges, int range_count,
                           const CandidateQuery& q, std::uint64_t* out) {
  const D d;
  const DI di;
  const DU du;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const V xi = hn::Set(d, q.x), yi = hn::Set(d, q.y), zi = hn::Set(d, q.z);
  const V ri = hn::Set(d, q.radius), skin = hn::Set(d, q.skin);
  const auto index_i = hn::Set(di, q.index);
  const auto i_low_key = hn::Set(du, static_cast<std::uint64_t>(q.index) << 32);
  const auto i_high_key = hn::Set(du, static_cast<std::uint64_t>(q.index));
  int written = 0;
  for (int r = 0; r < range_count; ++r)
    for (int k = ranges[r][0]; k < ranges[r][1]; k += lanes) {
      const auto index_b = hn::LoadU(di, c.index + k);
      const auto i_first_int = hn::Lt(index_i, index_b);
      const auto i_first = hn::RebindMask(d, i_first_int);
      const V rb = hn::LoadU(d, c.radius + k);
      const V reach = hn::Add(hn::Add(hn::IfThenElse(i_first, ri, rb), skin), hn::IfThenElse(i_first, rb, ri));
      const V dx = separation(xi, hn::LoadU(d, c.x + k), i_first, q, 0);
      const V dy = separation(yi, hn::LoadU(d, c.y + k), i_first, q, 1);
      const V dz = separation(zi, hn::LoadU(d, c.z + k), i_first, q, 2);
      const V d2 = hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz));
      const auto hit = hn::And(hn::Lt(d2, hn::Mul(reach, reach)), hn::FirstN(d, static_cast<size_t>(ranges[r][1] - k)));
      const auto b_key = hn::BitCast(du, index_b);
      const auto key = hn::IfThenElse(hn::RebindMask(du, i_first_int), hn::Or(i_low_key, b_key),
                                      hn::Or(hn::ShiftLeft<32>(b_key), i_high_key));
      written += static_cast<int>(hn::CompressStore(key, hn::RebindMask(du, hit), du, out + written));
    }
  return written;
}

}  // namespace HWY_NAMESPACE
}  // namespace dem
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace dem {

HWY_EXPORT(filter_candidates_here);

int filter_candidates(const CandidateColumns& columns, const std::array<int, 2>* ranges, int range_count,
                      const CandidateQuery& query, std::uint64_t* out) {
  return HWY_DYNAMIC_DISPATCH(filter_candidates_here)(columns, ranges, range_count, query, out);
}

}  // namespace dem
#endif  // HWY_ONCE
