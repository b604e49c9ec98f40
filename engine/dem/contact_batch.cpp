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
using DI = hn::RebindToSigned<D>;  // int64 lanes, one per double lane
using VI = hn::Vec<DI>;
using D32 = hn::Rebind<std::int32_t, D>;  // int32 lanes, one per double lane

HWY_INLINE law::V3<V> gather3(const double* base, VI index3) {
  const D d;
  return {hn::GatherIndex(d, base, index3), hn::GatherIndex(d, base + 1, index3), hn::GatherIndex(d, base + 2, index3)};
}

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

HWY_INLINE void compress3(const law::V3<V>& v, hn::Mask<D> m, double (*out)[PairChunk::kCapacity], int at) {
  const D d;
  hn::CompressStore(v.x, m, d, out[0] + at);
  hn::CompressStore(v.y, m, d, out[1] + at);
  hn::CompressStore(v.z, m, d, out[2] + at);
}

// int32 indices of lanes [k, k + n) of a list array, as int64 lanes; lanes past n repeat
// the first one (a valid index to gather by).
HWY_INLINE VI load_indices(const int* array, int k, int n) {
  const D32 d32;
  if (n == static_cast<int>(hn::Lanes(d32))) return hn::PromoteTo(DI(), hn::LoadU(d32, array + k));
  HWY_ALIGN std::int32_t part[hn::MaxLanes(d32)];
  for (size_t t = 0; t < hn::Lanes(d32); ++t) part[t] = array[k + (static_cast<int>(t) < n ? static_cast<int>(t) : 0)];
  return hn::PromoteTo(DI(), hn::Load(d32, part));
}

// The first stage: whether each pair of [k, k + n) touches (law::pair_geometry, as the
// scalar reference tests it); the touching ones are appended to the chunk with what the
// evaluation needs, and every pair's history in the list is zeroed (those touching get
// theirs back from the evaluation: the history is dropped when the spheres separate).
template <bool kPeriodic>
HWY_INLINE void test_and_append(const ContactArrays& a, const PairListView& l, int k, int n, PairChunk& c) {
  const D d;
  const DI di;
  const VI i = load_indices(l.pair_particle, k, n), j = load_indices(l.partner, k, n);
  const VI i3 = i + i + i, j3 = j + j + j;
  law::Side<L> si, sj;
  si.x = gather3(a.position, i3);
  sj.x = gather3(a.position, j3);
  si.radius = hn::GatherIndex(d, a.radius, i);
  sj.radius = hn::GatherIndex(d, a.radius, j);
  si.inv_mass = hn::GatherIndex(d, a.inv_mass, i);
  sj.inv_mass = hn::GatherIndex(d, a.inv_mass, j);
  law::V3<V> shift{hn::Zero(d), hn::Zero(d), hn::Zero(d)};
  if constexpr (kPeriodic) shift = gather3(a.image_shift, load_indices(l.image_offset, k, n));
  const law::PairGeometry<L> g = law::pair_geometry<L, kPeriodic>(si, sj, shift);
  const hn::Mask<D> touching = hn::And(g.touching, hn::FirstN(d, static_cast<size_t>(n)));
  const hn::Mask<DI> touching_i = hn::RebindMask(di, touching);
  double* history = l.history + 3 * static_cast<std::ptrdiff_t>(k);
  V sx, sy, sz;
  if (n == static_cast<int>(hn::Lanes(d))) {
    hn::LoadInterleaved3(d, history, sx, sy, sz);
  } else {
    HWY_ALIGN double part[3 * hn::MaxLanes(d)] = {};
    for (int t = 0; t < 3 * n; ++t) part[t] = history[t];
    hn::LoadInterleaved3(d, part, sx, sy, sz);
  }
  for (int t = 0; t < 3 * n; ++t) history[t] = 0.0;
  const int at = c.count;
  hn::CompressStore(hn::Iota(di, k), touching_i, di, c.pair + at);
  hn::CompressStore(i, touching_i, di, c.i + at);
  hn::CompressStore(j, touching_i, di, c.j + at);
  compress3(g.dx, touching, c.dx, at);
  hn::CompressStore(g.rsum, touching, d, c.rsum + at);
  hn::CompressStore(g.inv_mass_sum, touching, d, c.inv_mass_sum + at);
  hn::CompressStore(si.radius, touching, d, c.radius_i + at);
  hn::CompressStore(sj.radius, touching, d, c.radius_j + at);
  hn::CompressStore(hn::GatherIndex(d, a.guard_radius, i), touching, d, c.guard_i + at);
  hn::CompressStore(hn::GatherIndex(d, a.guard_radius, j), touching, d, c.guard_j + at);
  compress3({sx, sy, sz}, touching, c.shear_in, at);
  if (l.uniform_coefficient < 0) {  // more than one material pair in the list (rare): one by one
    HWY_ALIGN std::int64_t first[hn::MaxLanes(di)] = {};
    for (int t = 0; t < n; ++t)
      first[t] = kCoefficientFields *
                 (a.material[l.pair_particle[k + t]] * a.material_count + a.material[l.partner[k + t]]);
    hn::CompressStore(hn::Load(di, first), touching_i, di, c.coefficient + at);
  }
  c.count += static_cast<int>(hn::CountTrue(d, touching));
}

