// The vectorised contact evaluator: contact_law-inl.hpp compiled once per SIMD target by
// Highway (foreach_target re-includes this file), the best one picked at run time.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "dem/contact_batch.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <string_view>
#include <utility>

#include "dem/contact_batch.hpp"
#include "dem/contact_law.hpp"

HWY_BEFORE_NAMESPACE();
namespace dem {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Lanes for the evaluator: a full vector of doubles of this target.
struct VectorLanes {
  using D = hn::ScalableTag<double>;
  using V = hn::Vec<D>;
  using M = hn::Mask<D>;
  static HWY_INLINE V splat(double a) { return hn::Set(D(), a); }
  static HWY_INLINE V sqrt(V a) { return hn::Sqrt(a); }
  static HWY_INLINE V abs(V a) { return hn::Abs(a); }
  static HWY_INLINE V min(V a, V b) { return hn::Min(a, b); }
  static HWY_INLINE V neg(V a) { return hn::Neg(a); }
  static HWY_INLINE V select(M m, V a, V b) { return hn::IfThenElse(m, a, b); }
  static HWY_INLINE M not_(M m) { return hn::Not(m); }
  static HWY_INLINE M or_(M a, M b) { return hn::Or(a, b); }
  static HWY_INLINE bool any(M m) { return !hn::AllFalse(D(), m); }
};

namespace law {
#include "dem/contact_law-inl.hpp"
}  // namespace law

using L = VectorLanes;
using D = L::D;
using V = L::V;

HWY_INLINE law::V3<V> load3(const double (*in)[PairChunk::kCapacity], int k) {
  const D d;
  return {hn::Load(d, in[0] + k), hn::Load(d, in[1] + k), hn::Load(d, in[2] + k)};
}

HWY_INLINE void store3(const law::V3<V>& v, double (*out)[PairChunk::kCapacity], int k) {
  const D d;
  hn::Store(v.x, d, out[0] + k);
  hn::Store(v.y, d, out[1] + k);
  hn::Store(v.z, d, out[2] + k);
}

HWY_INLINE law::Side<L> side(const double* radius, const double* guard, const double (*v)[PairChunk::kCapacity],
                            const double (*w)[PairChunk::kCapacity], int k) {
  const D d;
  law::Side<L> s;  // x and inv_mass are in the geometry
  s.v = load3(v, k);
  s.w = load3(w, k);
  s.radius = hn::Load(d, radius + k);
  s.guard = hn::Load(d, guard + k);
  return s;
}

HWY_INLINE law::Coefficients<L> coefficients(const double* uniform, const PairChunk& chunk, int k) {
  const D d;
  if (uniform) {
    return {hn::Set(d, uniform[0]), hn::Set(d, uniform[1]), hn::Set(d, uniform[2]), hn::Set(d, uniform[3]),
            hn::Set(d, uniform[4]), hn::Set(d, uniform[5]), hn::Set(d, uniform[6])};
  }
  const auto& c = chunk.coefficients;
  return {hn::Load(d, c[0] + k), hn::Load(d, c[1] + k), hn::Load(d, c[2] + k), hn::Load(d, c[3] + k),
          hn::Load(d, c[4] + k), hn::Load(d, c[5] + k), hn::Load(d, c[6] + k)};
}

// The caller's code is SSE2 (the portable build): after 256- or 512-bit code the upper
// register halves must be cleared, or every SSE instruction there waits on them (GCC
// 12 does not emit the vzeroupper itself in these target-attributed functions).
HWY_INLINE void leave_vector_state() {
#if HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
  _mm256_zeroupper();
#endif
}

template <bool kCohesion, bool kRolling, bool kRestitution>
HWY_NOINLINE void evaluate_chunk(const double* uniform, double dt, PairChunk& c, bool advance) {
  const D d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  for (int k = 0; k < c.count; k += lanes) {
    law::PairGeometry<L> g;
    g.dx = load3(c.dx, k);
    g.rsum = hn::Load(d, c.rsum + k);
    g.inv_mass_sum = hn::Load(d, c.inv_mass_sum + k);
    g.touching = hn::FirstN(d, static_cast<std::size_t>(lanes));  // every entry touches
    const law::PairResult<L> r = law::evaluate_pair<L, kCohesion, kRolling, kRestitution>(
        side(c.radius_i, c.guard_i, c.v_i, c.w_i, k), side(c.radius_j, c.guard_j, c.v_j, c.w_j, k), g,
        coefficients(uniform, c, k), load3(c.shear_in, k), dt, advance);
    hn::Store(r.overlap_ratio, d, c.overlap_ratio + k);
    store3(r.f, c.f, k);
    store3(r.t_i, c.t_i, k);
    store3(r.t_j, c.t_j, k);
    store3(r.shear, c.shear, k);
  }
  leave_vector_state();
}

using ChunkFn = void (*)(const double*, double, PairChunk&, bool);

template <std::size_t... Bits>
constexpr std::array<ChunkFn, sizeof...(Bits)> chunk_table(std::index_sequence<Bits...>) {
  return {&evaluate_chunk<(Bits & 1) != 0, (Bits & 2) != 0, (Bits & 4) != 0>...};
}

void evaluate_pair_chunk_here(unsigned effect_bits, const double* uniform, double dt, PairChunk& chunk,
                              bool advance) {
  static constexpr auto kTable = chunk_table(std::make_index_sequence<8>{});
  kTable[effect_bits](uniform, dt, chunk, advance);
}

const char* target_name_here() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace dem
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace dem {

HWY_EXPORT(evaluate_pair_chunk_here);
HWY_EXPORT(target_name_here);

void evaluate_pair_chunk(unsigned effect_bits, const double* uniform, double dt, PairChunk& chunk, bool advance) {
  HWY_DYNAMIC_DISPATCH(evaluate_pair_chunk_here)(effect_bits, uniform, dt, chunk, advance);
}

const char* simd_target_name() { return HWY_DYNAMIC_DISPATCH(target_name_here)(); }

bool limit_simd_target(const char* best) {
  for (const std::int64_t target : {HWY_AVX3, HWY_AVX2, HWY_SSE4, HWY_SSSE3, HWY_EMU128}) {
    if (std::string_view(hwy::TargetName(target)) != best) continue;
    hwy::DisableTargets(target - 1);  // a lower bit is a better target
    return true;
  }
  return false;
}

void allow_every_simd_target() { hwy::DisableTargets(0); }

}  // namespace dem
#endif
