#include "cli/output_path.hpp"

#include <fmt/format.h>

#include <optional>

#include "common/error.hpp"

namespace campaign {

namespace {

using wheelsoil::BadInputError;

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  if (std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec)) return std::filesystem::equivalent(a, b, ec);
  return std::filesystem::weakly_canonical(a, ec) == std::filesystem::weakly_canonical(b, ec);
}

// The first part of `path` (or `path` itself) that exists and is not a folder.
std::optional<std::filesystem::path> file_in_the_way(const std::filesystem::path& path) {
  std::filesystem::path walked;
  for (const auto& part : path) {
    walked /= part;
    std::error_code ec;
    if (!std::filesystem::exists(walked, ec)) return std::nullopt;
    if (!std::filesystem::is_directory(walked, ec)) return walked;
  }
  return std::nullopt;
}

}  // namespace

void prepare_output(const std::filesystem::path& out, OutputKind kind,
                    const std::vector<std::filesystem::path>& inputs) {
  if (out.empty()) throw BadInputError("--out: an empty path");
  for (const std::filesystem::path& input : inputs) {
    for (const std::string suffix : {"", "-wal", "-shm", "-journal"})
      if (same_file(out, input.string() + suffix))
        throw BadInputError(fmt::format("--out {}: that is an input of this command ({}); refusing to overwrite it",
                                        out.string(), input.string() + suffix));
  }
  std::error_code ec;
  const std::filesystem::path folder = kind == OutputKind::kFolder ? out : out.parent_path();
  if (kind == OutputKind::kFile && std::filesystem::is_directory(out, ec))
    throw BadInputError(fmt::format("--out {}: is a folder; give a file name", out.string()));
  if (folder.empty()) return;
  if (const auto blocker = file_in_the_way(folder))
    throw BadInputError(fmt::format("--out {}: {} is a file, not a folder", out.string(), blocker->string()));
  std::filesystem::create_directories(folder, ec);
  if (ec)
    throw wheelsoil::IoError(fmt::format("--out {}: cannot create the folder {}: {}", out.string(), folder.string(),
                                         ec.message()));
}

}  // namespace campaign
