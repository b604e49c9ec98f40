#pragma once
// The vectorised contact evaluator (contact_batch.cpp): runs of listed pairs through the
// one evaluator of contact_law-inl.hpp, several contacts per instruction, on the best SIMD
// target of the CPU it runs on (Google Highway's runtime dispatch: one portable binary uses
// AVX-512 where it exists, AVX2, SSE4 or SSSE3 where not). Every lane does exactly what
// the scalar reference does for one contact, so the results are the same to the bit.
#include <cstdint>

namespace dem {

// Touching contacts of one list, in list order, prepared by the caller (forces.cpp: it
// tests every listed pair and copies what the touching ones need, law::PairGeometry and
// both sides), evaluated here, structure of arrays. The evaluator only loads and stores
// whole vectors: gather instructions are slow on many x86 machines (Intel's microcode
// against Gather Data Sampling makes them several times slower than scalar loads).
struct PairChunk {
  static constexpr int kCapacity = 64;  // a multiple of every target's lanes; fits L1 with room
  int count = 0;
  // inputs: the geometry, each side's radius, guard radius, velocity and spin, the
  // history, and (when the list has more than one material pair) the coefficients
  alignas(64) double dx[3][kCapacity], rsum[kCapacity], inv_mass_sum[kCapacity];
  alignas(64) double radius_i[kCapacity], radius_j[kCapacity], guard_i[kCapacity], guard_j[kCapacity];
  alignas(64) double v_i[3][kCapacity], v_j[3][kCapacity], w_i[3][kCapacity], w_j[3][kCapacity];
  alignas(64) double shear_in[3][kCapacity];
  alignas(64) double coefficients[7][kCapacity];  // kn, kt, damp_n, damp_t, mu_c, mu_r, kc
  // outputs (law::PairResult)
  alignas(64) double overlap_ratio[kCapacity];
  alignas(64) double f[3][kCapacity], t_i[3][kCapacity], t_j[3][kCapacity], shear[3][kCapacity];
  // the caller's bookkeeping: each entry's pair in the list
  int pair[kCapacity];
};

// Evaluates chunk.count entries (rounded up to whole vectors: entries past count must hold
// finite numbers, their results are ignored). `uniform` points to the coefficients every
// entry shares (a PairCoefficients), or is null when they are in chunk.coefficients.
// effect_bits as forces.cpp forms them: 1 cohesion, 2 rolling, 4 restitution damping.
void evaluate_pair_chunk(unsigned effect_bits, const double* uniform, double dt, PairChunk& chunk, bool advance);

// The SIMD target the dispatch picks on this CPU (Highway's name, e.g. "AVX3" for AVX-512).
const char* simd_target_name();

// Benchmarks and tests: leaves out every target better than `best` ("AVX3", "AVX2", "SSE4", "SSSE3"
// or the baseline "EMU128"); false for a name it does not know.
bool limit_simd_target(const char* best);
void allow_every_simd_target();  // undoes limit_simd_target

}  // namespace dem
