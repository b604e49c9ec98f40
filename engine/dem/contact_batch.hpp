#pragma once
// The vectorised contact evaluator (contact_batch.cpp): runs of listed pairs through the
// one evaluator of contact_law-inl.hpp, several contacts per instruction, on the best SIMD
// target of the CPU it runs on (Google Highway's runtime dispatch: one portable binary uses
// AVX-512 where it exists, AVX2, SSE4 or SSSE3 where not). Every lane does exactly what
// the scalar reference does for one contact, so the results are the same to the bit.
#include <cstdint>

namespace dem {

// What the evaluator gathers per particle, as flat arrays (a Vec3 array is x, y, z per
// particle), and the material pairs' coefficients.
struct ContactArrays {
  const double* position = nullptr;  // [particle * 3 + axis]
  const double* velocity = nullptr;
  const double* spin = nullptr;
  const double* radius = nullptr;        // [particle]
  const double* inv_mass = nullptr;      // State::contact_inv_mass
  const double* guard_radius = nullptr;
  const int* material = nullptr;
  int material_count = 0;
  const double* coefficients = nullptr;  // PairCoefficients as kCoefficientFields doubles each
  const double* image_shift = nullptr;   // PeriodicWrap::image_shift, [code * 3 + axis]
  double dt = 0.0;
};
inline constexpr int kCoefficientFields = 7;  // kn, kt, damp_n, damp_t, mu_c, mu_r, kc

// One neighbour list as the evaluator reads it (PairList), with its pairs' histories.
struct PairListView {
  const int* partner = nullptr;        // [pair]
  const int* pair_particle = nullptr;  // [pair]: the row particle
  const int* image_offset = nullptr;   // [pair]: 3 * periodic image code
  double* history = nullptr;           // [pair * 3 + axis]: State::history of this list
  int uniform_coefficient = -1;        // the first coefficient every pair shares, or -1
};

// The touching pairs of a run of a list's pairs, in list order: their index in the list
// and what the evaluator returns for them (law::PairResult), structure of arrays; between
// the two stages, what the touching test found (law::PairGeometry, radii, guards, history).
struct PairChunk {
  static constexpr int kCapacity = 256;  // a multiple of every target's lanes
  int count = 0;
  alignas(64) std::int64_t pair[kCapacity], i[kCapacity], j[kCapacity], coefficient[kCapacity];
  alignas(64) double dx[3][kCapacity], rsum[kCapacity], inv_mass_sum[kCapacity];
  alignas(64) double radius_i[kCapacity], radius_j[kCapacity], guard_i[kCapacity], guard_j[kCapacity];
  alignas(64) double shear_in[3][kCapacity];
  alignas(64) double overlap_ratio[kCapacity];
  alignas(64) double f[3][kCapacity], t_i[3][kCapacity], t_j[3][kCapacity], shear[3][kCapacity];
};

// Tests the pairs [first, end) of a list in order, several per instruction, drops the
// history of those apart, and evaluates the touching ones, until the chunk would overflow
// or the run ends; returns the pair it stopped before. effect_bits as forces.cpp forms
// them: 1 cohesion, 2 rolling, 4 restitution damping, 8 periodic.
int evaluate_touching_pairs(unsigned effect_bits, const ContactArrays& arrays, const PairListView& list, int first,
                            int end, PairChunk& chunk, bool advance);

// The SIMD target the dispatch picks on this CPU (Highway's name, e.g. "AVX3" for AVX-512).
const char* simd_target_name();

// Benchmarks: leaves out every target better than `best` ("AVX3", "AVX2", "SSE4", "SSSE3"
// or the baseline "EMU128"); false for a name it does not know.
bool limit_simd_target(const char* best);

}  // namespace dem
