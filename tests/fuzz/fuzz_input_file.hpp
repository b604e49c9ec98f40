#pragma once
// The fuzz input as a file (the readers take paths): in /dev/shm when it exists, named
// per process so parallel fuzzing jobs do not share one, removed afterwards.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace fuzz {

class InputFile {
 public:
  InputFile(const std::string& bytes, const std::string& extension) {
    const std::filesystem::path folder = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
    path_ = (folder / ("wheelsoil_fuzz_" + std::to_string(::getpid()) + extension)).string();
    std::ofstream(path_, std::ios::binary | std::ios::trunc) << bytes;
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace fuzz
