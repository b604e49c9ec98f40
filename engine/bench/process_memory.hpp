#pragma once
// Memory of this process from /proc/self/status, for the benchmarks' per-particle figures.
#include <fstream>
#include <string>

namespace bench {

// The field `key` ("VmRSS:" now, "VmHWM:" the peak) in MB; 0 if absent.
inline double status_megabytes(const std::string& key) {
  std::ifstream status("/proc/self/status");
  for (std::string word; status >> word;) {
    if (word == key) {
      double kb = 0;
      status >> kb;
      return kb / 1024.0;
    }
    std::getline(status, word);
  }
  return 0.0;
}

inline double resident_megabytes() { return status_megabytes("VmRSS:"); }
inline double peak_resident_megabytes() { return status_megabytes("VmHWM:"); }

}  // namespace bench