// One side of the touching contacts: velocities and spins gathered, the rest from the chunk.
HWY_INLINE law::Side<L> side(const ContactArrays& a, VI p, const double* radius, const double* guard, int k) {
  const D d;
  const VI p3 = p + p + p;
  law::Side<L> s;
  s.v = gather3(a.velocity, p3);
  s.w = gather3(a.spin, p3);
  s.radius = hn::Load(d, radius + k);
  s.guard = hn::Load(d, guard + k);
  return s;  // x and inv_mass are in the geometry
}

HWY_INLINE law::Coefficients<L> coefficients(const ContactArrays& a, const PairListView& l, const PairChunk& chunk,
                                             int k) {
  const D d;
  const double* c = a.coefficients;
  if (l.uniform_coefficient >= 0) {
    const double* u = c + l.uniform_coefficient;
    return {hn::Set(d, u[0]), hn::Set(d, u[1]), hn::Set(d, u[2]), hn::Set(d, u[3]),
            hn::Set(d, u[4]), hn::Set(d, u[5]), hn::Set(d, u[6])};
  }
  const VI first = hn::Load(DI(), chunk.coefficient + k);
  return {hn::GatherIndex(d, c + 0, first), hn::GatherIndex(d, c + 1, first), hn::GatherIndex(d, c + 2, first),
          hn::GatherIndex(d, c + 3, first), hn::GatherIndex(d, c + 4, first), hn::GatherIndex(d, c + 5, first),
          hn::GatherIndex(d, c + 6, first)};
}

// The second stage: the touching contacts of the chunk through the one evaluator.
template <bool kCohesion, bool kRolling, bool kRestitution>
HWY_INLINE void evaluate_chunk(const ContactArrays& a, const PairListView& l, PairChunk& chunk, bool advance) {
  const D d;
  const DI di;
  const int lanes = static_cast<int>(hn::Lanes(d));
  for (int t = chunk.count; t % lanes != 0; ++t) chunk.i[t] = chunk.j[t] = chunk.coefficient[t] = 0;  // gatherable
  for (int k = 0; k < chunk.count; k += lanes) {
    const law::Side<L> i = side(a, hn::Load(di, chunk.i + k), chunk.radius_i, chunk.guard_i, k);
    const law::Side<L> j = side(a, hn::Load(di, chunk.j + k), chunk.radius_j, chunk.guard_j, k);
    law::PairGeometry<L> g;
    g.dx = load3(chunk.dx, k);
    g.rsum = hn::Load(d, chunk.rsum + k);
    g.inv_mass_sum = hn::Load(d, chunk.inv_mass_sum + k);
    g.touching = hn::FirstN(d, static_cast<std::size_t>(lanes));  // every entry touches
    const law::PairResult<L> r = law::evaluate_pair<L, kCohesion, kRolling, kRestitution>(
        i, j, g, coefficients(a, l, chunk, k), load3(chunk.shear_in, k), a.dt, advance);
    hn::Store(r.overlap_ratio, d, chunk.overlap_ratio + k);
    store3(r.f, chunk.f, k);
    store3(r.t_i, chunk.t_i, k);
    store3(r.t_j, chunk.t_j, k);
    store3(r.shear, chunk.shear, k);
  }
}

template <bool kCohesion, bool kRolling, bool kRestitution, bool kPeriodic>
HWY_NOINLINE int evaluate_touching(const ContactArrays& a, const PairListView& l, int k, int end, PairChunk& chunk,
                                   bool advance) {
  const int lanes = static_cast<int>(hn::Lanes(D()));
  chunk.count = 0;
  while (k < end && chunk.count <= PairChunk::kCapacity - 2 * lanes) {  // room for a vector and its padding
    const int n = std::min(lanes, end - k);
    test_and_append<kPeriodic>(a, l, k, n, chunk);
    k += n;
  }
  if (chunk.count > 0) evaluate_chunk<kCohesion, kRolling, kRestitution>(a, l, chunk, advance);
  return k;
}

using TouchingFn = int (*)(const ContactArrays&, const PairListView&, int, int, PairChunk&, bool);

template <std::size_t... Bits>
constexpr std::array<TouchingFn, sizeof...(Bits)> touching_table(std::index_sequence<Bits...>) {
  return {&evaluate_touching<(Bits & 1) != 0, (Bits & 2) != 0, (Bits & 4) != 0, (Bits & 8) != 0>...};
}

int evaluate_touching_here(unsigned effect_bits, const ContactArrays& arrays, const PairListView& list, int first,
                           int end, PairChunk& chunk, bool advance) {
  static constexpr auto kTable = touching_table(std::make_index_sequence<16>{});
  return kTable[effect_bits](arrays, list, first, end, chunk, advance);
}

const char* target_name_here() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace dem
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace dem {

HWY_EXPORT(evaluate_touching_here);
HWY_EXPORT(target_name_here);

int evaluate_touching_pairs(unsigned effect_bits, const ContactArrays& arrays, const PairListView& list, int first,
                            int end, PairChunk& chunk, bool advance) {
  return HWY_DYNAMIC_DISPATCH(evaluate_touching_here)(effect_bits, arrays, list, first, end, chunk, advance);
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

}  // namespace dem
#endif
