#include "io/sealed_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>
#include <vector>

#include "common/checksum.hpp"
#include "common/error.hpp"

namespace dem::io {

namespace {

constexpr std::string_view kMagic = "wheelsoil sealed file 1\n";

using wheelsoil::ErrorCategory;

[[noreturn]] void io_fail(const std::filesystem::path& path, const std::string& what) {
  throw wheelsoil::Error(ErrorCategory::kIo, path.string() + ": " + what + ": " + std::strerror(errno));
}

class Fd {
 public:
  Fd(const std::filesystem::path& path, int flags) : fd_(::open(path.c_str(), flags | O_CLOEXEC)) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  [[nodiscard]] int get() const { return fd_; }

 private:
  int fd_;
};

// Reads exactly n bytes at offset (fewer only at the end of the file); returns the count.
std::size_t read_at(const Fd& fd, const std::filesystem::path& path, char* out, std::size_t n, off_t offset) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t got = ::pread(fd.get(), out + done, n - done, offset + static_cast<off_t>(done));
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) io_fail(path, "cannot read");
    if (got == 0) break;
    done += static_cast<std::size_t>(got);
  }
  return done;
}

// Bytes and FNV-1a 64 of everything after the seal block.
std::pair<std::size_t, std::uint64_t> digest_after_seal(const Fd& fd, const std::filesystem::path& path) {
  std::vector<char> buffer(1 << 20);
  std::uint64_t h = wheelsoil::kFnv1aBasis;
  std::size_t total = 0;
  for (;;) {
    const std::size_t n = read_at(fd, path, buffer.data(), buffer.size(), static_cast<off_t>(kSealBytes + total));
    if (n == 0) break;
    h = wheelsoil::fnv1a64(buffer.data(), n, h);
    total += n;
  }
  return {total, h};
}

std::string field(const std::string& header, std::string_view name) {
  std::istringstream in(header);
  for (std::string line; std::getline(in, line);)
    if (line.size() > name.size() + 1 && line.compare(0, name.size(), name) == 0 && line[name.size()] == ':')
      return line.substr(name.size() + 2);
  return "";
}

bool plain_text(std::string_view value) {
  for (const char c : value)
    if (c == '\n' || c == '\0') return false;
  return true;
}

}  // namespace

void seal_file(const std::filesystem::path& path, std::string_view kind, std::string_view identity) {
  if (!plain_text(kind) || !plain_text(identity))
    throw wheelsoil::Error(ErrorCategory::kInternal, path.string() + ": a seal's kind and identity are one line each");
  const Fd fd(path, O_RDWR);
  if (fd.get() < 0) io_fail(path, "cannot open to seal");
  char first[8] = {};
  // Hdf5File::create leaves the block zero-filled; anything else is not ours to overwrite
  if (read_at(fd, path, first, sizeof first, 0) != sizeof first || std::memcmp(first, "\0\0\0\0\0\0\0\0", 8) != 0)
    throw wheelsoil::Error(ErrorCategory::kInternal, path.string() + ": no empty seal block to write (not made by "
                                                                     "Hdf5File::create, or sealed already)");
  const auto [bytes, h] = digest_after_seal(fd, path);
  std::string header = std::string(kMagic) + "kind: " + std::string(kind) + "\nidentity: " + std::string(identity) +
                       "\nbytes: " + std::to_string(bytes) + "\nfnv1a64: " + wheelsoil::hex16(h) + "\n";
  if (header.size() > kSealBytes)
    throw wheelsoil::Error(ErrorCategory::kInternal, path.string() + ": identity too long for the seal block");
  header.resize(kSealBytes, '\0');
  if (::pwrite(fd.get(), header.data(), header.size(), 0) != static_cast<ssize_t>(header.size()))
    io_fail(path, "cannot write the seal");
}

bool is_sealed(const std::filesystem::path& path) {
  const Fd fd(path, O_RDONLY);
  if (fd.get() < 0) return false;
  std::string head(kMagic.size(), '\0');
  return read_at(fd, path, head.data(), head.size(), 0) == head.size() && head == kMagic;
}

Seal verify_seal(const std::filesystem::path& path, std::string_view kind) {
  const auto refuse = [&path](const std::string& why) -> wheelsoil::IntegrityError {
    return wheelsoil::IntegrityError(path.string() + ": " + why);
  };
  const Fd fd(path, O_RDONLY);
  if (fd.get() < 0) throw refuse(std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0 || !S_ISREG(st.st_mode)) throw refuse("not a regular file");
  std::string header(kSealBytes, '\0');
  const std::size_t got = read_at(fd, path, header.data(), header.size(), 0);
  if (header.compare(0, kMagic.size(), kMagic) != 0)
    throw refuse(got < kMagic.size() ? "truncated: " + std::to_string(got) + " bytes, shorter than a seal"
                                     : "not a sealed wheelsoil file (damaged, written by a version before sealed "
                                       "files, or by another program)");
  header.resize(std::min(header.find('\0'), header.size()));
  Seal seal;
  seal.kind = field(header, "kind");
  seal.identity = field(header, "identity");
  seal.checksum = field(header, "fnv1a64");
  const std::string bytes_text = field(header, "bytes");
  char* end = nullptr;
  seal.bytes = static_cast<std::size_t>(std::strtoull(bytes_text.c_str(), &end, 10));
  if (bytes_text.empty() || *end != '\0' || seal.checksum.size() != 16) throw refuse("its seal is damaged");
  if (seal.kind != kind) throw refuse("a " + seal.kind + " file, not a " + std::string(kind) + " file");
  const auto [bytes, h] = digest_after_seal(fd, path);
  if (bytes != seal.bytes)
    throw refuse(bytes < seal.bytes ? "truncated: " + std::to_string(bytes) + " of its " + std::to_string(seal.bytes) +
                                          " bytes after the seal"
                                    : "extended: " + std::to_string(bytes) + " bytes after the seal where it wrote " +
                                          std::to_string(seal.bytes));
  if (wheelsoil::hex16(h) != seal.checksum)
    throw refuse("damaged or edited: its content's checksum is " + wheelsoil::hex16(h) + ", its seal says " +
                 seal.checksum);
  return seal;
}

}  // namespace dem::io
