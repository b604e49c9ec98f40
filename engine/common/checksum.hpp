#pragma once
// FNV-1a 64: the project's one content hash (bed keys, run ids, file checksums).
// Not cryptographic: it finds damage and edits, not a forger.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace wheelsoil {

inline constexpr std::uint64_t kFnv1aBasis = 1469598103934665603ULL;

[[nodiscard]] inline std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h = kFnv1aBasis) {
  const auto* c = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ULL;
  return h;
}
[[nodiscard]] inline std::uint64_t fnv1a64(std::string_view text, std::uint64_t h = kFnv1aBasis) {
  return fnv1a64(text.data(), text.size(), h);
}

// 16 lower-case hex digits
[[nodiscard]] inline std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace wheelsoil
