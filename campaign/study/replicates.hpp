#pragma once
// Replicates (issue #15): each point of a study run on N soil beds poured from
// different seeds, so that the tables can see the spread between beds and not only
// the noise inside one run (studies/README.md, `replicates: N`).
//
// Replicate 0 is the point's own run, unchanged (same seed, id and bed key as a study
// without the key). Replicate k > 0 is the same scene with bed.seed replaced by
// replicate_seed(seed, k), so the seed, and with it the run id and the bed key, differ.
// A rough run and its flat control of one replicate get the same seed: their blocks are
// poured alike, as in replicate 0.
#include <cstdint>

#include "study/yaml_doc.hpp"

namespace campaign {

struct StudyRun;

// Above this a study is more likely a typo than a plan (and 64 beds per point already
// pin a between-bed standard deviation to about 9 %).
inline constexpr int kMaxReplicates = 64;

// The value of a `replicates:` key: an integer from 1 to kMaxReplicates, or a YamlError
// naming the file, line and key.
int replicate_count(const YamlNode& node);

// The bed seed of replicate k of a point whose bed seed is `seed`: the seed itself for
// k = 0, else the splitmix64 mix of (seed, k) kept below 2^53 (exact as a REAL in the
// database's run_params, and a non-negative integer a scene file accepts).
std::uint64_t replicate_seed(std::uint64_t seed, int k);

// Replicate k (> 0) of a point's run: its scene on the bed of replicate_seed, its id and
// bed key recomputed, its label the point's with " replicate=k".
StudyRun replicate_of(const StudyRun& point, int k);

}  // namespace campaign
