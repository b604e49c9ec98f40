#include "study/replicates.hpp"

#include <fmt/format.h>

#include "study/study.hpp"
#include "terra/bed_file.hpp"

namespace campaign {

int replicate_count(const YamlNode& node) {
  const auto bad = [&node] {
    const std::string got = node.is_scalar() ? fmt::format("'{}'", node.as<std::string>()) : "a list or map";
    node.fail(fmt::format("key '{}': expected a whole number of replicates from 1 to {}, got {}", node.path(),
                          kMaxReplicates, got));
  };
  if (!node.is_scalar()) bad();
  long long n = 0;
  try {
    n = node.raw().as<long long>();
  } catch (const YAML::BadConversion&) {
    bad();  // "2.5", "four", "1e3"
  }
  if (n < 1 || n > kMaxReplicates) bad();
  return static_cast<int>(n);
}

std::uint64_t replicate_seed(std::uint64_t seed, int k) {
  if (k == 0) return seed;
  // splitmix64 (Steele, Lea & Flood 2014): consecutive k give unrelated seeds
  std::uint64_t z = seed + static_cast<std::uint64_t>(k) * 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return z & ((1ULL << 53) - 1);
}

StudyRun replicate_of(const StudyRun& point, int k) {
  StudyRun r = point;
  r.replicate = k;
  r.scene.block.seed = replicate_seed(point.scene.block.seed, k);
  r.id = run_id(r.scene);
  r.bed_key = terra::bed_key(r.scene.block, r.scene.bed);
  r.label = fmt::format("{}{}replicate={}", point.label, point.label.empty() ? "" : " ", k);
  return r;
}

}  // namespace campaign
