#pragma once
// The engine's own version: bumped when a change can alter simulated numbers,
// so stored results and cached beds can say which engine made them.
namespace dem {
inline constexpr const char* kEngineVersion = "0.1.0";
}  // namespace dem
